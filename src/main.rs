//! The `vkshade` command line: argument parsing, messages and exit codes. It uses only the
//! library's public API. Exit codes: 0 success, 2 bad usage or bad input, 1 runtime failure.
//! One module per group of commands in `src/cli/`.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[macro_use]
mod cli;

use cli::bench::BenchArgs;
use cli::compare::{CompareArgs, ReferenceArgs};
use cli::watch::WatchArgs;
use cli::args::RenderArgs;
use cli::render::PlanArgs;
use cli::sheet::SheetArgs;
use cli::study::StudyArgs;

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
    /// Time a scene's frames: GPU, frame (submit to pixels in host memory) and PNG encode, with
    /// the pipeline creation apart.
    Bench(BenchArgs),
    /// Render a scene with the f64 twin on the CPU (the same triangles, at pixel centres): the
    /// oracle a GPU frame is checked against.
    Reference(ReferenceArgs),
    /// Render a scene again whenever its file (or a file it reads) changes; a broken edit is
    /// reported and the last good frame stays.
    Watch(WatchArgs),
    /// Show a scene in a window: orbit with the mouse, the lecture's switches on keys and in a
    /// panel of sliders, the scene's files read again as they change; S saves the scene, P the
    /// frame (docs/viewer.md).
    #[cfg(feature = "viewer")]
    View(cli::view::ViewArgs),
    /// Compare two images as the golden tests do: mean, max, RMSE, PSNR and FLIP, and the share
    /// of pixels over the tolerance; exit 1 where they differ.
    Compare(CompareArgs),
}

/// On SIGINT, SIGTERM or SIGHUP: remove the temporary files being written, say what the run
/// leaves (a capture: its last frame written and how many are missing), then end as the signal
/// would have (the shell's status 128 + the signal's number). SIGXFSZ (a file size limit) is
/// only caught: the write that passed the limit then fails with EFBIG, and is reported and
/// cleaned up as any failed write.
fn handle_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM, SIGXFSZ};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP, SIGXFSZ]) else { return };
    std::thread::spawn(move || {
        for signal in signals.forever() {
            if signal == SIGXFSZ || cli::STOPPING.swap(signal, std::sync::atomic::Ordering::SeqCst) != 0 {
                continue;
            }
            vkshade::output::remove_partial_files();
            let name = match signal {
                SIGINT => "SIGINT",
                SIGTERM => "SIGTERM",
                _ => "SIGHUP",
            };
            let what = cli::capture::interrupted().unwrap_or_else(|| "no partial file is left".into());
            {
                use std::io::Write as _;
                let _ = writeln!(std::io::stderr(), "vkshade: stopped by {name}: {what}");
            }
            let _ = signal_hook::low_level::emulate_default_handler(signal);
        }
    });
}

/// The library's log on standard error: warnings and errors, each line named by where it came
/// from (`vkshade: vulkan validation: ...`); nothing when standard error cannot be written.
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            use std::io::Write as _;
            let target = if record.target().starts_with("vkshade") { "note".to_string() } else { record.target().to_string() };
            let _ = writeln!(std::io::stderr(), "vkshade: {target}: {}", record.args());
        }
    }

    fn flush(&self) {}
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    handle_signals();
    static LOG: StderrLog = StderrLog;
    if log::set_logger(&LOG).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
    let result = match cli.command {
        None => cli::render::render_default(),
        Some(Command::Render(args)) => cli::render::render(args),
        Some(Command::Plan(args)) => cli::render::plan(args),
        Some(Command::Sheet(args)) => cli::sheet::sheet(args),
        Some(Command::Study(args)) => cli::study::study(args),
        Some(Command::Bench(args)) => cli::bench::bench(args),
        Some(Command::Reference(args)) => cli::compare::reference(args),
        Some(Command::Compare(args)) => cli::compare::compare(args),
        Some(Command::Watch(args)) => cli::watch::watch(args),
        #[cfg(feature = "viewer")]
        Some(Command::View(args)) => cli::view::view(args),
    };
    // A run that a signal is ending ends by it, whatever it made meanwhile.
    while cli::STOPPING.load(std::sync::atomic::Ordering::SeqCst) != 0 {
        std::thread::sleep(std::time::Duration::from_secs(1));
    }
    match result.and_then(|()| cli::stdout_failure().map_or(Ok(()), Err)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            use std::io::Write as _;
            let _ = writeln!(std::io::stderr(), "vkshade: error: {}", cli::message(&failure.error));
            ExitCode::from(failure.code)
        }
    }
}

