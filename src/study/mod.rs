//! The error-against-run-time study: for every shading choice (model x interpolation x
//! tessellation x MSAA samples, and resolution for one scene), the GPU time of a frame and its
//! error against the exact image ([`crate::reference::Exact`]), so a user can pick the cheapest
//! choice within an error budget.
//!
//! Each configuration is rendered twice: 8-bit (the PNG that `Config::command` reproduces; its
//! frames are the ones timed) and RGBA32F (the error before rounding to 8 bits, and the count of
//! non-finite pixels). `report` writes the tables, `plot` the error-against-time plots.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::error::{Error, Result};
use crate::reference::{Exact, ExactImage};
use crate::render::{timing, Renderer};
use crate::scene::{Interpolation, Model, PixelFormat, Scene};

pub mod budget;
pub mod metrics;
pub mod outline;
mod plot;
mod report;


pub mod stiff;

pub use metrics::{Errors, Measured};
pub use plot::plot;
pub use report::{write_csv, write_markdown, CSV_HEADER};

/// A scene of the study, as loaded from its file.
pub struct StudyScene {
    /// The file's stem: `point_sphere`.
    pub name: String,
    /// The scene file.
    pub path: PathBuf,
    /// The scene.
    pub scene: Scene,
}

impl StudyScene {
    /// Every `*.toml` in `dir`, by name.
    pub fn load_dir(dir: &Path) -> Result<Vec<StudyScene>> {
        let io = |error| Error::Io { path: dir.to_path_buf(), error };
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(io)?
            .map(|entry| entry.map(|e| e.path()).map_err(io))
            .collect::<Result<Vec<_>>>()?;
        paths.retain(|p| p.extension().is_some_and(|e| e == "toml"));
        paths.sort();
        paths
            .into_iter()
            .map(|path| {
                let scene = crate::scene::from_path(&path)?;
                // The exact reference hits a glTF mesh's triangles but does not sample textures.
                if scene.objects.iter().any(|o| o.texture.is_some()) {
                    return Err(Error::Model {
                        path: path.display().to_string(),
                        pointer: String::new(),
                        message: "a textured glTF material: the study's exact reference does not sample textures (give the object a `material` to study it untextured)".into(),
                    });
                }
                let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                Ok(StudyScene { name, path, scene })
            })
            .collect()
    }
}

/// What is varied, and how frames are timed.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Reflection models.
    pub models: Vec<Model>,
    /// Interpolations.
    pub interpolations: Vec<Interpolation>,
    /// Tessellations (`segments`).
    pub segments: Vec<u32>,
    /// MSAA sample counts.
    pub samples: Vec<u32>,
    /// Sizes besides each scene's own, measured on `resolution_scene` (or the first scene) with
    /// the first model.
    pub resolutions: Vec<(u32, u32)>,
    /// The scene measured at the extra sizes.
    pub resolution_scene: String,
    /// Light-cull thresholds (8-bit steps), measured on the scenes where they cull differently
    /// (elsewhere each scene's own threshold).
    pub cull_thresholds: Vec<f64>,
    /// Frames drawn before timing (pipeline compile and caches).
    pub warmup: usize,
    /// Frames timed.
    pub frames: usize,
}

impl Grid {
    /// Everything: segments 8 to 1024, doubling; every sample count the device offers; both
    /// models of the lecture's reflection; the first scene also at half and twice its size.
    pub fn full(samples: Vec<u32>) -> Grid {
        Grid {
            models: vec![Model::Phong, Model::BlinnPhong],
            interpolations: vec![Interpolation::Flat, Interpolation::Gouraud, Interpolation::Phong],
            segments: (3..=10).map(|k| 1 << k).collect(),
            samples,
            resolutions: vec![(160, 120), (640, 480)],
            resolution_scene: "point_sphere".into(),
            cull_thresholds: vec![0.0, 0.5, 8.0],
            warmup: 1,
            frames: 5,
        }
    }

    /// A reduced grid (under 2 minutes on 2 CPU cores): the Phong model, segments 8, 32, 128, no extra
    /// image sizes, each scene's own light-cull threshold.
    pub fn quick(samples: Vec<u32>) -> Grid {
        let models = vec![Model::Phong];
        Grid { models, segments: vec![8, 32, 128], resolutions: Vec::new(), cull_thresholds: Vec::new(), ..Grid::full(samples) }
    }
}

/// One configuration of the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// The scene's name.
    pub scene: String,
    /// Its file.
    pub path: PathBuf,
    /// The reflection model.
    pub model: Model,
    /// The interpolation.
    pub interpolation: Interpolation,
    /// The tessellation.
    pub segments: u32,
    /// The samples per pixel.
    pub samples: u32,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// The light-cull threshold, 8-bit steps.
    pub light_cull_threshold: f64,
    /// Whether that is the scene file's own threshold (the other rows measure culling).
    pub own_threshold: bool,
}

impl Config {
    /// The scene with this configuration applied, in the given pixel format.
    pub fn apply(&self, scene: &Scene, format: PixelFormat) -> Scene {
        let mut scene = scene.clone();
        scene.shading.model = self.model;
        scene.shading.interpolation = self.interpolation;
        scene.output.samples = self.samples;
        scene.output.width = self.width;
        scene.output.height = self.height;
        scene.output.format = format;
        scene.shading.light_cull_threshold = self.light_cull_threshold;
        for object in &mut scene.objects {
            object.segments = self.segments.max(object.mesh.min_segments());
        }
        scene
    }

    /// The command that renders the image this configuration measured (8-bit; `.exr` instead
    /// of `.png` gives the float one).
    pub fn command(&self) -> String {
        format!(
            "vkshade render {} --model {} --interpolation {} --segments {} --samples {} --width {} --height {} --light-cull-threshold {} -o x.png",
            self.path.display(),
            self.model.name(),
            self.interpolation.name(),
            self.segments,
            self.samples,
            self.width,
            self.height,
            self.light_cull_threshold
        )
    }
}

/// What one configuration measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The configuration.
    pub config: Config,
    /// Triangles drawn.
    pub triangles: usize,
    /// Object-light pairs left out by light culling.
    pub culled_lights: usize,
    /// Median GPU time of the timed 8-bit frames.
    pub gpu: Duration,
    /// Creating the pipelines this configuration needed first (zero when cached).
    pub compile: Duration,
    /// The warm-up frame.
    pub first: Duration,
    /// The 8-bit frame's error (what the PNG holds).
    pub errors: Measured,
    /// The float frame's error, before rounding to 8 bits.
    pub errors_f32: Measured,
    /// The 8-bit frame's mean FLIP (nv-flip) against the exact image.
    pub flip: f64,
    /// Non-finite pixels of the float frame.
    pub nonfinite: usize,
    /// How far the float frame's outline lies from the true one, pixels, at one sample (None at
    /// more, where a pixel's coverage is no longer one sample's).
    pub outline: Option<f64>,
    /// What the error is measured against: `exact` (the true shapes), or `triangles` where
    /// the scene has a glTF mesh (its own triangles, in the same f64 ray-caster).
    pub reference: &'static str,
}

/// The study's result.
pub struct Study {
    /// The device measured on.
    pub device: String,
    /// The grid measured.
    pub grid: Grid,
    /// One row per configuration.
    pub rows: Vec<Row>,
    /// Each scene at each of [`budget::BUDGETS`], as its own size and model: the plan's
    /// choice, predicted and measured.
    pub budgets: Vec<(String, budget::BudgetRow)>,
    /// Wall time of the whole study.
    pub elapsed: Duration,
}

impl Study {
    /// The error budgets' rows of `scene` drawn at `model` and `size`.
    pub fn budgets_of(&self, scene: &str, model: Model, size: (u32, u32)) -> Vec<&budget::BudgetRow> {
        self.budgets.iter().filter(|(s, b)| s == scene && b.model == model && b.size == size).map(|(_, b)| b).collect()
    }
}

/// Where the study is: `done` of `total` configurations, and the one measured next.
pub struct Progress<'a> {
    /// Configurations measured.
    pub done: usize,
    /// Configurations in all.
    pub total: usize,
    /// The next configuration.
    pub config: &'a Config,
}

/// Every configuration, in the order measured: per scene and size, per model and sample count
/// (which fix the exact image), every interpolation and tessellation.
pub fn configurations(scenes: &[StudyScene], grid: &Grid) -> Vec<Config> {
    let mut out = Vec::new();
    let resolution_scene = scenes.iter().position(|s| s.name == grid.resolution_scene).unwrap_or(0);
    for (index, s) in scenes.iter().enumerate() {
        let own = (s.scene.output.width, s.scene.output.height);
        let mut sizes = vec![(own, grid.models.clone())];
        if index == resolution_scene {
            sizes.extend(grid.resolutions.iter().filter(|&&r| r != own).map(|&r| (r, grid.models[..1].to_vec())));
        }
        // The thresholds where they change what is culled here; else the scene's own.
        let culled_at = |t: f64| {
            let mut s = s.scene.clone();
            s.shading.light_cull_threshold = t;
            crate::render::culled_lights(&s).iter().map(Vec::len).sum::<usize>()
        };
        let own = s.scene.shading.light_cull_threshold;
        let mut thresholds = grid.cull_thresholds.clone();
        if !thresholds.contains(&own) {
            thresholds.push(own);
            thresholds.sort_by(f64::total_cmp);
        }
        let counts: Vec<usize> = thresholds.iter().map(|&t| culled_at(t)).collect();
        if counts.windows(2).all(|w| w[0] == w[1]) {
            thresholds = vec![own];
        }
        for ((width, height), models) in sizes {
            for &light_cull_threshold in &thresholds {
                for &model in &models {
                    for &samples in &grid.samples {
                        for &interpolation in &grid.interpolations {
                            for &segments in &grid.segments {
                                out.push(Config {
                                    scene: s.name.clone(),
                                    path: s.path.clone(),
                                    model,
                                    interpolation,
                                    segments,
                                    samples,
                                    width,
                                    height,
                                    light_cull_threshold,
                                    own_threshold: light_cull_threshold == own,
                                });
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

/// Measures every configuration of `grid` on `scenes`.
pub fn run(renderer: &mut Renderer, scenes: &[StudyScene], grid: &Grid, progress: &mut dyn FnMut(Progress<'_>)) -> Result<Study> {
    let start = Instant::now();
    let configs = configurations(scenes, grid);
    let mut rows = Vec::with_capacity(configs.len());
    // The exact image depends on the scene, size, model and samples only: made once for each.
    let mut exact: Option<(Config, Exact, ExactImage)> = None;
    for (done, config) in configs.iter().enumerate() {
        progress(Progress { done, total: configs.len(), config });
        let base = &scenes.iter().find(|s| s.name == config.scene).expect("configured from these scenes").scene;
        // (Culling changes the frame, not the exact image.)
        let same_image = |c: &Config| {
            (&c.scene, c.model, c.samples, c.width, c.height) == (&config.scene, config.model, config.samples, config.width, config.height)
        };
        if !exact.as_ref().is_some_and(|(c, _, _)| same_image(c)) {
            let positions = renderer.sample_positions(config.samples)?;
            let shapes = Exact::new(&config.apply(base, PixelFormat::Rgba8))?;
            let image = shapes.image(positions);
            exact = Some((config.clone(), shapes, image));
        }
        let (_, shapes, image) = exact.as_ref().expect("made above");
        rows.push(measure(renderer, base, config, grid, shapes, image)?);
    }
    let mut budgets = Vec::new();
    for s in scenes {
        let exact = budget::ExactOf::new(&s.scene)?;
        for b in budget::BUDGETS {
            let mut row = budget::measure(renderer, &s.scene, b, &exact)?;
            let grid_rows: Vec<&Row> = rows.iter().filter(|r| r.config.scene == s.name && r.config.model == row.model && (r.config.width, r.config.height) == row.size && r.config.own_threshold).collect();
            row.beside = budget::beside(renderer, &s.scene, &row, &grid_rows, grid)?;
            budgets.push((s.name.clone(), row));
        }
    }
    Ok(Study { device: renderer.device_description(), grid: grid.clone(), rows, budgets, elapsed: start.elapsed() })
}

fn measure(renderer: &mut Renderer, base: &Scene, config: &Config, grid: &Grid, shapes: &Exact, exact: &ExactImage) -> Result<Row> {
    let prepared = renderer.prepare(&config.apply(base, PixelFormat::Rgba8))?;
    let (frame, timing) = timing::time_frames(&prepared, grid.warmup, grid.frames, false)?;
    let triangles = prepared.plan().objects.iter().map(|o| o.triangles).sum();
    let culled_lights = prepared.plan().objects.iter().map(|o| o.culled.len()).sum();
    drop(prepared);
    let float = renderer.prepare(&config.apply(base, PixelFormat::Rgba32F))?.draw()?;
    Ok(Row {
        config: config.clone(),
        triangles,
        culled_lights,
        gpu: timing.median(),
        compile: timing.compile,
        first: timing.warmup.first().map(|f| f.gpu).unwrap_or_default(),
        errors: metrics::measure(&frame, exact)?,
        errors_f32: metrics::measure(&float, exact)?,
        flip: metrics::flip_mean(&frame, exact)?,
        nonfinite: float.non_finite(),
        outline: (config.samples == 1).then(|| outline::outline_px(&float, shapes)),
        reference: if base.objects.iter().any(|o| matches!(o.mesh, crate::scene::MeshSource::Model(_))) { "triangles" } else { "exact" },
    })
}

/// The indices of the rows that no other row beats on both GPU time and `error`, fastest first:
/// where a user should choose.
pub fn pareto(rows: &[&Row], error: impl Fn(&Row) -> f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&a, &b| rows[a].gpu.cmp(&rows[b].gpu).then(error(rows[a]).total_cmp(&error(rows[b]))));
    let (mut front, mut best) = (Vec::new(), f64::INFINITY);
    for i in order {
        let e = error(rows[i]);
        if e < best {
            front.push(i);
            best = e;
        }
    }
    front
}

/// The rows of one plot: one scene, model and image size.
pub struct PlotGroup<'a> {
    /// The scene's name.
    pub scene: String,
    /// The reflection model.
    pub model: Model,
    /// Image size.
    pub size: (u32, u32),
    /// The rows, every interpolation and tessellation.
    pub rows: Vec<&'a Row>,
    /// The error budgets' choices for this scene, where the group is its own size and model.
    pub budgets: Vec<&'a budget::BudgetRow>,
}

impl PlotGroup<'_> {
    /// File-name friendly: `point_sphere-phong-320x240`.
    pub fn stem(&self) -> String {
        format!("{}-{}-{}x{}", self.scene, self.model.name(), self.size.0, self.size.1)
    }

    /// The plot's heading.
    pub fn title(&self) -> String {
        format!("{}: {} model, {}x{}, error against GPU time", self.scene, self.model.name(), self.size.0, self.size.1)
    }
}

/// The study's rows by scene, model and size, in the order measured.
pub fn plot_groups(study: &Study) -> Vec<PlotGroup<'_>> {
    let mut groups: Vec<PlotGroup<'_>> = Vec::new();
    for row in study.rows.iter().filter(|r| r.config.own_threshold) {
        let c = &row.config;
        match groups.iter_mut().find(|g| g.scene == c.scene && g.model == c.model && g.size == (c.width, c.height)) {
            Some(g) => g.rows.push(row),
            None => {
                let budgets = study.budgets_of(&c.scene, c.model, (c.width, c.height));
                groups.push(PlotGroup { scene: c.scene.clone(), model: c.model, size: (c.width, c.height), rows: vec![row], budgets })
            }
        }
    }
    groups
}
