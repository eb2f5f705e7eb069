//! The cheapest predicted choice for one object: each interpolation at the fewest segments that
//! meet the budget (found by the error's power law, [`super::search`]), then mixed rate, whole
//! and by region, at a few counts from Phong interpolation's fewest up, each estimated from the
//! errors at that fewest and the cheapest predicted again at its own segments.

use super::cost::{cost_ms, mixed_cost_ms, pipeline_ms, SEARCH_NS};
use super::mixed::{self, Errors, Fixed, Rate};
use super::predict::{Sampled, F32_FLOOR};
use super::regions::{self, Regions};
use super::search;
use super::surface::{Piece, Surface};
use super::ObjectChoice;
use crate::lighting::LightType;
use crate::scene::{Camera, Given, Interpolation, MeshSource, Model, Object, Scene, Term, MAX_SEGMENTS};

/// Where the search for the fewest segments starts.
const FIRST_GUESS: u32 = 64;
/// A sample whose error, carried from other segments, is below this share of the budget is
/// not evaluated again ([`Sampled::errors_at`]).
const SKIPPED: f64 = 0.5;
/// An object with fewer samples inside its outline than this has no prediction: the view sees
/// it too thinly (an ellipsoid a thousand times longer than it is wide, across the image) for
/// them to tell.
const FEWEST_INTERIOR: usize = 16;
/// Mixed rate tries more segments until its estimated cost rises past this share of the
/// cheapest so far.
const RISEN: f64 = 1.15;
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
    let pipeline_ms = pipeline_ms(frames);
    let kinds = Piece::of(&object.mesh);
    // Each piece from each view, view by view, each sampled as finely as one alone (fewer
    // samples in each missed what lies between them).
    let share = 1.0;
    let pieces: Vec<Sampled> = views
        .iter()
        .flat_map(|(camera, between)| kinds.iter().map(move |&piece| (camera, *between, piece)))
        .map(|(camera, between, piece)| {
            let mut sampled = Sampled::new(Surface::new(scene, camera, object, piece, between), share);
            sampled.skip_below = SKIPPED * budget;
            sampled
        })
        .collect();
    let model = object.model(&scene.shading);
    let own = object.interpolation(&scene.shading);
    let interior_samples = |view: &[Sampled]| view.iter().map(|p| p.interior_samples().count()).sum::<usize>();
    let fewest_seen = pieces.chunks(kinds.len().max(1)).map(interior_samples).min().unwrap_or(0);
    let unpredicted = match (pieces.is_empty(), fewest_seen < FEWEST_INTERIOR) {
        (true, _) => Some("no prediction: a glTF mesh has no closed form (drawn as its file has it)".to_string()),
        (false, true) => Some(format!(
            "no prediction: {fewest_seen} of its samples lie inside its outline in a view, fewer than {FEWEST_INTERIOR} (drawn as the scene has it)"
        )),
        _ => None,
    };
    if let Some(why) = unpredicted {
        let left_out = vec![why];
        let rates = vec![Rate::Fragment; scene.lights.len()];
        return ObjectChoice { interpolation: own, segments: object.segments, interior: f64::NAN, outline: f64::NAN, cost_ms: f64::NAN, within: false, hard: Vec::new(), left_out, predicted: false, rates, regions: None };
    }
    // Each hard edge said once, a cut with the most it jumps in any view.
    let mut jumps = std::collections::BTreeMap::new();
    for &(light, jump) in pieces.iter().flat_map(|p| &p.cut_jumps) {
        let most: &mut f64 = jumps.entry(light).or_insert(0.0);
        *most = most.max(jump);
    }
    let cuts = jumps.into_iter().map(|(light, jump)| format!("light {}'s specular is cut where l.n = 0, by up to {jump:.1} steps, a hard edge", light + 1));
    let hard: Vec<String> = pieces.iter().flat_map(|p| p.hard.iter().cloned()).chain(cuts).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    // The pixels a frame covers, about: the views' mean.
    let pixels: f64 = pieces.iter().map(|p| p.pixels).sum::<f64>() / views.len().max(1) as f64;
    let lights = if matches!(model, Model::Gooch | Model::Unlit) { 0.0 } else { scene.lights.len() as f64 };
    // What the scene or a switch names stays as named.
    let (named_segments, named_interpolation) = as_given(scene, object);
    let counts = match named_segments {
        Some(segments) => vec![segments],
        None => segment_counts(object.mesh.min_segments()),
    };
    let interior = |interpolation, segments, enough| pieces.iter().map(|p| p.interior(interpolation, segments, enough)).fold(0.0, f64::max);
    let outline = |segments| pieces.iter().map(|p| p.outline(segments)).fold(0.0, f64::max);
    let triangles = |segments: u32| object.mesh.size(segments).1 as f64;
    // Toon's bands and hard cone edges are placed per fragment: only Phong interpolation.
    let candidates: Vec<Interpolation> = match named_interpolation {
        Some(named) => vec![named],
        None if model == Model::Toon || !hard.is_empty() => vec![Interpolation::Phong],
        None => vec![Interpolation::Phong, Interpolation::Gouraud, Interpolation::Flat],
    };
    let first = candidates[0];
    // The outline's budget first (its sagitta falls as the square of the cells), then each
    // interpolation's from the counts that meet it.
    let least_outline = search::fewest(&counts, FIRST_GUESS.min(counts[counts.len() - 1]), 2.0, 0.0, outline_budget, |n, _| outline(n));
    let from = least_outline.map_or(&counts[counts.len()..], |n| &counts[counts.iter().position(|&c| c == n).unwrap_or(0)..]);
    let fewest = |interpolation: Interpolation, start: u32, within: &[u32]| match model {
        Model::Toon => within.first().copied(),
        _ => search::fewest(within, start, order(interpolation), F32_FLOOR, budget, |n, enough| interior(interpolation, n, enough)),
    };
    let mut options: Vec<(Interpolation, u32, f64)> = Vec::new();
    let mut left_out = Vec::new();
    let over = |interpolation: Interpolation| {
        let at = counts[counts.len() - 1];
        format!("{}: predicted {:.2} steps at {at} segments, over the budget", interpolation.name(), interior(interpolation, at, f64::INFINITY))
    };
    // A plane's Phong interpolation is exact at any count: from the fewest.
    let start = if matches!(object.mesh, MeshSource::Plane) { 0 } else { FIRST_GUESS };
    let found = fewest(first, start.max(from.first().copied().unwrap_or(0)), from);
    match found {
        Some(n) => options.push((first, n, cost_ms(first, triangles(n), pixels, lights))),
        None => left_out.push(over(first)),
    }
    // Mixed rate is an interpolation of its own: not where the scene or a switch names one.
    let mixed = match found {
        Some(least) if first == Interpolation::Phong && named_interpolation.is_none() && mixable(scene, object) && !scene.lights.is_empty() => {
            mixed_choice(&pieces, kinds.len(), &counts, least, budget, &triangles, pixels, frames, &mut left_out)
        }
        _ => None,
    };
    // Gouraud and flat shading: their error at Phong interpolation's count predicts their
    // own count, searched where what that costs could be the cheapest.
    let reference = found.unwrap_or(FIRST_GUESS.min(counts[counts.len() - 1]));
    for &interpolation in &candidates[1..] {
        let cheapest = options.iter().map(|o| o.2).chain(mixed.as_ref().map(|m| m.cost)).fold(f64::INFINITY, f64::min);
        // An estimate from a sixteenth of the samples, below their largest: what it prunes
        // costs more than the cheapest still.
        let e = pieces.iter().map(|p| p.interior_estimate(interpolation, reference, ESTIMATE_STRIDE)).fold(0.0, f64::max);
        let guess = if e > F32_FLOOR && budget > F32_FLOOR { reference as f64 * ((e - F32_FLOOR) / (budget - F32_FLOOR)).powf(1.0 / order(interpolation)) } else { 0.0 };
        let guess = (guess.ceil() as u32).clamp(counts[0], MAX_SEGMENTS);
        let estimate = cost_ms(interpolation, triangles(guess), pixels, lights);
        if estimate > WORTH_SEARCHING * cheapest {
            left_out.push(format!(
                "{}: about {guess} segments for the budget ({e:.2} steps at {reference}), {estimate:.2} ms predicted against {cheapest:.2}",
                interpolation.name()
            ));
            continue;
        }
        // The counts that could still be the cheapest.
        let worth = from.iter().take_while(|&&n| cost_ms(interpolation, triangles(n), pixels, lights) <= WORTH_SEARCHING * cheapest).count();
        // Over the budget at the most of them, at those samples: over at all of them.
        let over_at_most = worth == 0 || pieces.iter().any(|p| p.interior_estimate(interpolation, from[worth - 1], ESTIMATE_STRIDE) > budget);
        let found = if over_at_most { None } else { fewest(interpolation, guess, &from[..worth]) };
        match found {
            Some(n) => options.push((interpolation, n, cost_ms(interpolation, triangles(n), pixels, lights))),
            None if worth < from.len() => left_out.push(format!(
                "{}: over the budget below {} segments, which would cost more than {:.2} ms against {cheapest:.2}",
                interpolation.name(),
                from[worth],
                cost_ms(interpolation, triangles(from[worth]), pixels, lights)
            )),
            None => left_out.push(over(interpolation)),
        }
    }
    let cheapest = options.iter().copied().min_by(|a, b| a.2.total_cmp(&b.2));
    // Mixed rate where it is cheaper than the plain choice, at its cost model.
    let kinds: Vec<LightType> = pieces[0].surface.lights().iter().map(|l| l.kind).collect();
    let mixed = match (mixed, cheapest) {
        (Some(m), Some(plain)) => {
            let (plain_cost, every) = match plain.0 {
                Interpolation::Phong => (mixed_cost_ms(triangles(plain.1), pixels, &vec![Rate::Fragment; kinds.len()], &kinds), ", every light per fragment"),
                _ => (plain.2, ""),
            };
            // Each with its pipelines' creation, spread over the frames.
            let (with, plain_with) = (m.cost + m.pipelines as f64 * pipeline_ms, plain_cost + pipeline_ms);
            (with < plain_with).then(|| {
                let what = if pipeline_ms > 0.0 { format!("{plain_with:.2} ms a frame with its pipeline predicted against {with:.2}") } else { format!("{plain_cost:.2} ms predicted against {:.2}", m.cost) };
                left_out.push(format!("{} at {} segments{every}: within the budget, but {what} at mixed rate", plain.0.name(), plain.1));
                options.retain(|o| (o.0, o.1) != (plain.0, plain.1));
                m
            })
        }
        _ => None,
    };
    let (interpolation, segments, cost, within) = match (&mixed, cheapest) {
        (Some(m), _) => (Interpolation::Phong, m.segments, m.cost, true),
        (None, Some((i, n, c))) => (i, n, c, true),
        (None, None) => {
            // Over the budget at any segments: the first interpolation (Phong, unless one is
            // named) at the fewest that come within 5% of its error at the most (more segments
            // would cost and not help).
            let most = counts[counts.len() - 1];
            let best = interior(first, most, f64::INFINITY);
            let n = search::bisected(&counts, |n| interior(first, n, f64::INFINITY) <= 1.05 * best + 0.01).unwrap_or(most);
            (first, n, cost_ms(first, triangles(n), pixels, lights), false)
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

/// Phong interpolation at mixed rate.
#[derive(Clone)]
struct Mixed {
    segments: u32,
    rates: Vec<Rate>,
    regions: Option<Regions>,
    /// The predicted largest interior error, steps.
    error: f64,
    /// A frame's predicted GPU time, milliseconds.
    cost: f64,
    /// The pipelines it is drawn with.
    pipelines: usize,
}

impl Mixed {
    /// What it costs a frame with its pipelines' creation spread over the frames.
    fn total(&self, pipeline_ms: f64) -> f64 {
        self.cost + self.pipelines as f64 * pipeline_ms
    }
}

/// The cheapest mixed rate, whole or by region, for an object whose Phong interpolation needs
/// `least` segments; None where no light leaves per fragment within the budget. `pieces` are
/// each view's `per_view` pieces, view by view; `triangles(n)` is the mesh's at n segments,
/// `pixels` those a frame covers, and each pipeline costs `pipeline_ms` a frame.
#[allow(clippy::too_many_arguments)]
fn mixed_choice(pieces: &[Sampled], per_view: usize, counts: &[u32], least: u32, budget: f64, triangles: &(dyn Fn(u32) -> f64 + Sync), pixels: f64, frames: Option<u64>, left_out: &mut Vec<String>) -> Option<Mixed> {
    let pipeline_ms = pipeline_ms(frames);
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
    // Between the views predicted, what a light's specular term does at the vertices is not
    // known (the highlight moves with the eye): a whole light goes to the vertices only where
    // every view is predicted.
    let between = pieces.iter().any(|p| p.surface.between() > 0.0);
    let cost = |n: u32, rates: &[Rate]| mixed_cost_ms(triangles(n), pixels, rates, &kinds);
    let block_cost = |t: f64, p: f64, rates: &[Rate]| mixed_cost_ms(t, p, rates, &kinds);
    // Regions draw at least two pipelines: worth trying only where, with every light left
    // out, they would cost less than one pipeline with every light per fragment.
    let regions_pay = |n: u32| per_view == 1 && cost(n, &vec![Rate::LeftOut; lights.len()]) + 2.0 * pipeline_ms < cost(n, &vec![Rate::Fragment; lights.len()]) + pipeline_ms;
    let plain = cost(least, &vec![Rate::Fragment; lights.len()]);
    let regions_may = regions_pay(*tried.last()?);
    // Each light at its cheapest rate for the whole object.
    let fastest: Vec<Rate> = eligible.iter().map(|&e| if !e { Rate::Fragment } else if between { Rate::VertexDiffuse } else { Rate::Vertex }).collect();
    if !regions_may {
        // The whole object alone, at the counts where it could cost less than every light per
        // fragment at the fewest: none where no count could.
        tried.retain(|&n| cost(n, &fastest) < plain);
        if tried.is_empty() {
            return None;
        }
    }
    // The search costs time of its own: not made where the most it could save over the frames
    // is less.
    if let Some(frames) = frames {
        let saves = if regions_may { plain - cost(least, &vec![Rate::LeftOut; lights.len()]) - pipeline_ms } else { plain - cost(least, &fastest) };
        let interior: usize = pieces.iter().map(|p| p.interior_samples().count()).sum();
        let search = interior as f64 * lights.len() as f64 * SEARCH_NS * 1e-6;
        if frames as f64 * saves < search {
            let frames = if frames == 1 { "one frame".to_string() } else { format!("{frames} frames") };
            left_out.push(format!("mixed rate: not searched (it could save at most {saves:.2} ms a frame, over {frames}; its search takes about {search:.0} ms)"));
            return None;
        }
    }
    let fixed: Vec<Fixed> = pieces.iter().map(|p| p.fixed(lights.len())).collect();
    let exact = |n: u32| Errors::join(pieces.iter().zip(&fixed).map(|(p, f)| p.mixed_errors(n, f)).collect());
    // The cheapest at `n` segments with `errors` there: whole, and (one piece, from every
    // view) by region.
    let at = |n: u32, errors: &Errors| -> Option<Mixed> {
        let whole = mixed::whole(errors, n, &eligible, !between, budget, &cost).map(|(rates, error, cost)| Mixed { segments: n, rates, regions: None, error, cost, pipelines: 1 });
        let by_region = regions_pay(n).then(|| {
            let parts: Vec<(&Sampled, &Fixed)> = pieces.iter().zip(&fixed).collect();
            regions::at(&parts, errors, n, &eligible, !between, budget, triangles(n), &block_cost, pipeline_ms)
        });
        let by_region = by_region.flatten();
        let by_region = by_region.map(|(regions, error, cost)| Mixed { segments: n, rates: vec![Rate::Fragment; lights.len()], pipelines: regions.rates.len(), regions: Some(regions), error, cost });
        [whole, by_region].into_iter().flatten().min_by(|a, b| a.total(pipeline_ms).total_cmp(&b.total(pipeline_ms)))
    };
    // Each count's cheapest, from the errors at the fewest scaled to it, up from the fewest
    // while the cost has not risen well past the cheapest so far (the triangles' cost grows
    // with the segments); the cheapest of those predicted again at its own segments.
    let first = exact(least);
    let mut cheapest: Option<Mixed> = None;
    let mut at_least: Option<Mixed> = None;
    for &n in &tried {
        let estimate = if n == least { at(n, &first) } else { at(n, &first.scaled(least, n)) };
        let Some(estimate) = estimate else { continue };
        if cheapest.as_ref().is_some_and(|c| estimate.total(pipeline_ms) > RISEN * c.total(pipeline_ms)) {
            break;
        }
        if n == least {
            at_least = Some(estimate.clone());
        }
        if cheapest.as_ref().is_none_or(|c| estimate.total(pipeline_ms) < c.total(pipeline_ms)) {
            cheapest = Some(estimate);
        }
    }
    let best = cheapest?.segments;
    if best == least {
        return at_least;
    }
    let again = at(best, &exact(best));
    [at_least, again].into_iter().flatten().min_by(|a, b| a.total(pipeline_ms).total_cmp(&b.total(pipeline_ms)))
}

