//! What a caller can pass the library that it cannot take is refused with a typed error, never a
//! panic: frames of the wrong size and pixels outside them, meshes and textures that do not hold
//! together (an object index past a drawable's: tests/embed.rs), a sheet with nothing to lay out, images of two
//! sizes to measure, hits from another reference, a shard of no shards. (What must not be called
//! safely at all is not public or is `unsafe`: the `compile_fail` examples of `vkshade::vk`.)

use crate::common;

use std::sync::Arc;

use vkshade::glam::DVec3;
use vkshade::model::texture::{Level, Texture};
use vkshade::reference::{Exact, Reference};
use vkshade::scene::{materials, MeshData, MeshSource, Object};
use vkshade::{Error, Frame, Scene};

fn invalid_argument<T: std::fmt::Debug>(result: vkshade::Result<T>, needle: &str) {
    match result {
        Err(Error::InvalidArgument { message }) => assert!(message.contains(needle), "{message}"),
        other => panic!("expected Error::InvalidArgument ({needle}), got {other:?}"),
    }
}

fn invalid<T: std::fmt::Debug>(result: vkshade::Result<T>, field: &str, needle: &str) {
    match result {
        Err(Error::Invalid { field: f, message }) => {
            assert_eq!(f, field, "{message}");
            assert!(message.contains(needle), "{message}");
        }
        other => panic!("expected Error::Invalid at {field} ({needle}), got {other:?}"),
    }
}

#[test]
fn frames_are_made_only_of_pixels_that_fill_them_and_read_only_inside() {
    invalid_argument(Frame::from_rgba8(2, 2, vec![0; 15]), "a 2x2 frame takes 16 bytes, not 15");
    invalid_argument(Frame::from_rgba32f(3, 1, vec![0.0; 13]), "takes 12 values, not 13");
    invalid_argument(Frame::from_rgba8(u32::MAX, u32::MAX, Vec::new()), "frame takes");
    let frame = Frame::from_rgba8(2, 1, vec![10, 20, 30, 255, 40, 50, 60, 0]).unwrap();
    assert_eq!(frame.pixel(1, 0).unwrap(), [40, 50, 60, 0]);
    assert_eq!(frame.coverage(0, 0).unwrap(), 1.0);
    invalid_argument(frame.pixel(2, 0), "pixel (2, 0) is outside the 2x1 frame");
    invalid_argument(frame.value(0, 1), "outside");
    invalid_argument(frame.coverage(u32::MAX, u32::MAX), "outside");
}

#[test]
fn a_frame_is_written_as_its_extension_says_and_no_other() {
    let dir = tempfile::tempdir().unwrap();
    let frame = Frame::from_rgba8(4, 4, vec![128; 64]).unwrap();
    frame.save(&dir.path().join("a.png")).unwrap();
    frame.save(&dir.path().join("a.exr")).unwrap();
    let head = |name: &str| std::fs::read(dir.path().join(name)).unwrap()[..4].to_vec();
    assert_eq!(head("a.png"), b"\x89PNG");
    assert_eq!(head("a.exr"), [0x76, 0x2f, 0x31, 0x01], "OpenEXR's magic number");
    for name in ["a.jpg", "a", "a.png.tmp"] {
        match frame.save(&dir.path().join(name)) {
            Err(Error::Output { message, .. }) => assert!(message.contains("unknown image format"), "{name}: {message}"),
            other => panic!("{name}: {other:?}"),
        }
        assert!(!dir.path().join(name).exists(), "{name} was written");
    }
}

/// A scene with one glTF-like object whose mesh is `mesh`.
fn scene_with(mesh: vkshade::scene::Mesh) -> Scene {
    let mut scene = common::load_scene("directional.toml");
    scene.objects.truncate(1);
    let data = MeshData { mesh: Arc::new(mesh), label: "made in code".into(), centre: DVec3::ZERO, radius: 1.0, stats: Default::default() };
    scene.objects[0] = Object::new(MeshSource::Model(Arc::new(data)), materials::classic("gold").unwrap());
    scene
}

fn triangle() -> vkshade::scene::Mesh {
    vkshade::scene::Mesh {
        positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        normals: vec![[0.0, 0.0, 1.0]; 3],
        indices: vec![0, 1, 2],
        ..Default::default()
    }
}

#[test]
fn meshes_and_textures_that_do_not_hold_together_are_refused_before_anything_reads_them() {
    assert!(scene_with(triangle()).validate().is_ok());
    let broken = |change: &dyn Fn(&mut vkshade::scene::Mesh), needle: &str| {
        let mut mesh = triangle();
        change(&mut mesh);
        let scene = scene_with(mesh);
        invalid(scene.validate(), "objects[0].mesh", needle);
        // The references and the renderer hold a scene to the same rules.
        invalid(Reference::new(&scene).map(|_| ()), "objects[0].mesh", needle);
        invalid(Exact::new(&scene).map(|_| ()), "objects[0].mesh", needle);
        if let Some(mut renderer) = common::renderer() {
            invalid(renderer.prepare(&scene).map(|_| ()), "objects[0].mesh", needle);
        }
    };
    broken(&|m| m.indices[2] = 3, "index 3 at position 2 is beyond the 3 vertices");
    broken(&|m| m.indices.push(0), "4 indices: three per triangle");
    broken(&|m| m.normals.pop().map(drop).unwrap_or(()), "2 normals for 3 vertices");
    broken(&|m| m.colours = vec![[1.0; 3]; 2], "2 colours for 3 vertices");
    broken(&|m| m.uvs = vec![[0.0; 2]; 4], "4 texture coordinates for 3 vertices");
    broken(&|m| m.positions[1][0] = f32::NAN, "a position is not finite");

    let textured = |levels: Vec<Level>| {
        let mut scene = scene_with(vkshade::scene::Mesh { uvs: vec![[0.0; 2]; 3], ..triangle() });
        let sampler = vkshade::model::texture::Sampler {
            mag_linear: true,
            min_linear: true,
            mipmap: vkshade::model::texture::Mipmap::Linear,
            wrap: [vkshade::model::texture::Wrap::Repeat; 2],
        };
        scene.objects[0].texture = Some(Arc::new(Texture { levels, sampler, tex_coord: 0, label: "made in code".into() }));
        scene.validate()
    };
    let level = |width: u32, height: u32, bytes: usize| Level { width, height, rgba: vec![255; bytes] };
    assert!(textured(vec![level(2, 1, 8), level(1, 1, 4)]).is_ok());
    invalid(textured(Vec::new()), "objects[0].texture", "at least one level");
    invalid(textured(vec![level(2, 2, 15)]), "objects[0].texture", "level 0 holds 15 bytes, not the 16");
    invalid(textured(vec![level(4, 4, 64), level(3, 2, 24)]), "objects[0].texture", "level 1 is 3x2, not 2x2");
    invalid(textured(vec![level(0, 4, 0)]), "objects[0].texture", "each side is 1 to 16384");
    invalid(textured(vec![level(1, 1, 4), level(1, 1, 4)]), "objects[0].texture", "the chain ends at 1x1");
}

#[test]
fn a_sheet_needs_frames_of_one_size_and_columns() {
    let mut sheet = vkshade::sheet::by_name("lighting").unwrap();
    invalid_argument(sheet.compose(&[]), "no frames to lay out");
    let (small, large) = (Frame::from_rgba8(2, 2, vec![0; 16]).unwrap(), Frame::from_rgba8(3, 2, vec![0; 24]).unwrap());
    invalid_argument(sheet.compose(&[small.clone(), large]), "its frames are 2x2 and 3x2");
    assert!(sheet.compose(&[small.clone(), small.clone()]).is_ok());
    sheet.columns = 0;
    invalid_argument(sheet.compose(&[small]), "0 columns");
}

#[test]
fn the_study_measures_only_images_of_one_size() {
    let scene = common::load_scene("directional.toml");
    let exact = Exact::new(&scene).unwrap().image(vkshade::pixel::standard_sample_positions(1).unwrap());
    let frame = Frame::from_rgba8(4, 3, vec![0; 48]).unwrap();
    for result in [vkshade::study::metrics::measure(&frame, &exact).map(|_| ()), vkshade::study::metrics::flip_mean(&frame, &exact).map(|_| ())] {
        match result {
            Err(Error::Incomparable { message }) => {
                let want = format!("the frame is 4x3 and the exact image {}x{}", scene.output.width, scene.output.height);
                assert!(message.contains(&want), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }
    let (w, h) = (scene.output.width, scene.output.height);
    assert!(exact.at(w, 0).is_none() && exact.encoded(0, h).is_none() && !exact.is_interior(u32::MAX, 0, 2));
    assert!(exact.at(w - 1, h - 1).is_some());
}

#[test]
fn a_hit_is_shaded_only_by_the_reference_it_came_from() {
    let one = Reference::new(&scene_with(triangle())).unwrap();
    let many = Reference::new(&common::load_scene("multiple_lights.toml")).unwrap();
    let (w, h) = (800.0, 600.0);
    let hit = (0..600).flat_map(|y| (0..800).map(move |x| (x, y))).find_map(|(x, y)| many.hit(x as f64 + 0.5, y as f64 + 0.5)).unwrap();
    assert!(many.shade(&hit).is_some());
    // The triangle scene has one object of one triangle: the other's hit names neither.
    assert!(hit.object > 0 || hit.triangle > 0 || one.hit(w / 2.0, h / 2.0).is_some());
    let mut foreign = hit;
    foreign.object = 7;
    assert!(one.shade(&foreign).is_none());
    foreign.object = 0;
    foreign.triangle = 1;
    assert!(one.shade(&foreign).is_none());
}

#[test]
fn a_shard_of_no_shards_has_no_frames() {
    let none = vkshade::capture::Shard { index: 0, count: 0 };
    assert!(!(0..10).any(|k| none.has(k)));
    assert!(vkshade::capture::Shard::parse("0/0").is_err());
}
