//! A turntable: the camera circles the scene, one frame per step, with two frames in flight.
//!
//! vkshade's own device (`Renderer::new`) draws into the application's render pass; the
//! application keeps two sets of images, command buffers and fences. While the GPU renders
//! frame n, the host writes frame n-1's PNG and then updates frame n+1's uniforms, which
//! only frame n-1 read: `Drawable::update(slot, ..)` after that slot's fence.
//!
//! `cargo run --release --example turntable -- [SCENE] [-o FOLDER] [--frames N]` (default
//! `scenes/attenuation.toml`, `turntable/`, 36). Exits 1 if the validation layer said anything.

use std::sync::Arc;

use vkshade::ash::vk;
use vkshade::glam::{DQuat, DVec3};

mod support;

const FRAMES_IN_FLIGHT: usize = 2;

fn main() -> Result<(), support::Error> {
    let mut args = std::env::args().skip(1);
    let (mut scene_path, mut folder, mut count) = ("scenes/attenuation.toml".to_string(), "turntable".to_string(), 36usize);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-o" => folder = args.next().ok_or("-o needs a folder")?,
            "--frames" => count = args.next().ok_or("--frames needs a count")?.parse()?,
            _ => scene_path = arg,
        }
    }
    std::fs::create_dir_all(&folder)?;
    let mut scene = vkshade::scene::from_path(scene_path.as_ref())?;
    let options = vkshade::Options::default().with_validation(vkshade::Validation::IfInstalled);
    let mut renderer = vkshade::Renderer::new(options)?;
    let device = Arc::clone(renderer.device());
    let (raw, _, family) = device.raw();
    let allocator = device.allocator_handle();

    let pass = support::render_pass(raw)?;
    let (width, height) = (scene.output.width, scene.output.height);
    let images = (0..FRAMES_IN_FLIGHT).map(|_| support::FrameImages::new(raw, &allocator, pass, width, height)).collect::<Result<Vec<_>, _>>()?;
    let (pool, frames) = support::command_buffers(raw, family, FRAMES_IN_FLIGHT as u32)?;
    // SAFETY: subpass 0 of `pass` has these attachments at 1 sample; the pass is destroyed
    // after the renderer.
    let target = unsafe { vkshade::Target::render_pass(pass, 0, support::COLOR) }.with_depth(support::DEPTH).with_frames_in_flight(FRAMES_IN_FLIGHT);
    let mut drawable = renderer.prepare_for(&scene, &target)?;

    let (centre, orbit) = (scene.camera.target, scene.camera.eye - scene.camera.target);
    let background = scene.output.background.as_vec3();
    let clears = [
        vk::ClearValue { color: vk::ClearColorValue { float32: [background.x, background.y, background.z, 1.0] } },
        vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } },
    ];
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: images[0].extent };
    // Two more steps than frames: the last two only collect what is still in flight.
    for n in 0..count + FRAMES_IN_FLIGHT {
        let slot = n % FRAMES_IN_FLIGHT;
        let (cmd, fence) = frames[slot];
        unsafe { raw.wait_for_fences(&[fence], true, u64::MAX)? };
        if n >= FRAMES_IN_FLIGHT {
            support::save_png(&format!("{folder}/frame_{:03}.png", n - FRAMES_IN_FLIGHT), images[slot].pixels(), area.extent)?;
        }
        if n >= count {
            continue;
        }
        let turn = DQuat::from_axis_angle(DVec3::Y, std::f64::consts::TAU * n as f64 / count as f64);
        scene.camera.eye = centre + turn * orbit;
        drawable.update(slot, &scene, area.extent)?;
        unsafe {
            raw.reset_fences(&[fence])?;
            raw.reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty())?;
            raw.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT))?;
            let begin = vk::RenderPassBeginInfo::default().render_pass(pass).framebuffer(images[slot].framebuffer).render_area(area).clear_values(&clears);
            raw.cmd_begin_render_pass(cmd, &begin, vk::SubpassContents::INLINE);
            drawable.record(cmd, slot, area);
            raw.cmd_end_render_pass(cmd);
            images[slot].record_copy(raw, cmd);
            raw.end_command_buffer(cmd)?;
        }
        let buffers = [cmd];
        // SAFETY: `cmd` is recorded, `fence` was reset above, and both (with the images and the
        // drawable they use) live until the fence is waited for.
        unsafe { device.submit(&[vk::SubmitInfo::default().command_buffers(&buffers)], fence) }?;
    }
    println!("{folder}/: {count} frames of {scene_path}, {width}x{height}, {FRAMES_IN_FLIGHT} in flight");

    drop(drawable);
    for frame in images {
        frame.destroy(raw, &allocator)?;
    }
    unsafe {
        for (_, fence) in frames {
            raw.destroy_fence(fence, None);
        }
        raw.destroy_command_pool(pool, None);
        raw.destroy_render_pass(pass, None);
    }
    let log = renderer.validation_log();
    drop(allocator); // before the device: it frees its memory on it
    drop((renderer, device));
    match log.messages().len() {
        0 => Ok(()),
        n => Err(format!("the validation layer reported {n} message(s): {:?}", log.messages()).into()),
    }
}
