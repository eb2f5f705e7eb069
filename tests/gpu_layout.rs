//! The std140 layout of the uniform blocks, through the GPU: a compute shader reads every field
//! of `SceneBlock` (with its `uLight[MAX_LIGHTS]` array) and `ObjectBlock` and writes them out;
//! each must equal what the host's #[repr(C)] struct put there.

use crate::common;

use vkshade::render::gpu::{SceneBlock, LightStd140, MaterialStd140, ObjectBlock};
use vkshade::render::probe;

#[test]
fn uniform_blocks_round_trip_through_the_gpu() {
    let Some(renderer) = common::renderer() else { return };
    let log = renderer.validation_log();

    // Distinct values everywhere, so a field read from a shifted offset cannot pass.
    let mut next = 0.0f32;
    let mut n = || {
        next += 1.0;
        next
    };
    let mut lights = SceneBlock::default();
    for (i, l) in lights.lights.iter_mut().enumerate() {
        *l = LightStd140 {
            la: [n(), n(), n()],
            kind: 1 + i as i32,
            ld: [n(), n(), n()],
            inner_angle: n(),
            ls: [n(), n(), n()],
            outer_angle: n(),
            att: [n(), n(), n()],
            cutoff: n(),
            pos: [n(), n(), n()],
            exponent: n(),
            dir: [n(), n(), n()],
            spot_mode: 10 + i as i32,
            cos_inner: n(),
            cos_outer: n(),
            cos_cutoff: n(),
            _pad: 0.0,
        };
    }
    lights.global_ambient = [n(), n(), n()];
    lights.num_lights = 7;
    lights.cool_colour = [n(), n(), n()];
    lights.alpha = n();
    lights.warm_colour = [n(), n(), n()];
    lights.beta = n();
    lights.edge_thickness = n();
    lights.specular_cutoff = n();
    lights.num_of_thresholds = n();
    lights.gooch_mix = 3;
    let mut object = ObjectBlock::default();
    for column in object.model_view_projection.iter_mut().chain(object.model.iter_mut()) {
        *column = [n(), n(), n(), n()];
    }
    for column in object.normal.iter_mut() {
        *column = [n(), n(), n(), 0.0];
    }
    object.viewpoint = [n(), n(), n()];
    object.material = MaterialStd140 {
        ka: [n(), n(), n()],
        shininess: n(),
        kd: [n(), n(), n()],
        blinn_shininess: n(),
        ks: [n(), n(), n()],
        ke: [n(), n(), n()],
        surface_colour: [n(), n(), n()],
        ..Default::default()
    };
    object.ambient = [n(), n(), n()];
    object.ambient_ka = [n(), n(), n()];
    for slot in object.kd_ld.iter_mut().chain(&mut object.ks_ls) {
        *slot = [n(), n(), n(), 0.0];
    }

    // What the probe must see, in its write order.
    let mut want = Vec::new();
    for l in &lights.lights {
        want.extend(l.la);
        want.push(l.kind as f32);
        want.extend(l.ld);
        want.push(l.inner_angle);
        want.extend(l.ls);
        want.push(l.outer_angle);
        want.extend(l.att);
        want.push(l.cutoff);
        want.extend(l.pos);
        want.push(l.exponent);
        want.extend(l.dir);
        want.push(l.spot_mode as f32);
        want.extend([l.cos_inner, l.cos_outer, l.cos_cutoff]);
    }
    want.extend(lights.global_ambient);
    want.push(lights.num_lights as f32);
    want.extend(lights.cool_colour);
    want.push(lights.alpha);
    want.extend(lights.warm_colour);
    want.push(lights.beta);
    want.extend([lights.edge_thickness, lights.specular_cutoff, lights.num_of_thresholds, lights.gooch_mix as f32]);
    for column in object.model_view_projection.iter().chain(&object.model) {
        want.extend(column);
    }
    for column in &object.normal {
        want.extend(&column[..3]);
    }
    want.extend(object.viewpoint);
    let m = &object.material;
    want.extend(m.ka);
    want.push(m.shininess);
    want.extend(m.kd);
    want.push(m.blinn_shininess);
    want.extend(m.ks);
    want.extend(m.ke);
    want.extend(m.surface_colour);
    want.extend(object.ambient);
    want.extend(object.ambient_ka);
    for slot in object.kd_ld.iter().chain(&object.ks_ls) {
        want.extend(&slot[..3]);
    }
    assert_eq!(want.len(), probe::PROBE_LEN);

    let got = probe::read_back(renderer.device(), &lights, &object).expect("probe");
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(g, w, "field {i} of the probe's output");
    }
    drop(renderer);
    common::assert_validation_clean(&log);
}
