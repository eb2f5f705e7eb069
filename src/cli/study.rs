//! `vkshade study`: error against run time for every shading choice; `--stiff`, the stability
//! suite.

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;

use super::{bad_input, renderer, runtime, DeviceArgs, Failure};

#[derive(Args)]
pub(crate) struct StudyArgs {
    /// The folder to write report.md, report.csv and plots/ into (created if missing).
    #[arg(short, long, default_value = "study")]
    pub(crate) output: PathBuf,
    /// The scene files to study: every *.toml in this folder [default: scenes/study, or
    /// tests/stiff with --stiff].
    #[arg(long)]
    pub(crate) scenes: Option<PathBuf>,
    /// A reduced grid (the Phong model; segments 8, 32, 128; no extra image sizes): under 2 minutes on 2 CPU cores.
    #[arg(long)]
    pub(crate) quick: bool,
    /// The frames each configuration is timed over (its GPU time is their median), after one
    /// warm-up frame.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub(crate) frames: u32,
    /// Run the stability suite (the stiff scenes, against the exact reference) and print its
    /// table instead of the study.
    #[arg(long)]
    pub(crate) stiff: bool,
    #[command(flatten)]
    pub(crate) device: DeviceArgs,
}

pub(crate) fn study(args: StudyArgs) -> Result<(), Failure> {
    use vkshade::study::{self, Grid, StudyScene};
    if args.stiff {
        return stiff(&args);
    }
    let dir = args.scenes.clone().unwrap_or_else(|| PathBuf::from("scenes/study"));
    let scenes = StudyScene::load_dir(&dir).map_err(bad_input)?;
    if scenes.is_empty() {
        return Err(bad_input(anyhow::anyhow!("{}: no *.toml scene files to study", dir.display())));
    }
    let plots_dir = args.output.join("plots");
    super::output_folder(&plots_dir)?;
    let mut renderer = renderer(&args.device, super::default_memory_budget())?;
    let samples = renderer.sample_counts();
    let mut grid = if args.quick { Grid::quick(samples) } else { Grid::full(samples) };
    grid.frames = args.frames as usize;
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
    super::save_pipeline_cache(&renderer);
    let mut plots = Vec::new();
    for group in study::plot_groups(&result) {
        let stem = group.stem();
        let (png, svg) = (plots_dir.join(format!("{stem}.png")), plots_dir.join(format!("{stem}.svg")));
        study::plot(&group.rows, &group.budgets, &group.title(), &png, &svg).map_err(runtime)?;
        plots.push((group.scene.clone(), format!("plots/{stem}.png")));
    }
    study::write_csv(&result, &args.output.join("report.csv")).map_err(runtime)?;
    study::budget::write_csv(&result, &args.output.join("budget.csv")).map_err(runtime)?;
    study::write_markdown(&result, &args.output.join("report.md"), &plots).map_err(runtime)?;
    outln!(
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
pub(crate) fn stiff(args: &StudyArgs) -> Result<(), Failure> {
    use vkshade::study::stiff;
    let dir = args.scenes.clone().unwrap_or_else(|| PathBuf::from("tests/stiff"));
    let cases = stiff::load_cases(&dir).map_err(bad_input)?;
    if cases.is_empty() {
        return Err(bad_input(anyhow::anyhow!("{}: no *.toml stiff scenes", dir.display())));
    }
    let mut renderer = renderer(&args.device, super::default_memory_budget())?;
    let mut current = String::new();
    let outcomes = stiff::run(&mut renderer, &cases, &mut |name| current = name.to_string())
        .map_err(|e| runtime(anyhow::anyhow!("case {current}: {e}")))?;
    super::save_pipeline_cache(&renderer);
    out!("{}", stiff::table(&outcomes));
    let failed = outcomes.iter().filter(|(o, held)| !o.holds(*held)).count();
    let variants = outcomes.iter().filter(|(o, _)| o.variant().is_some()).count();
    outln!(
        "{} cases and {variants} variants (other sample counts and interpolations), {failed} failed (bounds, at every sample count: \
         mean <= {} steps, at most {} pixels over 8 steps, no non-finite pixel, speckle or hole; other interpolations: no \
         non-finite pixel, speckle or hole)",
        cases.len(),
        stiff::MEAN_LIMIT,
        stiff::OVER8_LIMIT
    );
    if failed > 0 {
        return Err(runtime(anyhow::anyhow!("{failed} stiff row(s) failed")));
    }
    Ok(())
}

