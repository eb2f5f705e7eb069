//! `vkshade render` of several scenes (`-o DIR/`) or of a sequence (`--frames N --orbit DEG -o
//! 'out/frame_%04d.png'`, with `--shard I/N`): the library's capture, with a progress bar on a
//! terminal or one JSON line per written frame.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use vkshade::capture::{self, Pattern, Request, Shard, Written};

use super::args::RenderArgs;
use super::{bad_input, load, renderer, runtime, Failure};

/// Whether `args` asks for more than one frame to one file.
pub(crate) fn is_capture(args: &RenderArgs) -> bool {
    args.scenes.len() > 1 || args.frames > 1 || is_folder(&args.output) || args.shard.is_some()
}

/// `-o DIR/`, or an existing folder.
fn is_folder(output: &Path) -> bool {
    output.as_os_str().to_string_lossy().ends_with('/') || output.is_dir()
}

fn stem(path: &Path) -> String {
    path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into())
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The requests, checked before anything renders: formats, the pattern, the folders.
fn requests(args: &RenderArgs) -> Result<Vec<Request>, Failure> {
    let fail = |message: String| Err(bad_input(anyhow::anyhow!(message)));
    let output = args.output.to_string_lossy().into_owned();
    let requests = if args.frames > 1 || args.shard.is_some() || Pattern::is_pattern(&output) {
        if args.scenes.len() > 1 {
            return fail("--frames renders one scene's sequence; give one scene file".into());
        }
        if !Pattern::is_pattern(&output) {
            return fail(format!("{output}: a sequence needs a file pattern with %d for the frame number, e.g. -o 'out/frame_%04d.png'"));
        }
        let pattern = Pattern::parse(&output).map_err(|e| bad_input(anyhow::anyhow!(e)))?;
        let scene = load(&args.scenes[0], &args.overrides)?;
        // Each frame to render is a scene of its own until it is written: bounded like the rest.
        let shard = args.shard.unwrap_or(Shard::ALL);
        let selected = (0..args.frames).filter(|&k| shard.has(k)).count() as u64;
        let per_frame = (std::mem::size_of::<vkshade::Scene>()
            + scene.objects.len() * std::mem::size_of::<vkshade::scene::Object>()
            + scene.lights.len() * std::mem::size_of::<vkshade::scene::Light>()
            + 1024) as u64;
        let (needed, budget) = (selected * per_frame, args.overrides.budget());
        if needed > budget {
            return fail(format!(
                "{selected} frames to render take about {} before the first is written, over the memory budget of {}: \
                 split the sequence with --shard I/N (or raise --memory-budget)",
                vkshade::memory::mib(needed),
                vkshade::memory::mib(budget)
            ));
        }
        capture::sequence(&stem(&args.scenes[0]), &scene, args.frames, args.orbit, &pattern, args.shard.unwrap_or(Shard::ALL))
    } else {
        if !is_folder(&args.output) {
            return fail(format!("{output}: several scenes are written into a folder; name one with a trailing slash, e.g. -o frames/"));
        }
        let mut names: Vec<String> = Vec::new();
        let mut scenes = Vec::new();
        for path in &args.scenes {
            let name = stem(path);
            if names.contains(&name) {
                return fail(format!("two scenes named {name} would write the same file in {output}"));
            }
            names.push(name.clone());
            scenes.push((name, load(path, &args.overrides)?));
        }
        capture::batch(scenes, &args.output, "png")
    };
    let mut checked: Vec<PathBuf> = Vec::new();
    let mut requests = requests;
    for request in &mut requests {
        let folder = request.path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf();
        if !checked.contains(&folder) {
            super::output_folder(&folder)?;
            checked.push(folder);
        }
        super::destination(&request.path, &mut request.scene, &args.scenes)?;
    }
    Ok(requests)
}

fn json_line(w: &Written) -> String {
    let path = w.path.display().to_string().replace('\\', "\\\\").replace('"', "\\\"");
    let name = w.name.replace('\\', "\\\\").replace('"', "\\\"");
    let gpu = w.gpu.map_or("null".into(), |g| format!("{:.3}", ms(g)));
    format!(
        "{{\"frame\": {}, \"scene\": \"{name}\", \"path\": \"{path}\", \"width\": {}, \"height\": {}, \"gpu_ms\": {gpu}, \
         \"render_ms\": {:.3}, \"encode_ms\": {:.3}, \"done\": {}, \"total\": {}}}",
        w.frame,
        w.width,
        w.height,
        ms(w.render),
        ms(w.encode),
        w.done,
        w.total
    )
}

pub(crate) fn capture(args: RenderArgs) -> Result<(), Failure> {
    let requests = requests(&args)?;
    let mut renderer = renderer(&args.device, args.overrides.budget())?;
    let workers = args.workers.map_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()), |w| w as usize);
    let bar = (!args.json && std::io::stderr().is_terminal()).then(|| {
        indicatif::ProgressBar::new(requests.len() as u64).with_style(
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} frames, {per_sec} ({eta} left) {msg}")
                .expect("a valid template")
                .progress_chars("=> "),
        )
    });
    let start = Instant::now();
    // The frames are the output: a standard output that fails stops the lines, not the frames.
    let mut stdout_failure = None;
    let result = capture::run(&mut renderer, &requests, workers, &mut |w| {
        if args.json && stdout_failure.is_none() {
            stdout_failure = super::write_stdout(format_args!("{}\n", json_line(w))).err();
        }
        if let Some(bar) = &bar {
            bar.set_position(w.done as u64);
            bar.set_message(w.path.display().to_string());
        }
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    super::save_pipeline_cache(&renderer);
    result.map_err(runtime)?;
    if let Some(failure) = stdout_failure {
        return Err(failure);
    }
    if !args.json {
        let seconds = start.elapsed().as_secs_f64();
        let first = requests.first().map(|r| r.path.display().to_string()).unwrap_or_default();
        outln!(
            "{} frames ({first} ...) on {} in {seconds:.2} s: {:.1} frames/s",
            requests.len(),
            renderer.device_description(),
            requests.len() as f64 / seconds.max(1e-9)
        );
    }
    Ok(())
}
