//! Choosing by error budget, held to the measurement: every scene of scenes/study/ and every
//! smooth case of the stability suite, rendered with `error_budget` at 0.5, 2 and 8 steps in
//! float, against the exact image: the largest interior error within the budget and the
//! outline within `silhouette_budget`, wherever the plan predicted it would be.

use crate::common;

use std::path::Path;

use vkshade::render::accuracy::Rate;
use vkshade::study::budget::{self, BudgetRow, BUDGETS};
use vkshade::study::{stiff, StudyScene};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// One scene's row at one budget in a line: what was chosen, predicted and measured.
pub fn said(name: &str, row: &BudgetRow) -> String {
    format!(
        "{name:<28} budget {:>3}: {:<24} predicted {:>6.3} steps {:>5.2} px, measured {:>6.3} steps ({} px) {:>5.2} px, {:.2} ms{}",
        row.budget,
        row.configuration(),
        row.predicted_interior(),
        row.predicted_outline(),
        row.interior,
        row.interior_pixels,
        row.outline,
        row.gpu_ms,
        if row.predicted_within() { "" } else { " (not predicted within)" }
    )
}

/// The rows of `scenes` at every budget, each line printed; the rows that broke their budget.
fn held(scenes: &[(String, vkshade::scene::Scene)]) -> (Vec<(String, BudgetRow)>, Vec<String>) {
    let Some(mut renderer) = common::renderer() else { return (Vec::new(), Vec::new()) };
    let log = renderer.validation_log();
    let (mut rows, mut broken) = (Vec::new(), Vec::new());
    for (name, scene) in scenes {
        // One exact image for every budget: it reads nothing a choice changes.
        let exact = budget::ExactOf::new(scene).unwrap();
        for b in BUDGETS {
            let row = budget::measure_untimed(&mut renderer, scene, b, &exact).unwrap_or_else(|e| panic!("{name} at {b}: {e}"));
            let line = said(name, &row);
            eprintln!("{line}");
            if row.predicted_within() && (row.interior > b || row.outline > scene.output.silhouette_budget) {
                broken.push(line);
            }
            rows.push((name.clone(), row));
        }
    }
    drop(renderer);
    common::assert_validation_clean(&log);
    (rows, broken)
}

#[test]
fn the_study_scenes_keep_their_budgets() {
    let scenes = StudyScene::load_dir(&root().join("scenes").join("study")).unwrap();
    let scenes: Vec<_> = scenes.into_iter().map(|s| (s.name, s.scene)).collect();
    let (rows, broken) = held(&scenes);
    assert!(broken.is_empty(), "over the budget:\n{}", broken.join("\n"));
    for (name, row) in &rows {
        assert!(row.interior_pixels > 100, "{name}: {} interior pixels", row.interior_pixels);
    }
    // Mixed rate is among what was chosen and held (a light at the vertices).
    let mixed: Vec<String> = rows.iter().filter(|(_, r)| r.choice.objects.iter().any(|o| o.mixed_rate().is_some())).map(|(n, r)| format!("{n} at {}", r.budget)).collect();
    assert!(mixed.len() >= 3, "mixed rate chosen only for {mixed:?}");
    // And by region, with some light left out of some region.
    let regional: Vec<String> = rows
        .iter()
        .filter(|(_, r)| r.choice.objects.iter().any(|o| o.regions.as_ref().is_some_and(|g| g.rates.iter().flatten().any(|&rate| rate == Rate::LeftOut))))
        .map(|(n, r)| format!("{n} at {}", r.budget))
        .collect();
    assert!(regional.len() >= 3, "mixed rate by region, with a light left out, chosen only for {regional:?}");
}

#[test]
fn the_smooth_stiff_cases_keep_their_budgets() {
    let cases = stiff::load_cases(&root().join("tests").join("stiff")).unwrap();
    // Smooth: held to the bounds, and no hard edge (a cone's cutoff, toon's bands).
    let smooth: Vec<_> = cases
        .into_iter()
        .filter(|c| !c.ill_posed)
        .filter(|c| {
            let mut s = c.scene.clone();
            s.output.error_budget = Some(1.0);
            vkshade::render::accuracy::Choice::for_scene(&s).expect("the prediction does not fail").is_some_and(|choice| choice.objects.iter().all(|o| o.hard.is_empty() && o.predicted))
        })
        .map(|c| (c.name, c.scene))
        .collect();
    assert!(smooth.len() >= 30, "only {} smooth cases", smooth.len());
    let (_, broken) = held(&smooth);
    assert!(broken.is_empty(), "over the budget:\n{}", broken.join("\n"));
}

/// A choice holds for the views it was made for: a prepared scene under a budget takes the same
/// scene again and refuses a moved camera, mixed by region or not (a capture or the window
/// chooses again), where one made for the orbit about the target follows any eye of it.
#[test]
fn a_choice_holds_for_its_views_only() {
    use vkshade::render::accuracy::{Choice, Views};
    let Some(mut renderer) = common::renderer() else { return };
    let mut scene = vkshade::scene::from_path(&root().join("scenes").join("study").join("point_sphere.toml")).unwrap();
    scene.output.error_budget = Some(2.0);
    let mut prepared = renderer.prepare(&scene).unwrap();
    assert!(prepared.plan().objects[0].regions.len() > 1, "{}", prepared.plan());
    let draws = prepared.drawable().draws();
    assert_eq!(draws[0].len(), prepared.plan().objects[0].regions.len());
    assert!(!prepared.drawable().follows_camera());
    let mut whole = scene.clone();
    whole.output.error_budget = None;
    assert!(renderer.prepare(&whole).unwrap().drawable().follows_camera(), "without a budget");
    let indices: u32 = draws[0].iter().map(|d| d.2).sum();
    assert_eq!(indices as usize, prepared.plan().objects[0].triangles * 3);
    prepared.update(&scene).unwrap();
    let mut moved = scene.clone();
    moved.camera = vkshade::capture::orbit(&scene.camera, 30.0);
    let refused = |result: vkshade::Result<()>| match result {
        Err(vkshade::Error::Changed { what }) => assert!(what.contains("error budget's choice was made for its camera"), "{what}"),
        other => panic!("a moved camera under a budget: {other:?}"),
    };
    refused(prepared.update(&moved));
    // A choice of one rate for the whole object is refused alike (it was kept for any view).
    let mut at_8 = scene.clone();
    at_8.output.error_budget = Some(8.0);
    at_8.output.width = 64;
    at_8.output.height = 48;
    let mut one = renderer.prepare(&at_8).unwrap();
    assert!(one.plan().objects[0].regions.is_empty(), "{}", one.plan());
    let mut turned = at_8.clone();
    turned.camera = moved.camera.clone();
    refused(one.update(&turned));
    // Made for the orbit, the choice follows an orbit's eye; a nearer eye is another choice.
    let orbit = Choice::new(&scene, Views::Orbit, None).expect("the prediction does not fail").unwrap();
    let mut nearer = scene.clone();
    nearer.camera.eye = scene.camera.target + (scene.camera.eye - scene.camera.target) * 0.9;
    assert!(orbit.holds_for(&moved) && !orbit.holds_for(&nearer));
    let mut orbiting = renderer.prepare_chosen(&scene, Some(orbit)).unwrap();
    orbiting.update(&moved).unwrap();
    let frame = orbiting.draw().unwrap();
    assert_eq!((frame.width(), frame.height()), (scene.output.width, scene.output.height));
    // And a choice made for another scene is refused before anything is made.
    let other = Choice::new(&at_8, Views::Camera, Some(1)).expect("the prediction does not fail").unwrap();
    assert!(matches!(renderer.prepare_chosen(&scene, Some(other)), Err(vkshade::Error::Changed { .. })));
}

/// An object mixed by region draws a copy of its mesh, its triangles ordered by region: the
/// memory budget counts it before anything is allocated (a budget that holds the scene as
/// chosen, with one mesh, refuses it, saying the figure).
#[test]
fn the_memory_budget_counts_the_mesh_a_region_orders() {
    let Some(mut renderer) = common::renderer() else { return };
    let mut scene = vkshade::scene::from_path(&root().join("scenes").join("study").join("point_sphere.toml")).unwrap();
    scene.output.error_budget = Some(2.0);
    let prepared = renderer.prepare(&scene).unwrap();
    let object = &prepared.plan().objects[0];
    assert!(object.regions.len() > 1, "{}", prepared.plan());
    let one_mesh = vkshade::memory::MemoryEstimate::of(&prepared.plan().budget.as_ref().unwrap().apply(&scene));
    drop(prepared);
    let Some(mut tight) = common::renderer_with_budget(one_mesh.total() + one_mesh.meshes / 2) else { return };
    match tight.prepare(&scene) {
        Err(vkshade::Error::OverBudget { estimate, .. }) => assert_eq!(estimate.meshes, 2 * one_mesh.meshes, "{estimate}"),
        other => panic!("a region's copy of the mesh over the budget: {:?}", other.map(|_| ())),
    }
}

/// A texture's pipelines evaluate every light per fragment: a textured sphere (an engine may
/// give a built-in shape one) is chosen without mixed rate, as it is drawn, where the same
/// sphere without its texture is mixed by region.
#[test]
fn a_textured_object_is_not_chosen_at_mixed_rate() {
    use vkshade::model::texture::{Level, Mipmap, Sampler, Texture, Wrap};
    let Some(renderer) = common::renderer() else { return };
    let mut scene = vkshade::scene::from_path(&root().join("scenes").join("study").join("point_sphere.toml")).unwrap();
    scene.output.error_budget = Some(2.0);
    let chosen = |scene: &vkshade::scene::Scene| renderer.plan(scene).unwrap().budget.unwrap().objects.remove(0);
    assert!(chosen(&scene).regions.is_some(), "untextured, by region");
    let sampler = Sampler { mag_linear: true, min_linear: true, mipmap: Mipmap::Linear, wrap: [Wrap::Repeat; 2] };
    let level = Level { width: 1, height: 1, rgba: vec![255; 4] };
    scene.objects[0].texture = Some(std::sync::Arc::new(Texture { levels: vec![level], sampler, tex_coord: 0, label: "white".into() }));
    let textured = chosen(&scene);
    assert!(textured.regions.is_none() && textured.mixed_rate().is_none(), "{textured:?}");
    assert!(textured.within, "{textured:?}");
}

/// The specular term is cut where l.n = 0, and at Blinn-Phong's low exponents it is far from 0
/// there: a hard edge along each such light's terminator, which the plan says, and whose pixels
/// the measure leaves out (a pixel between the true terminator and the mesh's takes the whole
/// jump, at any tessellation). The rest is held to the budget; at a high exponent there is no
/// cut to say.
#[test]
fn a_cut_specular_is_said_and_its_pixels_left_out() {
    let Some(mut renderer) = common::renderer() else { return };
    let mut scene = vkshade::scene::from_path(&root().join("tests").join("budget").join("blinn_phong_cut.toml")).unwrap();
    let exact = budget::ExactOf::new(&scene).unwrap();
    for b in [2.0, 8.0] {
        let row = budget::measure_untimed(&mut renderer, &scene, b, &exact).unwrap();
        let cuts: Vec<&String> = row.choice.objects[0].hard.iter().filter(|h| h.contains("specular is cut where l.n = 0")).collect();
        assert!(cuts.len() >= 2, "at {b}: {:?}", row.choice.objects[0].hard);
        assert!(row.predicted_within() && row.interior <= b, "at {b}: measured {} steps", row.interior);
        assert!(row.interior_pixels > 5000, "{} interior pixels", row.interior_pixels);
    }
    scene.objects[0].material.shininess = 1000.0;
    scene.output.error_budget = Some(2.0);
    let high = vkshade::render::accuracy::Choice::for_scene(&scene).expect("the prediction does not fail").unwrap();
    assert!(high.objects[0].hard.is_empty(), "{:?}", high.objects[0].hard);
}

/// Mixed rate is searched for only where it could pay for its search: for one frame of the study's
/// seven lights the plan says it was not (its search costs more than it could save), for as many
/// frames as wanted it is searched and chosen. Needs no device: the choice reads the scene alone.
#[test]
fn mixed_rate_is_searched_where_it_could_pay_for_its_search() {
    use vkshade::render::accuracy::{Choice, Views};
    let mut scene = vkshade::scene::from_path(&root().join("scenes").join("study").join("ellipsoid_seven_lights.toml")).unwrap();
    scene.output.error_budget = Some(0.5);
    let one = Choice::new(&scene, Views::Camera, Some(1)).expect("the prediction does not fail").unwrap();
    let object = &one.objects[0];
    assert!(object.rates.iter().all(|&r| r == Rate::Fragment) && object.regions.is_none(), "{one}");
    assert!(object.left_out.iter().any(|l| l.starts_with("mixed rate: not searched")), "{one}");
    let many = Choice::new(&scene, Views::Camera, None).expect("the prediction does not fail").unwrap();
    let object = &many.objects[0];
    assert!(object.rates.iter().any(|&r| r != Rate::Fragment) || object.regions.is_some(), "{many}");
    assert!(!object.left_out.iter().any(|l| l.starts_with("mixed rate: not searched")), "{many}");
}
