//! The `vkshade` command line: argument parsing, messages and exit codes. It uses only the
//! library's public API. Exit codes: 0 success, 2 bad usage or bad input, 1 runtime failure.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context as _;
use clap::{Args, Parser, Subcommand, ValueEnum};
use vkshade::{Options, Renderer, Scene, Validation};

#[derive(Parser)]
#[command(
    name = "vkshade",
    version,
    about = "Renders the lecture's local lighting and shading model offscreen with Vulkan.",
    long_about = "Renders the lecture's local lighting and shading model offscreen with Vulkan.\n\n\
                  With no arguments, renders the embedded default scene (a brass sphere under a \
                  point, a directional and a spot light) to ./frame.png."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file to a PNG.
    Render(RenderArgs),
    /// Print what a scene needs from the GPU and what is left out, without rendering.
    Plan(PlanArgs),
    /// Render the lecture's comparison pictures as labelled PNG grids.
    Sheet(SheetArgs),
}

#[derive(Args)]
struct SheetArgs {
    /// Which sheets (default: all): lighting, interpolation, shininess, blinn-phong, toon, gooch, materials.
    #[arg(value_parser = clap::builder::PossibleValuesParser::new(vkshade::sheet::NAMES))]
    names: Vec<String>,
    /// The folder to write NAME.png into (created if missing).
    #[arg(short, long, default_value = "sheets")]
    output: PathBuf,
    #[command(flatten)]
    device: DeviceArgs,
}

#[derive(Args)]
struct DeviceArgs {
    /// Khronos validation layer: on when installed (auto), required (on), or off.
    #[arg(long, value_enum, default_value_t = ValidationArg::Auto)]
    validation: ValidationArg,
}

#[derive(Args)]
struct Overrides {
    /// Image width in pixels (overrides [output] width).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: Option<u32>,
    /// Image height in pixels (overrides [output] height).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: Option<u32>,
    /// MSAA samples: 1, 2, 4 or 8 (overrides [output] samples).
    #[arg(long, value_parser = parse_samples)]
    samples: Option<u32>,
}

#[derive(Args)]
struct RenderArgs {
    /// The scene file (TOML, format 1).
    scene: PathBuf,
    /// Where to write the PNG; replaced only by a complete file.
    #[arg(short, long, default_value = "frame.png")]
    output: PathBuf,
    #[command(flatten)]
    overrides: Overrides,
    /// Also print the plan: what the scene needs and what is left out.
    #[arg(long)]
    plan: bool,
    #[command(flatten)]
    device: DeviceArgs,
}

#[derive(Args)]
struct PlanArgs {
    /// The scene file (TOML, format 1).
    scene: PathBuf,
    #[command(flatten)]
    overrides: Overrides,
    #[command(flatten)]
    device: DeviceArgs,
}

#[derive(Clone, Copy, ValueEnum)]
enum ValidationArg {
    Auto,
    On,
    Off,
}

fn parse_samples(s: &str) -> Result<u32, String> {
    match s.parse::<u32>() {
        Ok(n @ (1 | 2 | 4 | 8)) => Ok(n),
        _ => Err(format!("must be 1, 2, 4 or 8, got {s}")),
    }
}

/// A failure and the exit code it maps to.
struct Failure {
    code: u8,
    error: anyhow::Error,
}

fn bad_input(error: impl Into<anyhow::Error>) -> Failure {
    Failure { code: 2, error: error.into() }
}

fn runtime(error: impl Into<anyhow::Error>) -> Failure {
    Failure { code: 1, error: error.into() }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => render_default(),
        Some(Command::Render(args)) => render(args),
        Some(Command::Plan(args)) => plan(args),
        Some(Command::Sheet(args)) => sheet(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("vkshade: error: {:#}", failure.error);
            ExitCode::from(failure.code)
        }
    }
}

fn load(path: &Path, overrides: &Overrides) -> Result<Scene, Failure> {
    let mut scene = vkshade::scene::from_path(path).map_err(bad_input)?;
    if let Some(w) = overrides.width {
        scene.output.width = w;
    }
    if let Some(h) = overrides.height {
        scene.output.height = h;
    }
    if let Some(s) = overrides.samples {
        scene.output.samples = s;
    }
    Ok(scene)
}

fn renderer(device: &DeviceArgs) -> Result<Renderer, Failure> {
    let validation = match device.validation {
        ValidationArg::Auto => Validation::IfInstalled,
        ValidationArg::On => Validation::Required,
        ValidationArg::Off => Validation::Off,
    };
    Renderer::new(Options { validation }).context("cannot start Vulkan").map_err(runtime)
}

fn render_default() -> Result<(), Failure> {
    let scene = Scene::default_scene();
    let renderer = renderer(&DeviceArgs { validation: ValidationArg::Auto })?;
    draw(renderer, &scene, "the default scene", Path::new("frame.png"), false)
}

fn render(args: RenderArgs) -> Result<(), Failure> {
    let scene = load(&args.scene, &args.overrides)?;
    let renderer = renderer(&args.device)?;
    draw(renderer, &scene, &args.scene.display().to_string(), &args.output, args.plan)
}

fn plan(args: PlanArgs) -> Result<(), Failure> {
    let scene = load(&args.scene, &args.overrides)?;
    let renderer = renderer(&args.device)?;
    println!("device: {}", renderer.device_description());
    print!("{}", renderer.plan(&scene));
    Ok(())
}

fn sheet(args: SheetArgs) -> Result<(), Failure> {
    let names: Vec<&str> =
        if args.names.is_empty() { vkshade::sheet::NAMES.to_vec() } else { args.names.iter().map(String::as_str).collect() };
    let mut renderer = renderer(&args.device)?;
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("cannot create {}", args.output.display()))
        .map_err(runtime)?;
    for name in names {
        let start = Instant::now();
        let sheet = vkshade::sheet::by_name(name).expect("clap checked the name");
        let frame = sheet.render(&mut renderer).with_context(|| format!("rendering sheet {name}")).map_err(runtime)?;
        let path = args.output.join(format!("{name}.png"));
        frame.save_png(&path).map_err(runtime)?;
        println!("{}: {}x{}, {} cells, {:.2} s", path.display(), frame.width, frame.height, sheet.cells.len(), start.elapsed().as_secs_f64());
    }
    Ok(())
}

fn draw(mut renderer: Renderer, scene: &Scene, name: &str, output: &Path, show_plan: bool) -> Result<(), Failure> {
    let start = Instant::now();
    let plan = renderer.plan(scene);
    if show_plan {
        print!("{plan}");
    }
    if plan.samples != plan.requested_samples {
        eprintln!(
            "vkshade: note: {} offers no {}x MSAA; using {}x",
            renderer.device_description(),
            plan.requested_samples,
            plan.samples
        );
    }
    let frame = renderer.render(scene).context("rendering failed").map_err(runtime)?;
    frame.save_png(output).map_err(runtime)?;
    let gpu = frame.gpu_time.map(|t| format!(", GPU {:.1} ms", t.as_secs_f64() * 1e3)).unwrap_or_default();
    println!(
        "{name} -> {}: {}x{}, {} sample{}, on {}, {:.2} s{gpu}",
        output.display(),
        frame.width,
        frame.height,
        plan.samples,
        if plan.samples == 1 { "" } else { "s" },
        renderer.device_description(),
        start.elapsed().as_secs_f64(),
    );
    let messages = renderer.validation_log().messages();
    if !messages.is_empty() {
        eprintln!("vkshade: warning: the validation layer reported {} message(s)", messages.len());
    }
    Ok(())
}
