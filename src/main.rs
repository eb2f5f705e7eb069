//! The `vkshade` command line: argument parsing, messages and exit codes. It uses only the
//! library's public API. Exit codes: 0 success, 2 bad usage or bad input, 1 runtime failure.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context as _;
use clap::builder::PossibleValuesParser;
use clap::{Args, Parser, Subcommand, ValueEnum};
use vkshade::render::FileFormat;
use vkshade::scene::{PixelFormat, INTERPOLATIONS, MAX_SEGMENTS, MODELS};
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
    /// Measure every shading choice: GPU time and error against the exact image (report.md,
    /// report.csv, plots); with --stiff, the stability suite instead.
    Study(StudyArgs),
}

#[derive(Args)]
struct StudyArgs {
    /// The folder to write report.md, report.csv and plots/ into (created if missing).
    #[arg(short, long, default_value = "study")]
    output: PathBuf,
    /// The scene files to study: every *.toml in this folder [default: scenes/study, or
    /// tests/stiff with --stiff].
    #[arg(long)]
    scenes: Option<PathBuf>,
    /// A reduced grid (the Phong model; segments 8, 32, 128; no extra image sizes): under a minute.
    #[arg(long)]
    quick: bool,
    /// Run the stability suite (the stiff scenes, against the exact reference) and print its
    /// table instead of the study.
    #[arg(long)]
    stiff: bool,
    #[command(flatten)]
    device: DeviceArgs,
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
    /// Draw with the uniform-driven pipeline (the lecture's loop over uNumLights with its type
    /// switch) and leave nothing out: to measure what the specialised plan is worth.
    #[arg(long)]
    uber: bool,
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
    /// The shading model (overrides [shading] model).
    #[arg(long, value_parser = PossibleValuesParser::new(MODELS.iter().map(|m| m.0)))]
    model: Option<String>,
    /// Where the model is evaluated (overrides [shading] interpolation).
    #[arg(long, value_parser = PossibleValuesParser::new(INTERPOLATIONS.iter().map(|m| m.0)))]
    interpolation: Option<String>,
    /// Tessellation of every built-in mesh (overrides each object's segments).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SEGMENTS as i64))]
    segments: Option<u32>,
    /// Leave a light out of an object where all such lights together add at most this many
    /// 8-bit steps to any of its pixels (overrides [shading] light_cull_threshold; 0: only
    /// lights that add nothing).
    #[arg(long, value_parser = parse_threshold)]
    light_cull_threshold: Option<f64>,
}

#[derive(Args)]
struct RenderArgs {
    /// The scene file (TOML, format 1).
    scene: PathBuf,
    /// Where to write the frame: .png (8-bit) or .exr (RGBA32F, linear); replaced only by a
    /// complete file.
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

fn parse_threshold(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if (0.0..=255.0).contains(&x) => Ok(x),
        _ => Err(format!("must be a number of 8-bit steps in [0, 255], got {s}")),
    }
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
        Some(Command::Study(args)) => study(args),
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
    if let Some(name) = &overrides.model {
        scene.shading.model = MODELS.iter().find(|m| m.0 == name).expect("clap checked the name").1;
    }
    if let Some(name) = &overrides.interpolation {
        scene.shading.interpolation = INTERPOLATIONS.iter().find(|m| m.0 == name).expect("clap checked the name").1;
    }
    if let Some(threshold) = overrides.light_cull_threshold {
        scene.shading.light_cull_threshold = threshold;
    }
    if let Some(segments) = overrides.segments {
        for object in &mut scene.objects {
            let min = object.mesh.min_segments();
            if segments < min {
                return Err(bad_input(anyhow::anyhow!("--segments {segments}: a {} needs at least {min}", object.mesh.name())));
            }
            object.segments = segments;
        }
    }
    Ok(scene)
}

fn renderer(device: &DeviceArgs) -> Result<Renderer, Failure> {
    let validation = match device.validation {
        ValidationArg::Auto => Validation::IfInstalled,
        ValidationArg::On => Validation::Required,
        ValidationArg::Off => Validation::Off,
    };
    Renderer::new(Options { validation, uber: device.uber }).context("cannot start Vulkan").map_err(runtime)
}

fn render_default() -> Result<(), Failure> {
    let scene = Scene::default_scene();
    let renderer = renderer(&DeviceArgs { validation: ValidationArg::Auto, uber: false })?;
    draw(renderer, &scene, "the default scene", Path::new("frame.png"), false)
}

fn render(args: RenderArgs) -> Result<(), Failure> {
    let Some(format) = FileFormat::of(&args.output) else {
        return Err(bad_input(anyhow::anyhow!(
            "{}: unknown image format; the extension decides: .png (8-bit) or .exr (RGBA32F)",
            args.output.display()
        )));
    };
    let mut scene = load(&args.scene, &args.overrides)?;
    if format == FileFormat::Exr {
        scene.output.format = PixelFormat::Rgba32F;
    }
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

fn study(args: StudyArgs) -> Result<(), Failure> {
    use vkshade::study::{self, Grid, StudyScene};
    if args.stiff {
        return stiff(&args);
    }
    let dir = args.scenes.clone().unwrap_or_else(|| PathBuf::from("scenes/study"));
    let scenes = StudyScene::load_dir(&dir).map_err(bad_input)?;
    if scenes.is_empty() {
        return Err(bad_input(anyhow::anyhow!("{}: no *.toml scene files to study", dir.display())));
    }
    let mut renderer = renderer(&args.device)?;
    let plots_dir = args.output.join("plots");
    std::fs::create_dir_all(&plots_dir).with_context(|| format!("cannot create {}", plots_dir.display())).map_err(runtime)?;
    let samples = renderer.sample_counts();
    let grid = if args.quick { Grid::quick(samples) } else { Grid::full(samples) };
    let total = study::configurations(&scenes, &grid).len() as u64;
    let bar = indicatif::ProgressBar::new(total).with_style(
        indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} {msg} (about {eta} left)")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    let result = study::run(&mut renderer, &scenes, &grid, &mut |p| {
        bar.set_position(p.done as u64);
        let c = p.config;
        bar.set_message(format!("{} {} {} {}seg {}x", c.scene, c.model.name(), c.interpolation.name(), c.segments, c.samples));
    });
    bar.finish_and_clear();
    let result = result.context("the study failed").map_err(runtime)?;
    let mut plots = Vec::new();
    for group in study::plot_groups(&result) {
        let stem = group.stem();
        let (png, svg) = (plots_dir.join(format!("{stem}.png")), plots_dir.join(format!("{stem}.svg")));
        study::plot(&group.rows, &group.title(), &png, &svg).map_err(runtime)?;
        plots.push((group.scene.clone(), format!("plots/{stem}.png")));
    }
    study::write_csv(&result, &args.output.join("report.csv")).map_err(runtime)?;
    study::write_markdown(&result, &args.output.join("report.md"), &plots).map_err(runtime)?;
    println!(
        "{} configurations of {} scenes in {:.0} s -> {}/report.md, report.csv, {} plots",
        result.rows.len(),
        scenes.len(),
        result.elapsed.as_secs_f64(),
        args.output.display(),
        plots.len()
    );
    Ok(())
}

/// The stability suite: every stiff scene against the exact reference, as a table; exit 1 when a
/// case that is not ill-posed fails.
fn stiff(args: &StudyArgs) -> Result<(), Failure> {
    use vkshade::study::stiff;
    let dir = args.scenes.clone().unwrap_or_else(|| PathBuf::from("tests/stiff"));
    let cases = stiff::load_cases(&dir).map_err(bad_input)?;
    if cases.is_empty() {
        return Err(bad_input(anyhow::anyhow!("{}: no *.toml stiff scenes", dir.display())));
    }
    let mut renderer = renderer(&args.device)?;
    let mut outcomes = Vec::new();
    for case in &cases {
        let outcome = stiff::check(&mut renderer, &case.name, &case.scene).with_context(|| format!("case {}", case.name)).map_err(runtime)?;
        outcomes.push((outcome, case.ill_posed));
    }
    print!("{}", stiff::table(&outcomes));
    let failed = outcomes.iter().filter(|(o, ill_posed)| !ill_posed && !o.passed()).count();
    println!(
        "{} cases, {failed} failed (bounds: mean <= {} steps, at most {} pixels over 8 steps, no non-finite pixel, speckle or hole)",
        outcomes.len(),
        stiff::MEAN_LIMIT,
        stiff::OVER8_LIMIT
    );
    if failed > 0 {
        return Err(runtime(anyhow::anyhow!("{failed} stiff case(s) failed")));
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
    frame.save(output).map_err(runtime)?;
    let gpu = frame.gpu_time.map(|t| format!(", GPU {:.1} ms", t.as_secs_f64() * 1e3)).unwrap_or_default();
    let non_finite = frame.non_finite();
    let float = if frame.is_float() { format!(", rgba32f, {non_finite} non-finite pixels") } else { String::new() };
    println!(
        "{name} -> {}: {}x{}, {} sample{}{float}, on {}, {:.2} s{gpu}",
        output.display(),
        frame.width,
        frame.height,
        plan.samples,
        if plan.samples == 1 { "" } else { "s" },
        renderer.device_description(),
        start.elapsed().as_secs_f64(),
    );
    if non_finite > 0 {
        // Every accepted scene has finite, bounded colours: a NaN or infinity is the renderer's fault.
        return Err(runtime(anyhow::anyhow!(
            "{non_finite} pixels are not finite (NaN or infinity); that is a bug in vkshade, not in the scene: \
             please report it with the scene ({} holds the frame)",
            output.display()
        )));
    }
    let messages = renderer.validation_log().messages();
    if !messages.is_empty() {
        eprintln!("vkshade: warning: the validation layer reported {} message(s)", messages.len());
    }
    Ok(())
}
