//! Fuzzing the loaders: scene files and glTF files from the repository's own corpus (every
//! example scene, study and stiff scene, every test model, good and broken), mutated at random
//! (bytes flipped, ranges cut, doubled or spliced from another file, tokens of the formats put
//! in), and each mutant loaded: it must load or be refused with an error, never panic, take
//! more than a couple of seconds or leave the memory budget. Scenes that load are planned, and
//! some rendered, so the planner and the renderer see them too.
//!
//! A fixed seed, so the suite's run is the same every time; `VKSHADE_FUZZ_SEED` and
//! `VKSHADE_FUZZ_ITERATIONS` choose others for a longer run (docs/tests.md). A failing input
//! is written to `target/fuzz-failures/` with its seed and iteration.
//!
//! Why this harness: cargo-fuzz needs a nightly compiler and AFL its own instrumented build, and
//! neither fits a stable-Rust test suite; mutating real files keeps the inputs near valid, where
//! loaders are weakest, and a fixed seed makes any failure reproducible from its number.

mod common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const SCENE_TOKENS: &[&str] = &[
    "\n[[objects]]\nmesh = \"sphere\"\n", "\n[[lights]]\ntype = \"spot\"\n", "\n[camera]\n", "\n[output]\n", "\n[shading]\n",
    "segments = 4096", "segments = 0", "scale = [1e30, 1e-30, 0.0]", "1e308", "-1e308", "nan", "inf", "-0.0", "1e-45",
    "[0.0, 0.0, 0.0]", "[1.0, 2.0, 3.0, 4.0]", "\"", "'", "[", "]", "{", "}", "=", ",", "\n", "#", "\u{0}", "\u{1b}[31m",
    "mesh = \"../tests/gltf/bunny.glb\"", "mesh = \"/dev/zero.glb\"", "node = \"x\"", "scene = 99", "material = \"nope\"",
    "width = 16384", "height = 1", "samples = 8", "model = \"toon\"", "interpolation = \"flat\"", "cutoff = 0.0",
    "exponent = 1e30", "shininess = 1e30", "attenuation = [0.0, 0.0, 0.0]", "direction = [0.0, 0.0, 0.0]", "1979-05-27T07:32:00Z",
];
const GLTF_TOKENS: &[&str] = &[
    "\"accessors\"", "\"bufferViews\"", "\"buffers\"", "\"count\": 4294967295", "\"byteOffset\": 4294967295",
    "\"byteStride\": 3", "\"componentType\": 5126", "\"componentType\": 5125", "\"type\": \"VEC3\"", "\"mode\": 0",
    "\"mode\": 6", "\"nodes\": [0]", "\"children\": [0]", "\"matrix\": [0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0]",
    "\"scale\": [1e308, 0, -1]", "\"uri\": \"data:application/octet-stream;base64,AAAA\"", "\"uri\": \"../../../etc/passwd\"",
    "\"uri\": \"http://example.com/x.bin\"", "\"sparse\": {\"count\": 1}", "\"extensionsRequired\": [\"KHR_draco_mesh_compression\"]",
    "null", "-1", "1e400", "{", "}", "[", "]", ",", ":", "\"", "\u{0}",
];

struct Rng(fastrand::Rng);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0.usize(..n.max(1))
    }

    /// One or two mutations of `seed`, some with `tokens` or a piece of `other`.
    fn mutate(&mut self, seed: &[u8], other: &[u8], tokens: &[&str]) -> Vec<u8> {
        let mut data = seed.to_vec();
        for _ in 0..1 + self.below(2) {
            let at = self.below(data.len() + 1);
            match self.below(7) {
                0 if !data.is_empty() => {
                    let i = self.below(data.len());
                    data[i] ^= 1 << self.below(8);
                }
                1 => {
                    let end = (at + 1 + self.below(64)).min(data.len());
                    data.drain(at.min(end)..end);
                }
                2 => {
                    let end = (at + 1 + self.below(256)).min(data.len());
                    let piece = data[at.min(end)..end].to_vec();
                    data.splice(at..at, piece);
                }
                3 if !other.is_empty() => {
                    let start = self.below(other.len());
                    let end = (start + 1 + self.below(512)).min(other.len());
                    data.splice(at..at, other[start..end].iter().copied());
                }
                4 => data.truncate(at),
                _ => {
                    let token = tokens[self.below(tokens.len())];
                    data.splice(at..at, token.bytes());
                }
            }
        }
        data
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn files(dirs: &[&str], extensions: &[&str]) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack: Vec<PathBuf> = dirs.iter().map(|d| root().join(d)).collect();
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if extensions.iter().any(|e| path.extension().is_some_and(|x| x == *e)) {
                found.push(path);
            }
        }
    }
    found.sort();
    found
}

fn settings() -> (u64, usize) {
    let number = |name: &str, default: u64| std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    (number("VKSHADE_FUZZ_SEED", 20261214), number("VKSHADE_FUZZ_ITERATIONS", 3000) as usize)
}

/// Runs `check` on `input`: a panic or a slow input is a failure, reported with the input kept.
fn survive(what: &str, seed: u64, iteration: usize, input: &[u8], check: impl FnOnce() + std::panic::UnwindSafe) {
    let start = Instant::now();
    let result = std::panic::catch_unwind(check);
    let elapsed = start.elapsed();
    if result.is_err() || elapsed > Duration::from_secs(3) {
        let dir = root().join("target/fuzz-failures");
        std::fs::create_dir_all(&dir).unwrap();
        let kept = dir.join(format!("{what}-{seed}-{iteration}"));
        std::fs::write(&kept, input).unwrap();
        let why = if result.is_err() { "panicked" } else { "took too long" };
        panic!("{what} mutant {iteration} (seed {seed}) {why} after {elapsed:?}; kept as {}", kept.display());
    }
}

fn resident_mib() -> u64 {
    common::resident_kib() >> 10
}

#[test]
fn mutated_scene_files_load_plan_and_render_or_are_refused() {
    let (seed, iterations) = settings();
    let seeds: Vec<(PathBuf, Vec<u8>)> = files(&["scenes", "tests/stiff"], &["toml"]).into_iter().map(|p| (p.clone(), std::fs::read(p).unwrap())).collect();
    assert!(seeds.len() > 50, "the corpus: {} scene files", seeds.len());
    let options = vkshade::model::LoadOptions { memory_budget: 64 << 20, ..Default::default() };
    let renderer = common::renderer_with_budget(256 << 20);
    let renderer = std::sync::Mutex::new(renderer);
    let mut rng = Rng(fastrand::Rng::with_seed(seed));
    let (mut loaded, mut rendered) = (0, 0);
    for iteration in 0..iterations {
        let (path, text) = &seeds[rng.below(seeds.len())];
        let other = &seeds[rng.below(seeds.len())].1;
        let input = rng.mutate(text, other, SCENE_TOKENS);
        let render_this = loaded % 4 == 0;
        let (name, options, renderer) = (path.to_string_lossy().into_owned(), &options, &renderer);
        let mut outcome = (false, false);
        let (outcome_ref, bytes) = (&mut outcome, input.as_slice());
        survive("scene", seed, iteration, &input, std::panic::AssertUnwindSafe(move || {
            let Ok(text) = std::str::from_utf8(bytes) else { return };
            let Ok(mut scene) = vkshade::scene::from_str_with(text, &name, options) else { return };
            outcome_ref.0 = true;
            let mut guard = renderer.lock().unwrap_or_else(|p| p.into_inner());
            let Some(renderer) = guard.as_mut() else { return };
            if renderer.check_memory(&scene).is_err() {
                return;
            }
            let _ = renderer.plan(&scene);
            if render_this {
                scene.output.width = scene.output.width.min(48);
                scene.output.height = scene.output.height.min(36);
                // The plan above made the default error budget's choice (where the scene leaves
                // one open); the frame is drawn as the scene says, so that each mutant does not
                // compile pipelines of kinds of its own.
                scene.output.default_budget = false;
                outcome_ref.1 = renderer.render(&scene).is_ok();
            }
        }));
        loaded += outcome.0 as usize;
        rendered += outcome.1 as usize;
    }
    eprintln!("{iterations} scene mutants (seed {seed}): {loaded} loaded, {rendered} rendered; resident {} MiB", resident_mib());
    assert!(loaded > iterations / 20 && rendered > loaded / 10, "the mutants stay near valid: {loaded} of {iterations} loaded, {rendered} rendered");
    assert!(resident_mib() < 1024, "memory stayed bounded");
    if let Some(renderer) = renderer.into_inner().unwrap() {
        let log = renderer.validation_log();
        drop(renderer);
        common::assert_validation_clean(&log);
    }
}

#[test]
fn mutated_gltf_files_load_or_are_refused() {
    let (seed, iterations) = settings();
    let seeds: Vec<(PathBuf, Vec<u8>)> = files(&["tests/gltf"], &["gltf", "glb"]).into_iter().map(|p| (p.clone(), std::fs::read(p).unwrap())).collect();
    assert!(seeds.len() >= 10, "the corpus: {} glTF files", seeds.len());
    let dir = tempfile::tempdir().unwrap();
    let options = vkshade::model::LoadOptions { memory_budget: 64 << 20, ..Default::default() };
    let mut rng = Rng(fastrand::Rng::with_seed(seed ^ 0x9e37_79b9));
    let mut loaded = 0;
    for iteration in 0..iterations / 3 {
        let (path, bytes) = &seeds[rng.below(seeds.len())];
        let other = &seeds[rng.below(seeds.len())].1;
        let input = rng.mutate(bytes, other, GLTF_TOKENS);
        // Beside it, the files its URIs name (copied once from the seed's folder).
        let file = dir.path().join(format!("mutant.{}", path.extension().unwrap().to_string_lossy()));
        copy_siblings(path.parent().unwrap(), dir.path());
        std::fs::write(&file, &input).unwrap();
        let mut ok = false;
        let ok_ref = &mut ok;
        let options = &options;
        survive("gltf", seed, iteration, &input, std::panic::AssertUnwindSafe(move || {
            *ok_ref = vkshade::model::load(&file, options).is_ok();
        }));
        loaded += ok as usize;
    }
    eprintln!("{} glTF mutants (seed {seed}): {loaded} loaded; resident {} MiB", iterations / 3, resident_mib());
    assert!(resident_mib() < 1024, "memory stayed bounded");
}

/// Copies the non-glTF files of `from` into `to` (buffers and images a model names).
fn copy_siblings(from: &Path, to: &Path) {
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let ext = path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default();
        if path.is_file() && !["gltf", "glb", "md", "txt"].contains(&ext.as_str()) {
            let target = to.join(path.file_name().unwrap());
            if !target.exists() {
                std::fs::copy(&path, target).unwrap();
            }
        }
    }
}
