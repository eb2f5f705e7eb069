//! A frame as bytes, for an image pipeline: a scene built in code (validated like a file),
//! rendered offscreen on vkshade's own device, and handed on as RGBA8 bytes, with no file.
//!
//! `cargo run --release --example render_to_memory` prints the frame's size, its GPU time,
//! and the mean of each channel over the lit pixels.

fn main() -> Result<(), vkshade::Error> {
    // A scene from text (a file's contents, or one made in code) ...
    let mut scene = vkshade::scene::from_str(
        r#"
format = 1
[output]
width = 320
height = 240
samples = 4
[camera]
eye = [0.0, 0.0, 4.0]
target = [0.0, 0.0, 0.0]
fov_y = 40.0
[[lights]]
type = "point"
position = [2.0, 2.0, 3.0]
[[objects]]
mesh = "sphere"
material = "gold"
"#,
        "in-memory scene",
    )?;
    // ... changed in code, and checked again by the file's rules before it is used.
    scene.output.width = 256;
    scene.validate()?;

    let mut renderer = vkshade::Renderer::new(vkshade::Options::default())?;
    let frame = renderer.render(&scene)?;
    let vkshade::render::Pixels::Rgba8(bytes) = &frame.pixels else { unreachable!("an 8-bit scene") };
    // Hand `bytes` (row 0 at the top, 4 bytes a pixel) to the next stage; here, a summary.
    let lit: Vec<&[u8]> = bytes.chunks_exact(4).filter(|p| p[3] > 0).collect();
    let mean = |c: usize| lit.iter().map(|p| p[c] as f64).sum::<f64>() / lit.len().max(1) as f64;
    println!(
        "{}x{} RGBA8, {} bytes, GPU {:?}; {} lit pixels, mean RGB {:.1} {:.1} {:.1}",
        frame.width,
        frame.height,
        bytes.len(),
        frame.gpu_time.unwrap_or_default(),
        lit.len(),
        mean(0),
        mean(1),
        mean(2)
    );
    Ok(())
}
