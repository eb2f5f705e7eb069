//! A plain ash application that draws vkshade's lit scene inside its own frame.
//!
//! It creates its own instance (with the validation layer where installed), device, queue,
//! memory allocator, render pass, colour and depth images; begins its pass, clears a band of its
//! own, records vkshade's draws, clears a square of its own on top, ends the pass, copies the
//! image out, submits, waits, and writes a PNG. vkshade creates no device and submits nothing
//! per frame here: it only uploads the scene's meshes once, in `prepare_for`.
//!
//! `cargo run --release --example embed_ash -- [SCENE] [-o OUT.png]` (default
//! `scenes/attenuation.toml`, `embed_ash.png`). Exits 1 if the validation layer said anything.

use std::ffi::c_void;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use vkshade::ash::{self, vk};
use vkshade::gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

mod support;

/// Validation messages seen (warnings and errors).
static MESSAGES: AtomicUsize = AtomicUsize::new(0);

unsafe extern "system" fn on_message(
    _severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    _user: *mut c_void,
) -> vk::Bool32 {
    let message = unsafe { (*data).message_as_c_str() }.map(|m| m.to_string_lossy().into_owned()).unwrap_or_default();
    eprintln!("validation: {message}");
    MESSAGES.fetch_add(1, Ordering::SeqCst);
    vk::FALSE
}

fn main() -> Result<(), support::Error> {
    let mut args = std::env::args().skip(1);
    let (mut scene_path, mut out) = ("scenes/attenuation.toml".to_string(), "embed_ash.png".to_string());
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-o" => out = args.next().ok_or("-o needs a file")?,
            _ => scene_path = arg,
        }
    }
    let scene = vkshade::scene::from_path(scene_path.as_ref())?;
    let (width, height) = (scene.output.width, scene.output.height);

    // --- The application's own Vulkan ---
    let entry = unsafe { ash::Entry::load()? };
    let layer = c"VK_LAYER_KHRONOS_validation";
    let validated = unsafe { entry.enumerate_instance_layer_properties()? }.iter().any(|l| l.layer_name_as_c_str() == Ok(layer));
    let api_version = vk::API_VERSION_1_1;
    let app = vk::ApplicationInfo::default().application_name(c"embed_ash").api_version(api_version);
    let (layers, extensions) = ([layer.as_ptr()], [ash::ext::debug_utils::NAME.as_ptr()]);
    // Synchronisation validation too: hazards between the application's commands and vkshade's.
    let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
    let mut info = vk::InstanceCreateInfo::default().application_info(&app);
    if validated {
        info = info.enabled_layer_names(&layers).enabled_extension_names(&extensions).push_next(&mut features);
    }
    let instance = unsafe { entry.create_instance(&info, None)? };
    let debug = ash::ext::debug_utils::Instance::new(&entry, &instance);
    let messenger = validated
        .then(|| {
            let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
                .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
                .message_type(vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE)
                .pfn_user_callback(Some(on_message));
            unsafe { debug.create_debug_utils_messenger(&info, None) }
        })
        .transpose()?;

    let physical = unsafe { instance.enumerate_physical_devices()? }[0];
    let family = unsafe { instance.get_physical_device_queue_family_properties(physical) }
        .iter()
        .position(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS))
        .ok_or("no graphics queue")? as u32;
    let geometry_shader = unsafe { instance.get_physical_device_features(physical) }.geometry_shader == vk::TRUE;
    let features = vk::PhysicalDeviceFeatures::default().geometry_shader(geometry_shader);
    let queues = [vk::DeviceQueueCreateInfo::default().queue_family_index(family).queue_priorities(&[1.0])];
    let device = unsafe {
        instance.create_device(physical, &vk::DeviceCreateInfo::default().queue_create_infos(&queues).enabled_features(&features), None)?
    };
    let queue = unsafe { device.get_device_queue(family, 0) };
    let allocator = Arc::new(Mutex::new(Allocator::new(&AllocatorCreateDesc {
        instance: instance.clone(),
        device: device.clone(),
        physical_device: physical,
        debug_settings: Default::default(),
        buffer_device_address: false,
        allocation_sizes: Default::default(),
    })?));

    // Its render pass, images and readback buffer (examples/support), as any application has.
    let render_pass = support::render_pass(&device)?;
    let images = support::FrameImages::new(&device, &allocator, render_pass, width, height)?;

    // --- vkshade on the application's device, drawing into its pass ---
    let raw = vkshade::RawVulkan::new(instance.clone(), api_version, physical, device.clone(), family, queue)
        .with_allocator(Arc::clone(&allocator))
        .with_features(geometry_shader, false);
    // SAFETY: every handle above is valid and outlives the renderer and the drawable, and
    // nothing else submits to the queue while vkshade uploads in prepare_for.
    let mut renderer = unsafe { vkshade::Renderer::from_raw(raw, vkshade::Options::default())? };
    // SAFETY: subpass 0 of `render_pass` has these attachments at 1 sample; the pass is
    // destroyed after the renderer.
    let target = unsafe { vkshade::Target::render_pass(render_pass, 0, support::COLOR) }.with_depth(support::DEPTH);
    let drawable = renderer.prepare_for(&scene, &target)?;

    // --- One frame: the application's commands around vkshade's draws ---
    let (pool, frames) = support::command_buffers(&device, family, 1)?;
    let (cmd, fence) = frames[0];
    let extent = images.extent;
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent };
    let clear = |r: f32, g: f32, b: f32| vk::ClearValue { color: vk::ClearColorValue { float32: [r, g, b, 1.0] } };
    let clears = [clear(0.05, 0.05, 0.15), vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } }];
    let rect = |x: u32, y: u32, w: u32, h: u32| vk::ClearRect {
        rect: vk::Rect2D { offset: vk::Offset2D { x: x as i32, y: y as i32 }, extent: vk::Extent2D { width: w, height: h } },
        base_array_layer: 0,
        layer_count: 1,
    };
    let colour_clear = |value| [vk::ClearAttachment { aspect_mask: vk::ImageAspectFlags::COLOR, color_attachment: 0, clear_value: value }];
    unsafe {
        device.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default())?;
        let begin = vk::RenderPassBeginInfo::default().render_pass(render_pass).framebuffer(images.framebuffer).render_area(area).clear_values(&clears);
        device.cmd_begin_render_pass(cmd, &begin, vk::SubpassContents::INLINE);
        // The application's own work before: a band along the top (vkshade draws over it).
        device.cmd_clear_attachments(cmd, &colour_clear(clear(0.2, 0.2, 0.2)), &[rect(0, 0, width, height / 8)]);
        drawable.record(cmd, 0, area);
        // ... and after: a square in the corner, over vkshade's draws.
        device.cmd_clear_attachments(cmd, &colour_clear(clear(1.0, 0.5, 0.0)), &[rect(8, 8, 32, 32)]);
        device.cmd_end_render_pass(cmd);
        images.record_copy(&device, cmd);
        device.end_command_buffer(cmd)?;
        device.reset_fences(&[fence])?;
        let buffers = [cmd];
        device.queue_submit(queue, &[vk::SubmitInfo::default().command_buffers(&buffers)], fence)?;
        device.wait_for_fences(&[fence], true, u64::MAX)?;
    }
    support::save_png(&out, images.pixels(), extent)?;
    println!("{out}: {width}x{height}, {} objects drawn by vkshade into the application's render pass", drawable.plan().objects.len());

    // --- vkshade's resources go first, then the application's ---
    drop(drawable);
    drop(renderer);
    images.destroy(&device, &allocator)?;
    unsafe {
        device.destroy_fence(fence, None);
        device.destroy_command_pool(pool, None);
        device.destroy_render_pass(render_pass, None);
    }
    drop(Arc::try_unwrap(allocator).map_err(|_| "the allocator is still shared")?);
    unsafe {
        device.destroy_device(None);
        if let Some(messenger) = messenger {
            debug.destroy_debug_utils_messenger(messenger, None);
        }
        instance.destroy_instance(None);
    }
    match MESSAGES.load(Ordering::SeqCst) {
        0 => Ok(()),
        n => Err(format!("the validation layer reported {n} message(s)").into()),
    }
}
