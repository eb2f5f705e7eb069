//! `vkshade render` of several scenes (`-o DIR/`) or of a sequence (`--frames N --orbit DEG -o
//! 'out/frame_%04d.png'`, with `--shard I/N`): the library's capture, with a progress bar on a
//! terminal or one JSON line per written frame.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use vkshade::capture::{self, Pattern, Request, Shard, Written};

use super::args::RenderArgs;
use super::{bad_input, load, renderer, runtime, Failure};

/// Whether `args` asks for a capture: more than one frame, a folder, a shard, or
/// `--skip-existing` of a frame to a file.
pub(crate) fn is_capture(args: &RenderArgs) -> bool {
    let stdout = || vkshade::output::Destination::resolve(&args.output, &[]).is_ok_and(|d| d.is_stdout());
    args.scenes.len() > 1 || args.frames > 1 || is_folder(&args.output) || args.shard.is_some() || (args.skip_existing && !stdout())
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
    } else if args.scenes.len() == 1 && !is_folder(&args.output) {
        // One frame to one file (--skip-existing).
        let scene = load(&args.scenes[0], &args.overrides)?;
        vec![Request { name: stem(&args.scenes[0]), frame: 0, scene, path: args.output.clone(), sequence: None }]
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
        let destination = super::destination(&request.path, &mut request.scene, &args.scenes)?;
        // Resuming reads what is there: only a regular file can be whole, and a stream (a FIFO,
        // a device) would be written to, or block, in a frame's place.
        if let Some(what) = destination.stream().filter(|_| args.skip_existing) {
            return fail(format!(
                "{}: --skip-existing resumes a capture's files, and this is {what}: remove it, or render without --skip-existing",
                request.path.display()
            ));
        }
    }
    Ok(requests)
}

/// One `--json` line: a frame written (with its times), or skipped as whole (`times` None).
fn json_line(frame: u32, name: &str, path: &Path, (width, height): (u32, u32), times: Option<[String; 3]>, done: usize, total: usize) -> String {
    let skipped = times.is_none();
    let [gpu, render, encode] = times.unwrap_or_else(|| ["null".into(), "null".into(), "null".into()]);
    format!(
        "{{\"frame\": {frame}, \"scene\": {}, \"path\": {}, \"width\": {width}, \"height\": {height}, \"skipped\": {skipped}, \
         \"gpu_ms\": {gpu}, \"render_ms\": {render}, \"encode_ms\": {encode}, \"done\": {done}, \"total\": {total}}}",
        super::json_string(name),
        super::json_string(&path.display().to_string()),
    )
}

fn written_line(w: &Written) -> String {
    let gpu = w.gpu.map_or("null".into(), |g| format!("{:.3}", ms(g)));
    let times = [gpu, format!("{:.3}", ms(w.render)), format!("{:.3}", ms(w.encode))];
    json_line(w.frame, &w.name, &w.path, (w.width, w.height), Some(times), w.done, w.total)
}

fn skipped_line(r: &Request, done: usize, total: usize) -> String {
    json_line(r.frame, &r.name, &r.path, (r.scene.output.width, r.scene.output.height), None, done, total)
}

/// What a capture renders, for the line a signal that ends it prints: read from the files
/// themselves then, since a frame is renamed into place on an encode worker before the
/// rendering thread hears of it.
struct Standing {
    /// The frames to render, and their files.
    frames: Vec<(u32, PathBuf)>,
    /// The capture's frames (this shard's), those skipped as whole included.
    total: usize,
    /// When rendering began: a file changed since was written by this run.
    start: std::time::SystemTime,
}

static STANDING: std::sync::Mutex<Option<Standing>> = std::sync::Mutex::new(None);

/// What a capture that a signal ends says: the last frame it wrote and how many frames have no
/// file; None when no capture runs.
pub(crate) fn interrupted() -> Option<String> {
    let standing = STANDING.lock().unwrap_or_else(|p| p.into_inner());
    let s = standing.as_ref()?;
    let modified = |path: &Path| std::fs::metadata(path).and_then(|m| m.modified()).ok();
    let mut missing = 0;
    let mut last: Option<(std::time::SystemTime, u32, &Path)> = None;
    for (frame, path) in &s.frames {
        match modified(path) {
            None => missing += 1,
            Some(time) if time >= s.start && last.is_none_or(|(t, ..)| time > t) => last = Some((time, *frame, path)),
            Some(_) => {}
        }
    }
    let last = match last {
        Some((_, frame, path)) => format!("the last frame written was {frame} ({})", path.display()),
        None => "no frame was written".into(),
    };
    Some(format!("{last}; {missing} of the {} frames are missing (rerun with --skip-existing to render only those)", s.total))
}

pub(crate) fn capture(args: RenderArgs) -> Result<(), Failure> {
    let requests = requests(&args)?;
    let workers = args.workers.map_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()), |w| w as usize);
    let removed = vkshade::output::remove_stale_partial_files(&requests.iter().map(|r| r.path.clone()).collect::<Vec<_>>());
    if removed > 0 {
        note!("vkshade: note: removed {removed} temporary file(s) that runs which are gone left beside this capture's frames");
    }
    let total = requests.len();
    let (skipped, requests): (Vec<Request>, Vec<Request>) = if args.skip_existing {
        let whole = capture::whole(&requests, workers);
        let (skipped, rest): (Vec<_>, Vec<_>) = requests.into_iter().zip(whole).partition(|(_, whole)| *whole);
        (skipped.into_iter().map(|(r, _)| r).collect(), rest.into_iter().map(|(r, _)| r).collect())
    } else {
        (Vec::new(), requests)
    };
    if args.json {
        for (k, r) in skipped.iter().enumerate() {
            outln!("{}", skipped_line(r, k + 1, total));
        }
    }
    if requests.is_empty() {
        if !args.json {
            let all = if total == 1 { "the frame is".to_string() } else { format!("all {total} frames are") };
            outln!("nothing to render: {all} there already, whole (--skip-existing)");
        }
        return Ok(());
    }
    let frames = requests.iter().map(|r| (r.frame, r.path.clone())).collect();
    *STANDING.lock().unwrap_or_else(|p| p.into_inner()) = Some(Standing { frames, total, start: std::time::SystemTime::now() });
    let mut renderer = renderer(&args.device, args.overrides.budget())?;
    let bar = (!args.json && std::io::stderr().is_terminal()).then(|| {
        indicatif::ProgressBar::new(total as u64).with_position(skipped.len() as u64).with_style(
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} frames, {per_sec} ({eta} left) {msg}")
                .expect("a valid template")
                .progress_chars("=> "),
        )
    });
    let start = Instant::now();
    // The frames are the output: a standard output that fails stops the lines, not the frames.
    let result = capture::run(&mut renderer, &requests, workers, &mut |w| {
        let w = Written { done: w.done + skipped.len(), total, ..w.clone() };
        if args.json {
            outln!("{}", written_line(&w));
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
    if !args.json {
        let seconds = start.elapsed().as_secs_f64();
        let frames = match requests.as_slice() {
            [one] => format!("1 frame ({})", one.path.display()),
            all => format!("{} frames ({} ...)", all.len(), all[0].path.display()),
        };
        let skipped = match skipped.len() {
            0 => String::new(),
            n => format!("; {n} skipped, already whole"),
        };
        outln!(
            "{frames} on {} in {seconds:.2} s: {:.1} frames/s{skipped}",
            renderer.device_description(),
            requests.len() as f64 / seconds.max(1e-9)
        );
    }
    Ok(())
}
