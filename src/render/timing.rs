//! The one timing harness (the study, the stability suite and benchmarks share it): warm-up
//! frames first, then the median of several, GPU time from timestamps. The pipeline compile is
//! not in any frame: it happened in `prepare`, and is reported on its own.

use std::time::{Duration, Instant};

use super::{Frame, Prepared};
use crate::error::Result;

/// How a prepared scene was timed.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// Creating the pipelines that were not cached yet (the driver's compile).
    pub compile: Duration,
    /// The warm-up frames (the driver may still specialise on the first).
    pub warmup: Vec<Duration>,
    /// The timed frames, in the order drawn.
    pub frames: Vec<Duration>,
    /// Whether the times are the GPU's (timestamps) or, where the device cannot time, the wall
    /// clock around each frame's submission.
    pub gpu: bool,
}

impl Timing {
    /// The median of the timed frames.
    pub fn median(&self) -> Duration {
        let mut sorted = self.frames.clone();
        sorted.sort();
        match sorted.len() {
            0 => Duration::ZERO,
            n if n % 2 == 1 => sorted[n / 2],
            n => (sorted[n / 2 - 1] + sorted[n / 2]) / 2,
        }
    }
}

/// Draws `warmup` frames, then `frames` timed ones, and returns the last frame with the times.
pub fn time_frames(prepared: &Prepared, warmup: usize, frames: usize) -> Result<(Frame, Timing)> {
    let mut timing = Timing { compile: prepared.compile_time, warmup: Vec::new(), frames: Vec::new(), gpu: true };
    let mut last = None;
    for i in 0..warmup + frames.max(1) {
        let start = Instant::now();
        let frame = prepared.draw()?;
        let time = frame.gpu_time.unwrap_or_else(|| {
            timing.gpu = false;
            start.elapsed()
        });
        if i < warmup { timing.warmup.push(time) } else { timing.frames.push(time) }
        last = Some(frame);
    }
    Ok((last.expect("at least one frame"), timing))
}
