//! The one timing harness (the study, the stability suite and `vkshade bench` share it):
//! warm-up frames first, then several timed ones, each with its GPU time (timestamps), its frame
//! time (submit to pixels in host memory) and, where asked, the time to encode it as a PNG. The
//! pipeline compile is not in any frame: it happened in `prepare`, and is reported on its own.

use std::time::{Duration, Instant};

use super::Prepared;
use crate::frame::Frame;
use crate::error::Result;

/// One frame's times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTime {
    /// The render pass on the GPU (timestamps), or the frame time where the device cannot time.
    pub gpu: Duration,
    /// Recording, submitting, waiting and reading back: submit to pixels in host memory.
    pub frame: Duration,
    /// Encoding the frame as a PNG in memory, where asked.
    pub encode: Option<Duration>,
}

/// The median, least and most of some times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// The middle time (the mean of the two middle ones for an even count).
    pub median: Duration,
    /// The least.
    pub min: Duration,
    /// The most.
    pub max: Duration,
}

impl Stats {
    /// The statistics of `times`; None where there are none.
    pub fn of(times: impl IntoIterator<Item = Duration>) -> Option<Stats> {
        let mut sorted: Vec<Duration> = times.into_iter().collect();
        sorted.sort();
        let n = sorted.len();
        let median = match n {
            0 => return None,
            n if n % 2 == 1 => sorted[n / 2],
            n => (sorted[n / 2 - 1] + sorted[n / 2]) / 2,
        };
        Some(Stats { median, min: sorted[0], max: sorted[n - 1] })
    }
}

/// How a prepared scene was timed.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// Creating the pipelines that were not cached yet (the driver's compile).
    pub compile: Duration,
    /// The warm-up frames (the driver may still specialise on the first).
    pub warmup: Vec<FrameTime>,
    /// The timed frames, in the order drawn.
    pub frames: Vec<FrameTime>,
    /// Whether `gpu` is the GPU's time (timestamps) or, where the device cannot time, the frame
    /// time.
    pub gpu_timestamps: bool,
}

impl Timing {
    /// The median GPU time of the timed frames.
    pub fn median(&self) -> Duration {
        self.gpu().map_or(Duration::ZERO, |s| s.median)
    }

    /// GPU times of the render pass, where timestamps exist.
    pub fn gpu(&self) -> Option<Stats> {
        Stats::of(self.frames.iter().map(|f| f.gpu))
    }

    /// Frame times: submit to pixels in host memory.
    pub fn frame(&self) -> Option<Stats> {
        Stats::of(self.frames.iter().map(|f| f.frame))
    }

    /// PNG encoding times, where asked.
    pub fn encode(&self) -> Option<Stats> {
        Stats::of(self.frames.iter().filter_map(|f| f.encode))
    }
}

/// Draws `warmup` frames, then `frames` timed ones (at least one), and returns the last frame
/// with the times; with `encode`, each frame is also encoded as a PNG in memory, and timed.
pub fn time_frames(prepared: &Prepared, warmup: usize, frames: usize, encode: bool) -> Result<(Frame, Timing)> {
    let mut timing =
        Timing { compile: prepared.compile_time(), warmup: Vec::new(), frames: Vec::new(), gpu_timestamps: true };
    // One frame drawn into again and again, as a caller reading frames in a loop would.
    let mut frame = Frame::empty();
    for i in 0..warmup + frames.max(1) {
        let start = Instant::now();
        prepared.draw_into(&mut frame)?;
        let frame_time = start.elapsed();
        let encode = if encode {
            let start = Instant::now();
            std::hint::black_box(frame.encode_png()?);
            Some(start.elapsed())
        } else {
            None
        };
        let gpu = frame.gpu_time.unwrap_or_else(|| {
            timing.gpu_timestamps = false;
            frame_time
        });
        let time = FrameTime { gpu, frame: frame_time, encode };
        if i < warmup { timing.warmup.push(time) } else { timing.frames.push(time) }
    }
    Ok((frame, timing))
}
