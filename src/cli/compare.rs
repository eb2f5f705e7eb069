//! `vkshade reference`, the f64 twin's image of a scene on the CPU, and `vkshade compare`, two
//! images compared as the golden tests compare a render with its golden.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use super::{bad_input, runtime, Failure, Overrides};
use vkshade::compare::{Comparison, Tolerance};

#[derive(Args)]
pub(crate) struct ReferenceArgs {
    /// The scene file (TOML) or glTF file.
    pub(crate) scene: PathBuf,
    /// Where to write the image: .png (8-bit, as the GPU stores it) or .exr (RGBA32F, linear).
    #[arg(short, long, default_value = "reference.png")]
    pub(crate) output: PathBuf,
    #[command(flatten)]
    pub(crate) overrides: Overrides,
}

/// The twin's image: the same triangles as the GPU draws, one ray through each pixel centre,
/// lit in f64 by `src/lighting` (the twin of `glsl/lighting.glsl`), on every CPU.
pub(crate) fn reference(args: ReferenceArgs) -> Result<(), Failure> {
    let mut scene = super::load(&args.scene, &args.overrides)?;
    if scene.shading.literal {
        return Err(super::bad_input(anyhow::anyhow!(
            "{}: the twin is the oracle of lighting.glsl with its guards; the slide as written ([shading] literal) is undefined \
             where they matter (NaN on the GPU), and has no reference: `vkshade sheet robustness` shows what each guard changes",
            args.scene.display()
        )));
    }
    let destination = super::destination(&args.output, &mut scene, std::slice::from_ref(&args.scene))?;
    // The triangles `vkshade render` draws: under an error budget, its interpolation and segments
    // (every light per fragment: the twin has no vertex rate).
    if let Some(choice) = vkshade::render::accuracy::Choice::new(&scene, vkshade::render::accuracy::Views::Camera, Some(1)).map_err(runtime)? {
        scene = choice.apply(&scene);
    }
    let start = Instant::now();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let frame = vkshade::reference::Reference::new(&scene).map_err(bad_input)?.image(threads);
    frame.save_to(&destination).map_err(runtime)?;
    outln!(
        "{} -> {}: {}x{}, the f64 twin at pixel centres, {:.2} s on {threads} threads",
        args.scene.display(),
        args.output.display(),
        frame.width(),
        frame.height(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

#[derive(Args)]
pub(crate) struct CompareArgs {
    /// The image (PNG, or OpenEXR for float values).
    pub(crate) a: PathBuf,
    /// The image it is compared with (its reference).
    pub(crate) b: PathBuf,
    /// A pixel differs when a channel is off by more than this many 8-bit steps.
    #[arg(long, default_value_t = Tolerance::GOLDEN.steps, value_parser = steps)]
    pub(crate) tolerance: f64,
    /// The images match while at most this percentage of pixels differ.
    #[arg(long, value_name = "PERCENT", default_value_t = 100.0 * Tolerance::GOLDEN.differing, value_parser = percent)]
    pub(crate) differing: f64,
    /// Write the difference image here (each channel's difference times 16; PNG).
    #[arg(short, long)]
    pub(crate) output: Option<PathBuf>,
}

fn steps(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(format!("{s}: a tolerance is a number of 8-bit steps, 0 or more")),
    }
}

fn percent(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if (0.0..=100.0).contains(&x) => Ok(x),
        _ => Err(format!("{s}: a percentage is a number from 0 to 100")),
    }
}

/// Exit 0 where the images match, 1 where they differ, 2 where they cannot be read or compared.
pub(crate) fn compare(args: CompareArgs) -> Result<(), Failure> {
    let inputs = [args.a.clone(), args.b.clone()];
    let destination = args.output.as_ref().map(|path| vkshade::output::Destination::resolve(path, &inputs)).transpose().map_err(bad_input)?;
    let a = vkshade::compare::open(&args.a).map_err(bad_input)?;
    let b = vkshade::compare::open(&args.b).map_err(bad_input)?;
    let tolerance = Tolerance { steps: args.tolerance, differing: args.differing / 100.0 };
    let comparison = Comparison::of(&a, &b, tolerance).map_err(bad_input)?;
    if let Some(destination) = &destination {
        comparison.difference_image().save_to(destination).map_err(runtime)?;
    }
    let (w, h) = comparison.size;
    outln!("{} against {}, {w}x{h}: {comparison}", args.a.display(), args.b.display());
    if comparison.matches() {
        Ok(())
    } else {
        Err(runtime(anyhow::anyhow!("the images differ: {:.3} % of pixels over {} steps", 100.0 * comparison.differing_share(), args.tolerance)))
    }
}
