//! Phong interpolation at mixed rate for one object: the cheapest, whole or by region, at a few
//! counts from Phong interpolation's fewest up, each estimated from the errors at that fewest,
//! and the cheapest predicted again at its own segments.

use super::super::cost::{mixed_cost_ms, pipeline_ms, SEARCH_NS};
use super::super::mixed::{self, Errors, Fixed, Rate};
use super::super::predict::Sampled;
use super::super::regions::{self, Regions};
use crate::lighting::LightType;

/// Mixed rate tries more segments until its estimated cost rises past this share of the
/// cheapest so far.
const RISEN: f64 = 1.15;

/// Phong interpolation at mixed rate.
#[derive(Clone)]
pub(super) struct Mixed {
    pub(super) segments: u32,
    pub(super) rates: Vec<Rate>,
    pub(super) regions: Option<Regions>,
    /// The predicted largest interior error, steps.
    pub(super) error: f64,
    /// A frame's predicted GPU time, milliseconds.
    pub(super) cost: f64,
    /// The pipelines it is drawn with.
    pub(super) pipelines: usize,
}

impl Mixed {
    /// What it costs a frame with its pipelines' creation spread over the frames.
    pub(super) fn total(&self, pipeline_ms: f64) -> f64 {
        self.cost + self.pipelines as f64 * pipeline_ms
    }
}

/// The cheapest mixed rate, whole or by region, for an object whose Phong interpolation needs
/// `least` segments; None where no light leaves per fragment within the budget. `pieces` are
/// each view's `per_view` pieces, view by view; `triangles(n)` is the mesh's at n segments,
/// `pixels` those a frame covers, and each pipeline costs `pipeline_ms` a frame.
#[allow(clippy::too_many_arguments)]
pub(super) fn mixed_choice(pieces: &[Sampled], per_view: usize, counts: &[u32], least: u32, budget: f64, triangles: &(dyn Fn(u32) -> f64 + Sync), pixels: f64, frames: Option<u64>, left_out: &mut Vec<String>) -> Option<Mixed> {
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

