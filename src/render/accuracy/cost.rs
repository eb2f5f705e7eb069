//! What a choice costs a frame, as the budget compares choices: the GPU time of drawing an
//! object at each interpolation and mixed rate, the pipelines' creation spread over the frames,
//! and the search for mixed rate itself. Fitted to lavapipe here (docs/performance.md).

use super::mixed::Rate;
use crate::lighting::LightType;
use crate::scene::Interpolation;

/// What creating a pipeline costs, milliseconds, spread over the frames drawn with them: the
/// specialised Phong pipelines' creation on lavapipe here before the light loop was left to the
/// driver (now about 58 ms, 100 for a region's: docs/accuracy.md says why it stays).
pub(super) const PIPELINE_MS: f64 = 250.0;
/// What the search for mixed rate costs, nanoseconds per interior sample and light: 87 ms for
/// the bench scene's 8476 samples and 7 lights on 2 cores.
pub(super) const SEARCH_NS: f64 = 1500.0;

/// What a pipeline's creation costs each of `frames` frames (none where they are not counted).
pub(super) fn pipeline_ms(frames: Option<u64>) -> f64 {
    frames.map_or(0.0, |n| PIPELINE_MS / n.max(1) as f64)
}
/// A predicted GPU time, milliseconds, of drawing `triangles` covering `pixels` with `lights`
/// at `interpolation`: a cost per triangle and per lit vertex or fragment, fitted to the
/// study's timings on lavapipe (docs/accuracy.md).
pub(super) fn cost_ms(interpolation: Interpolation, triangles: f64, pixels: f64, lights: f64) -> f64 {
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
pub(super) fn mixed_cost_ms(triangles: f64, pixels: f64, rates: &[Rate], kinds: &[LightType]) -> f64 {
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
