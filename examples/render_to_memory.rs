//! A frame as bytes, for an image pipeline: a scene built in code (validated like a file),
//! rendered offscreen on vkshade's own device, and handed on as RGBA8 bytes, with no file.
//!
//! `cargo run --release --example render_to_memory` prints the frame's size, its GPU time,
//! and the mean of each channel over the lit pixels.

use vkshade::glam::DVec3;
use vkshade::scene::{Camera, Light, LightKind, MeshSource, Object, Scene};

fn main() -> Result<(), vkshade::Error> {
    // A scene built in code: the format's defaults, changed ...
    let mut scene = Scene::new(Camera::look_at(DVec3::new(0.0, 0.0, 4.0), DVec3::ZERO));
    scene.output.width = 256;
    scene.output.height = 240;
    scene.output.samples = 4;
    scene.camera.fov_y = 40.0;
    scene.lights.push(Light::new(LightKind::Point { position: DVec3::new(2.0, 2.0, 3.0) }));
    let gold = vkshade::scene::materials::classic("gold").expect("a classic material");
    scene.objects.push(Object::new(MeshSource::Sphere, gold));
    // ... and checked by the scene file's rules before it is used (prepare checks again).
    scene.validate()?;

    let mut renderer = vkshade::Renderer::new(vkshade::Options::default())?;
    let frame = renderer.render(&scene)?;
    let vkshade::frame::Pixels::Rgba8(bytes) = &frame.pixels() else { unreachable!("an 8-bit scene") };
    // Hand `bytes` (row 0 at the top, 4 bytes a pixel) to the next stage; here, a summary.
    let lit: Vec<&[u8]> = bytes.chunks_exact(4).filter(|p| p[3] > 0).collect();
    let mean = |c: usize| lit.iter().map(|p| p[c] as f64).sum::<f64>() / lit.len().max(1) as f64;
    println!(
        "{}x{} RGBA8, {} bytes, GPU {:?}; {} lit pixels, mean RGB {:.1} {:.1} {:.1}",
        frame.width(),
        frame.height(),
        bytes.len(),
        frame.gpu_time().unwrap_or_default(),
        lit.len(),
        mean(0),
        mean(1),
        mean(2)
    );
    Ok(())
}
