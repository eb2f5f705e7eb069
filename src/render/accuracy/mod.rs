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

mod mixed;
mod predict;
mod regions;
mod surface;

pub use mixed::Rate;
pub use regions::Regions;
use predict::Sampled;
use surface::{Piece, Surface};
use crate::lighting::LightType;
use crate::scene::{Interpolation, MeshSource, Model, Scene, Term, MAX_SEGMENTS};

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

/// An error budget's choices for a scene.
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
}

/// The first of `counts` (ascending) that `meets`, by bisection (what meets it at some count
/// meets it at every count above); None where the last does not.
fn fewest(counts: &[u32], meets: impl Fn(u32) -> bool) -> Option<u32> {
    let (mut lo, mut hi) = (0, counts.len().checked_sub(1)?);
    if !meets(counts[hi]) {
        return None;
    }
    while lo < hi {
        let mid = (lo + hi) / 2;
        if meets(counts[mid]) { hi = mid } else { lo = mid + 1 }
    }
    Some(counts[lo])
}

/// The segment counts a budget tries: about 1.06 times apart, even (a sphere's stacks are
/// half its slices).
fn segment_counts(min: u32) -> Vec<u32> {
    let mut out = Vec::new();
    let mut n = min.max(4) as f64;
    while (n as u32) < MAX_SEGMENTS {
        let even = ((n / 2.0).round() as u32 * 2).max(min);
        if out.last() != Some(&even) {
            out.push(even);
        }
        n *= 1.06;
    }
    out.push(MAX_SEGMENTS);
    out
}

/// A predicted GPU time, milliseconds, of drawing `triangles` covering `pixels` with `lights`
/// at `interpolation`: a cost per triangle and per lit vertex or fragment, fitted to the
/// study's timings on lavapipe (docs/accuracy.md).
fn cost_ms(interpolation: Interpolation, triangles: f64, pixels: f64, lights: f64) -> f64 {
    let ns = match interpolation {
        Interpolation::Phong => triangles * (60.0 + 10.0 * lights) + pixels * (20.0 + 15.0 * lights),
        Interpolation::Gouraud => triangles * (50.0 + 25.0 * lights) + pixels * 20.0,
        Interpolation::Flat => triangles * (100.0 + 45.0 * lights) + pixels * 20.0,
    };
    0.05 + ns * 1e-6
}

/// The cost of Phong interpolation at mixed rate, milliseconds, fitted to the bench scene's
/// timings on lavapipe (docs/performance.md, "Mixed rate"), where triangles of a few pixels
/// each are shaded in 2 x 2 quads: each triangle facing the eye (half of them) adds about 10
/// fragments to the F covered, and each fragment costs 17 ns and, per light, 5.3 ns per
/// fragment, 2.1 ns at the vertices (or with a spot's falloff and diffuse term there: the angle's
/// `acos` is most of a spot's cost), 5 ns with only a point or directional light's diffuse term
/// there; a light at the vertices costs 5 ns per triangle.
fn mixed_cost_ms(triangles: f64, pixels: f64, rates: &[Rate], kinds: &[LightType]) -> f64 {
    let per_fragment: f64 = rates
        .iter()
        .zip(kinds)
        .map(|(rate, kind)| match (rate, kind) {
            (Rate::Fragment, _) => 5.3,
            (Rate::Vertex, _) | (Rate::VertexDiffuse, LightType::Spot) => 2.1,
            (Rate::VertexDiffuse, _) => 5.0,
            (Rate::NoSpecular, _) => 2.5,
            (Rate::LeftOut, _) => 0.0,
        })
        .sum();
    let at_vertices = rates.iter().filter(|&&r| matches!(r, Rate::Vertex | Rate::VertexDiffuse)).count() as f64;
    let fragments = pixels + 10.0 * triangles / 2.0;
    0.05 + (fragments * (17.0 + per_fragment) + triangles * 5.0 * at_vertices) * 1e-6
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
    /// The budget's choices for `scene`; None where it has no `error_budget`.
    pub fn for_scene(scene: &Scene) -> Option<Choice> {
        let budget = scene.output.error_budget?;
        let outline = scene.output.silhouette_budget;
        let objects = scene.objects.iter().map(|object| choose_object(scene, object, budget, outline)).collect();
        Some(Choice { budget, silhouette_budget: outline, requested_samples: scene.output.samples, objects })
    }

    /// Object `object`'s regions, where the budget mixes it by region.
    pub(crate) fn regions_of(choice: Option<&Choice>, object: usize) -> Option<&Regions> {
        choice?.objects.get(object)?.regions.as_ref()
    }

    /// `scene` as a plan with `choice` draws it: chosen where both have a budget, else as it is.
    pub fn drawn<'a>(choice: Option<&Choice>, scene: &'a Scene) -> std::borrow::Cow<'a, Scene> {
        match choice {
            Some(choice) if scene.output.error_budget.is_some() => std::borrow::Cow::Owned(choice.apply(scene)),
            _ => std::borrow::Cow::Borrowed(scene),
        }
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
}

/// The cheapest predicted choice for one object.
fn choose_object(scene: &Scene, object: &crate::scene::Object, budget: f64, outline_budget: f64) -> ObjectChoice {
    let pieces: Vec<Sampled> = Piece::of(&object.mesh).into_iter().map(|piece| Sampled::new(Surface::new(scene, object, piece))).collect();
    let model = object.model(&scene.shading);
    let own = object.interpolation(&scene.shading);
    if pieces.is_empty() {
        let left_out = vec!["no prediction: a glTF mesh has no closed form (drawn as its file has it)".into()];
        let rates = vec![Rate::Fragment; scene.lights.len()];
        return ObjectChoice { interpolation: own, segments: object.segments, interior: f64::NAN, outline: f64::NAN, cost_ms: f64::NAN, within: false, hard: Vec::new(), left_out, predicted: false, rates, regions: None };
    }
    let hard: Vec<String> = pieces.iter().flat_map(|p| p.hard.iter().cloned()).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    let pixels: f64 = pieces.iter().map(|p| p.pixels).sum();
    let lights = if matches!(model, Model::Gooch | Model::Unlit) { 0.0 } else { scene.lights.len() as f64 };
    let counts = match object.mesh {
        MeshSource::Cube => vec![object.segments],
        _ => segment_counts(object.mesh.min_segments()),
    };
    let interior = |interpolation, segments, enough| pieces.iter().map(|p| p.interior(interpolation, segments, enough)).fold(0.0, f64::max);
    let outline = |segments| pieces.iter().map(|p| p.outline(segments)).fold(0.0, f64::max);
    let triangles = |segments: u32| object.mesh.size(segments).1 as f64;
    // Toon's bands and hard cone edges are placed per fragment: only Phong interpolation.
    let candidates: Vec<Interpolation> = if model == Model::Toon || !hard.is_empty() {
        vec![Interpolation::Phong]
    } else {
        vec![Interpolation::Flat, Interpolation::Gouraud, Interpolation::Phong]
    };
    let mut options = Vec::new();
    let mut left_out = Vec::new();
    for &interpolation in &candidates {
        let meets = |n: u32| outline(n) <= outline_budget && (model == Model::Toon || interior(interpolation, n, budget) <= budget);
        // The fewest segments that meet the budget (the error falls as the segments grow).
        let Some(n) = fewest(&counts, meets) else {
            let at = counts[counts.len() - 1];
            left_out.push(format!("{}: predicted {:.2} steps at {at} segments, over the budget", interpolation.name(), interior(interpolation, at, f64::INFINITY)));
            continue;
        };
        options.push((interpolation, n, cost_ms(interpolation, triangles(n), pixels, lights)));
    }
    let cheapest = options.iter().copied().min_by(|a, b| a.2.total_cmp(&b.2));
    // As the plan mixes: not two-sided lighting, nor a texture (a glTF material's, or one an
    // engine gives a built-in shape), whose pipelines evaluate every light per fragment.
    let mixable = matches!(model, Model::Phong | Model::BlinnPhong) && !object.lit_two_sided(&scene.shading) && object.texture.is_none() && scene.output.term == Term::Full && !scene.shading.literal;
    let phong_least = options.iter().find(|o| o.0 == Interpolation::Phong).map(|o| o.1);
    let mixed = match (phong_least, cheapest) {
        (Some(least), Some(plain)) if mixable && !scene.lights.is_empty() => mixed_choice(&pieces, &counts, least, plain, budget, |n| triangles(n), pixels),
        _ => None,
    };
    if let (Some(m), Some(plain)) = (&mixed, cheapest) {
        left_out.push(m.instead.clone());
        options.retain(|o| (o.0, o.1) != (plain.0, plain.1));
    }
    let (interpolation, segments, cost, within) = match (&mixed, cheapest) {
        (Some(m), _) => (Interpolation::Phong, m.segments, m.cost, true),
        (None, Some((i, n, c))) => (i, n, c, true),
        (None, None) => {
            // Over the budget at any segments: Phong at the fewest that come within 5% of its
            // error at the most (more segments would cost and not help).
            let best = interior(Interpolation::Phong, MAX_SEGMENTS, f64::INFINITY);
            let n = fewest(&counts, |n| interior(Interpolation::Phong, n, f64::INFINITY) <= 1.05 * best + 0.01).unwrap_or(MAX_SEGMENTS);
            (Interpolation::Phong, n, cost_ms(Interpolation::Phong, triangles(n), pixels, lights), false)
        }
    };
    for &(i, n, c) in &options {
        if (i, n) != (interpolation, segments) {
            left_out.push(format!("{} at {n} segments: within the budget, but {c:.2} ms predicted against {cost:.2}", i.name()));
        }
    }
    let interior_error = match &mixed {
        Some(m) => m.error,
        None if model == Model::Toon => f64::NAN,
        None => interior(interpolation, segments, f64::INFINITY),
    };
    let (rates, regions) = mixed.map_or_else(|| (vec![Rate::Fragment; scene.lights.len()], None), |m| (m.rates, m.regions));
    ObjectChoice { interpolation, segments, interior: interior_error, outline: outline(segments), cost_ms: cost, within, hard, left_out, predicted: true, rates, regions }
}

/// Phong interpolation at mixed rate, where it is cheaper than the plain choice.
struct Mixed {
    segments: u32,
    rates: Vec<Rate>,
    regions: Option<Regions>,
    /// The predicted largest interior error, steps.
    error: f64,
    cost: f64,
    /// What it was chosen instead of, said.
    instead: String,
}

/// The cheapest mixed rate for an object whose plain choice is `plain` (interpolation,
/// segments, cost) and whose Phong interpolation needs `least` segments; None where it is not
/// cheaper. `triangles(n)` is the mesh's at n segments, `pixels` those it covers.
fn mixed_choice(pieces: &[Sampled], counts: &[u32], least: u32, plain: (Interpolation, u32, f64), budget: f64, triangles: impl Fn(u32) -> f64 + Sync, pixels: f64) -> Option<Mixed> {
    // From the fewest segments Phong interpolation needs, up to about twice as many, each about
    // 1.2 times the last.
    let mut tried: Vec<u32> = Vec::new();
    for n in counts.iter().copied().filter(|&n| n >= least) {
        if tried.len() < 5 && tried.last().is_none_or(|&last| n as f64 >= 1.2 * last as f64) {
            tried.push(n);
        }
    }
    let lights = pieces[0].surface.lights();
    let eligible: Vec<bool> = (0..lights.len()).map(|i| !pieces.iter().any(|p| p.hard_lights.contains(&i))).collect();
    let kinds: Vec<LightType> = lights.iter().map(|l| l.kind).collect();
    let cost = |n: u32, rates: &[Rate]| mixed_cost_ms(triangles(n), pixels, rates, &kinds);
    // The plain choice at mixed rate's cost model, where it is Phong interpolation too.
    let (plain_cost, every) = match plain.0 {
        Interpolation::Phong => (cost(plain.1, &vec![Rate::Fragment; lights.len()]), ", every light per fragment"),
        _ => (plain.2, ""),
    };
    let whole = mixed::cheapest(pieces, &tried, &eligible, budget, &cost).map(|(n, rates, error, c)| Mixed { segments: n, rates, regions: None, error, cost: c, instead: String::new() });
    let by_region = match pieces {
        [piece] => regions::cheapest(piece, &tried, &eligible, budget, &triangles, |t, p, rates| mixed_cost_ms(t, p, rates, &kinds)),
        _ => None,
    };
    let by_region = by_region.map(|(n, regions, error, c)| Mixed { segments: n, rates: vec![Rate::Fragment; lights.len()], regions: Some(regions), error, cost: c, instead: String::new() });
    let best = [whole, by_region].into_iter().flatten().min_by(|a, b| a.cost.total_cmp(&b.cost))?;
    let instead = format!("{} at {} segments{every}: within the budget, but {plain_cost:.2} ms predicted against {:.2} at mixed rate", plain.0.name(), plain.1, best.cost);
    (best.cost < plain_cost).then_some(Mixed { instead, ..best })
}

impl fmt::Display for Choice {
    /// What `vkshade plan` says of the budget: each object's choice, its prediction, and what
    /// the budget left out.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "error budget  {} steps inside objects, outline within {} px (predicted; docs/accuracy.md)", self.budget, self.silhouette_budget)?;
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
