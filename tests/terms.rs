//! One term of the equation at a time (`[output] term`, `--term`, `--light`): in float the
//! five sums add up to the full image, every term agrees with the f64 twin's, and a term that
//! does not fit the scene is refused with the reason.

use crate::common;

use vkshade::reference::Reference;
use vkshade::scene::{Interpolation, Model, PixelFormat, Term, SUMMANDS, TERMS};
use vkshade::{Frame, Renderer, Scene};

fn float(mut scene: Scene, term: Term) -> Scene {
    scene.output.format = PixelFormat::Rgba32F;
    scene.output.term = term;
    scene.validate().unwrap_or_else(|e| panic!("{e}"));
    scene
}

fn render(renderer: &mut Renderer, scene: &Scene) -> Frame {
    let frame = renderer.render(scene).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(frame.non_finite(), 0);
    frame
}

/// The terms scene, and variants of it: each interpolation, Blinn-Phong and toon, and the
/// seven-light scene; `width` pixels across, meshes at most `segments`.
fn scenes(width: u32, segments: u32) -> Vec<(String, Scene)> {
    let small = |mut scene: Scene| {
        scene.output.height = scene.output.height * width / scene.output.width;
        scene.output.width = width;
        for object in &mut scene.objects {
            object.segments = object.segments.min(segments);
        }
        scene
    };
    let base = small(common::load_scene("terms.toml"));
    let mut out = vec![("terms".to_string(), base.clone())];
    for interpolation in [Interpolation::Gouraud, Interpolation::Flat] {
        let mut scene = base.clone();
        scene.shading.interpolation = interpolation;
        out.push((format!("terms, {interpolation:?}"), scene));
    }
    for model in [Model::BlinnPhong, Model::Toon] {
        let mut scene = base.clone();
        scene.shading.model = model;
        out.push((format!("terms, {model:?}"), scene));
    }
    out.push(("multiple_lights".into(), small(common::load_scene("multiple_lights.toml"))));
    out
}

#[test]
fn the_five_sums_add_up_to_the_full_float_image() {
    let Some(mut renderer) = common::renderer() else { return };
    for (name, scene) in scenes(480, 96) {
        let full = render(&mut renderer, &float(scene.clone(), Term::Full));
        let terms: Vec<Frame> = SUMMANDS.iter().map(|&t| render(&mut renderer, &float(scene.clone(), t))).collect();
        let (mut compared, mut worst) = (0, 0.0f32);
        for y in 0..full.height() {
            for x in 0..full.width() {
                let want = full.value(x, y).unwrap();
                // Where the full image is clipped at 1 the sum goes on past it.
                if want[3] < 1.0 || want[..3].iter().any(|&c| c >= 0.999) {
                    continue;
                }
                for (c, want) in want[..3].iter().enumerate() {
                    let sum: f32 = terms.iter().map(|t| t.value(x, y).unwrap()[c]).sum();
                    worst = worst.max((sum - want).abs());
                }
                compared += 1;
            }
        }
        assert!(compared > 5000, "{name}: only {compared} pixels below 1");
        assert!(worst < 2e-5, "{name}: the terms' sum is {worst} off the full image");
        // Every term of the terms scene is something: none is black everywhere.
        for (term, frame) in SUMMANDS.iter().zip(&terms).filter(|_| name == "terms") {
            let most = (0..frame.height()).flat_map(|y| (0..frame.width()).map(move |x| (x, y))).map(|(x, y)| frame.value(x, y).unwrap()[0]).fold(0.0, f32::max);
            assert!(most > 0.01, "{name}: the {} term is black", term.name());
        }
    }
    common::assert_validation_clean(&renderer.validation_log());
}

/// The pixels well inside one smooth surface, away from the image's discontinuities (toon
/// bands), and where their rays hit: the same for every term of a scene.
fn interior(scene: &Scene) -> Vec<(u32, u32, vkshade::reference::Hit)> {
    let reference = Reference::new(scene).unwrap();
    let (w, h) = (scene.output.width, scene.output.height);
    (1..h - 1)
        .flat_map(|y| (1..w - 1).map(move |x| (x, y)))
        .filter(|&(x, y)| reference.is_interior(x, y) && reference.is_continuous(x, y, 2.0 / 255.0))
        .map(|(x, y)| (x, y, reference.hit(x as f64 + 0.5, y as f64 + 0.5).unwrap()))
        .collect()
}

/// The largest difference between the GPU's float frame and the twin's at `pixels`.
fn against_twin(scene: &Scene, frame: &Frame, pixels: &[(u32, u32, vkshade::reference::Hit)]) -> f64 {
    let reference = Reference::new(scene).unwrap();
    let mut worst = 0.0f64;
    for (x, y, hit) in pixels {
        let (want, got) = (reference.shade(hit).unwrap(), frame.value(*x, *y).unwrap());
        for c in 0..3 {
            worst = worst.max((got[c] as f64 - want[c]).abs());
        }
    }
    worst
}

#[test]
fn every_term_of_one_light_agrees_with_the_twin() {
    let Some(mut renderer) = common::renderer() else { return };
    for (name, scene) in scenes(120, 32).into_iter().filter(|(n, _)| !n.contains("Flat")) {
        let pixels = interior(&scene);
        for light in 0..scene.lights.len().min(2) {
            let mut one = scene.clone();
            one.only_light(light).unwrap();
            for &(term_name, term) in TERMS {
                let scene = float(one.clone(), term);
                let worst = against_twin(&scene, &render(&mut renderer, &scene), &pixels);
                let pixels = pixels.len();
                assert!(pixels > 1000, "{name}, light {}, {term_name}: {pixels} pixels", light + 1);
                assert!(worst < 2.0 / 255.0, "{name}, light {}, {term_name}: {worst} off the twin", light + 1);
            }
        }
    }
    common::assert_validation_clean(&renderer.validation_log());
}

/// `--term specular --light 2` against the lecture's formula evaluated here, on its own, at the
/// points the rays through pixel centres hit: att spot Ks Ls max(r.v, 0)^alpha where n.l > 0.
#[test]
fn the_specular_term_of_light_2_is_the_lectures_formula() {
    let Some(mut renderer) = common::renderer() else { return };
    let mut scene = scenes(160, 48).remove(0).1;
    scene.only_light(1).unwrap();
    let scene = float(scene, Term::Specular);
    let frame = render(&mut renderer, &scene);
    let reference = Reference::new(&scene).unwrap();
    let light = &scene.lights[0];
    let vkshade::scene::LightKind::Spot { position, direction, cone: vkshade::scene::Cone::InnerOuter { inner, outer } } = light.kind else {
        panic!("light 2 of terms.toml is an inner/outer spotlight")
    };
    let (mut checked, mut lit) = (0, 0);
    for y in 1..frame.height() - 1 {
        for x in 1..frame.width() - 1 {
            if !reference.is_interior(x, y) {
                continue;
            }
            let hit = reference.hit(x as f64 + 0.5, y as f64 + 0.5).unwrap();
            let material = &scene.objects[hit.object].material;
            let (p, n) = (hit.position, hit.normal.normalize());
            let v = (scene.camera.eye - p).normalize();
            let to_light = position - p;
            let (l, d) = (to_light.normalize(), to_light.length());
            let r = 2.0 * l.dot(n) * n - l;
            let angle = l.dot(-direction.normalize()).clamp(-1.0, 1.0).acos().to_degrees();
            let spot = ((outer - angle) / (outer - inner)).clamp(0.0, 1.0);
            let k = light.attenuation;
            let att = 1.0 / (k.x + k.y * d + k.z * d * d);
            let want = if l.dot(n) > 0.0 { att * spot * material.specular * light.specular * r.dot(v).max(0.0).powf(material.shininess) } else { glam::DVec3::ZERO };
            let got = frame.value(x, y).unwrap();
            for c in 0..3 {
                assert!((got[c] as f64 - want[c]).abs() < 1.0 / 255.0, "({x}, {y}): {} against {}", got[c], want[c]);
            }
            checked += 1;
            lit += (want.x > 0.01) as usize;
        }
    }
    assert!(checked > 5000 && lit > 20, "{checked} pixels, {lit} in the highlight");
}

#[test]
fn terms_that_do_not_fit_the_scene_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let terms = common::scene_path("terms.toml");
    let terms = terms.to_str().unwrap();
    let run = |args: &[&str]| common::vkshade(dir.path(), args);
    let out = run(&["render", terms, "--term", "n.l", "-o", "a.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("term \"n.l\" is a factor of one light and the scene has 2 lights"), "{}", common::stderr(&out));
    let out = run(&["render", terms, "--light", "3", "-o", "a.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("--light 3: light 3: the scene has 2 lights, 1 to 2"), "{}", common::stderr(&out));
    let gooch = common::scene_path("gooch.toml");
    let out = run(&["render", gooch.to_str().unwrap(), "--term", "diffuse", "-o", "a.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("is shaded gooch, which is not a sum"), "{}", common::stderr(&out));
    assert!(!dir.path().join("a.png").exists());

    // In a scene file: the place of the value.
    let text = std::fs::read_to_string(common::scene_path("terms.toml")).unwrap();
    let with = |output: &str| text.replace("width = 480\n", &format!("width = 480\n{output}\n"));
    let error = vkshade::scene::from_str(&with("term = \"spot\""), "t.toml").unwrap_err().to_string();
    assert!(error.starts_with("t.toml:10:8: term \"spot\" is a factor of one light"), "{error}");
    let error = vkshade::scene::from_str(&with("light = 8"), "t.toml").unwrap_err().to_string();
    assert!(error.starts_with("t.toml:10:9: light must be"), "{error}");
    let error = vkshade::scene::from_str(&with("light = 3"), "t.toml").unwrap_err().to_string();
    assert!(error.starts_with("t.toml:10:9: light 3: the scene has 2 lights"), "{error}");
    let error = vkshade::scene::from_str(&with("term = \"speculr\""), "t.toml").unwrap_err().to_string();
    assert!(error.contains("did you mean \"specular\""), "{error}");
    let scene = vkshade::scene::from_str(&with("term = \"spot\"\nlight = 2"), "t.toml").unwrap();
    assert_eq!((scene.output.term, scene.lights.len()), (Term::Spot, 1));
    assert!(scene.notes.iter().any(|n| n == "only light 2 is drawn ([output] light): light 1 left out"), "{:?}", scene.notes);
}

#[test]
fn the_terms_sheet_takes_a_scene_apart() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = common::vkshade(dir.path(), &["sheet", "terms", "-o", "sheets"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let sheet = image::open(dir.path().join("sheets/terms.png")).unwrap();
    // 7 columns of 200-pixel cells; a row of sums and one per light, each 150 high plus a label.
    assert_eq!((sheet.width(), sheet.height()), (7 * 208 + 8, 32 + 3 * (150 + 32)));
    let gooch = common::scene_path("gooch.toml");
    let out = common::vkshade(dir.path(), &["sheet", "terms", "--scene", gooch.to_str().unwrap(), "-o", "sheets"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("which is not a sum of the equation's terms"), "{}", common::stderr(&out));
}
