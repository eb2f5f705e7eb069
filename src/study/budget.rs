//! An error budget held to the measurement: a scene rendered with `error_budget` (in float, one
//! sample), against the exact image: the largest interior error and how far the outline moved,
//! beside what the plan predicted.

use crate::error::Result;
use crate::pixel::{standard_sample_positions, PixelFormat};
use crate::reference::Exact;
use crate::render::accuracy::Choice;
use crate::render::Renderer;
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
    /// The GPU time of the frame, ms (median of 5 after a warm-up).
    pub gpu_ms: f64,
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

/// The cheapest of `rows` (one scene's grid) at one sample whose float interior error is within
/// `budget`: what a budget's choice is compared with.
pub fn cheapest_within<'a>(rows: &[&'a super::Row], budget: f64) -> Option<&'a super::Row> {
    rows.iter().copied().filter(|r| r.config.samples == 1 && r.errors_f32.interior.max <= budget).min_by_key(|r| r.gpu)
}

/// The grid's cheapest configuration within `budget`, in words, its interior error (steps) and
/// its GPU time (ms).
fn grid_cheapest(rows: &[&super::Row], budget: f64) -> Option<(String, f64, f64)> {
    let r = cheapest_within(rows, budget)?;
    Some((format!("{} {} seg", r.config.interpolation.name(), r.config.segments), r.errors_f32.interior.max, r.gpu.as_secs_f64() * 1e3))
}

/// `scene` rendered with an error budget of `budget` steps, measured.
pub fn measure(renderer: &mut Renderer, scene: &Scene, budget: f64) -> Result<BudgetRow> {
    let mut scene = scene.clone();
    scene.output.error_budget = Some(budget);
    scene.output.format = PixelFormat::Rgba32F;
    let prepared = renderer.prepare(&scene)?;
    let choice = prepared.plan().budget.clone().expect("a scene with an error budget has a choice");
    let (frame, timing) = crate::render::timing::time_frames(&prepared, 1, 5, false)?;
    let timing = timing.median().as_secs_f64() * 1e3;
    let exact = Exact::new(&choice.apply(&scene))?;
    let image = exact.image(standard_sample_positions(1).unwrap_or(&[(0.5, 0.5)]));
    let measured = super::metrics::measure(&frame, &image)?;
    let outline = super::outline::outline_px(&frame, &exact);
    Ok(BudgetRow { budget, choice, interior: measured.interior.max, interior_pixels: measured.interior.pixels, outline, rmse_all: measured.all.rmse, gpu_ms: timing, model: scene.shading.model, size: (scene.output.width, scene.output.height) })
}

/// The budgets' rows of one scene against its grid (`rows`: its own size and model): what was
/// chosen, predicted and measured, and the cheapest grid configuration within the same budget.
pub fn markdown(rows: &[&super::Row], budgets: &[&BudgetRow]) -> String {
    use std::fmt::Write;
    let mut w = String::new();
    if budgets.is_empty() {
        return w;
    }
    let _ = writeln!(
        w,
        "Chosen by error budget (`--error-budget STEPS`, one sample, outline within 0.5 px), against the cheapest \
         configuration of the grid whose float interior maximum is within the same budget, timed in this run:\n"
    );
    let _ = writeln!(w, "| budget | chosen | predicted inside / outline | measured inside / outline | GPU ms | cheapest of the grid within it | its GPU ms | ratio |");
    let _ = writeln!(w, "| --- | --- | --- | --- | --- | --- | --- | --- |");
    for b in budgets {
        let (grid, grid_ms, ratio) = match grid_cheapest(rows, b.budget) {
            Some((grid, error, ms)) => (format!("{grid} ({error:.3})"), format!("{ms:.2}"), format!("{:.2}", b.gpu_ms / ms)),
            None => ("none".into(), "-".into(), "-".into()),
        };
        let _ = writeln!(
            w,
            "| {} | {} | {:.3} / {:.2} px | {:.3} / {:.2} px | {:.2} | {grid} | {grid_ms} | {ratio} |",
            b.budget,
            b.configuration(),
            b.predicted_interior(),
            b.predicted_outline(),
            b.interior,
            b.outline,
            b.gpu_ms
        );
    }
    let _ = writeln!(w);
    w
}

/// `budget.csv`: one row per scene and budget.
pub fn write_csv(study: &super::Study, path: &std::path::Path) -> Result<()> {
    let mut text = String::from("scene,budget,chosen,predicted_interior,predicted_outline_px,measured_interior,measured_outline_px,gpu_ms,grid_cheapest,grid_cheapest_ms\n");
    for (scene, b) in &study.budgets {
        let rows: Vec<&super::Row> =
            study.rows.iter().filter(|r| r.config.scene == *scene && r.config.model == b.model && (r.config.width, r.config.height) == b.size && r.config.own_threshold).collect();
        let (grid, ms) = grid_cheapest(&rows, b.budget).map_or((String::new(), String::new()), |(grid, _, ms)| (grid, format!("{ms:.4}")));
        text += &format!(
            "{scene},{},\"{}\",{:.4},{:.4},{:.4},{:.4},{:.4},{grid},{ms}\n",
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
