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

pub(crate) fn bench(args: BenchArgs) -> Result<(), Failure> {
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
    let prepared = renderer.prepare_chosen(&scene, choice).context("preparing the scene failed").map_err(runtime)?;
    let prepare = start.elapsed();
    let (_, timing) = timing::time_frames(&prepared, args.warmup as usize, args.frames as usize, true)
        .context("rendering failed")
        .map_err(runtime)?;
    let measured = match exact_budget {
        Some(budget) => Some(vkshade::study::budget::measure_untimed(&mut renderer, &scene, budget).context("measuring against the exact image failed").map_err(runtime)?),
        None => None,
    };
    super::save_pipeline_cache(&renderer);
    let plan = prepared.plan();
    // The error budget's choice: made once, before the scene was prepared.
    let choose = plan.budget.as_ref().map(|c| ms(c.time));
    let variant = if plan.uber { "uber" } else { "specialised" };
    let triangles: usize = plan.objects.iter().map(|o| o.triangles).sum();
    let scene_name = args.scene.display().to_string();
    if args.json {
        outln!(
            "{{\"scene\": {}, \"device\": {}, \"width\": {}, \"height\": {}, \"samples\": {}, \"frames\": {}, \"warmup\": {}, \
             \"gpu_ms\": {}, \"frame_ms\": {}, \"encode_ms\": {}, \"pipeline_ms\": {:.3}, \"prepare_ms\": {:.3}, \
             \"load_ms\": {:.3}, \"choose_ms\": {}, \"triangles\": {}, \"gpu_timestamps\": {}, \"variant\": \"{variant}\", \"peak_rss_mb\": {}, \"exact\": {}}}",
            super::json_string(&scene_name),
            super::json_string(&renderer.device_description()),
            plan.width,
            plan.height,
            plan.samples,
            timing.frames.len(),
            timing.warmup.len(),
            json_stats(timing.gpu()),
            json_stats(timing.frame()),
            json_stats(timing.encode()),
            ms(timing.compile),
            ms(prepare),
            ms(load_time),
            choose.map_or("null".into(), |t| format!("{t:.3}")),
            triangles,
            timing.gpu_timestamps,
            peak_rss_mb().map_or("null".into(), |m| format!("{m:.1}")),
            measured.as_ref().map_or("null".into(), |m| format!(
                "{{\"budget\": {}, \"chosen\": {}, \"predicted_interior\": {}, \"measured_interior\": {}, \"predicted_outline_px\": {}, \"measured_outline_px\": {}}}",
                m.budget,
                super::json_string(&m.configuration()),
                json_number(m.predicted_interior()),
                json_number(m.interior),
                json_number(m.predicted_outline()),
                json_number(m.outline)
            )),
        );
        return Ok(());
    }
    outln!("{scene_name}: {}x{}, {} sample(s), {variant}, on {}", plan.width, plan.height, plan.samples, renderer.device_description());
    outln!(
        "  {} frames after {} warm-up; pipelines {:.1} ms, prepare {:.1} ms (ms below)",
        timing.frames.len(),
        timing.warmup.len(),
        ms(timing.compile),
        ms(prepare)
    );
    if let Some(choose) = choose {
        outln!("  the error budget's choice made in {choose:.1} ms");
    }
    let rate = triangles as f64 / load_time.as_secs_f64().max(1e-9);
    outln!("  scene loaded in {:.1} ms: {triangles} triangles, {:.2} M triangles/s", ms(load_time), rate / 1e6);
    let gpu = if timing.gpu_timestamps { "gpu" } else { "gpu (no timestamps: frame time)" };
    outln!("  {gpu:<7} {}", text_stats(timing.gpu()));
    outln!("  {:<7} {}", "frame", text_stats(timing.frame()));
    outln!("  {:<7} {}", "encode", text_stats(timing.encode()));
    if let Some(mb) = peak_rss_mb() {
        outln!("  peak resident memory {mb:.0} MB");
    }
    if let Some(m) = &measured {
        outln!(
            "  error budget {} steps: {}; inside predicted {:.3}, measured {:.3} steps; outline predicted {:.2}, measured {:.2} px",
            m.budget,
            m.configuration(),
            m.predicted_interior(),
            m.interior,
            m.predicted_outline(),
            m.outline
        );
    }
    Ok(())
}
