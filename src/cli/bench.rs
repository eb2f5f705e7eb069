//! `vkshade bench`: a scene's frames timed, warm, as a table or one JSON object.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use clap::Args;
use vkshade::render::timing::{self, Stats};

use super::{load, renderer, runtime, DeviceArgs, Failure, Overrides};

#[derive(Args)]
pub(crate) struct BenchArgs {
    /// The scene file (TOML, format 1) or glTF file (.gltf, .glb).
    pub(crate) scene: PathBuf,
    /// Timed frames.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) frames: u32,
    /// Frames drawn first and not timed (the driver may still specialise on the first).
    #[arg(long, default_value_t = 2)]
    pub(crate) warmup: u32,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also draw the error budget's choice once in float and measure it against the exact
    /// image: the largest interior error and the outline's distance, beside the prediction.
    #[arg(long)]
    pub(crate) exact: bool,
    #[command(flatten)]
    pub(crate) overrides: Overrides,
    #[command(flatten)]
    pub(crate) device: DeviceArgs,
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn json_stats(s: Option<Stats>) -> String {
    match s {
        Some(s) => format!("{{\"median\": {:.3}, \"min\": {:.3}, \"max\": {:.3}}}", ms(s.median), ms(s.min), ms(s.max)),
        None => "null".into(),
    }
}

/// A number as JSON has it: null where it is not finite (a prediction toon's bands have not).
fn json_number(x: f64) -> String {
    if x.is_finite() { format!("{x:.4}") } else { "null".into() }
}

fn text_stats(s: Option<Stats>) -> String {
    match s {
        Some(s) => format!("median {:8.2}   min {:8.2}   max {:8.2}", ms(s.median), ms(s.min), ms(s.max)),
        None => "-".into(),
    }
}

/// The process's peak resident memory (Linux: VmHWM), in MB.
fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// What one bench run measured.
struct Measured {
    scene: String,
    device: String,
    size: (u32, u32),
    samples: u32,
    variant: &'static str,
    triangles: usize,
    timing: timing::Timing,
    load: Duration,
    prepare: Duration,
    /// The error budget's choice's own time, milliseconds (made once, before preparing).
    choose: Option<f64>,
    /// `--exact`: the choice drawn in float against the exact image.
    exact: Option<vkshade::study::budget::BudgetRow>,
}

pub(crate) fn bench(args: BenchArgs) -> Result<(), Failure> {
    let measured = measure(&args)?;
    if args.json {
        outln!("{}", json(&measured));
    } else {
        table(&measured);
    }
    Ok(())
}

/// Loads, chooses, prepares and times the scene (and measures it against the exact image with
/// `--exact`).
fn measure(args: &BenchArgs) -> Result<Measured, Failure> {
    let start = Instant::now();
    let scene = load(&args.scene, &args.overrides)?;
    let load_time = start.elapsed();
    let exact_budget = match (args.exact, scene.output.budget()) {
        (true, None) => return Err(super::bad_input(anyhow::anyhow!("--exact measures an error budget's choice: give --error-budget STEPS or [output] error_budget"))),
        (true, budget) => budget,
        (false, _) => None,
    };
    let mut renderer = renderer(&args.device, args.overrides.budget())?;
    let start = Instant::now();
    // Chosen for the frames the bench draws, as many as wanted (the default budget too).
    let choice = renderer.choose(&scene, vkshade::render::accuracy::Views::Camera, None);
    let prepared = choice.and_then(|choice| renderer.prepare_chosen(&scene, choice)).context("preparing the scene failed").map_err(runtime)?;
    let prepare = start.elapsed();
    let (_, timing) = timing::time_frames(&prepared, args.warmup as usize, args.frames as usize, true)
        .context("rendering failed")
        .map_err(runtime)?;
    let exact = match exact_budget {
        Some(budget) => Some(vkshade::study::budget::ExactOf::new(&scene).and_then(|exact| vkshade::study::budget::measure_untimed(&mut renderer, &scene, budget, &exact)).context("measuring against the exact image failed").map_err(runtime)?),
        None => None,
    };
    super::save_pipeline_cache(&renderer);
    let plan = prepared.plan();
    Ok(Measured {
        scene: args.scene.display().to_string(),
        device: renderer.device_description(),
        size: (plan.width, plan.height),
        samples: plan.samples,
        variant: if plan.uber { "uber" } else { "specialised" },
        triangles: plan.objects.iter().map(|o| o.triangles).sum(),
        timing,
        load: load_time,
        prepare,
        choose: plan.budget.as_ref().map(|c| ms(c.time)),
        exact,
    })
}

/// `--json`: one object.
fn json(m: &Measured) -> String {
    let t = &m.timing;
    let exact = m.exact.as_ref().map_or("null".into(), |e| {
        format!(
            "{{\"budget\": {}, \"chosen\": {}, \"predicted_interior\": {}, \"measured_interior\": {}, \"predicted_outline_px\": {}, \"measured_outline_px\": {}}}",
            e.budget,
            super::json_string(&e.configuration()),
            json_number(e.predicted_interior()),
            json_number(e.interior),
            json_number(e.predicted_outline()),
            json_number(e.outline)
        )
    });
    format!(
        "{{\"scene\": {}, \"device\": {}, \"width\": {}, \"height\": {}, \"samples\": {}, \"frames\": {}, \"warmup\": {}, \
         \"gpu_ms\": {}, \"frame_ms\": {}, \"encode_ms\": {}, \"pipeline_ms\": {:.3}, \"prepare_ms\": {:.3}, \
         \"load_ms\": {:.3}, \"choose_ms\": {}, \"triangles\": {}, \"gpu_timestamps\": {}, \"variant\": \"{}\", \"peak_rss_mb\": {}, \"exact\": {exact}}}",
        super::json_string(&m.scene),
        super::json_string(&m.device),
        m.size.0,
        m.size.1,
        m.samples,
        t.frames.len(),
        t.warmup.len(),
        json_stats(t.gpu()),
        json_stats(t.frame()),
        json_stats(t.encode()),
        ms(t.compile),
        ms(m.prepare),
        ms(m.load),
        m.choose.map_or("null".into(), |c| format!("{c:.3}")),
        m.triangles,
        t.gpu_timestamps,
        m.variant,
        peak_rss_mb().map_or("null".into(), |mb| format!("{mb:.1}")),
    )
}

/// The table.
fn table(m: &Measured) {
    let t = &m.timing;
    outln!("{}: {}x{}, {} sample(s), {}, on {}", m.scene, m.size.0, m.size.1, m.samples, m.variant, m.device);
    outln!("  {} frames after {} warm-up; pipelines {:.1} ms, prepare {:.1} ms (ms below)", t.frames.len(), t.warmup.len(), ms(t.compile), ms(m.prepare));
    if let Some(choose) = m.choose {
        outln!("  the error budget's choice made in {choose:.1} ms");
    }
    let rate = m.triangles as f64 / m.load.as_secs_f64().max(1e-9);
    outln!("  scene loaded in {:.1} ms: {} triangles, {:.2} M triangles/s", ms(m.load), m.triangles, rate / 1e6);
    let gpu = if t.gpu_timestamps { "gpu" } else { "gpu (no timestamps: frame time)" };
    outln!("  {gpu:<7} {}", text_stats(t.gpu()));
    outln!("  {:<7} {}", "frame", text_stats(t.frame()));
    outln!("  {:<7} {}", "encode", text_stats(t.encode()));
    if let Some(mb) = peak_rss_mb() {
        outln!("  peak resident memory {mb:.0} MB");
    }
    if let Some(e) = &m.exact {
        outln!(
            "  error budget {} steps: {}; inside predicted {:.3}, measured {:.3} steps; outline predicted {:.2}, measured {:.2} px",
            e.budget,
            e.configuration(),
            e.predicted_interior(),
            e.interior,
            e.predicted_outline(),
            e.outline
        );
    }
}
