//! glTF models (tests/gltf/, copies of ../shared/models with their licences): every good file
//! renders, on the command line and in a scene file, with its silhouette and shading checked
//! against the f64 twin's ray-cast of the same triangles; broken and hostile files are refused
//! with the file and the JSON path, exit 2 and nothing written.

use crate::common;

use std::path::{Path, PathBuf};

use vkshade::reference::Reference;
use vkshade::Scene;

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("gltf")
}

const GOOD: &[&str] = &[
    "Triangle.gltf",
    "SimpleMeshes.gltf",
    "Box.gltf",
    "Box-current-layout.gltf",
    "BoxInterleaved.gltf",
    "Duck.gltf",
    "bunny.glb",
    "real/OrientationTest.glb",
    "real/VertexColorTest.glb",
    "real/CesiumMilkTruck.glb",
    "real/Node_NegativeScale_06/Node_NegativeScale_06.gltf",
    "real/Buffer_Interleaved_03/Buffer_Interleaved_03.gltf",
    "real/Mesh_PrimitiveMode_04/Mesh_PrimitiveMode_04.gltf",
    "real/LightsSpot/LightsSpot.gltf",
];

use common::vkshade;

fn model_scene(file: &Path) -> Scene {
    let text = vkshade::scene::model_scene_text(file, None, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
    vkshade::scene::from_str(&text, &file.display().to_string()).unwrap_or_else(|e| panic!("{}: {e}\n{text}", file.display()))
}

/// Intersection over union of the pixels the GPU covered (alpha > 0) and those whose centre
/// ray hits a triangle in the twin's ray-caster.
fn silhouette_iou(scene: &Scene, frame: &vkshade::Frame) -> f64 {
    let reference = Reference::new(scene).unwrap();
    let (mut both, mut either) = (0usize, 0usize);
    for y in 0..frame.height() {
        for x in 0..frame.width() {
            let gpu = frame.coverage(x, y).unwrap() > 0.0;
            let twin = reference.hit(x as f64 + 0.5, y as f64 + 0.5).is_some();
            both += (gpu && twin) as usize;
            either += (gpu || twin) as usize;
        }
    }
    both as f64 / either.max(1) as f64
}

#[test]
fn every_good_model_matches_the_twin_in_silhouette_and_shading() {
    for name in GOOD {
        let mut scene = model_scene(&models().join(name));
        (scene.output.width, scene.output.height) = (200, 150);
        let Some(renderer) = common::renderer() else { return };
        let frame = common::render_clean(renderer, &scene);
        let iou = silhouette_iou(&scene, &frame);
        let agreement = common::agreement(&scene, &frame, 2);
        eprintln!("{name}: silhouette IoU {iou:.4}; against the twin {agreement:?}");
        assert!(iou >= 0.98, "{name}: the silhouette differs from the twin's: IoU {iou:.4}");
        // A texture's level of detail is the GPU's own approximation (per 2x2 pixels): where a
        // texture has sharp detail, its blend of two mip levels can differ from the twin's by
        // a few steps; the mean stays within rounding.
        let textured = scene.objects.iter().any(|o| o.texture.is_some());
        let (max, mean) = if textured { (6.0, 0.5) } else { (2.0, 0.5) };
        assert!(agreement.max <= max, "{name}: GPU differs from the twin by {:.2}/255 at {:?}", agreement.max, agreement.worst);
        assert!(agreement.mean <= mean, "{name}: GPU differs from the twin by {:.3}/255 on average", agreement.mean);
        // And the picture the twin agreed with is kept: tests/golden/gltf_NAME.png.
        let stem = Path::new(name).file_stem().unwrap().to_string_lossy().replace('-', "_");
        common::golden::compare(&format!("gltf_{stem}"), &frame);
    }
}

#[test]
fn a_model_renders_on_the_command_line_and_its_printed_scene_renders_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let duck = models().join("Duck.gltf");
    let direct = dir.path().join("direct.png");
    let out = vkshade(dir.path(), &["render", duck.to_str().unwrap(), "--width", "160", "--height", "120", "-o", "direct.png"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let printed = vkshade(dir.path(), &["render", duck.to_str().unwrap(), "--print-scene"]);
    assert!(printed.status.success());
    let text = String::from_utf8(printed.stdout).unwrap();
    assert!(text.contains("# the file's camera 0"), "{text}");
    // The printed scene, saved beside the model's copy, draws the same picture.
    std::fs::copy(&duck, dir.path().join("Duck.gltf")).unwrap();
    std::fs::write(dir.path().join("duck.toml"), &text).unwrap();
    let out = vkshade(dir.path(), &["render", "duck.toml", "--width", "160", "--height", "120", "-o", "printed.png"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read(direct).unwrap(), std::fs::read(dir.path().join("printed.png")).unwrap());
    // A camera the file does not have is named as missing.
    let out = vkshade(dir.path(), &["plan", "Duck.gltf", "--camera", "9"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no camera \"9\" (the scene has cameras 0"), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_scene_file_places_parts_of_a_model_and_overrides_its_material() {
    let dir = models();
    let scene = |object: &str| {
        let text = format!(
            "format = 1\n[camera]\neye = [0.5, 0.5, 3.0]\ntarget = [0.5, 0.5, 0.0]\n[[lights]]\ntype = \"directional\"\ndirection = [0.0, 0.0, -1.0]\n[[objects]]\n{object}\n"
        );
        vkshade::scene::from_str(&text, &dir.join("scene.toml").display().to_string())
    };
    // One mesh drawn by two nodes: two objects, the second moved by its node's translation.
    let two = scene("mesh = \"SimpleMeshes.gltf\"").unwrap();
    assert_eq!(two.objects.len(), 2);
    let moved = two.objects[1].model_matrix().w_axis.truncate() - two.objects[0].model_matrix().w_axis.truncate();
    assert_eq!(moved, glam::DVec3::X);
    // The object's transform applies on top of the node's; a named material replaces the file's.
    let placed = scene("mesh = \"SimpleMeshes.gltf\"\ntranslation = [0.0, 2.0, 0.0]\nmaterial = \"jade\"").unwrap();
    assert_eq!(placed.objects[1].model_matrix().w_axis.truncate(), glam::DVec3::new(1.0, 2.0, 0.0));
    assert_eq!(placed.objects[0].material_name, "jade");
    // Part of a file by node name, or by scene.
    let whole = scene("mesh = \"real/OrientationTest.glb\"").unwrap();
    let arrow = scene("mesh = \"real/OrientationTest.glb\"\nnode = \"ArrowX1\"").unwrap();
    assert!(!arrow.objects.is_empty() && arrow.objects.len() < whole.objects.len(), "{} of {}", arrow.objects.len(), whole.objects.len());
    assert!(arrow.notes.iter().any(|n| n.contains("primitives and 0 of its 0 images are not drawn here: not read")), "{:?}", arrow.notes);
    let truck = scene("mesh = \"real/CesiumMilkTruck.glb\"").unwrap();
    let e = scene("mesh = \"real/CesiumMilkTruck.glb\"\nnode = \"Nope\"").unwrap_err().to_string();
    assert!(e.contains("scene.toml:9:8:") && e.contains("no node named \"Nope\""), "{e}");
    let e = scene("mesh = \"Duck.gltf\"\nscene = 3").unwrap_err().to_string();
    assert!(e.contains("no scene 3 (the file has 1)"), "{e}");
    let e = scene("mesh = \"Duck.gltf\"\nsegments = 8").unwrap_err().to_string();
    assert!(e.contains("`segments` applies to the built-in meshes"), "{e}");
    // A strip without indices (and without normals) becomes triangles with made normals.
    let strip = scene("mesh = \"real/Mesh_PrimitiveMode_04/Mesh_PrimitiveMode_04.gltf\"").unwrap();
    assert!(strip.objects[0].mesh().triangle_count() > 0);
    assert!(strip.notes.iter().any(|n| n.contains("made by averaging the faces' normals")), "{:?}", strip.notes);
    // The milk truck's animations are noted, drawn in the static pose.
    assert!(truck.notes.iter().any(|n| n.contains("static pose")), "{:?}", truck.notes);
}

/// The one triangle's buffer: positions (0, 0, 0), (1, 0, 0), (0, 1, 0) in bytes 0..36, then
/// u16 indices 0, 1, 2 and a pad in 36..44.
fn triangle_bytes() -> Vec<u8> {
    let positions = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].map(f32::to_le_bytes);
    let indices = [0u16, 1, 2, 0].map(u16::to_le_bytes);
    positions.iter().flatten().chain(indices.iter().flatten()).copied().collect()
}

/// Writes a glTF file of one triangle into `dir`, with `edit` applied to its JSON text.
fn crafted(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    use base64::Engine as _;
    let buffer = triangle_bytes();
    let data = base64::engine::general_purpose::STANDARD.encode(&buffer);
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}],
"buffers": [{{"byteLength": 44, "uri": "data:application/octet-stream;base64,{data}"}}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 8}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
{{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}]}}"#
    );
    let path = dir.join(name);
    std::fs::write(&path, edit(json)).unwrap();
    path
}

/// Runs `render FILE` directly and through a scene file; both must exit 2 with `message`
/// (and the file's name) and write no image.
fn refused(dir: &Path, file: &Path, message: &str) {
    let scene = dir.join("uses.toml");
    let mesh = file.display().to_string().replace('\\', "/");
    std::fs::write(&scene, format!("format = 1\n[camera]\neye = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n[[objects]]\nmesh = \"{mesh}\"\n")).unwrap();
    for input in [file, scene.as_path()] {
        let out = vkshade(dir, &["render", input.to_str().unwrap(), "-o", "out.png"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {stderr}", input.display());
        let name = file.file_name().unwrap().to_string_lossy();
        assert!(stderr.contains(&*name) && stderr.contains(message), "{}: wanted {message:?} in {stderr}", input.display());
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!dir.join("out.png").exists(), "an image was written for {}", input.display());
    }
}

#[test]
fn broken_files_are_refused_with_where_they_are_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let broken = models().join("broken");
    refused(d, &broken.join("truncated.glb"), "not a valid GLB container");
    refused(d, &broken.join("glb_json_chunk_overflow.glb"), "not a valid GLB container");
    refused(d, &crafted(d, "json.gltf", |j| j[..j.len() / 2].to_string()), "not valid glTF JSON");
    let past = crafted(d, "past.gltf", |j| j.replace(r#""count": 3, "type": "VEC3""#, r#""count": 4000, "type": "VEC3""#));
    refused(d, &past, "/accessors/0: count 4000 runs past bufferView 0 (byteLength 36)");
    let index = crafted(d, "index.gltf", |j| j.replace(r#""byteOffset": 36, "byteLength": 8"#, r#""byteOffset": 30, "byteLength": 8"#));
    refused(d, &index, "/meshes/0/primitives/0/indices: index 16256 at position 0 is beyond the 3 vertices");
    let stride = crafted(d, "stride.gltf", |j| j.replace(r#""byteOffset": 0, "byteLength": 36"#, r#""byteOffset": 0, "byteLength": 36, "byteStride": 4"#));
    refused(d, &stride, "/bufferViews/0: byteStride 4 is smaller than an element of /accessors/0 (12 bytes)");
    let short = crafted(d, "short.gltf", |j| j.replace(r#""byteLength": 44"#, r#""byteLength": 4400"#));
    refused(d, &short, "/buffers/0: holds 44 bytes, fewer than its byteLength 4400");
    let draco = crafted(d, "draco.gltf", |j| j.replacen('{', r#"{"extensionsRequired": ["KHR_draco_mesh_compression"], "extensionsUsed": ["KHR_draco_mesh_compression"], "#, 1));
    refused(d, &draco, "/extensionsRequired/0: unsupported required extension \"KHR_draco_mesh_compression\"");
    let nan = {
        use base64::Engine as _;
        crafted(d, "nan.gltf", |j| {
            let start = j.find("base64,").unwrap() + 7;
            let end = start + j[start..].find('"').unwrap();
            let mut bytes = base64::engine::general_purpose::STANDARD.decode(&j[start..end]).unwrap();
            bytes[0..4].copy_from_slice(&f32::NAN.to_le_bytes());
            format!("{}{}{}", &j[..start], base64::engine::general_purpose::STANDARD.encode(bytes), &j[end..])
        })
    };
    refused(d, &nan, "/accessors/0: position 0 is not finite");
    // Each node the child of the one before, twice over: 2^20 instances of the last.
    let nodes: Vec<String> = (0..20).map(|i| format!(r#"{{"children": [{0}, {0}]}}"#, i + 1)).chain([r#"{"mesh": 0}"#.to_string()]).collect();
    let shared = crafted(d, "shared.gltf", |j| j.replace(r#""nodes": [{"mesh": 0}]"#, &format!(r#""nodes": [{}]"#, nodes.join(", "))));
    refused(d, &shared, "the hierarchy draws more than 100000 nodes");
    let cycle = crafted(d, "cycle.gltf", |j| j.replace(r#""nodes": [{"mesh": 0}]"#, r#""nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}]"#));
    refused(d, &cycle, "/nodes/");
    // Found by tests/fuzz.rs: gltf-json's own validation indexed the accessors with this.
    let position = crafted(d, "position.gltf", |j| j.replace(r#""POSITION": 0"#, r#""POSITION": 7"#));
    refused(d, &position, "/meshes/0/primitives/0/attributes/POSITION: Index out of bounds");
}

#[test]
fn uris_outside_the_model_folder_are_not_read() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("secret.bin"), [0u8; 44]).unwrap();
    let inner = d.join("model");
    std::fs::create_dir(&inner).unwrap();
    for (name, uri) in [("up.gltf", "../secret.bin"), ("abs.gltf", "/etc/passwd"), ("scheme.gltf", "file:///etc/passwd"), ("web.gltf", "http://example.com/x.bin"), ("encoded.gltf", "%2e%2e/secret.bin")] {
        let file = crafted(&inner, name, |j| {
            let start = j.find("data:").unwrap();
            let end = start + j[start..].find('"').unwrap();
            format!("{}{uri}{}", &j[..start], &j[end..])
        });
        refused(d, &file, &format!("/buffers/0: uri \"{uri}\""));
    }
    // Allowed, the file outside is read (here the triangle's own buffer).
    use base64::Engine as _;
    let inside = crafted(d, "inside.gltf", |j| j);
    let text = std::fs::read_to_string(&inside).unwrap();
    let start = text.find("base64,").unwrap() + 7;
    let end = start + text[start..].find('"').unwrap();
    std::fs::write(d.join("secret.bin"), base64::engine::general_purpose::STANDARD.decode(&text[start..end]).unwrap()).unwrap();
    let up = inner.join("up.gltf");
    let out = vkshade(d, &["render", up.to_str().unwrap(), "--allow-outside-uris", "-o", "out.png"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn the_memory_budget_is_checked_before_decoding() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A 3 MB buffer in a 4 MB file, against a budget of 5 MiB: the file fits, the buffer no more.
    let big = crafted(d, "big.gltf", |j| {
        let start = j.find("base64,").unwrap() + 7;
        format!("{}{}{}", &j[..start], "A".repeat(4_000_000), &j[start..])
    });
    let out = vkshade(d, &["render", big.to_str().unwrap(), "--memory-budget", "5", "-o", "out.png"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("/buffers/0: its data: URI holds about 3000045 bytes, over what is left of the memory budget (1242259 bytes)"), "{stderr}");
    assert!(!d.join("out.png").exists());
}

#[test]
fn unlit_and_double_sided_materials_are_the_objects_own() {
    let dir = tempfile::tempdir().unwrap();
    let material = r#""materials": [{"doubleSided": true, "extensions": {"KHR_materials_unlit": {}}, "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 1.0]}}], "extensionsUsed": ["KHR_materials_unlit"], "#;
    let file = crafted(dir.path(), "unlit.gltf", |j| {
        j.replacen('{', &format!("{{{material}"), 1).replace(r#""indices": 1}"#, r#""indices": 1, "material": 0}"#)
    });
    // Seen from behind: a single-sided triangle would be culled; this one is drawn, unlit, in
    // its base colour, while the scene itself is Phong-lit and one-sided.
    let text = format!(
        "format = 1\n[output]\nwidth = 64\nheight = 64\n[camera]\neye = [0.3, 0.3, -2.0]\ntarget = [0.3, 0.3, 0.0]\n[[lights]]\ntype = \"directional\"\ndirection = [0.0, 0.0, 1.0]\n[[objects]]\nmesh = \"{}\"\n",
        file.display()
    );
    let scene = vkshade::scene::from_str(&text, "unlit.toml").unwrap();
    assert!(scene.objects[0].unlit && scene.objects[0].two_sided);
    let Some(renderer) = common::renderer() else { return };
    let frame = common::render_clean(renderer, &scene);
    assert_eq!(&frame.pixel(32, 32).unwrap()[..3], &[51, 102, 153]);
    common::assert_agrees(&scene, &frame, 2, 1.0, 50);
    let plan = vkshade::Renderer::new(Default::default()).unwrap().plan(&scene).unwrap().to_string();
    assert!(plan.contains("lights: none, Unlit (its material), two-sided (its material)"), "{plan}");
}

#[test]
fn sparse_accessors_replace_the_elements_they_name() {
    use base64::Engine as _;
    let mut buffer = triangle_bytes();
    // Sparse: element 1 becomes (2, 0, 0).
    buffer.extend([1u16, 0].iter().flat_map(|i| i.to_le_bytes()));
    for v in [2.0f32, 0.0, 0.0] {
        buffer.extend(v.to_le_bytes());
    }
    let data = base64::engine::general_purpose::STANDARD.encode(&buffer);
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}],
"buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{data}"}}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 8}},
{{"buffer": 0, "byteOffset": 44, "byteLength": 4}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 12}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [2, 1, 0],
"sparse": {{"count": 1, "indices": {{"bufferView": 2, "componentType": 5123}}, "values": {{"bufferView": 3}}}}}},
{{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}]}}"#,
        buffer.len()
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sparse.gltf");
    std::fs::write(&path, json).unwrap();
    let model = vkshade::model::load(&path, &Default::default()).unwrap();
    assert_eq!(model.instances[0].mesh.mesh.positions, vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    // With no scene property, scene 0 is drawn; no normals in the file: made, facing +Z.
    assert_eq!(model.instances[0].mesh.mesh.normals[0], [0.0, 0.0, 1.0]);
}

#[test]
fn a_files_orthographic_camera_is_its_scenes() {
    let dir = tempfile::tempdir().unwrap();
    let file = crafted(dir.path(), "ortho.gltf", |j| {
        j.replace(r#""nodes": [{"mesh": 0}]"#, r#""nodes": [{"mesh": 0}, {"camera": 0, "translation": [0.3137, 0.2911, 5.0]}]"#)
            .replace(r#""scenes": [{"nodes": [0]}]"#, r#""scenes": [{"nodes": [0, 1]}], "cameras": [{"type": "orthographic", "orthographic": {"xmag": 1.0, "ymag": 0.75, "znear": 0.5, "zfar": 10.0}}]"#)
    });
    let text = vkshade::scene::model_scene_text(&file, None, &Default::default()).unwrap();
    assert!(text.contains("projection = \"orthographic\"\nymag = 0.75\nnear = 0.5\nfar = 10.0"), "{text}");
    let mut scene = vkshade::scene::from_str(&text, &file.display().to_string()).unwrap();
    (scene.output.width, scene.output.height) = (160, 120);
    let Some(renderer) = common::renderer() else { return };
    let frame = common::render_clean(renderer, &scene);
    // The triangle's right angle at the origin, 0.3137 left of and 0.2911 below the camera: 80
    // pixels a unit (60 rows are 0.75), so at pixel (54.9, 83.3); its legs run right and up.
    assert!(frame.coverage(57, 81).unwrap() > 0.0 && frame.coverage(53, 81).unwrap() == 0.0 && frame.coverage(57, 85).unwrap() == 0.0);
    let iou = silhouette_iou(&scene, &frame);
    assert!(iou >= 0.98, "IoU {iou}");
}

#[test]
fn vertex_colours_multiply_the_material() {
    use base64::Engine as _;
    let mut buffer = triangle_bytes();
    // COLOR_0 as normalized u8 RGBA: half red, full green, a quarter blue, at every vertex.
    for _ in 0..3 {
        buffer.extend([128u8, 255, 64, 255]);
    }
    let data = base64::engine::general_purpose::STANDARD.encode(&buffer);
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
"extensionsUsed": ["KHR_materials_unlit"],
"materials": [{{"extensions": {{"KHR_materials_unlit": {{}}}}, "pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.6, 1.0, 1.0]}}}}],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "COLOR_0": 2}}, "indices": 1, "material": 0}}]}}],
"buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{data}"}}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 8}},
{{"buffer": 0, "byteOffset": 44, "byteLength": 12}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
{{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}},
{{"bufferView": 2, "componentType": 5121, "normalized": true, "count": 3, "type": "VEC4"}}]}}"#,
        buffer.len()
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("colours.gltf");
    std::fs::write(&path, json).unwrap();
    let text = format!(
        "format = 1\n[output]\nwidth = 64\nheight = 64\n[camera]\neye = [0.3, 0.3, 2.0]\ntarget = [0.3, 0.3, 0.0]\n[[objects]]\nmesh = \"{}\"\n",
        path.display()
    );
    let scene = vkshade::scene::from_str(&text, "colours.toml").unwrap();
    let Some(renderer) = common::renderer() else { return };
    let frame = common::render_clean(renderer, &scene);
    // Unlit: the base colour times the vertex colour, (0.8 * 128/255, 0.6, 0.25) in 8 bits.
    let want = [(0.8f64 * 128.0 / 255.0 * 255.0).round() as u8, 153, 64];
    assert_eq!(&frame.pixel(32, 32).unwrap()[..3], &want);
    common::assert_agrees(&scene, &frame, 2, 1.0, 50);
}

/// A unit quad in the XY plane (z = 0), facing +Z, with texture coordinates (0, 0) at its
/// top-left corner (x = 0, y = 1) to `uv_max` at its bottom-right, an unlit white material and a
/// base colour texture of `png` bytes sampled with `sampler` (glTF JSON).
fn textured_quad(dir: &Path, png: &[u8], uv_max: f32, sampler: &str) -> PathBuf {
    use base64::Engine as _;
    let mut buffer = Vec::new();
    for v in [0.0f32, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0] {
        buffer.extend(v.to_le_bytes());
    }
    for v in [0.0f32, 0.0, uv_max, 0.0, 0.0, uv_max, uv_max, uv_max] {
        buffer.extend(v.to_le_bytes());
    }
    for i in [0u16, 2, 1, 1, 2, 3] {
        buffer.extend(i.to_le_bytes());
    }
    let b64 = |bytes: &[u8]| base64::engine::general_purpose::STANDARD.encode(bytes);
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
"extensionsUsed": ["KHR_materials_unlit"],
"materials": [{{"extensions": {{"KHR_materials_unlit": {{}}}}, "pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}}}}}],
"textures": [{{"source": 0, "sampler": 0}}], "samplers": [{sampler}],
"images": [{{"uri": "data:image/png;base64,{}"}}],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "TEXCOORD_0": 1}}, "indices": 2, "material": 0}}]}}],
"buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 32}},
{{"buffer": 0, "byteOffset": 80, "byteLength": 12}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
{{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"}},
{{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}}]}}"#,
        b64(png),
        buffer.len(),
        b64(&buffer)
    );
    let path = dir.join("quad.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

#[test]
fn a_texture_is_the_right_way_up_sampled_and_wrapped_as_its_sampler_says() {
    // 2x2 sRGB texels: red, green on the top row; blue, grey (128) below.
    let mut png = Vec::new();
    let image = image::RgbaImage::from_raw(2, 2, vec![255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 128, 128, 128, 255]).unwrap();
    image.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let scene_of = |file: &Path| {
        let text = format!(
            "format = 1\n[output]\nwidth = 100\nheight = 100\n[camera]\neye = [0.5, 0.5, 2.0]\ntarget = [0.5, 0.5, 0.0]\nprojection = \"orthographic\"\nymag = 0.5\nfar = 10.0\n[[objects]]\nmesh = \"{}\"\n",
            file.display()
        );
        vkshade::scene::from_str(&text, "quad.toml").unwrap()
    };
    // Nearest, magnified: each quarter of the quad is one texel, decoded to linear light (128
    // in sRGB is 0.2158, 55 in 8 bits).
    let nearest = r#"{"magFilter": 9728, "minFilter": 9728}"#;
    let scene = scene_of(&textured_quad(dir.path(), &png, 1.0, nearest));
    let Some(renderer) = common::renderer() else { return };
    let frame = common::render_clean(renderer, &scene);
    assert_eq!(&frame.pixel(25, 25).unwrap()[..3], &[255, 0, 0], "top left");
    assert_eq!(&frame.pixel(75, 25).unwrap()[..3], &[0, 255, 0], "top right");
    assert_eq!(&frame.pixel(25, 75).unwrap()[..3], &[0, 0, 255], "bottom left");
    assert_eq!(&frame.pixel(75, 75).unwrap()[..3], &[55, 55, 55], "bottom right");
    common::assert_agrees(&scene, &frame, 3, 1.0, 500);
    // Repeat twice across the quad: red again in the second column's top; mirrored: green.
    for (wrap, want) in [(10497, [255, 0, 0]), (33648, [0, 255, 0])] {
        let sampler = format!(r#"{{"magFilter": 9728, "minFilter": 9728, "wrapS": {wrap}, "wrapT": {wrap}}}"#);
        let scene = scene_of(&textured_quad(dir.path(), &png, 2.0, &sampler));
        let Some(renderer) = common::renderer() else { return };
        let frame = common::render_clean(renderer, &scene);
        assert_eq!(&frame.pixel(62, 12).unwrap()[..3], &want, "wrap {wrap}");
        common::assert_agrees(&scene, &frame, 3, 1.0, 500);
    }
    // Linear, the default sampler: the twin's bilinear blend, in linear light.
    let scene = scene_of(&textured_quad(dir.path(), &png, 1.0, "{}"));
    let Some(renderer) = common::renderer() else { return };
    let frame = common::render_clean(renderer, &scene);
    common::assert_agrees(&scene, &frame, 3, 1.0, 500);
}

#[test]
fn punctual_lights_map_to_the_lectures_lights() {
    // LightsSpot: SpotRed at (2, 5, 0), turned -90 degrees about X (so its -Z points down),
    // colour (0.8, 0, 0), 450 cd, cones 0.314 and 0.524 rad (18 and 30 degrees).
    let file = models().join("real/LightsSpot/LightsSpot.gltf");
    let text = vkshade::scene::model_scene_text(&file, None, &Default::default()).unwrap();
    let scene = vkshade::scene::from_str(&text, &file.display().to_string()).unwrap();
    assert_eq!(scene.lights.len(), 3);
    let red = &scene.lights[0];
    let vkshade::scene::LightKind::Spot { position, direction, cone } = red.kind else { panic!("{:?}", red.kind) };
    assert!(position.distance(glam::DVec3::new(2.0, 5.0, 0.0)) < 1e-6, "{position}");
    assert!(direction.normalize().distance(glam::DVec3::NEG_Y) < 1e-6, "{direction}");
    let vkshade::scene::Cone::InnerOuter { inner, outer } = cone else { panic!("{cone:?}") };
    assert!((inner - 18.0).abs() < 1e-4 && (outer - 30.0).abs() < 1e-4, "{inner} {outer}");
    let intensity = 0.8 * 450.0 / (4.0 * std::f64::consts::PI);
    assert!((red.diffuse.x - intensity).abs() < 1e-4 && red.diffuse.y == 0.0, "{}", red.diffuse);
    assert_eq!(red.specular, red.diffuse);
    assert_eq!(red.attenuation, glam::DVec3::new(0.0, 0.0, 1.0));
    assert!(text.contains("\"SpotBlue\"; its range 40.0 is not a window here"), "{text}");

    // More lights than a scene holds: an error naming the count.
    let dir = tempfile::tempdir().unwrap();
    let lights: Vec<String> = (0..8).map(|_| r#"{"type": "point", "intensity": 1.0}"#.to_string()).collect();
    let holders: Vec<String> = (0..8).map(|i| format!(r#"{{"extensions": {{"KHR_lights_punctual": {{"light": {i}}}}}}}"#)).collect();
    let many = crafted(dir.path(), "many.gltf", |j| {
        j.replace(r#""nodes": [{"mesh": 0}]"#, &format!(r#""nodes": [{{"mesh": 0}}, {}]"#, holders.join(", ")))
            .replace(r#""scenes": [{"nodes": [0]}]"#, r#""scenes": [{"nodes": [0, 1, 2, 3, 4, 5, 6, 7, 8]}]"#)
            .replacen('{', &format!(r#"{{"extensionsUsed": ["KHR_lights_punctual"], "extensions": {{"KHR_lights_punctual": {{"lights": [{}]}}}}, "#, lights.join(", ")), 1)
    });
    // (Only a scene made from the file takes its lights; a scene file that uses its meshes has
    // its own.)
    let out = vkshade(dir.path(), &["render", many.to_str().unwrap(), "-o", "out.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("many.gltf: 8 lights; vkshade lights at most 7"), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!dir.path().join("out.png").exists());
}
