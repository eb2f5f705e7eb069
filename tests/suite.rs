//! The integration tests as one binary: one link instead of one for each file, and every
//! test of every file shares the cores (`cargo test` runs test binaries one after another, each
//! test of a binary on a thread of its own). Each file is a module of its own; `tests/soak.rs`
//! and `tests/fuzz.rs` measure this process's memory, so they are binaries of their own.
//!
//! One file's tests: `./dev test --test suite golden::` (the module's name, then `::`).

mod common;

#[path = "api.rs"]
mod api;
#[path = "bench.rs"]
mod bench;
#[path = "budget.rs"]
mod budget;
#[path = "budget_orbit.rs"]
mod budget_orbit;
#[path = "budget_random.rs"]
mod budget_random;
#[path = "capture.rs"]
mod capture;
#[path = "cli.rs"]
mod cli;
#[path = "compare.rs"]
mod compare;
#[path = "default_budget.rs"]
mod default_budget;
#[path = "embed.rs"]
mod embed;
#[path = "gltf.rs"]
mod gltf;
#[path = "golden.rs"]
mod golden;
#[path = "gpu_layout.rs"]
mod gpu_layout;
#[path = "hostile.rs"]
mod hostile;
#[path = "lecture.rs"]
mod lecture;
#[path = "limits.rs"]
mod limits;
#[path = "literal.rs"]
mod literal;
#[path = "models.rs"]
mod models;
#[path = "output.rs"]
mod output;
#[path = "output_paths.rs"]
mod output_paths;
#[path = "pipeline_cache.rs"]
mod pipeline_cache;
#[path = "pipelines.rs"]
mod pipelines;
#[path = "resume.rs"]
mod resume;
#[path = "shaders.rs"]
mod shaders;
#[path = "stiff.rs"]
mod stiff;
#[path = "study.rs"]
mod study;
#[path = "terms.rs"]
mod terms;
#[path = "threads.rs"]
mod threads;
#[path = "twin.rs"]
mod twin;
#[cfg(feature = "viewer")]
#[path = "view.rs"]
mod view;
#[path = "watch.rs"]
mod watch;
