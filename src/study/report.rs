//! The study as `report.csv` (one row per configuration) and `report.md` (the tables, and what
//! they say for a given error budget, in words).

use std::fmt::Write as _;
use std::path::Path;

use super::{pareto, Row, Study};
use crate::output as atomic;
use crate::error::Result;
use crate::scene::{Interpolation, Model};

/// The columns of `report.csv`, in order.
pub const CSV_HEADER: &str = "scene,model,interpolation,segments,samples,width,height,triangles,light_cull_threshold,culled_lights,gpu_ms,compile_ms,first_ms,\
rmse,max,p99,psnr_db,flip,over2,over8,nonfinite,rmse_interior,max_interior,\
rmse_f32,max_f32,rmse_interior_f32,max_interior_f32,pixels,interior_pixels,outline_px,reference,command";

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Writes `report.csv` (whole or not at all).
pub fn write_csv(study: &Study, path: &Path) -> Result<()> {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for row in &study.rows {
        let (c, e, f) = (&row.config, &row.errors, &row.errors_f32);
        writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{:.3},{:.1},{:.3},{:.4},{:.4},{:.4},{:.3},{:.5},{:.6},{:.6},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{},{},{},{},{}",
            c.scene,
            c.model.name(),
            c.interpolation.name(),
            c.segments,
            c.samples,
            c.width,
            c.height,
            row.triangles,
            c.light_cull_threshold,
            row.culled_lights,
            ms(row.gpu),
            ms(row.compile),
            ms(row.first),
            e.all.rmse,
            e.all.max,
            e.all.p99,
            e.all.psnr_db(),
            row.flip,
            e.all.over2,
            e.all.over8,
            row.nonfinite,
            e.interior.rmse,
            e.interior.max,
            f.all.rmse,
            f.all.max,
            f.interior.rmse,
            f.interior.max,
            e.all.pixels,
            e.interior.pixels,
            row.outline.map_or(String::new(), |o| format!("{o:.3}")),
            row.reference,
            c.command()
        )
        .expect("writing to a String");
    }
    atomic::write_text(path, &out)
}

/// The error budgets the report answers for, in 8-bit steps of float RMSE over all pixels.
const BUDGETS: [f64; 5] = [8.0, 4.0, 2.0, 1.0, 0.5];

/// Writes `report.md`: per scene, the cheapest configuration for each error budget, the Pareto
/// front, how error falls with tessellation, and every row; `plots` are the plots' file names
/// (relative to the report) to show.
pub fn write_markdown(study: &Study, path: &Path, plots: &[(String, String)]) -> Result<()> {
    let mut md = String::new();
    let w = &mut md;
    let grid = &study.grid;
    let _ = writeln!(w, "# Error against run time\n");
    let _ = writeln!(
        w,
        "Device: {}. {} configurations in {:.0} s. Every configuration is rendered twice: in 8 bits (the PNG; \
         its frames are timed: GPU time from timestamps, the median of {} after {} warm-up frame(s), the pipeline \
         compile excluded and given on its own) and in RGBA32F (the error before rounding).\n",
        study.device,
        study.rows.len(),
        study.elapsed.as_secs_f64(),
        grid.frames,
        grid.warmup
    );
    let _ = writeln!(
        w,
        "The reference is exact: rays against the true sphere, ellipsoid, plane, cube and torus, lit in f64 by the \
         lecture's equations with the exact normal, averaged over the device's MSAA sample positions. Errors are in \
         8-bit steps (1/255). **All** pixels are those the exact image or the frame covers (silhouette error \
         included); the **interior** is pixels whose 5 x 5 neighbourhood lies on one smooth surface (shading error \
         only). Rounding to 8 bits alone adds 1/sqrt(12) = 0.29 steps RMS, so 8-bit RMSE cannot fall below about \
         0.29: the budgets below use the float RMSE over all pixels. `report.csv` has every figure of every row, \
         with the command that renders its image.\n"
    );
    for scene in scene_names(study) {
        let rows: Vec<&Row> = study.rows.iter().filter(|r| r.config.scene == scene).collect();
        let _ = writeln!(w, "## {scene}\n");
        for (name, file) in plots.iter().filter(|(s, _)| *s == scene) {
            let _ = writeln!(w, "![{name}]({file})\n");
        }
        for model in [Model::Phong, Model::BlinnPhong] {
            let rows: Vec<&Row> =
                rows.iter().copied().filter(|r| r.config.model == model && r.config.own_threshold && is_base_size(r, &rows)).collect();
            if rows.is_empty() {
                continue;
            }
            let _ = writeln!(w, "### {} model\n", model.name());
            reading(w, &rows);
            let size = (rows[0].config.width, rows[0].config.height);
            let chosen = study.budgets_of(&scene, model, size);
            w.push_str(&super::budget::markdown(&chosen));
            budget_table(w, &rows);
            convergence_table(w, &rows);
            let front = pareto(&rows, |r| r.errors_f32.all.rmse);
            let _ = writeln!(w, "Pareto front (no other configuration is both faster and more exact):\n");
            row_table(w, front.iter().map(|&i| rows[i]), false);
        }
        culling_table(w, &rows);
        let sizes: Vec<&Row> = rows.iter().copied().filter(|r| !is_base_size(r, &rows)).collect();
        if !sizes.is_empty() {
            let _ = writeln!(w, "### Other image sizes ({} model)\n", sizes[0].config.model.name());
            resolution_table(w, &rows);
        }
        let _ = writeln!(w, "<details><summary>Every configuration of {scene}, with the command that renders its image</summary>\n");
        row_table(w, rows.iter().copied(), true);
        let _ = writeln!(w, "</details>\n");
    }
    atomic::write_text(path, &md)
}

fn scene_names(study: &Study) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for row in &study.rows {
        if !names.contains(&row.config.scene) {
            names.push(row.config.scene.clone());
        }
    }
    names
}

/// Whether the row has the scene's own size (that of its first row).
fn is_base_size(row: &Row, scene_rows: &[&Row]) -> bool {
    let first = &scene_rows[0].config;
    (row.config.width, row.config.height) == (first.width, first.height)
}

fn describe(row: &Row) -> String {
    let c = &row.config;
    format!("{} at {} segments, {}x MSAA", c.interpolation.name(), c.segments, c.samples)
}

/// The cheapest row within `budget` (float RMSE over all pixels).
fn cheapest<'a>(rows: &[&'a Row], budget: f64) -> Option<&'a Row> {
    rows.iter().copied().filter(|r| r.errors_f32.all.rmse <= budget).min_by(|a, b| a.gpu.cmp(&b.gpu))
}

/// The reading in words: the cheapest choice per budget, and the most exact one.
fn reading(w: &mut String, rows: &[&Row]) {
    let best = rows.iter().min_by(|a, b| a.errors_f32.all.rmse.total_cmp(&b.errors_f32.all.rmse)).expect("not empty");
    let fastest = rows.iter().min_by(|a, b| a.gpu.cmp(&b.gpu)).expect("not empty");
    let _ = write!(
        w,
        "The fastest configuration, {} ({:.1} ms), is off by {:.2} steps RMS; the most exact, {} ({:.1} ms), by {:.3}. ",
        describe(fastest),
        ms(fastest.gpu),
        fastest.errors_f32.all.rmse,
        describe(best),
        ms(best.gpu),
        best.errors_f32.all.rmse
    );
    for budget in [2.0, 0.5] {
        match cheapest(rows, budget) {
            Some(r) => {
                let _ = write!(w, "Within {budget} steps, take {} ({:.1} ms). ", describe(r), ms(r.gpu));
            }
            None => {
                let _ = write!(w, "No configuration here is within {budget} steps. ");
            }
        }
    }
    msaa(w, rows);
    for interpolation in [Interpolation::Flat, Interpolation::Gouraud, Interpolation::Phong] {
        let first_within = rows
            .iter()
            .filter(|r| r.config.interpolation == interpolation && r.config.samples == rows[0].config.samples)
            .filter(|r| r.errors_f32.interior.rmse <= 1.0)
            .min_by_key(|r| r.config.segments);
        match first_within {
            Some(r) => {
                let _ = write!(w, "{} shading is within 1 step in the interior from {} segments. ", capital(interpolation.name()), r.config.segments);
            }
            None => {
                let _ = write!(w, "{} shading is never within 1 step in the interior here. ", capital(interpolation.name()));
            }
        }
    }
    let _ = writeln!(w, "\n");
}

/// What MSAA buys with Phong interpolation: up to which tessellation it lowers the error over
/// all pixels, and at what cost.
fn msaa(w: &mut String, rows: &[&Row]) {
    let phong = |segments: u32, samples: u32| {
        rows.iter().find(|r| (r.config.interpolation, r.config.segments, r.config.samples) == (Interpolation::Phong, segments, samples))
    };
    let Some(&most) = rows.iter().map(|r| r.config.samples).collect::<Vec<_>>().iter().max() else { return };
    if most == 1 {
        return;
    }
    let mut segments: Vec<u32> = rows.iter().map(|r| r.config.segments).collect();
    segments.sort();
    segments.dedup();
    let helps: Vec<u32> = segments
        .iter()
        .copied()
        .filter(|&s| matches!((phong(s, 1), phong(s, most)), (Some(a), Some(b)) if b.errors_f32.all.rmse < a.errors_f32.all.rmse))
        .collect();
    let cost: Vec<f64> = segments
        .iter()
        .filter_map(|&s| Some(ms(phong(s, most)?.gpu) / ms(phong(s, 1)?.gpu)))
        .collect();
    let cost = cost.iter().sum::<f64>() / cost.len().max(1) as f64;
    match helps.last() {
        Some(_) if helps.len() == segments.len() => {
            let _ = write!(w, "{most}x MSAA lowers the error at every tessellation, at {cost:.1} times the GPU time. ");
        }
        Some(up_to) => {
            let _ = write!(
                w,
                "{most}x MSAA (at {cost:.1} times the GPU time) lowers the error up to {up_to} segments, where the coarse \
                 silhouette dominates; finer than that it does not pay: it samples coverage, but shades once per pixel, \
                 at its centre. "
            );
        }
        None => {
            let _ = write!(w, "{most}x MSAA does not lower the error here (it shades once per pixel), at {cost:.1} times the GPU time. ");
        }
    }
}

fn capital(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_uppercase().chain(c).collect()).unwrap_or_default()
}

fn budget_table(w: &mut String, rows: &[&Row]) {
    let _ = writeln!(w, "| error budget (RMSE, steps) | cheapest configuration | GPU ms | RMSE | interior RMSE | max |");
    let _ = writeln!(w, "| --- | --- | --- | --- | --- | --- |");
    for budget in BUDGETS {
        match cheapest(rows, budget) {
            Some(r) => {
                let _ = writeln!(
                    w,
                    "| {budget} | {} | {:.1} | {:.3} | {:.3} | {:.1} |",
                    describe(r),
                    ms(r.gpu),
                    r.errors_f32.all.rmse,
                    r.errors_f32.interior.rmse,
                    r.errors_f32.all.max
                );
            }
            None => {
                let _ = writeln!(w, "| {budget} | none in this grid | | | | |");
            }
        }
    }
    let _ = writeln!(w);
}

/// Interior float RMSE by tessellation, one column per interpolation and sample count.
fn convergence_table(w: &mut String, rows: &[&Row]) {
    let mut columns: Vec<(Interpolation, u32)> = Vec::new();
    for r in rows {
        if !columns.contains(&(r.config.interpolation, r.config.samples)) {
            columns.push((r.config.interpolation, r.config.samples));
        }
    }
    let mut segments: Vec<u32> = rows.iter().map(|r| r.config.segments).collect();
    segments.sort();
    segments.dedup();
    let _ = writeln!(w, "Float RMSE over all pixels / in the interior, by tessellation:\n");
    let header: Vec<String> = columns.iter().map(|(i, s)| format!("{} {}x", i.name(), s)).collect();
    let _ = writeln!(w, "| segments | {} |", header.join(" | "));
    let _ = writeln!(w, "| --- |{}", " --- |".repeat(columns.len()));
    for s in segments {
        let cells: Vec<String> = columns
            .iter()
            .map(|&(i, n)| {
                rows.iter()
                    .find(|r| r.config.segments == s && r.config.interpolation == i && r.config.samples == n)
                    .map(|r| format!("{:.3} / {:.3}", r.errors_f32.all.rmse, r.errors_f32.interior.rmse))
                    .unwrap_or_default()
            })
            .collect();
        let _ = writeln!(w, "| {s} | {} |", cells.join(" | "));
    }
    let _ = writeln!(w);
}

/// Where the scene's rows differ in light-cull threshold: what culling buys and costs, at one
/// sample and about 64 segments.
fn culling_table(w: &mut String, rows: &[&Row]) {
    let mut thresholds: Vec<f64> = rows.iter().map(|r| r.config.light_cull_threshold).collect();
    thresholds.sort_by(f64::total_cmp);
    thresholds.dedup();
    if thresholds.len() < 2 {
        return;
    }
    // The tessellation nearest 64 segments that the grid has.
    let segments = rows.iter().map(|r| r.config.segments).min_by_key(|&s| (s as i64 - 64).abs()).unwrap_or(64);
    let _ = writeln!(w, "### Light culling\n");
    let _ = writeln!(
        w,
        "The same configurations with lights culled per object within each threshold (their bounds add up to at most \
         that many steps on any pixel; 0 culls only lights that add nothing), at {segments} segments and one sample:\n"
    );
    let _ = writeln!(w, "| threshold | model | interpolation | culled object-light pairs | GPU ms | RMSE (float) | max (float) |");
    let _ = writeln!(w, "| --- | --- | --- | --- | --- | --- | --- |");
    let picked = rows.iter().filter(|r| r.config.segments == segments && r.config.samples == 1 && is_base_size(r, rows));
    for r in picked {
        let c = &r.config;
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {:.2} | {:.3} | {:.2} |",
            c.light_cull_threshold,
            c.model.name(),
            c.interpolation.name(),
            r.culled_lights,
            ms(r.gpu),
            r.errors_f32.all.rmse,
            r.errors_f32.all.max
        );
    }
    let _ = writeln!(w);
}

fn resolution_table(w: &mut String, rows: &[&Row]) {
    let _ = writeln!(w, "| size | interpolation | segments | samples | GPU ms | RMSE (float) | interior RMSE (float) |");
    let _ = writeln!(w, "| --- | --- | --- | --- | --- | --- | --- |");
    let model = rows.iter().find(|r| !is_base_size(r, rows)).map(|r| r.config.model);
    for r in rows.iter().filter(|r| Some(r.config.model) == model && [64, 256].contains(&r.config.segments)) {
        let c = &r.config;
        let _ = writeln!(
            w,
            "| {}x{} | {} | {} | {} | {:.1} | {:.3} | {:.3} |",
            c.width,
            c.height,
            c.interpolation.name(),
            c.segments,
            c.samples,
            ms(r.gpu),
            r.errors_f32.all.rmse,
            r.errors_f32.interior.rmse
        );
    }
    let _ = writeln!(w);
}

fn row_table<'a>(w: &mut String, rows: impl Iterator<Item = &'a Row>, commands: bool) {
    let _ = writeln!(
        w,
        "| model | interpolation | segments | samples | size | triangles | GPU ms | RMSE 8-bit | max | p99 | FLIP | >2 | >8 | interior RMSE | RMSE float | interior float |{}",
        if commands { " command |" } else { "" }
    );
    let _ = writeln!(w, "|{}", " --- |".repeat(16 + commands as usize));
    for r in rows {
        let (c, e, f) = (&r.config, &r.errors, &r.errors_f32);
        let command = if commands { format!(" `{}` |", c.command()) } else { String::new() };
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {}x{} | {} | {:.2} | {:.3} | {:.1} | {:.2} | {:.4} | {:.2}% | {:.2}% | {:.3} | {:.3} | {:.3} |{command}",
            c.model.name(),
            c.interpolation.name(),
            c.segments,
            c.samples,
            c.width,
            c.height,
            r.triangles,
            ms(r.gpu),
            e.all.rmse,
            e.all.max,
            e.all.p99,
            r.flip,
            100.0 * e.all.over2,
            100.0 * e.all.over8,
            e.interior.rmse,
            f.all.rmse,
            f.interior.rmse
        );
    }
    let _ = writeln!(w);
}
