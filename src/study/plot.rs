//! Error against GPU time on log-log axes (plotters), as PNG and SVG: one colour per
//! interpolation, one marker per MSAA sample count, each series joined in order of
//! tessellation, and the Pareto front marked.

use super::budget::BudgetRow;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{pareto, Row};
use crate::error::{Error, Result};
use crate::scene::Interpolation;

/// DejaVu Sans, cut to the characters the labels use (assets/fonts/LICENSE).
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");
const SIZE: (u32, u32) = (960, 640);
/// Errors are drawn no lower than this (a log axis has no 0).
const FLOOR: f64 = 1e-3;
/// RMS of rounding to 8 bits: 1/sqrt(12) steps.
const ROUNDING: f64 = 0.288_675_134_594_812_9;

fn colour(interpolation: Interpolation) -> RGBColor {
    match interpolation {
        Interpolation::Flat => RGBColor(230, 120, 20),
        Interpolation::Gouraud => RGBColor(40, 100, 220),
        Interpolation::Phong => RGBColor(30, 150, 70),
    }
}

fn error(row: &Row) -> f64 {
    row.errors_f32.all.rmse.max(FLOOR)
}

fn time(row: &Row) -> f64 {
    (row.gpu.as_secs_f64() * 1e3).max(1e-3)
}

/// Draws `rows` (one scene, model and size) to `png` and `svg`, each whole or not at all.
/// Each of `chosen` (an error budget's choice: its GPU time, error and budget) is marked.
pub fn plot(rows: &[&Row], chosen: &[&BudgetRow], title: &str, png: &Path, svg: &Path) -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let registered = *REGISTERED.get_or_init(|| plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok());
    let failed = |what: &str, path: &Path, e: String| Error::Io {
        path: path.to_path_buf(),
        error: std::io::Error::other(format!("cannot draw the {what} plot: {e}")),
    };
    if !registered {
        return Err(failed("PNG", png, "the embedded font does not load".into()));
    }

    let mut pixels = vec![255u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, SIZE).into_drawing_area();
        draw(&root, rows, chosen, title).map_err(|e| failed("PNG", png, e))?;
        root.present().map_err(|e| failed("PNG", png, e.to_string()))?;
    }
    let image = crate::frame::Frame::from_rgba8(SIZE.0, SIZE.1, pixels.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect())?;
    image.save(png)?;

    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
        draw(&root, rows, chosen, title).map_err(|e| failed("SVG", svg, e))?;
        root.present().map_err(|e| failed("SVG", svg, e.to_string()))?;
    }
    crate::output::write_text(svg, &text)
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, rows: &[&Row], chosen: &[&BudgetRow], title: &str) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (t0, t1) = bounds(rows.iter().map(|r| time(r)).chain(chosen.iter().map(|b| marked(b).0)));
    let (e0, e1) = bounds(rows.iter().map(|r| error(r)).chain([ROUNDING]).chain(chosen.iter().map(|b| marked(b).1)));
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d((t0..t1).log_scale(), (e0..e1).log_scale())
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("GPU time per frame (ms, median of the timed frames)")
        .y_desc("RMSE over all pixels (8-bit steps, float frame)")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(e)?;

    let rounding = [(t0, ROUNDING), (t1, ROUNDING)];
    chart
        .draw_series(LineSeries::new(rounding, ShapeStyle::from(&BLACK.mix(0.35)).stroke_width(1)))
        .map_err(e)?
        .label("8-bit rounding alone (0.29)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.mix(0.35)));
    draw_rows(&mut chart, rows).map_err(e)?;
    draw_front(&mut chart, rows).map_err(e)?;
    draw_chosen(&mut chart, chosen).map_err(e)?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    Ok(())
}

/// The plot's axes: GPU time and error, both log scales.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>;
type Drawn<DB> = std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Where a budget's choice is marked: its GPU time and error.
fn marked(b: &BudgetRow) -> (f64, f64) {
    (b.gpu_ms.max(1e-3), b.rmse_all.max(FLOOR))
}

/// Each interpolation at each sample count: its rows by segments, a line with a marker each.
fn draw_rows<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, rows: &[&Row]) -> Drawn<DB> {
    let mut samples: Vec<u32> = rows.iter().map(|r| r.config.samples).collect();
    samples.sort();
    samples.dedup();
    for interpolation in [Interpolation::Flat, Interpolation::Gouraud, Interpolation::Phong] {
        let colour = colour(interpolation);
        for (k, &n) in samples.iter().enumerate() {
            let mut series: Vec<&Row> =
                rows.iter().copied().filter(|r| r.config.interpolation == interpolation && r.config.samples == n).collect();
            if series.is_empty() {
                continue;
            }
            series.sort_by_key(|r| r.config.segments);
            let points: Vec<(f64, f64)> = series.iter().map(|r| (time(r), error(r))).collect();
            chart.draw_series(LineSeries::new(points.clone(), colour.mix(0.6).stroke_width(if k == 0 { 2 } else { 1 })))?;
            let label = format!("{} {}x", interpolation.name(), n);
            let style = colour.filled();
            let anno = if k == 0 {
                chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, style)))?
            } else {
                chart.draw_series(points.iter().map(|&p| TriangleMarker::new(p, 5, style)))?
            };
            anno.label(label).legend(move |(x, y)| {
                if k == 0 {
                    Circle::new((x + 9, y), 4, style).into_dyn()
                } else {
                    TriangleMarker::new((x + 9, y), 5, style).into_dyn()
                }
            });
        }
    }

    Ok(())
}

/// The Pareto front as a staircase: from each optimal point, right to the next one's time, then
/// down.
fn draw_front<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, rows: &[&Row]) -> Drawn<DB> {
    let front: Vec<(f64, f64)> = pareto(rows, error).iter().map(|&i| (time(rows[i]), error(rows[i]))).collect();
    let mut stairs = Vec::new();
    for (i, &(t, err)) in front.iter().enumerate() {
        stairs.push((t, err));
        if let Some(&(next, _)) = front.get(i + 1) {
            stairs.push((next, err));
        }
    }
    chart
        .draw_series(LineSeries::new(stairs, BLACK.stroke_width(2)))
        ?
        .label("Pareto front (choose on it)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.stroke_width(2)));
    chart.draw_series(front.iter().map(|&p| Circle::new(p, 8, BLACK.stroke_width(2))))?;
    Ok(())
}

/// Each budget's choice: a red cross, labelled with the budget.
fn draw_chosen<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, chosen: &[&BudgetRow]) -> Drawn<DB> {
    let red = RGBColor(200, 0, 40);
    if !chosen.is_empty() {
        chart
            .draw_series(chosen.iter().map(|b| Cross::new(marked(b), 9, red.stroke_width(3))))
            ?
            .label("chosen by --error-budget (steps)")
            .legend(move |(x, y)| Cross::new((x + 9, y), 6, red.stroke_width(3)));
        chart
            .draw_series(chosen.iter().map(|b| {
                Text::new(format!("{}", b.budget), (marked(b).0 * 1.08, marked(b).1 * 1.12), ("sans-serif", 16).into_font().color(&red))
            }))
            ?;
    }
    Ok(())
}

/// A log axis's range around the values, with some room.
fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return (FLOOR, 1.0);
    }
    (lo / 1.5, (hi * 1.5).max(lo * 2.0))
}
