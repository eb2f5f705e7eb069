//! The cheapest predicted choice for one object: each interpolation at the fewest segments that
//! meet the budget (found by the error's power law, [`super::search`]), then mixed rate, whole
//! and by region, at a few counts from Phong interpolation's fewest up, each estimated from the
//! errors at that fewest and the cheapest predicted again at its own segments.

use super::cost::{cost_ms, mixed_cost_ms, pipeline_ms};
use super::mixed::Rate;
use super::predict::{Sampled, F32_FLOOR};
use super::search;
use super::surface::{Piece, Surface};
use super::ObjectChoice;
use crate::lighting::LightType;
use crate::scene::{Camera, Given, Interpolation, MeshSource, Model, Object, Scene, Term, MAX_SEGMENTS};

mod at_mixed_rate;
use at_mixed_rate::Mixed;

/// Where the search for the fewest segments starts.
const FIRST_GUESS: u32 = 64;
/// A sample whose error, carried from other segments, is below this share of the budget is
/// not evaluated again ([`Sampled::errors_at`]).
const SKIPPED: f64 = 0.5;
/// An object with fewer samples inside its outline than this has no prediction: the view sees
/// it too thinly (an ellipsoid a thousand times longer than it is wide, across the image) for
/// them to tell.
const FEWEST_INTERIOR: usize = 16;
/// Every this many samples estimate whether Gouraud or flat shading is worth searching for.
const ESTIMATE_STRIDE: usize = 16;
/// Gouraud or flat shading is searched for only where the cost its power law predicts is below
/// this share of the cheapest found (the prediction is an estimate).
const WORTH_SEARCHING: f64 = 1.25;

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

/// The power of the segments an interpolation's error falls with.
fn order(interpolation: Interpolation) -> f64 {
    match interpolation {
        Interpolation::Flat => 1.0,
        Interpolation::Gouraud | Interpolation::Phong => 2.0,
    }
}

/// Whether `object`'s pipelines can evaluate its lights at mixed rate: Phong or Blinn-Phong lit
/// on one side, the whole equation as the model says it (not the slide's code as written), no
/// texture (a glTF material's, or one an engine gives a built-in shape) and no vertex colours,
/// whose pipelines evaluate every light per fragment.
fn mixable(scene: &Scene, object: &Object) -> bool {
    let model = object.model(&scene.shading);
    let colours = matches!(&object.mesh, MeshSource::Model(data) if !data.mesh.colours.is_empty());
    matches!(model, Model::Phong | Model::BlinnPhong)
        && !object.lit_two_sided(&scene.shading)
        && object.texture.is_none()
        && !colours
        && scene.output.term == Term::Full
        && !scene.shading.literal
}

/// What the budget keeps of `object` as the scene gives it: its segments and its
/// interpolation where a switch names them, or (under the format's default budget) the scene
/// does; None where the budget chooses.
fn as_given(scene: &Scene, object: &Object) -> (Option<u32>, Option<Interpolation>) {
    let default = scene.output.is_default_budget();
    let kept = |given: Given| match given {
        Given::Open => false,
        Given::Scene => default,
        Given::Switch => true,
    };
    let own = if object.interpolation.is_some() { Given::Scene } else { scene.shading.interpolation_given };
    let grid = matches!(object.mesh, MeshSource::Sphere | MeshSource::Torus | MeshSource::Plane);
    ((kept(object.segments_given) || !grid).then_some(object.segments), kept(own).then(|| object.interpolation(&scene.shading)))
}

/// Whether the budget has something to choose for `object`: a built-in mesh whose segments or
/// interpolation it chooses.
pub(super) fn open(scene: &Scene, object: &Object) -> bool {
    let predicted = !matches!(object.mesh, MeshSource::Model(_));
    predicted && matches!(as_given(scene, object), (None, _) | (_, None))
}

/// The cheapest predicted choice for one object seen from each of `views` (a camera, and the
/// largest angle to the eyes it stands for between it and the next, [`super::views`]), each
/// pipeline it needs costing `pipeline_ms` (its creation spread over the frames drawn).
pub(super) fn object(scene: &Scene, object: &Object, views: &[(Camera, f64)], budget: f64, outline_budget: f64, frames: Option<u64>) -> ObjectChoice {
    let per_view = Piece::of(&object.mesh).len();
    let pieces = sampled(scene, object, views, budget);
    if let Some(why) = unpredicted(&pieces, per_view) {
        let rates = vec![Rate::Fragment; scene.lights.len()];
        let (interpolation, segments) = (object.interpolation(&scene.shading), object.segments);
        return ObjectChoice { interpolation, segments, interior: f64::NAN, outline: f64::NAN, cost_ms: f64::NAN, within: false, hard: Vec::new(), left_out: vec![why], predicted: false, rates, regions: None };
    }
    let hard = hard_said(&pieces);
    let model = object.model(&scene.shading);
    // What the scene or a switch names stays as named.
    let (named_segments, named_interpolation) = as_given(scene, object);
    let counts = match named_segments {
        Some(segments) => vec![segments],
        None => segment_counts(object.mesh.min_segments()),
    };
    let search = Search {
        pieces: &pieces,
        object,
        model,
        budget,
        // The pixels a frame covers, about: the views' mean.
        pixels: pieces.iter().map(|p| p.pixels).sum::<f64>() / views.len().max(1) as f64,
        lights: if matches!(model, Model::Gooch | Model::Unlit) { 0.0 } else { scene.lights.len() as f64 },
        counts,
    };
    // Toon's bands and hard cone edges are placed per fragment: only Phong interpolation.
    let candidates: Vec<Interpolation> = match named_interpolation {
        Some(named) => vec![named],
        None if model == Model::Toon || !hard.is_empty() => vec![Interpolation::Phong],
        None => vec![Interpolation::Phong, Interpolation::Gouraud, Interpolation::Flat],
    };
    let first = candidates[0];
    let counts = &search.counts;
    // The outline's budget first (its sagitta falls as the square of the cells), then each
    // interpolation's from the counts that meet it.
    let least_outline = search::fewest(counts, FIRST_GUESS.min(counts[counts.len() - 1]), 2.0, 0.0, outline_budget, |n, _| search.outline(n));
    let from = least_outline.map_or(&counts[counts.len()..], |n| &counts[counts.iter().position(|&c| c == n).unwrap_or(0)..]);
    let mut options: Vec<(Interpolation, u32, f64)> = Vec::new();
    let mut left_out = Vec::new();
    // A plane's Phong interpolation is exact at any count: from the fewest.
    let start = if matches!(object.mesh, MeshSource::Plane) { 0 } else { FIRST_GUESS };
    let found = search.fewest(first, start.max(from.first().copied().unwrap_or(0)), from);
    match found {
        Some(n) => options.push((first, n, search.cost(first, n))),
        None => left_out.push(search.over(first)),
    }
    // Mixed rate is an interpolation of its own: not where the scene or a switch names one.
    let mixed = match found {
        Some(least) if first == Interpolation::Phong && named_interpolation.is_none() && mixable(scene, object) && !scene.lights.is_empty() => {
            at_mixed_rate::mixed_choice(&pieces, per_view, counts, least, budget, &|n| search.triangles(n), search.pixels, frames, &mut left_out)
        }
        _ => None,
    };
    let reference = found.unwrap_or(FIRST_GUESS.min(counts[counts.len() - 1]));
    let mixed_cost = mixed.as_ref().map(|m| m.cost);
    for &interpolation in &candidates[1..] {
        search.other(interpolation, reference, from, mixed_cost, &mut options, &mut left_out);
    }
    let cheapest = options.iter().copied().min_by(|a, b| a.2.total_cmp(&b.2));
    let mixed = mixed.and_then(|m| search.taken_at_mixed_rate(m, cheapest?, pipeline_ms(frames), &mut options, &mut left_out));
    let (interpolation, segments, cost, within) = match (&mixed, cheapest) {
        (Some(m), _) => (Interpolation::Phong, m.segments, m.cost, true),
        (None, Some((i, n, c))) => (i, n, c, true),
        (None, None) => {
            let n = search.least_over(first);
            (first, n, search.cost(first, n), false)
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
        None => search.interior(interpolation, segments, f64::INFINITY),
    };
    let (rates, regions) = mixed.map_or_else(|| (vec![Rate::Fragment; scene.lights.len()], None), |m| (m.rates, m.regions));
    ObjectChoice { interpolation, segments, interior: interior_error, outline: search.outline(segments), cost_ms: cost, within, hard, left_out, predicted: true, rates, regions }
}

/// Each piece of `object` from each of `views`, view by view, each sampled as finely as one
/// alone (fewer samples in each missed what lies between them).
fn sampled(scene: &Scene, object: &Object, views: &[(Camera, f64)], budget: f64) -> Vec<Sampled> {
    let kinds = Piece::of(&object.mesh);
    views
        .iter()
        .flat_map(|(camera, between)| kinds.iter().map(move |&piece| (camera, *between, piece)))
        .map(|(camera, between, piece)| {
            let mut sampled = Sampled::new(Surface::new(scene, camera, object, piece, between), 1.0);
            sampled.skip_below = SKIPPED * budget;
            sampled
        })
        .collect()
}

/// Why an object has no prediction, if it has none: a glTF mesh (no pieces), or a view that
/// sees too few of its samples inside its outline (`per_view` pieces a view).
fn unpredicted(pieces: &[Sampled], per_view: usize) -> Option<String> {
    let interior_samples = |view: &[Sampled]| view.iter().map(|p| p.interior_samples().count()).sum::<usize>();
    let fewest_seen = pieces.chunks(per_view.max(1)).map(interior_samples).min().unwrap_or(0);
    match (pieces.is_empty(), fewest_seen < FEWEST_INTERIOR) {
        (true, _) => Some("no prediction: a glTF mesh has no closed form (drawn as its file has it)".to_string()),
        (false, true) => Some(format!("no prediction: {fewest_seen} of its samples lie inside its outline in a view, fewer than {FEWEST_INTERIOR} (drawn as the scene has it)")),
        _ => None,
    }
}

/// Each hard edge of the pieces said once, a cut with the most it jumps in any view.
fn hard_said(pieces: &[Sampled]) -> Vec<String> {
    let mut jumps = std::collections::BTreeMap::new();
    for &(light, jump) in pieces.iter().flat_map(|p| &p.cut_jumps) {
        let most: &mut f64 = jumps.entry(light).or_insert(0.0);
        *most = most.max(jump);
    }
    let cuts = jumps.into_iter().map(|(light, jump)| format!("light {}'s specular is cut where l.n = 0, by up to {jump:.1} steps, a hard edge", light + 1));
    pieces.iter().flat_map(|p| p.hard.iter().cloned()).chain(cuts).collect::<std::collections::BTreeSet<_>>().into_iter().collect()
}

/// What one object's search reads: its pieces from every view, the counts it may take, and
/// what a frame of it covers and is lit by.
struct Search<'a> {
    pieces: &'a [Sampled],
    object: &'a Object,
    model: Model,
    budget: f64,
    /// The pixels a frame covers, about.
    pixels: f64,
    /// The lights it is lit by (none for Gooch and unlit).
    lights: f64,
    counts: Vec<u32>,
}

impl Search<'_> {
    /// The largest predicted interior error over the pieces at `interpolation` and `segments`,
    /// counted up to `enough`.
    fn interior(&self, interpolation: Interpolation, segments: u32, enough: f64) -> f64 {
        self.pieces.iter().map(|p| p.interior(interpolation, segments, enough)).fold(0.0, f64::max)
    }

    /// The outline's largest predicted distance over the pieces at `segments`, pixels.
    fn outline(&self, segments: u32) -> f64 {
        self.pieces.iter().map(|p| p.outline(segments)).fold(0.0, f64::max)
    }

    fn triangles(&self, segments: u32) -> f64 {
        self.object.mesh.size(segments).1 as f64
    }

    /// A frame's predicted GPU time at `interpolation` and `segments`, milliseconds.
    fn cost(&self, interpolation: Interpolation, segments: u32) -> f64 {
        cost_ms(interpolation, self.triangles(segments), self.pixels, self.lights)
    }

    /// The fewest of `within` that meet the budget at `interpolation`, from `start`.
    fn fewest(&self, interpolation: Interpolation, start: u32, within: &[u32]) -> Option<u32> {
        match self.model {
            Model::Toon => within.first().copied(),
            _ => search::fewest(within, start, order(interpolation), F32_FLOOR, self.budget, |n, enough| self.interior(interpolation, n, enough)),
        }
    }

    /// `interpolation` over the budget at the most segments, said.
    fn over(&self, interpolation: Interpolation) -> String {
        let at = self.counts[self.counts.len() - 1];
        format!("{}: predicted {:.2} steps at {at} segments, over the budget", interpolation.name(), self.interior(interpolation, at, f64::INFINITY))
    }

    /// Over the budget at any segments: the fewest at which `interpolation` comes within 5% of
    /// its error at the most (more segments would cost and not help).
    fn least_over(&self, interpolation: Interpolation) -> u32 {
        let most = self.counts[self.counts.len() - 1];
        let best = self.interior(interpolation, most, f64::INFINITY);
        search::bisected(&self.counts, |n| self.interior(interpolation, n, f64::INFINITY) <= 1.05 * best + 0.01).unwrap_or(most)
    }

    /// Gouraud or flat shading (`interpolation`): its error at Phong interpolation's count
    /// (`reference`) predicts its own count, searched in `from` where what that costs could
    /// be the cheapest of `options` and mixed rate's `mixed_cost`; the option found, or why not.
    fn other(&self, interpolation: Interpolation, reference: u32, from: &[u32], mixed_cost: Option<f64>, options: &mut Vec<(Interpolation, u32, f64)>, left_out: &mut Vec<String>) {
        let cheapest = options.iter().map(|o| o.2).chain(mixed_cost).fold(f64::INFINITY, f64::min);
        // An estimate from a sixteenth of the samples, below their largest: what it prunes
        // costs more than the cheapest still.
        let e = self.pieces.iter().map(|p| p.interior_estimate(interpolation, reference, ESTIMATE_STRIDE)).fold(0.0, f64::max);
        let budget = self.budget;
        let guess = if e > F32_FLOOR && budget > F32_FLOOR { reference as f64 * ((e - F32_FLOOR) / (budget - F32_FLOOR)).powf(1.0 / order(interpolation)) } else { 0.0 };
        let guess = (guess.ceil() as u32).clamp(self.counts[0], MAX_SEGMENTS);
        let estimate = self.cost(interpolation, guess);
        if estimate > WORTH_SEARCHING * cheapest {
            left_out.push(format!("{}: about {guess} segments for the budget ({e:.2} steps at {reference}), {estimate:.2} ms predicted against {cheapest:.2}", interpolation.name()));
            return;
        }
        // The counts that could still be the cheapest.
        let worth = from.iter().take_while(|&&n| self.cost(interpolation, n) <= WORTH_SEARCHING * cheapest).count();
        // Over the budget at the most of them, at those samples: over at all of them.
        let over_at_most = worth == 0 || self.pieces.iter().any(|p| p.interior_estimate(interpolation, from[worth - 1], ESTIMATE_STRIDE) > budget);
        let found = if over_at_most { None } else { self.fewest(interpolation, guess, &from[..worth]) };
        match found {
            Some(n) => options.push((interpolation, n, self.cost(interpolation, n))),
            None if worth < from.len() => left_out.push(format!(
                "{}: over the budget below {} segments, which would cost more than {:.2} ms against {cheapest:.2}",
                interpolation.name(),
                from[worth],
                self.cost(interpolation, from[worth])
            )),
            None => left_out.push(self.over(interpolation)),
        }
    }

    /// Mixed rate `m` where it is cheaper than the plain choice `plain` at its cost model, each
    /// with its pipelines' creation spread over the frames (`pipeline_ms` each); the plain
    /// choice then left out, said.
    fn taken_at_mixed_rate(&self, m: Mixed, plain: (Interpolation, u32, f64), pipeline_ms: f64, options: &mut Vec<(Interpolation, u32, f64)>, left_out: &mut Vec<String>) -> Option<Mixed> {
        let kinds: Vec<LightType> = self.pieces[0].surface.lights().iter().map(|l| l.kind).collect();
        let (plain_cost, every) = match plain.0 {
            Interpolation::Phong => (mixed_cost_ms(self.triangles(plain.1), self.pixels, &vec![Rate::Fragment; kinds.len()], &kinds), ", every light per fragment"),
            _ => (plain.2, ""),
        };
        let (with, plain_with) = (m.total(pipeline_ms), plain_cost + pipeline_ms);
        if with >= plain_with {
            return None;
        }
        let what = if pipeline_ms > 0.0 { format!("{plain_with:.2} ms a frame with its pipeline predicted against {with:.2}") } else { format!("{plain_cost:.2} ms predicted against {:.2}", m.cost) };
        left_out.push(format!("{} at {} segments{every}: within the budget, but {what} at mixed rate", plain.0.name(), plain.1));
        options.retain(|o| (o.0, o.1) != (plain.0, plain.1));
        Some(m)
    }
}
