//! The twin's own checks: the lecture's formulas at chosen points.

use super::*;

fn light(kind: LightType) -> Light {
    Light {
        La: DVec3::splat(0.1),
        kind,
        Ld: DVec3::ONE,
        innerAngle: 0.2,
        Ls: DVec3::ONE,
        outerAngle: 0.3,
        att: DVec3::X,
        cutoff: std::f64::consts::PI,
        pos: DVec3::new(0.0, 2.0, 0.0),
        exponent: 0.0,
        dir: DVec3::NEG_Y,
        spotMode: SpotMode::InnerOuter,
        cosInner: 0.2f64.cos(),
        cosOuter: 0.3f64.cos(),
        cosCutoff: -1.0,
    }
}

const M: Material = Material {
    Ka: DVec3::ONE,
    shininess: 10.0,
    Kd: DVec3::splat(0.5),
    blinnShininess: 40.0,
    Ks: DVec3::splat(0.5),
    Ke: DVec3::ZERO,
    surfaceColour: DVec3::splat(0.5),
};

fn uniforms(lights: Vec<Light>, model: Model) -> SceneUniforms {
    SceneUniforms {
        uLight: lights,
        uGlobalAmbient: DVec3::ZERO,
        uCoolColour: DVec3::new(0.0, 0.0, 0.4),
        uAlpha: 0.2,
        uWarmColour: DVec3::new(0.4, 0.4, 0.0),
        uBeta: 0.6,
        uEdgeThickness: 0.2,
        uSpecularCutoff: 0.5,
        uNumOfThresholds: 4.0,
        uGoochMix: GoochMix::Paper,
        MODEL: model,
        TERM: Term::Full,
    }
}

#[test]
fn head_on_point_light_is_ambient_plus_diffuse_plus_full_specular() {
    let u = uniforms(vec![light(LightType::Point)], Model::Phong);
    let c = Shader { u: &u, uMaterial: &M }.point_light(0, DVec3::ZERO, DVec3::Y, DVec3::Y);
    assert!((c - DVec3::splat(0.1 + 0.5 + 0.5)).length() < 1e-12, "{c}");
}

#[test]
fn no_specular_leak_behind_the_light() {
    let mut l = light(LightType::Point);
    l.pos = DVec3::new(0.0, -2.0, 0.0);
    for model in [Model::Phong, Model::BlinnPhong, Model::Toon] {
        let u = uniforms(vec![l], model);
        let c = Shader { u: &u, uMaterial: &M }.point_light(0, DVec3::ZERO, DVec3::Y, DVec3::Y);
        assert!((c - DVec3::splat(0.1)).length() < 1e-12, "{model:?}: {c}");
    }
}

#[test]
fn stiff_inputs_stay_finite() {
    let mut l = light(LightType::Spot);
    l.pos = DVec3::ZERO; // light on the surface
    l.att = DVec3::new(0.0, 1.0, 0.0); // a = 0
    l.innerAngle = 0.3; // inner == outer
    let mut m = M;
    for model in [Model::Phong, Model::BlinnPhong, Model::Toon, Model::Gooch, Model::Unlit] {
        let u = uniforms(vec![l, light(LightType::Point)], model);
        for shininess in [0.0, 1e-9, 1e9, f64::MAX] {
            m.shininess = shininess;
            m.blinnShininess = shininess;
            for p in [DVec3::ZERO, DVec3::new(0.0, 1e-300, 0.0), DVec3::new(1e300, 0.0, 0.0)] {
                // v = 0 (the eye on the surface) and l = -v (h undefined) included.
                for v in [DVec3::ZERO, DVec3::Y, DVec3::NEG_Y] {
                    let c = Shader { u: &u, uMaterial: &m }.illuminate(p, DVec3::Y, v);
                    assert!(c.is_finite(), "{model:?}: {c} for shininess {shininess} at {p}");
                }
            }
        }
    }
}

#[test]
fn the_five_sums_add_up_to_the_whole_and_the_factors_are_the_lectures() {
    let mut spot = light(LightType::Spot);
    spot.pos = DVec3::new(0.3, 2.0, 0.1);
    let mut point = light(LightType::Point);
    point.att = DVec3::new(1.0, 0.3, 0.1);
    let m = Material { Ke: DVec3::new(0.05, 0.0, 0.0), Ka: DVec3::splat(0.2), ..M };
    let mut u = uniforms(vec![point, spot], Model::Phong);
    u.uGlobalAmbient = DVec3::splat(0.1);
    let (p, n, v) = (DVec3::new(0.1, 0.0, 0.0), DVec3::new(0.2, 1.0, 0.1).normalize(), DVec3::new(0.0, 0.6, 0.8));
    let at = |u: &SceneUniforms, term: Term| Shader { u: &SceneUniforms { TERM: term, ..u.clone() }, uMaterial: &m }.illuminate(p, n, v);
    let sum: DVec3 = scene::SUMMANDS.iter().map(|&t| at(&u, t)).sum();
    let full = at(&u, Term::Full);
    assert!(full.max_element() < 1.0 && (sum - full).length() < 1e-12, "{sum} against {full}");
    // The factors of the point light, as the slide writes them.
    u.uLight.truncate(1);
    let at = |term: Term| at(&u, term);
    let l = (point.pos - p).normalize();
    let d = (point.pos - p).length();
    assert!((at(Term::Attenuation).x - 1.0 / (1.0 + 0.3 * d + 0.1 * d * d)).abs() < 1e-12);
    assert!((at(Term::NDotL).x - l.dot(n)).abs() < 1e-12);
    assert!((at(Term::RDotV).x - (2.0 * l.dot(n) * n - l).dot(v)).abs() < 1e-12);
    assert!((at(Term::NDotH).x - n.dot((l + v).normalize())).abs() < 1e-12);
    assert_eq!((at(Term::Spot), at(Term::Normal)), (DVec3::ONE, 0.5 + 0.5 * n));
}

#[test]
fn spot_inner_outer_is_linear_in_the_angle() {
    let u = uniforms(vec![light(LightType::Spot)], Model::Phong);
    let s = Shader { u: &u, uMaterial: &M };
    let at = |angle: f64| s.spot_falloff(0, DVec3::new(angle.sin(), angle.cos(), 0.0));
    assert_eq!(at(0.1), 1.0);
    assert!((at(0.25) - 0.5).abs() < 1e-12);
    assert_eq!(at(0.35), 0.0);
}

#[test]
fn blinn_phong_at_4_alpha_matches_phong_near_the_highlight() {
    // Eye on the mirror direction, then off it by small angles: the two factors agree.
    let (pu, bu) = (uniforms(vec![], Model::Phong), uniforms(vec![], Model::BlinnPhong));
    let (phong, blinn) = (Shader { u: &pu, uMaterial: &M }, Shader { u: &bu, uMaterial: &M });
    let l = DVec3::new(0.3, 1.0, 0.0).normalize();
    for off in [0.0f64, 0.05, 0.1] {
        let r = reflect(-l, DVec3::Y);
        let v = glam::DQuat::from_rotation_z(off) * r;
        let (a, b) = (phong.specular_factor(l, DVec3::Y, v), blinn.specular_factor(l, DVec3::Y, v));
        assert!((a - b).abs() < 0.02, "{off}: phong {a}, blinn {b}");
    }
}

#[test]
fn toon_quantises_diffuse_and_cuts_specular() {
    let u = uniforms(vec![light(LightType::Directional)], Model::Toon);
    let s = Shader { u: &u, uMaterial: &M };
    // l.n = cos(50 deg) = 0.64 -> floor(2.57) / 4 = 0.5; the eye far from the highlight.
    let n = DVec3::new(50f64.to_radians().sin(), 50f64.to_radians().cos(), 0.0);
    let (_, Id, Is) = s.phong_terms(0, DVec3::Y, n, DVec3::Z);
    assert!((Id - DVec3::splat(0.25)).length() < 1e-12, "{Id}");
    assert_eq!(Is, DVec3::ZERO);
    // The outline: v nearly perpendicular to n.
    assert_eq!(s.illuminate(DVec3::ZERO, DVec3::Y, DVec3::new(1.0, 0.1, 0.0).normalize()), DVec3::ZERO);
}

#[test]
fn gooch_mixes_cool_to_warm() {
    let mut u = uniforms(vec![light(LightType::Directional)], Model::Gooch);
    let s = Shader { u: &u, uMaterial: &M };
    let (warm, cool) = (s.gooch(DVec3::ZERO, DVec3::Y, DVec3::Y), s.gooch(DVec3::ZERO, DVec3::NEG_Y, DVec3::Y));
    assert!((warm - (u.uWarmColour + 0.6 * M.surfaceColour)).length() < 1e-12);
    assert!((cool - (u.uCoolColour + 0.2 * M.surfaceColour)).length() < 1e-12);
    // Side-on: the paper's mapping is half way, the lecture's is all cool.
    let side = Shader { u: &u, uMaterial: &M }.gooch(DVec3::ZERO, DVec3::X, DVec3::Y);
    assert!((side - (warm + cool) / 2.0).length() < 1e-12);
    u.uGoochMix = GoochMix::Lecture;
    let side = Shader { u: &u, uMaterial: &M }.gooch(DVec3::ZERO, DVec3::X, DVec3::Y);
    assert!((side - cool).length() < 1e-12);
}

#[test]
fn the_specular_cut_at_the_terminator_is_what_the_gate_takes_away() {
    // A directional light along +X grazing a surface facing +Y: l.n = 0, the terminator.
    let mut l = light(LightType::Directional);
    l.dir = DVec3::NEG_X;
    let (n, beside) = (DVec3::Y, DVec3::new(1.0, 0.0, 0.0));
    let tilted = |a: f64| DVec3::new(a.sin(), a.cos(), 0.0);
    // Blinn-Phong seen from above: n.h = cos 45 degrees, a jump of Ks Ls 0.5^(40/2).
    let u = uniforms(vec![l], Model::BlinnPhong);
    let shader = Shader { u: &u, uMaterial: &M };
    let cut = shader.specular_cut(0, DVec3::ZERO, n, DVec3::Y);
    assert!((cut.x - 0.5 * 0.5f64.powf(20.0)).abs() < 1e-15, "{cut}");
    let lit = shader.directional_light(0, DVec3::ZERO, tilted(1e-9), DVec3::Y) - shader.directional_light(0, DVec3::ZERO, tilted(-1e-9), DVec3::Y);
    assert!((lit - cut).length() < 1e-9, "{lit} against {cut}");
    // Either side of the terminator, marked where the cut is over 0.1 steps.
    let (a, b) = (shader.cut_sides(DVec3::ZERO, tilted(0.01), DVec3::Y), shader.cut_sides(DVec3::ZERO, tilted(-0.01), DVec3::Y));
    assert_eq!((a.0, b.0), (1, 0));
    assert_eq!((a.1, b.1), (0, 0), "0.5^20 of a step is no edge");
    let low = Material { blinnShininess: 2.0, ..M };
    let shader = Shader { u: &u, uMaterial: &low };
    assert_eq!(shader.cut_sides(DVec3::ZERO, tilted(0.01), DVec3::Y).1, 1, "Ks Ls / 2 is");
    // Phong with the eye on the light's side: r = -l points away from it, nothing is cut.
    let u = uniforms(vec![l], Model::Phong);
    let shader = Shader { u: &u, uMaterial: &low };
    assert_eq!(shader.specular_cut(0, DVec3::ZERO, n, beside), DVec3::ZERO);
}
