//! The exact reference and the error-against-run-time study: the reference against closed-form
//! geometry and against the GPU at a tessellation fine enough to agree; `vkshade study --quick`
//! end to end (report.md, report.csv, plots), its rows reproduced by their printed commands, and
//! the same figures from two runs.

use crate::common;

use std::collections::HashMap;
use std::path::Path;

use glam::DVec3;
use vkshade::pixel::standard_sample_positions;
use vkshade::reference::Exact;
use vkshade::scene::{Interpolation, Model, PixelFormat};
use vkshade::study::{self, metrics, Grid, StudyScene};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

const SPHERE: &str = r#"format = 1
[output]
width = 200
height = 150
[camera]
eye = [0.0, 0.0, 4.0]
target = [0.0, 0.0, 0.0]
fov_y = 40.0
[[lights]]
type = "point"
position = [2.0, 2.0, 3.0]
[[objects]]
mesh = "sphere"
material = "brass"
"#;

#[test]
fn exact_coverage_of_a_sphere_is_its_projected_disc() {
    // Seen from distance D, the unit sphere's silhouette is a cone of half-angle asin(1/D): a disc
    // of radius tan(asin(1/D)) / tan(fov/2) half-heights in the image.
    let scene = common::scene(SPHERE);
    let image = Exact::new(&scene).unwrap().image(standard_sample_positions(8).unwrap());
    let covered: f64 = image.pixels().iter().map(|p| p.coverage).sum();
    let radius = (1.0f64 / 4.0).asin().tan() / 20f64.to_radians().tan() * 75.0;
    let disc = std::f64::consts::PI * radius * radius;
    assert!((covered / disc - 1.0).abs() < 0.002, "covered {covered:.1} pixels, the disc has {disc:.1}");
}

#[test]
fn exact_normals_of_an_ellipsoid_are_the_gradient_of_its_equation() {
    let scene = common::scene(&SPHERE.replace("material = \"brass\"", "material = \"brass\"\nscale = [1.6, 0.8, 0.5]\n"));
    let exact = Exact::new(&scene).unwrap();
    let mut hits = 0;
    for (x, y) in [(100.0, 75.0), (60.5, 80.2), (140.0, 70.0), (100.0, 55.0), (75.3, 91.7)] {
        let Some(hit) = exact.hit(x, y) else { continue };
        let p = hit.position;
        // x^2/a^2 + y^2/b^2 + z^2/c^2 = 1, gradient (x/a^2, y/b^2, z/c^2).
        let equation = (p.x / 1.6).powi(2) + (p.y / 0.8).powi(2) + (p.z / 0.5).powi(2);
        let gradient = DVec3::new(p.x / 2.56, p.y / 0.64, p.z / 0.25).normalize();
        assert!((equation - 1.0).abs() < 1e-12, "({x}, {y}) lies off the ellipsoid: {equation}");
        assert!((hit.normal - gradient).length() < 1e-12, "({x}, {y}): normal {} against {gradient}", hit.normal);
        hits += 1;
    }
    assert_eq!(hits, 5);
}

#[test]
fn the_gpu_converges_to_the_exact_image() {
    // Two independent descriptions of the same sphere: 1024 segments of triangles on the GPU, the
    // equation of the sphere in the reference. Phong shading at one sample: they must agree.
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let mut scene = common::scene(SPHERE);
    scene.objects[0].segments = 1024;
    scene.output.format = PixelFormat::Rgba32F;
    let frame = renderer.render(&scene).unwrap();
    let measured = metrics::measure(&frame, &Exact::new(&scene).unwrap().image(standard_sample_positions(1).unwrap())).unwrap();
    assert!(measured.interior.pixels > 5000, "{measured:?}");
    assert!(measured.interior.rmse < 0.01 && measured.interior.max < 0.2, "{measured:?}");
    assert!(measured.all.rmse < 0.05, "{measured:?}");
    // At 16 segments the same comparison sees the tessellation.
    scene.objects[0].segments = 16;
    let coarse = metrics::measure(&renderer.render(&scene).unwrap(), &Exact::new(&scene).unwrap().image(standard_sample_positions(1).unwrap())).unwrap();
    assert!(coarse.interior.rmse > 1.0 && coarse.all.rmse > 2.0, "{coarse:?}");
    drop(renderer);
    common::assert_validation_clean(&log);
}

#[test]
fn the_study_is_deterministic() {
    let Some(mut renderer) = common::renderer() else { return };
    let scenes: Vec<StudyScene> =
        StudyScene::load_dir(&root().join("scenes/study")).unwrap().into_iter().filter(|s| s.name == "torus").collect();
    let grid = Grid { segments: vec![16], samples: renderer.sample_counts(), ..Grid::quick(Vec::new()) };
    let runs: Vec<_> = (0..2).map(|_| study::run(&mut renderer, &scenes, &grid, &mut |_| {}).unwrap()).collect();
    assert_eq!(runs[0].rows.len(), 6);
    for (a, b) in runs[0].rows.iter().zip(&runs[1].rows) {
        assert_eq!((&a.errors, &a.errors_f32, a.flip), (&b.errors, &b.errors_f32, b.flip), "{:?}", a.config);
    }
}

type Csv = Vec<HashMap<String, String>>;

fn read_csv(path: &Path) -> Csv {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|line| {
            // The command, last, has no comma in it; neither has any other field.
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), header.len(), "{line}");
            header.iter().cloned().zip(fields.into_iter().map(String::from)).collect()
        })
        .collect()
}

fn number(row: &HashMap<String, String>, column: &str) -> f64 {
    row[column].parse().unwrap_or_else(|_| panic!("{column} = {}", row[column]))
}

#[test]
fn quick_study_writes_a_report_whose_rows_are_reproduced_by_their_commands() {
    if common::renderer().is_none() {
        return;
    }
    let out = tempfile::tempdir().unwrap();
    let run = common::command()
        // One timed frame per configuration: the test reads the times' presence and ratios,
        // not their values.
        .args(["study", "--quick", "--frames", "1", "-o"])
        .arg(out.path())
        .current_dir(root())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    eprintln!("{stdout}");

    // report.csv: the columns the study promises, one row per configuration.
    let header = std::fs::read_to_string(out.path().join("report.csv")).unwrap().lines().next().unwrap().to_string();
    for column in "scene,model,interpolation,segments,samples,width,height,triangles,gpu_ms,rmse,max,p99,psnr_db,flip,over2,over8,nonfinite,rmse_interior,max_interior".split(',') {
        assert!(header.split(',').any(|c| c == column), "report.csv has no column {column}");
    }
    let rows = read_csv(&out.path().join("report.csv"));
    let scenes = StudyScene::load_dir(&root().join("scenes/study")).unwrap();
    assert!(scenes.len() >= 7);
    let counts = common::renderer().unwrap().sample_counts();
    assert_eq!(rows.len(), study::configurations(&scenes, &Grid::quick(counts.clone())).len());
    for row in &rows {
        assert_eq!(row["nonfinite"], "0", "{row:?}");
        assert!(number(row, "gpu_ms") > 0.0 && number(row, "rmse") >= number(row, "rmse_interior") * 0.5, "{row:?}");
        // The outline is measured at one sample, where a pixel's coverage is its centre's.
        assert_eq!(row["outline_px"].is_empty(), row["samples"] != "1", "{row:?}");
    }

    // What the plot must show: error falls with tessellation, and at equal triangles Phong
    // interpolation is below Gouraud and flat (interior, float, one sample).
    let find = |scene: &str, model: &str, interpolation: &str, segments: u32, samples: u32| {
        rows.iter()
            .find(|r| {
                (r["scene"].as_str(), r["model"].as_str(), r["interpolation"].as_str()) == (scene, model, interpolation)
                    && r["segments"] == segments.to_string()
                    && r["samples"] == samples.to_string()
            })
            .unwrap_or_else(|| panic!("no row {scene} {model} {interpolation} {segments} {samples}"))
    };
    for s in &scenes {
        for model in [Model::Phong.name()] {
            for interpolation in [Interpolation::Flat, Interpolation::Gouraud, Interpolation::Phong].map(Interpolation::name) {
                let (coarse, fine) = (find(&s.name, model, interpolation, 8, 1), find(&s.name, model, interpolation, 128, 1));
                assert!(
                    number(fine, "rmse_interior_f32") <= number(coarse, "rmse_interior_f32") + 1e-3,
                    "{} {model} {interpolation}: error grows with tessellation",
                    s.name
                );
            }
            let at = |i| number(find(&s.name, model, i, 128, 1), "rmse_interior_f32");
            assert!(at("phong") <= at("gouraud") && at("phong") <= at("flat"), "{} {model}: Phong is not the most exact", s.name);
            // A curved outline comes nearer the true one as the polygon gets more sides (an
            // octagon's sagitta is 8% of the radius: pixels here).
            let outline = |segments| number(find(&s.name, model, "phong", segments, 1), "outline_px");
            if !s.name.contains("plane") && s.name != "grazing" {
                assert!(outline(8) > 1.0 && outline(128) < 0.5, "{}: outline {} px at 8 segments, {} at 128", s.name, outline(8), outline(128));
            }
        }
        if *counts.last().unwrap() > 1 && !s.name.contains("plane") && s.name != "grazing" {
            // MSAA smooths a coarse silhouette.
            let n = *counts.last().unwrap();
            let (one, many) = (find(&s.name, "phong", "phong", 8, 1), find(&s.name, "phong", "phong", 8, n));
            assert!(number(many, "rmse") < number(one, "rmse"), "{}: {n}x MSAA does not reduce the error", s.name);
        }
    }

    // budget.csv: each scene at each budget, against the grid's cheapest within it, timed
    // side by side (the chosen text is quoted: it can hold commas).
    let budget = std::fs::read_to_string(out.path().join("budget.csv")).unwrap();
    let mut lines = budget.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|c| *c == name).unwrap_or_else(|| panic!("budget.csv has no column {name}"));
    let (grid, chosen_ms, grid_ms, ratio) = (column("grid_cheapest"), column("beside_chosen_ms"), column("beside_grid_ms"), column("ratio"));
    let budget_rows: Vec<Vec<&str>> = lines
        .map(|line| {
            let (before, rest) = line.split_once(",\"").unwrap();
            let (_, after) = rest.split_once("\",").unwrap();
            before.split(',').chain(["chosen"]).chain(after.split(',')).collect()
        })
        .collect();
    assert_eq!(budget_rows.len(), scenes.len() * 3);
    for row in budget_rows.iter().filter(|r| !r[grid].is_empty()) {
        let n = |i: usize| row[i].parse::<f64>().unwrap();
        assert!(n(chosen_ms) > 0.0 && n(grid_ms) > 0.0 && (n(ratio) - n(chosen_ms) / n(grid_ms)).abs() < 1e-3, "{row:?}");
    }
    assert!(budget_rows.iter().any(|r| !r[grid].is_empty()), "no budget met by the quick grid: {budget}");

    // report.md reads the tables in words and shows the plots; the plots are real PNG and SVG.
    let md = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    assert!(md.contains("Within 2 steps, take") && md.contains("Pareto front"), "{md}");
    let plots: Vec<_> = std::fs::read_dir(out.path().join("plots")).unwrap().map(|e| e.unwrap().path()).collect();
    let pngs: Vec<_> = plots.iter().filter(|p| p.extension().unwrap() == "png").collect();
    assert_eq!(pngs.len(), scenes.len());
    for png in &pngs {
        let image = image::open(png).unwrap();
        assert_eq!((image.width(), image.height()), (960, 640));
        let name = png.file_name().unwrap().to_string_lossy();
        assert!(md.contains(&format!("plots/{name}")), "report.md does not show {name}");
        let svg = std::fs::read_to_string(png.with_extension("svg")).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("Pareto front"), "{}", png.display());
    }

    // Rows reproduced by hand: the printed command renders the very image that was measured.
    let Some(renderer) = common::renderer() else { return };
    for (scene, interpolation, segments, samples) in [("torus", "gouraud", 32, 1), ("shininess_200", "phong", 128, *counts.last().unwrap())] {
        let row = find(scene, "phong", interpolation, segments, samples);
        let png = out.path().join("x.png");
        let command = row["command"].replace("-o x.png", &format!("-o {}", png.display()));
        let args: Vec<&str> = command.split(' ').skip(1).collect();
        let status = common::command().args(&args).current_dir(root()).output().unwrap();
        assert!(status.status.success(), "{command}: {}", String::from_utf8_lossy(&status.stderr));
        let rendered = image::open(&png).unwrap().to_rgb8();
        let s = scenes.iter().find(|s| s.name == scene).unwrap();
        let config = study::configurations(std::slice::from_ref(s), &Grid::quick(counts.clone()))
            .into_iter()
            .find(|c| c.interpolation.name() == interpolation && c.segments == segments && c.samples == samples && c.model == Model::Phong)
            .unwrap();
        let configured = config.apply(&s.scene, PixelFormat::Rgba8);
        let positions = renderer.sample_positions(samples).unwrap();
        let exact = Exact::new(&configured).unwrap().image(positions);
        let frame = vkshade::Frame::from_rgba8(
            rendered.width(),
            rendered.height(),
            rendered.pixels().flat_map(|p| [p[0], p[1], p[2], 255]).collect(),
        )
        .unwrap();
        // The PNG has no alpha: coverage comes from the exact image alone here, which is the
        // interior's definition anyway.
        let interior = metrics::measure(&frame, &exact).unwrap().interior;
        assert!(
            (interior.rmse - number(row, "rmse_interior")).abs() < 1e-3,
            "{command}: interior RMSE {} against the row's {}",
            interior.rmse,
            row["rmse_interior"]
        );
    }
}
