//! An error budget held to the measurement: a scene rendered with `error_budget` (in float, one
//! sample), against the exact image: the largest interior error and how far the outline moved,
//! beside what the plan predicted.

use crate::error::Result;
use crate::pixel::{standard_sample_positions, PixelFormat};
use crate::reference::{Exact, ExactImage};
use crate::render::accuracy::Choice;
use crate::render::timing::{time_frames, Stats};
use crate::render::{Prepared, Renderer};
use crate::scene::Scene;

/// The error budgets the study and the tests hold the prediction to, steps.
pub const BUDGETS: [f64; 3] = [0.5, 2.0, 8.0];

/// One scene at one budget: what was chosen, predicted and measured.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct BudgetRow {
    /// The budget, steps.
    pub budget: f64,
    /// What the plan chose for each object, with its predictions.
    pub choice: Choice,
    /// The largest interior error measured, steps, in float.
    pub interior: f64,
    /// The interior pixels measured.
    pub interior_pixels: usize,
    /// The largest distance of the outline from the true one, pixels.
    pub outline: f64,
    /// The float frame's RMSE over all covered pixels, steps (the study's plots' axis).
    pub rmse_all: f64,
    /// The GPU time of the 8-bit frame, ms (median of 5 after 3 drawn to warm up).
    pub gpu_ms: f64,
    /// Against the grid's cheapest within the same budget, timed side by side (the study's;
    /// None elsewhere, and where none of the grid is within the budget).
    pub beside: Option<Beside>,
    /// The scene's model and size.
    pub model: crate::scene::Model,
    /// See `model`.
    pub size: (u32, u32),
}

impl BudgetRow {
    /// The largest predicted interior error over the objects, steps (NaN where none has one).
    pub fn predicted_interior(&self) -> f64 {
        self.choice.objects.iter().map(|o| o.interior).fold(f64::NAN, f64::max)
    }

    /// The largest predicted outline distance over the objects, pixels.
    pub fn predicted_outline(&self) -> f64 {
        self.choice.objects.iter().map(|o| o.outline).fold(f64::NAN, f64::max)
    }

    /// Whether every object's prediction was within the budget.
    pub fn predicted_within(&self) -> bool {
        self.choice.objects.iter().all(|o| o.within)
    }

    /// The choice in words: `phong 184 seg` for each object.
    pub fn configuration(&self) -> String {
        let each: Vec<String> = self
            .choice
            .objects
            .iter()
            .map(|o| match o.mixed_rate() {
                Some(mixed) => format!("{} {} seg ({mixed})", o.interpolation.name(), o.segments),
                None => format!("{} {} seg", o.interpolation.name(), o.segments),
            })
            .collect();
        each.join(" + ")
    }
}

/// The rows of `rows` (one scene's grid) at one sample whose float interior error is within
/// `budget` and whose outline is within `outline` pixels of the true one, cheapest first as the
/// grid timed them: what a budget's choice is compared with.
fn cheapest_within<'a>(rows: &[&'a super::Row], budget: f64, outline: f64) -> Vec<&'a super::Row> {
    let meets = |r: &super::Row| r.config.samples == 1 && r.errors_f32.interior.max <= budget && r.outline.is_some_and(|o| o <= outline);
    let mut within: Vec<&super::Row> = rows.iter().copied().filter(|r| meets(r)).collect();
    within.sort_by_key(|r| r.gpu);
    within
}

/// The exact image a scene's frames are measured against at one sample, whatever the budget: it
/// reads none of what a choice changes (interpolation, segments, rates), so one serves every
/// budget of the scene and its camera.
pub struct ExactOf {
    exact: Exact,
    image: ExactImage,
}

impl ExactOf {
    /// `scene`'s exact shapes and its exact image at the pixels' centres.
    pub fn new(scene: &Scene) -> Result<ExactOf> {
        let exact = Exact::new(scene)?;
        let image = exact.image(standard_sample_positions(1).unwrap_or(&[(0.5, 0.5)]));
        Ok(ExactOf { exact, image })
    }
}

/// `scene` rendered with an error budget of `budget` steps, measured: the float frame against
/// the exact image (`exact`, of the same scene and camera), and the 8-bit frame (the grid's)
/// timed.
pub fn measure(renderer: &mut Renderer, scene: &Scene, budget: f64, exact: &ExactOf) -> Result<BudgetRow> {
    let mut row = measure_untimed(renderer, scene, budget, exact)?;
    let mut scene = scene.clone();
    scene.output.error_budget = Some(budget);
    let (_, timing) = time_frames(&at_8_bits(renderer, &scene, &row.choice)?, 3, 5, false)?;
    row.gpu_ms = ms(timing.median());
    Ok(row)
}

/// [`measure`] but for the timing (`gpu_ms` is NaN): what holds the prediction to the
/// measurement without timing a frame.
pub fn measure_untimed(renderer: &mut Renderer, scene: &Scene, budget: f64, exact: &ExactOf) -> Result<BudgetRow> {
    let mut scene = scene.clone();
    scene.output.error_budget = Some(budget);
    // A scene with a budget has a choice, once it validates.
    scene.validate()?;
    let Some(choice) = Choice::for_scene(&scene)? else {
        return Err(crate::Error::InvalidArgument { message: format!("an error budget of {budget} steps chooses nothing for this scene") });
    };
    scene.output.format = PixelFormat::Rgba32F;
    let frame = renderer.prepare_chosen(&scene, Some(choice.clone()))?.draw()?;
    let held = against_exact(&frame, exact)?;
    Ok(BudgetRow {
        budget,
        choice,
        interior: held.interior,
        interior_pixels: held.interior_pixels,
        outline: held.outline,
        rmse_all: held.rmse_all,
        gpu_ms: f64::NAN,
        beside: None,
        model: scene.shading.model,
        size: (scene.output.width, scene.output.height),
    })
}

/// A float frame of `scene` drawn as `choice` chose, against the exact image.
#[derive(Clone, Copy, Debug)]
#[non_exhaustive]
pub struct Held {
    /// The largest interior error, steps.
    pub interior: f64,
    /// The interior pixels.
    pub interior_pixels: usize,
    /// The largest distance of the outline from the true one, pixels.
    pub outline: f64,
    /// The RMSE over all covered pixels, steps.
    pub rmse_all: f64,
}

/// `frame` (float, one sample), drawn of a scene as a choice chose, against its exact image
/// (`exact`, of the scene and the frame's camera).
pub fn against_exact(frame: &crate::frame::Frame, exact: &ExactOf) -> Result<Held> {
    let measured = super::metrics::measure(frame, &exact.image)?;
    let outline = super::outline::outline_px(frame, &exact.exact);
    Ok(Held { interior: measured.interior.max, interior_pixels: measured.interior.pixels, outline, rmse_all: measured.all.rmse })
}

/// `scene` (with its budget) prepared at 8 bits, as the grid's frames are, as `choice` chose.
fn at_8_bits(renderer: &mut Renderer, scene: &Scene, choice: &Choice) -> Result<Prepared> {
    let mut scene = scene.clone();
    scene.output.format = PixelFormat::Rgba8;
    renderer.prepare_chosen(&scene, Some(choice.clone()))
}

/// The grid's configurations compared with a choice, timed again beside it.
const CANDIDATES: usize = 3;
/// Rounds of that: each draws every one of them in turn.
const ROUNDS: usize = 4;

/// `row` (of `scene`) against the [`CANDIDATES`] cheapest configurations of its grid (`rows`)
/// within the same budgets (interior and outline), all timed again in [`ROUNDS`] alternating
/// rounds: times taken minutes apart on a noisy machine make a ratio that says little, and the
/// least of a grid's noisy times is biased low. None where no configuration of the grid is
/// within the budgets.
pub fn beside(renderer: &mut Renderer, scene: &Scene, row: &BudgetRow, rows: &[&super::Row], grid: &super::Grid) -> Result<Option<Beside>> {
    let mut candidates = cheapest_within(rows, row.budget, scene.output.silhouette_budget);
    candidates.truncate(CANDIDATES);
    if candidates.is_empty() {
        return Ok(None);
    }
    let mut budgeted = scene.clone();
    budgeted.output.error_budget = Some(row.budget);
    let mut prepared = vec![at_8_bits(renderer, &budgeted, &row.choice)?];
    for c in &candidates {
        prepared.push(renderer.prepare(&c.config.apply(scene, PixelFormat::Rgba8))?);
    }
    // A round untimed first (the device and the CPU settle after the exact image's burst),
    // then each round in another order, so that none is always drawn first.
    for p in &prepared {
        time_frames(p, grid.warmup, grid.frames, false)?;
    }
    let mut times = vec![Vec::new(); prepared.len()];
    for round in 0..ROUNDS {
        for k in 0..prepared.len() {
            let i = (k + round) % prepared.len();
            times[i].extend(time_frames(&prepared[i], grid.warmup, grid.frames, false)?.1.frames.iter().map(|f| f.gpu));
        }
    }
    let median = |t: &[std::time::Duration]| Stats::of(t.iter().copied()).map_or(f64::NAN, |s| ms(s.median));
    let (best, grid_ms) = (1..times.len()).map(|i| (i, median(&times[i]))).min_by(|a, b| a.1.total_cmp(&b.1)).expect("one candidate at least");
    let c = &candidates[best - 1];
    Ok(Some(Beside {
        grid: format!("{} {} seg", c.config.interpolation.name(), c.config.segments),
        grid_interior: c.errors_f32.interior.max,
        grid_outline: c.outline.unwrap_or(f64::NAN),
        grid_ms,
        chosen_ms: median(&times[0]),
    }))
}

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// A budget's choice and the grid's cheapest configuration within the same budget, timed in the
/// same rounds.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Beside {
    /// The grid's configuration, in words (`phong 64 seg`).
    pub grid: String,
    /// Its float interior maximum, as the grid measured it, steps.
    pub grid_interior: f64,
    /// Its outline's distance from the true one, as the grid measured it, pixels.
    pub grid_outline: f64,
    /// Its GPU time, ms: the median of the rounds' frames.
    pub grid_ms: f64,
    /// The choice's GPU time in the same rounds, ms.
    pub chosen_ms: f64,
}

impl Beside {
    /// The choice's time over the grid's.
    pub fn ratio(&self) -> f64 {
        self.chosen_ms / self.grid_ms
    }
}

/// The budgets' rows of one scene: what was chosen, predicted and measured, and the cheapest
/// grid configuration within the same budget, timed beside it.
pub fn markdown(budgets: &[&BudgetRow]) -> String {
    use std::fmt::Write;
    let mut w = String::new();
    if budgets.is_empty() {
        return w;
    }
    let _ = writeln!(
        w,
        "Chosen by error budget (`--error-budget STEPS`, one sample, outline within 0.5 px), against the cheapest \
         configurations of the grid whose float interior maximum and outline are within the same budgets, timed again side by side \
         ({ROUNDS} alternating rounds with the {CANDIDATES} cheapest; the fastest of them shown):\n"
    );
    let _ = writeln!(w, "| budget | chosen | predicted inside / outline | measured inside / outline | cheapest of the grid within it | GPU ms side by side | ratio |");
    let _ = writeln!(w, "| --- | --- | --- | --- | --- | --- | --- |");
    for b in budgets {
        let (grid, times, ratio) = match &b.beside {
            Some(g) => (format!("{} ({:.3} / {:.2} px)", g.grid, g.grid_interior, g.grid_outline), format!("{:.2} / {:.2}", g.chosen_ms, g.grid_ms), format!("{:.2}", g.ratio())),
            None => ("none".into(), "-".into(), "-".into()),
        };
        let _ = writeln!(
            w,
            "| {} | {} | {:.3} / {:.2} px | {:.3} / {:.2} px | {grid} | {times} | {ratio} |",
            b.budget,
            b.configuration(),
            b.predicted_interior(),
            b.predicted_outline(),
            b.interior,
            b.outline,
        );
    }
    let _ = writeln!(w);
    w
}

/// `budget.csv`: one row per scene and budget.
pub fn write_csv(study: &super::Study, path: &std::path::Path) -> Result<()> {
    let mut text = String::from(
        "scene,budget,chosen,predicted_interior,predicted_outline_px,measured_interior,measured_outline_px,gpu_ms,\
         grid_cheapest,grid_cheapest_interior,grid_cheapest_outline_px,beside_chosen_ms,beside_grid_ms,ratio\n",
    );
    for (scene, b) in &study.budgets {
        let grid = b.beside.as_ref().map_or(",,,,,".into(), |g| {
            format!("{},{:.4},{:.4},{:.4},{:.4},{:.4}", g.grid, g.grid_interior, g.grid_outline, g.chosen_ms, g.grid_ms, g.ratio())
        });
        text += &format!(
            "{scene},{},\"{}\",{:.4},{:.4},{:.4},{:.4},{:.4},{grid}\n",
            b.budget,
            b.configuration(),
            b.predicted_interior(),
            b.predicted_outline(),
            b.interior,
            b.outline,
            b.gpu_ms
        );
    }
    crate::output::write_text(path, &text)
}

