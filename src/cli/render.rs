//! `vkshade` (the default scene), `vkshade render` and `vkshade plan`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use vkshade::output::Destination;
use vkshade::render::accuracy::Views;
use vkshade::{Renderer, Scene};

use super::args::{DeviceArgs, Overrides, RenderArgs};
use super::{bad_input, load, renderer, runtime, Failure};

#[derive(Args)]
pub(crate) struct PlanArgs {
    /// The scene file (TOML, format 1) or glTF file (.gltf, .glb).
    pub(crate) scene: PathBuf,
    /// The plan of a sequence of this many frames, as `render --frames` draws it (an error
    /// budget chooses once for all its cameras).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=10_000_000))]
    pub(crate) frames: u32,
    /// The sequence's turn about the camera's target, degrees, as `render --orbit`.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = super::args::parse_orbit)]
    pub(crate) orbit: f64,
    #[command(flatten)]
    pub(crate) overrides: Overrides,
    #[command(flatten)]
    pub(crate) device: DeviceArgs,
}

pub(crate) fn render_default() -> Result<(), Failure> {
    let mut scene = Scene::default_scene();
    let destination = super::destination(Path::new("frame.png"), &mut scene, &[])?;
    let renderer = renderer(&DeviceArgs::default(), super::default_memory_budget())?;
    draw(renderer, &scene, "the default scene", &destination, false)
}

pub(crate) fn render(args: RenderArgs) -> Result<(), Failure> {
    if args.print_scene {
        let [path] = args.scenes.as_slice() else {
            return Err(bad_input(anyhow::anyhow!("--print-scene takes one glTF file")));
        };
        if !super::is_model(path) {
            return Err(bad_input(anyhow::anyhow!("--print-scene prints the scene made from a glTF file; {} is a scene file", path.display())));
        }
        out!("{}", super::model_scene(path, &args.overrides)?);
        return Ok(());
    }
    if super::capture::is_capture(&args) || vkshade::capture::Pattern::is_pattern(&args.output.to_string_lossy()) {
        return super::capture::capture(args);
    }
    let mut scene = load(&args.scenes[0], &args.overrides)?;
    let destination = super::destination(&args.output, &mut scene, &args.scenes)?;
    let renderer = renderer(&args.device, args.overrides.budget())?;
    draw(renderer, &scene, &args.scenes[0].display().to_string(), &destination, args.plan)
}

pub(crate) fn plan(args: PlanArgs) -> Result<(), Failure> {
    let scene = load(&args.scene, &args.overrides)?;
    let renderer = renderer(&args.device, args.overrides.budget())?;
    outln!("device: {}", renderer.device_description());
    // What `vkshade render` draws: one frame, or a sequence chosen for once.
    let views = match args.frames {
        1 => Views::Camera,
        n => Views::Cameras((0..n).map(|k| vkshade::capture::orbit(&scene.camera, args.orbit * k as f64 / n as f64)).collect()),
    };
    let plan = renderer.choose(&scene, views, Some(args.frames as u64)).and_then(|choice| renderer.plan_chosen(&scene, choice)).map_err(super::render_failure)?;
    out!("{plan}");
    Ok(())
}

/// Renders `scene` into `destination`. With the frame on standard output, what would be printed
/// there goes to standard error.
pub(crate) fn draw(mut renderer: Renderer, scene: &Scene, name: &str, destination: &Destination, show_plan: bool) -> Result<(), Failure> {
    let start = Instant::now();
    let failed = |e: vkshade::Error| match e {
        vkshade::Error::Timeout { .. } => runtime(anyhow::anyhow!("rendering failed: {e} (--timeout SECONDS)")),
        e @ vkshade::Error::Glsl { .. } => super::render_failure(e),
        e => runtime(anyhow::Error::new(e).context("rendering failed")),
    };
    // Prepared once: the plan said is the one drawn (an error budget's choice is made once).
    let spinner = super::Spinner::start("rendering");
    let choice = renderer.choose(scene, Views::Camera, Some(1));
    let prepared = choice.and_then(|choice| renderer.prepare_chosen(scene, choice));
    drop(spinner);
    let prepared = prepared.map_err(failed)?;
    let plan = prepared.plan().clone();
    let say = |text: std::fmt::Arguments| {
        if destination.is_stdout() {
            use std::io::Write as _;
            let _ = std::io::stderr().write_fmt(text);
        } else {
            super::write_stdout(text)
        }
    };
    if show_plan {
        say(format_args!("{plan}"));
    }
    if plan.samples != plan.requested_samples {
        note!(
            "vkshade: note: {} offers no {}x MSAA; using {}x",
            renderer.device_description(),
            plan.requested_samples,
            plan.samples
        );
    }
    let spinner = super::Spinner::start("rendering");
    let frame = prepared.draw().map_err(failed);
    drop(spinner);
    let frame = frame?;
    super::save_pipeline_cache(&renderer);
    frame.save_to(destination).map_err(runtime)?;
    let gpu = frame.gpu_time().map(|t| format!(", GPU {:.1} ms", t.as_secs_f64() * 1e3)).unwrap_or_default();
    let non_finite = frame.non_finite();
    let float = if frame.is_float() { format!(", rgba32f, {non_finite} non-finite pixels") } else { String::new() };
    say(format_args!(
        "{name} -> {}: {}x{}, {} sample{}{float}, on {}, {:.2} s{gpu}\n",
        destination.path.display(),
        frame.width(),
        frame.height(),
        plan.samples,
        if plan.samples == 1 { "" } else { "s" },
        renderer.device_description(),
        start.elapsed().as_secs_f64(),
    ));
    if non_finite > 0 && scene.shading.literal {
        note!("vkshade: note: {non_finite} pixels are not finite: the slide's code as written ([shading] literal) is undefined there");
    } else if non_finite > 0 {
        // Every accepted scene has finite, bounded colours: a NaN or infinity is the renderer's fault.
        return Err(runtime(anyhow::anyhow!(
            "{non_finite} pixels are not finite (NaN or infinity); that is a bug in vkshade, not in the scene: \
             please report it with the scene ({} holds the frame)",
            destination.path.display()
        )));
    }
    let messages = renderer.validation_log().messages();
    if !messages.is_empty() {
        note!("vkshade: warning: the validation layer reported {} message(s)", messages.len());
    }
    Ok(())
}
