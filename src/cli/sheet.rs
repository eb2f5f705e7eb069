//! `vkshade sheet`: the lecture's comparison pictures.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context as _;
use clap::Args;

use super::{bad_input, renderer, runtime, DeviceArgs, Failure};

#[derive(Args)]
pub(crate) struct SheetArgs {
    /// Which sheets (default: all): lighting, interpolation, shininess, blinn-phong, toon, gooch,
    /// materials, terms (one scene's equation, term by term) and robustness (the slide's code as
    /// written against vkshade's guards).
    #[arg(value_parser = clap::builder::PossibleValuesParser::new(vkshade::sheet::NAMES))]
    pub(crate) names: Vec<String>,
    /// The folder to write NAME.png into (created if missing).
    #[arg(short, long, default_value = "sheets")]
    pub(crate) output: PathBuf,
    /// The scene the terms sheet takes apart [default: scenes/terms.toml, built in].
    #[arg(long)]
    pub(crate) scene: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) device: DeviceArgs,
}

pub(crate) fn sheet(args: SheetArgs) -> Result<(), Failure> {
    let names: Vec<&str> =
        if args.names.is_empty() { vkshade::sheet::NAMES.to_vec() } else { args.names.iter().map(String::as_str).collect() };
    super::output_folder(&args.output)?;
    let mut renderer = renderer(&args.device, super::default_memory_budget())?;
    for name in names {
        let start = Instant::now();
        let sheet = match (&args.scene, name) {
            (Some(path), "terms") => {
                let scene = vkshade::scene::from_path(path).map_err(bad_input)?;
                vkshade::sheet::terms(&scene, &path.display().to_string()).map_err(|e| bad_input(anyhow::anyhow!("{}: {e}", path.display())))?
            }
            _ => vkshade::sheet::by_name(name).expect("clap checked the name"),
        };
        let frame = sheet.render(&mut renderer).with_context(|| format!("rendering sheet {name}")).map_err(runtime)?;
        let path = args.output.join(format!("{name}.png"));
        frame.save(&path).map_err(runtime)?;
        outln!("{}: {}x{}, {} cells, {:.2} s", path.display(), frame.width(), frame.height(), sheet.cells.len(), start.elapsed().as_secs_f64());
    }
    super::save_pipeline_cache(&renderer);
    Ok(())
}

