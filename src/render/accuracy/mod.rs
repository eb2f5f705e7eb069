//! Choosing by error budget (`[output] error_budget`, `--error-budget STEPS`): for each object
//! the cheapest interpolation and tessellation whose **predicted** error is within the budget,
//! at one sample per pixel. The prediction is computed from the scene ([`predict`]); the
//! rules, and how they compare with the measured error, are in docs/accuracy.md.
//!
//! The budget is held against the exact image at the same sample positions: inside an object
//! (every pixel whose 5 x 5 neighbourhood lies on one smooth piece) no pixel is further than
//! the budget's steps from it, in float, before rounding; the outline is within
//! `silhouette_budget` pixels of the true one. MSAA lowers neither: it shades each triangle
//! once per pixel at a point of its own (adding interior error where triangle edges cross a
//! pixel), and it moves no outline; so a budget draws one sample per pixel.

use std::fmt;

mod choose;
mod cost;
mod kept;
mod mixed;
mod par;
mod predict;
mod regions;
mod search;
mod surface;
mod views;

use std::sync::Arc;
use std::time::Duration;

pub use kept::Kept;
pub use mixed::Rate;
pub use regions::Regions;
pub use views::Views;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::{Camera, Interpolation, MeshSource, Object, Scene};

/// What an error budget chose for one object.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ObjectChoice {
    /// The interpolation chosen.
    pub interpolation: Interpolation,
    /// The segments chosen (a built-in mesh's; the cube's and a glTF mesh's are as they are).
    pub segments: u32,
    /// The predicted largest error inside the object, 8-bit steps.
    pub interior: f64,
    /// The predicted distance of its outline from the true one, pixels.
    pub outline: f64,
    /// The predicted GPU time of drawing it, milliseconds (the cost model the choice compares).
    pub cost_ms: f64,
    /// Whether the prediction is within the budget (else: the most exact choice tried).
    pub within: bool,
    /// Discontinuities no tessellation removes (a hard cone edge, toon's bands): placed per
    /// fragment by Phong interpolation, and the pixels they cross not held to the budget.
    pub hard: Vec<String>,
    /// What the budget left out, and why (the cheaper choices, with their predictions).
    pub left_out: Vec<String>,
    /// Whether the object has a prediction: a glTF mesh has no closed form, and keeps the
    /// scene's interpolation and its own triangles.
    pub predicted: bool,
    /// Where each of the scene's lights is evaluated (mixed rate, under Phong interpolation);
    /// all per fragment where it is not mixed, or mixed by region.
    pub rates: Vec<Rate>,
    /// Mixed rate by region: each region's own rates (a built-in sphere, torus or plane).
    pub regions: Option<Regions>,
}

/// An error budget's choices for a scene: the one value the plan, the meshes and the memory
/// check read how the scene is drawn from ([`Choice::apply`], [`ObjectChoice::mesh`],
/// [`ObjectChoice::draws`], [`ObjectChoice::own_mesh`]). It holds for the views it was made
/// for ([`Choice::holds_for`]).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Choice {
    /// The budget inside objects, 8-bit steps.
    pub budget: f64,
    /// The budget of the outline, pixels.
    pub silhouette_budget: f64,
    /// The samples the scene asked for; a budget draws 1.
    pub requested_samples: u32,
    /// Per object, in scene order.
    pub objects: Vec<ObjectChoice>,
    /// The views it was made for.
    pub views: Views,
    /// The frames it was made for (a pipeline's creation is spread over them); None: as many
    /// as wanted.
    pub frames: Option<u64>,
    /// How long choosing took.
    pub time: Duration,
    /// Whether it was kept from an earlier choice for the same scene and views ([`Kept`]),
    /// rather than made now.
    pub kept: bool,
    /// The scene it was made for, with the camera it was made from: what it holds for.
    made_for: Arc<Scene>,
}

/// `f`'s result, or `Error::Prediction` where it panics (on this thread, or on one of
/// [`par`]'s, whose panics its callers resume here).
fn caught<T>(f: impl FnOnce() -> T) -> Result<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|panic| {
        let what = panic.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| panic.downcast_ref::<String>().cloned());
        Error::Prediction(what.unwrap_or_else(|| "a panic with no message".into()))
    })
}

impl ObjectChoice {
    /// Which lights are evaluated at the vertices (`light 3 per vertex; light 1, 2 diffuse per
    /// vertex`), counted from 1 in the scene's order; None where all are per fragment.
    pub fn mixed_rate(&self) -> Option<String> {
        if let Some(r) = &self.regions {
            return Some(format!("by region: {} x {} blocks of {} x {} cells, in {} groups", r.blocks.0, r.blocks.1, r.block.0, r.block.1, r.rates.len()));
        }
        said(&self.rates)
    }

    /// Mixed rate by region: each group's share of the object's pixels and its rates
    /// (`41% of its pixels: light 3 per vertex; light 6 left out`).
    pub fn region_rates(&self) -> Vec<String> {
        let Some(r) = &self.regions else { return Vec::new() };
        r.rates.iter().zip(&r.share).map(|(rates, share)| format!("{:.0}% of its pixels: {}", share * 100.0, said(rates).unwrap_or_else(|| "every light per fragment".into()))).collect()
    }
}

/// Which lights `rates` evaluates other than per fragment, counted from 1 in the scene's order;
/// None where all are per fragment.
fn said(rates: &[Rate]) -> Option<String> {
    let each: Vec<String> = [Rate::Vertex, Rate::VertexDiffuse, Rate::NoSpecular, Rate::LeftOut]
        .into_iter()
        .filter_map(|rate| {
            let lights: Vec<String> = rates.iter().enumerate().filter(|(_, &r)| r == rate).map(|(i, _)| (i + 1).to_string()).collect();
            (!lights.is_empty()).then(|| format!("light {} {}", lights.join(", "), rate.name()))
        })
        .collect();
    (!each.is_empty()).then(|| each.join("; "))
}

impl Choice {
    /// The budget's choices for `scene` seen from its camera, for as many frames as wanted;
    /// None where it has no `error_budget`.
    pub fn for_scene(scene: &Scene) -> Result<Option<Choice>> {
        Choice::new(scene, Views::Camera, None)
    }

    /// The budget's choices for `scene` from `views`, for `frames` frames (None: as many as
    /// wanted, where creating the pipelines is not counted); None where it has no
    /// `error_budget`, and where it does not validate ([`Scene::validate`] says why, and
    /// preparing it refuses it). A prediction that fails (a fault of vkshade's: a panic in
    /// its code, on this thread or one it spread the work over) is `Error::Prediction`, never
    /// a panic of the caller's and never a choice made without it.
    pub fn new(scene: &Scene, views: Views, frames: Option<u64>) -> Result<Option<Choice>> {
        caught(|| Choice::made(scene, views, frames))
    }

    fn made(scene: &Scene, views: Views, frames: Option<u64>) -> Option<Choice> {
        let budget = scene.output.budget()?;
        if scene.validate().is_err() || !views::valid(scene, &views) {
            return None;
        }
        // The format's default decides only what the scene leaves open, for the lecture's
        // equation as vkshade draws it.
        if scene.output.is_default_budget() && (scene.shading.literal || !scene.objects.iter().any(|o| choose::open(scene, o))) {
            return None;
        }
        let start = std::time::Instant::now();
        let outline = scene.output.silhouette_budget;
        let cameras = views::predicted(scene, &views);
        let objects = scene.objects.iter().map(|object| choose::object(scene, object, &cameras, budget, outline, frames)).collect();
        Some(Choice { budget, silhouette_budget: outline, requested_samples: scene.output.samples, objects, views, frames, time: start.elapsed(), kept: false, made_for: Arc::new(scene.clone()) })
    }

    /// Whether this choice holds for `scene`: the scene it was made for, but for the camera,
    /// which is one of its views.
    pub fn holds_for(&self, scene: &Scene) -> bool {
        views::holds(&self.views, &self.made_for.camera, &scene.camera) && reads_alike(&self.made_for, scene)
    }

    /// The camera it was made from (for an orbit, the one whose target, distance, up axis and
    /// projection the orbit keeps).
    pub fn camera(&self) -> &Camera {
        &self.made_for.camera
    }

    /// `scene` drawn as chosen: each object's interpolation and segments, one sample.
    pub fn apply(&self, scene: &Scene) -> Scene {
        let mut chosen = scene.clone();
        chosen.output.samples = 1;
        for (object, choice) in chosen.objects.iter_mut().zip(&self.objects) {
            object.interpolation = Some(choice.interpolation);
            if !matches!(object.mesh, MeshSource::Model(_) | MeshSource::Cube) {
                object.segments = choice.segments;
            }
        }
        chosen
    }

    /// `scene` as `choice` draws it: chosen where there is a choice, else as it is.
    pub fn drawn<'a>(choice: Option<&Choice>, scene: &'a Scene) -> std::borrow::Cow<'a, Scene> {
        match choice {
            Some(choice) => std::borrow::Cow::Owned(choice.apply(scene)),
            None => std::borrow::Cow::Borrowed(scene),
        }
    }
}

impl ObjectChoice {
    /// Whether the object draws a mesh of its own (mixed by region: its triangles ordered by
    /// region), which the memory check counts.
    pub fn own_mesh(&self) -> bool {
        self.regions.is_some()
    }

    /// The mesh the object draws, from `shared` (the mesh its kind and segments make): its
    /// triangles ordered by region where it is mixed by region.
    pub(crate) fn mesh(&self, shared: &Arc<Mesh>) -> Arc<Mesh> {
        match self.regions.as_ref().and_then(|r| r.ordered(shared)) {
            Some(ordered) => Arc::new(ordered),
            None => Arc::clone(shared),
        }
    }

    /// The object's draws of `mesh` (the one [`ObjectChoice::mesh`] gave): each one's rates,
    /// one per light of the scene, and its range of indices (first, count; None: all of them).
    pub(crate) fn draws(&self, mesh: &Mesh) -> Vec<(&[Rate], Option<(u32, u32)>)> {
        match &self.regions {
            Some(regions) => regions.ranges(mesh).into_iter().map(|(group, first, count)| (regions.rates[group].as_slice(), Some((first, count)))).collect(),
            None => vec![(self.rates.as_slice(), None)],
        }
    }
}

/// Whether `a` and `b` read alike to a choice: the same but for the camera and what the choice
/// does not read of the output (its format, background and samples: a budget draws one), their
/// models' meshes and textures the same (compared by what they point at).
fn reads_alike(a: &Scene, b: &Scene) -> bool {
    let read = |o: &crate::scene::Output| (o.width, o.height, o.color, o.term, o.budget(), o.is_default_budget(), o.silhouette_budget);
    let object = |x: &Object, y: &Object| {
        let mesh = match (&x.mesh, &y.mesh) {
            (MeshSource::Model(p), MeshSource::Model(q)) => Arc::ptr_eq(p, q),
            (p, q) => p == q,
        };
        let texture = match (&x.texture, &y.texture) {
            (Some(p), Some(q)) => Arc::ptr_eq(p, q),
            (p, q) => p.is_none() && q.is_none(),
        };
        let rest = Object { mesh: MeshSource::Cube, texture: None, ..x.clone() } == Object { mesh: MeshSource::Cube, texture: None, ..y.clone() };
        mesh && texture && rest
    };
    read(&a.output) == read(&b.output)
        && a.shading == b.shading
        && a.lights == b.lights
        && a.objects.len() == b.objects.len()
        && a.objects.iter().zip(&b.objects).all(|(x, y)| object(x, y))
}

impl fmt::Display for Choice {
    /// What `vkshade plan` says of the budget: each object's choice, its prediction, and what
    /// the budget left out.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let default = if self.made_for.output.is_default_budget() { ", the default: it chooses what the scene leaves open (error_budget = \"off\" draws what it says)" } else { "" };
        writeln!(f, "error budget  {} steps inside objects, outline within {} px (predicted; docs/accuracy.md){default}", self.budget, self.silhouette_budget)?;
        let frames = match self.frames {
            Some(1) => "one frame".to_string(),
            Some(n) => format!("{n} frames"),
            None => "as many frames as wanted".to_string(),
        };
        let kept = if self.kept { " (kept: chosen before for the same scene and views)" } else { "" };
        writeln!(f, "  chosen     in {:.1} ms, for {} and {frames}{kept}", self.time.as_secs_f64() * 1e3, self.views.said())?;
        if self.requested_samples > 1 {
            writeln!(f, "  samples    1 (asked for {}: MSAA lowers neither error the budget holds)", self.requested_samples)?;
        }
        for (index, o) in self.objects.iter().enumerate() {
            if !o.predicted {
                writeln!(f, "    {} {} interpolation, as the scene has it: no prediction", index + 1, o.interpolation.name())?;
            } else {
                let interior = if o.interior.is_nan() { "not predicted (toon's bands)".to_string() } else { format!("{:.2} steps", o.interior) };
                let over = if o.within { "" } else { ", over the budget: the most exact choice tried" };
                writeln!(
                    f,
                    "    {} {}, {} segments: predicted {interior} inside, outline {:.2} px, {:.2} ms{over}",
                    index + 1,
                    o.interpolation.name(),
                    o.segments,
                    o.outline,
                    o.cost_ms
                )?;
            }
            if let Some(mixed) = o.mixed_rate() {
                writeln!(f, "      - mixed rate: {mixed}")?;
            }
            for group in o.region_rates() {
                writeln!(f, "          {group}")?;
            }
            for hard in &o.hard {
                writeln!(f, "      - {hard}: no tessellation removes it; placed per fragment, its pixels not held to the budget")?;
            }
            for item in &o.left_out {
                writeln!(f, "      - left out: {item}")?;
            }
        }
        Ok(())
    }
}
