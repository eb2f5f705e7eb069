//! `vkshade view`: the scene in a window (`vkshade::view`), the window's news on standard error
//! and what it saves on standard output.

use std::path::PathBuf;

use clap::Args;

use super::{bad_input, runtime, validation_choice, DeviceArgs, Failure, ValidationArg};

#[derive(Args)]
pub(crate) struct ViewArgs {
    /// The scene file (TOML) or glTF file to show [default: the default scene, a brass sphere
    /// under three lights].
    pub(crate) scene: Option<PathBuf>,
    /// The window's size [default: the scene's [output] size].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub(crate) size: Option<(u32, u32)>,
    /// Present this many frames, then close (scripted runs: tests, screenshots for the docs).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) exit_after: Option<u64>,
    /// With --exit-after: write the last frame as this PNG, the window as shown (with
    /// --hide-panel, the scene alone: what vkshade render writes).
    #[arg(long, value_name = "FILE", requires = "exit_after")]
    pub(crate) screenshot: Option<PathBuf>,
    /// Start with the panel hidden (H shows it).
    #[arg(long)]
    pub(crate) hide_panel: bool,
    /// Where S and P write the scene file and PNG (the current folder by default).
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub(crate) save_dir: PathBuf,
    /// Let glTF files read external URIs outside their own folder (absolute paths, `..`).
    #[arg(long)]
    pub(crate) allow_outside_uris: bool,
    /// The error budget instead of the scene's (`off` draws exactly what the scene says); the
    /// window chooses for every eye of the orbit about the target, at its own size.
    #[arg(long, value_name = "STEPS|off", value_parser = super::args::parse_error_budget)]
    pub(crate) error_budget: Option<super::args::Budget>,
    #[command(flatten)]
    pub(crate) device: DeviceArgs,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("expected WIDTHxHEIGHT, got \"{s}\""))?;
    let side = |v: &str| v.trim().parse::<u32>().ok().filter(|v| (1..=16384).contains(v)).ok_or_else(|| format!("each side is 1 to 16384 pixels, got \"{v}\""));
    Ok((side(w)?, side(h)?))
}

pub(crate) fn view(args: ViewArgs) -> Result<(), Failure> {
    if !args.save_dir.is_dir() {
        return Err(bad_input(anyhow::anyhow!("--save-dir {}: is not a folder", args.save_dir.display())));
    }
    if let Some(shot) = &args.screenshot {
        let inputs: Vec<PathBuf> = args.scene.iter().cloned().collect();
        vkshade::output::Destination::resolve(shot, &inputs).map_err(bad_input)?;
    }
    let validation = match validation_choice(&args.device)? {
        ValidationArg::Auto => vkshade::Validation::IfInstalled,
        ValidationArg::On => vkshade::Validation::Required,
        ValidationArg::Off => vkshade::Validation::Off,
    };
    let budget = super::args::default_memory_budget();
    let renderer = vkshade::Options::default()
        .with_uber(args.device.uber)
        .with_pipeline_cache_dir(if args.device.no_pipeline_cache { None } else { super::cache_dir() })
        .with_memory_budget(Some(budget))
        .with_frame_timeout(args.device.timeout.map(std::time::Duration::from_secs_f64))
        // --device, else VKSHADE_DEVICE, as for every command.
        .with_device(args.device.device.clone().or_else(|| std::env::var("VKSHADE_DEVICE").ok().filter(|d| !d.is_empty())));
    let mut options = vkshade::view::ViewOptions::new(args.scene.clone());
    options.size = args.size;
    options.exit_after = args.exit_after;
    options.screenshot = args.screenshot.clone();
    options.shaders = args.device.shaders.clone();
    options.hide_panel = args.hide_panel;
    options.save_dir = args.save_dir.clone();
    options.models = vkshade::model::LoadOptions { allow_outside_uris: args.allow_outside_uris, memory_budget: budget, ..Default::default() };
    options.renderer = renderer;
    options.validation = validation;
    options.error_budget = args.error_budget.map(|b| match b {
        super::args::Budget::Off => None,
        super::args::Budget::Steps(steps) => Some(steps),
    });
    let mut events = |event: vkshade::view::Event| {
        use vkshade::view::Event;
        match event {
            Event::Opened { window, width, height } => note!("vkshade view: window {window:#x}, {width}x{height}"),
            Event::Showing(what) => note!("vkshade view: showing {what}"),
            Event::Note(what) => note!("vkshade view: {what}"),
            Event::Error(what) => note!("vkshade view: error: {what}; the window keeps the last good frame"),
            Event::Saved { scene, image: Some(image), command } => outln!("wrote {} and {}: `{command}` renders it again", scene.display(), image.display()),
            Event::Saved { scene, image: None, command } => outln!("wrote {}: `{command}` renders this view", scene.display()),
            Event::Screenshot(path) => outln!("wrote {}", path.display()),
            _ => {}
        }
    };
    let summary = vkshade::view::run(options, &mut events).map_err(|e| match e {
        vkshade::Error::NoDevice(why) if why.contains("matches none of") && args.device.device.is_some() => bad_input(anyhow::anyhow!("--device: {}", vkshade::Error::NoDevice(why))),
        vkshade::Error::Scene { .. } | vkshade::Error::Model { .. } | vkshade::Error::Invalid { .. } | vkshade::Error::Io { .. } | vkshade::Error::Glsl { .. } | vkshade::Error::Output { .. } => bad_input(e),
        other => runtime(other),
    })?;
    if !summary.validation_messages.is_empty() {
        note!("vkshade: warning: the validation layer reported {} message(s)", summary.validation_messages.len());
    }
    let rate = if summary.seconds > 0.0 { format!(", {:.1} frames/s", (summary.frames.max(1) - 1) as f64 / summary.seconds) } else { String::new() };
    let gpu = summary.gpu_ms.map_or(String::new(), |(scene, panel)| format!("; GPU per frame: scene {scene:.2} ms, panel {panel:.2} ms"));
    note!(
        "vkshade view: {} frames presented{rate}, the longest {:.0} ms{gpu}; the panel's host time {:.2} ms per frame",
        summary.frames,
        summary.longest_frame_ms,
        summary.panel_host_ms
    );
    Ok(())
}
