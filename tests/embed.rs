//! vkshade inside someone else's Vulkan: the examples run (validation on and fatal) and match
//! the library's own render; an ash program written from the crate's documentation records
//! vkshade into its own dynamic-rendering pass with two frames in flight; what a prepared scene
//! cannot follow is refused; a scene built in code is validated like a file.

#[path = "embed/app.rs"]
mod app;
#[path = "embed/target.rs"]
mod target;
use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use vkshade::ash::vk;
use vkshade::glam::{DQuat, DVec3};
use vkshade::gpu_allocator::vulkan::{AllocationCreateDesc, AllocationScheme};
use vkshade::gpu_allocator::MemoryLocation;
use app::{App, COLOUR, DEPTH};
use vkshade::{Error, Frame, RawVulkan, Renderer, Scene, Target};

/// An example built by `cargo test` (next to this test's own binary).
fn example(name: &str) -> Command {
    let exe = std::env::current_exe().unwrap();
    let path = exe.parent().unwrap().parent().unwrap().join("examples").join(name);
    assert!(path.exists(), "{} is not built: `cargo test` builds the examples, `cargo test --test embed` alone does not (cargo build --release --examples)", path.display());
    let mut command = Command::new(path);
    command.current_dir(env!("CARGO_MANIFEST_DIR"));
    command
}

fn scene(path: &str) -> Scene {
    vkshade::scene::from_path(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap()
}

fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let image = image::open(path).unwrap().to_rgba8();
    (image.width(), image.height(), image.into_raw())
}

/// The largest difference (8-bit steps) over the pixels `frame` covers fully, outside
/// `skip` (x, y, width, height: where the application drew over them), and how many there are.
fn lit_difference(frame: &Frame, pixels: &[u8], skip: [u32; 4]) -> (u8, usize) {
    let (mut worst, mut count) = (0u8, 0usize);
    for y in 0..frame.height() {
        for x in 0..frame.width() {
            let inside = x >= skip[0] && x < skip[0] + skip[2] && y >= skip[1] && y < skip[1] + skip[3];
            let expected = frame.pixel(x, y).unwrap();
            if inside || expected[3] < 255 {
                continue;
            }
            let i = 4 * (y * frame.width() + x) as usize;
            count += 1;
            worst = worst.max((0..3).map(|c| expected[c].abs_diff(pixels[i + c])).max().unwrap());
        }
    }
    (worst, count)
}

fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn embed_ash_records_vkshade_into_its_own_pass_validation_clean_and_as_vkshade_renders() {
    let Some(mut renderer) = common::renderer() else { return };
    let dir = tempdir();
    let png = dir.path().join("embed.png");
    let out = example("embed_ash").arg("scenes/attenuation.toml").arg("-o").arg(&png).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "embed_ash failed: {stderr}");
    assert!(!stderr.contains("validation"), "{stderr}");
    let (width, height, pixels) = read_png(&png);
    let frame = renderer.render(&scene("scenes/attenuation.toml")).unwrap();
    assert_eq!((width, height), (frame.width(), frame.height()));
    // The application's own commands: a band along the top, a square in the corner.
    assert_eq!(&pixels[..4], &[51, 51, 51, 255], "the application's band");
    let corner = 4 * (20 * width + 20) as usize;
    assert_eq!(&pixels[corner..corner + 4], &[255, 128, 0, 255], "the application's square, drawn after vkshade's");
    let (worst, lit) = lit_difference(&frame, &pixels, [0, 0, width, height / 8]);
    assert!(lit > 50_000, "{lit} lit pixels");
    assert_eq!(worst, 0, "the lit objects differ from vkshade render by up to {worst} steps");
}

#[test]
fn turntable_frames_in_flight_match_a_render_at_each_camera() {
    let Some(mut renderer) = common::renderer() else { return };
    let dir = tempdir();
    let count = 6;
    let out = example("turntable").arg("-o").arg(dir.path()).args(["--frames", &count.to_string()]).output().unwrap();
    assert!(out.status.success(), "turntable failed: {}", String::from_utf8_lossy(&out.stderr));
    let mut scene = scene("scenes/attenuation.toml");
    let (centre, orbit) = (scene.camera.target, scene.camera.eye - scene.camera.target);
    for n in 0..count {
        let turn = DQuat::from_axis_angle(DVec3::Y, std::f64::consts::TAU * n as f64 / count as f64);
        scene.camera.eye = centre + turn * orbit;
        let frame = renderer.render(&scene).unwrap();
        let (_, _, pixels) = read_png(&dir.path().join(format!("frame_{n:03}.png")));
        let (worst, lit) = lit_difference(&frame, &pixels, [0; 4]);
        assert!(lit > 10_000, "frame {n}: {lit} lit pixels");
        assert_eq!(worst, 0, "frame {n} differs by up to {worst} steps: a frame read another's uniforms");
    }
}

#[test]
fn render_to_memory_prints_its_frame() {
    if common::renderer().is_none() {
        return;
    }
    let out = example("render_to_memory").output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.starts_with("256x240 RGBA8, 245760 bytes"), "{stdout}");
}


/// Written from the crate's documentation: `Renderer::from_raw` on the application's device,
/// `prepare_for` a `Target::dynamic` with two frames in flight, `update` of frame 1 while frame
/// 0 is recorded, `record` inside `vkCmdBeginRendering`, both frames in one submission.
#[test]
fn an_ash_program_records_two_frames_in_flight_into_dynamic_rendering() {
    let Some(mut reference) = common::renderer() else { return };
    let app = App::new();
    let scene = scene("scenes/spot_inner_outer.toml");
    let first = reference.render(&scene).unwrap();
    let mut moved = scene.clone();
    moved.camera.eye += DVec3::new(1.5, 0.5, 0.0);
    let second = reference.render(&moved).unwrap();

    // SAFETY: the app's handles outlive the renderer (dropped before the app).
    let mut renderer = unsafe { Renderer::from_raw(app.raw().with_features(false, true), Default::default()) }.unwrap();
    let target = Target::dynamic(COLOUR).with_depth(DEPTH).with_frames_in_flight(2);
    let mut drawable = renderer.prepare_for(&scene, &target).unwrap();
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: vk::Extent2D { width: first.width(), height: first.height() } };
    drawable.update(1, &moved, area.extent).unwrap();
    // SAFETY: recording, inside dynamic rendering of the target's formats; the drawable outlives the frames.
    let frames = app.draw_frames(&renderer, (first.width(), first.height()), 2, |cmd, frame| unsafe { drawable.record(cmd, frame, area) });
    for (frame, (expected, pixels)) in [&first, &second].into_iter().zip(&frames).enumerate() {
        let (worst, lit) = lit_difference(expected, pixels, [0; 4]);
        assert!(lit > 10_000, "frame {frame}: {lit} lit pixels");
        assert_eq!(worst, 0, "frame {frame} differs from the library's render by up to {worst} steps");
    }
    drop(drawable);
    drop(renderer);
    app.assert_validation_clean();
}

/// docs/engine.md's own fragment stage: lighting.glsl included by an engine's shader, made into
/// a pipeline of the engine's with vkshade's set layout and an object's specialisation, drawing
/// the engine's copy of the object's mesh with the object's descriptor set.
#[test]
fn an_engines_own_shader_includes_lighting_glsl_and_shades_with_vkshades_uniforms() {
    mod shaders {
        include!(concat!(env!("OUT_DIR"), "/example_shaders.rs"));
    }
    let Some(mut reference) = common::renderer() else { return };
    let app = App::new();
    let scene = common::scene(
        "format = 1\n[output]\nwidth = 160\nheight = 120\n[camera]\neye = [0.0, 0.5, 3.0]\ntarget = [0.0, 0.0, 0.0]\n\
         [[lights]]\ntype = \"point\"\nposition = [2.0, 2.0, 3.0]\n[[objects]]\nmesh = \"sphere\"\nsegments = 48\nmaterial = \"pearl\"\n",
    );
    let expected = reference.render(&scene).unwrap();
    // SAFETY: as above.
    let mut renderer = unsafe { Renderer::from_raw(app.raw().with_features(false, true), Default::default()) }.unwrap();
    let drawable = renderer.prepare_for(&scene, &Target::dynamic(COLOUR).with_depth(DEPTH)).unwrap();
    let device = &app.device;

    // The engine's pipeline: vkshade's vertex stage, its own fragment stage, vkshade's layout.
    let module = |code: &[u32]| unsafe { device.create_shader_module(&vk::ShaderModuleCreateInfo::default().code(code), None) }.unwrap();
    let (vertex, fragment) = (module(vkshade::vk::shaders::PHONG_VERT), module(shaders::STRIPES_FRAG));
    let mut constants = drawable.plan().specialization(0).unwrap();
    constants[11] = 1; // VERTEX_COLOUR: gSurface counts
    let entries: Vec<_> = (0..constants.len() as u32).map(|i| vk::SpecializationMapEntry { constant_id: i, offset: 4 * i, size: 4 }).collect();
    let data: Vec<u8> = constants.iter().flat_map(|c| c.to_ne_bytes()).collect();
    let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(&data);
    let stages = [
        vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::VERTEX).module(vertex).name(c"main").specialization_info(&specialization),
        vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::FRAGMENT).module(fragment).name(c"main").specialization_info(&specialization),
    ];
    let bindings = [
        vk::VertexInputBindingDescription { binding: 0, stride: 24, input_rate: vk::VertexInputRate::VERTEX },
        vk::VertexInputBindingDescription { binding: 1, stride: 0, input_rate: vk::VertexInputRate::VERTEX },
    ];
    let float3 = vk::Format::R32G32B32_SFLOAT;
    let attributes = [
        vk::VertexInputAttributeDescription { location: 0, binding: 0, format: float3, offset: 0 },
        vk::VertexInputAttributeDescription { location: 1, binding: 0, format: float3, offset: 12 },
        vk::VertexInputAttributeDescription { location: 2, binding: 1, format: float3, offset: 0 },
    ];
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default().vertex_binding_descriptions(&bindings).vertex_attribute_descriptions(&attributes);
    let assembly = vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
    let raster = vk::PipelineRasterizationStateCreateInfo::default().cull_mode(vk::CullModeFlags::BACK).front_face(vk::FrontFace::COUNTER_CLOCKWISE).line_width(1.0);
    let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
    let depth = vk::PipelineDepthStencilStateCreateInfo::default().depth_test_enable(true).depth_write_enable(true).depth_compare_op(vk::CompareOp::GREATER);
    let blend_attachments = [vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA)];
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
    let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    let formats = [COLOUR];
    let mut rendering = vk::PipelineRenderingCreateInfo::default().color_attachment_formats(&formats).depth_attachment_format(DEPTH);
    let layout = drawable.pipeline_layouts().0;
    let info = vk::GraphicsPipelineCreateInfo::default()
        .stages(&stages)
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&assembly)
        .viewport_state(&viewport)
        .rasterization_state(&raster)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(layout)
        .push_next(&mut rendering);
    let pipeline = unsafe { device.create_graphics_pipelines(vk::PipelineCache::null(), &[info], None) }.unwrap()[0];

    // The engine's own copy of the object's mesh, in host-visible buffers.
    let mesh = scene.objects[0].mesh();
    let vertices: Vec<[f32; 6]> = mesh.positions.iter().zip(&mesh.normals).map(|(p, n)| [p[0], p[1], p[2], n[0], n[1], n[2]]).collect();
    let allocator = renderer.device().allocator_handle();
    let mut allocations = Vec::new();
    let mut buffer = |bytes: &[u8], usage| {
        let buffer = unsafe { device.create_buffer(&vk::BufferCreateInfo::default().size(bytes.len() as u64).usage(usage), None) }.unwrap();
        let requirements = unsafe { device.get_buffer_memory_requirements(buffer) };
        let desc = AllocationCreateDesc { name: "mesh", requirements, location: MemoryLocation::CpuToGpu, linear: true, allocation_scheme: AllocationScheme::GpuAllocatorManaged };
        let mut allocation = allocator.lock().unwrap().allocate(&desc).unwrap();
        allocation.mapped_slice_mut().unwrap()[..bytes.len()].copy_from_slice(bytes);
        unsafe { device.bind_buffer_memory(buffer, allocation.memory(), allocation.offset()) }.unwrap();
        allocations.push(allocation);
        buffer
    };
    let vertex_buffer = buffer(bytemuck::cast_slice(&vertices), vk::BufferUsageFlags::VERTEX_BUFFER);
    let white = buffer(bytemuck::cast_slice(&[[1.0f32; 3]]), vk::BufferUsageFlags::VERTEX_BUFFER);
    let index_buffer = buffer(bytemuck::cast_slice(&mesh.indices), vk::BufferUsageFlags::INDEX_BUFFER);
    let set = drawable.descriptor_set(0, 0).unwrap();
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: vk::Extent2D { width: expected.width(), height: expected.height() } };
    let frames = app.draw_frames(&renderer, (expected.width(), expected.height()), 1, |cmd, _| unsafe {
        let viewport = vk::Viewport { x: 0.0, y: 0.0, width: area.extent.width as f32, height: area.extent.height as f32, min_depth: 0.0, max_depth: 1.0 };
        device.cmd_set_viewport(cmd, 0, &[viewport]);
        device.cmd_set_scissor(cmd, 0, &[area]);
        device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline);
        device.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout, 0, &[set], &[]);
        device.cmd_bind_vertex_buffers(cmd, 0, &[vertex_buffer, white], &[0, 0]);
        device.cmd_bind_index_buffer(cmd, index_buffer, 0, vk::IndexType::UINT32);
        device.cmd_draw_indexed(cmd, mesh.indices.len() as u32, 1, 0, 0, 0);
    });
    // Where the stripe is 1 the engine's shading is vkshade's; where it is 0.5 it is darker
    // (ambient and diffuse halved; the highlight kept).
    let (mut same, mut darker, mut brighter) = (0, 0, 0);
    for (got, want) in frames[0].chunks_exact(4).zip(expected_pixels(&expected).chunks_exact(4)) {
        if want[3] < 255 || got[3] < 255 {
            continue;
        }
        let differences: Vec<i32> = (0..3).map(|c| got[c] as i32 - want[c] as i32).collect();
        match differences.iter().copied().max().unwrap() {
            d if d > 1 => brighter += 1,
            _ if differences.iter().all(|d| d.abs() <= 1) => same += 1,
            _ => darker += 1,
        }
    }
    assert_eq!(brighter, 0, "{brighter} pixels brighter than vkshade's own shading");
    assert!(same > 2000 && darker > 2000, "{same} pixels as vkshade shades them, {darker} darker: the stripes did not show");
    unsafe {
        device.destroy_pipeline(pipeline, None);
        device.destroy_shader_module(vertex, None);
        device.destroy_shader_module(fragment, None);
        for b in [vertex_buffer, white, index_buffer] {
            device.destroy_buffer(b, None);
        }
    }
    for allocation in allocations {
        allocator.lock().unwrap().free(allocation).unwrap();
    }
    drop((allocator, drawable, renderer));
    app.assert_validation_clean();
}

fn expected_pixels(frame: &Frame) -> Vec<u8> {
    (0..frame.height()).flat_map(|y| (0..frame.width()).flat_map(move |x| frame.pixel(x, y).unwrap())).collect()
}

#[test]
fn the_callers_vulkan_is_checked_for_what_vkshade_needs() {
    if common::renderer().is_none() {
        return;
    }
    let app = App::new();
    let unsupported = |raw: RawVulkan, needle: &str| match unsafe { Renderer::from_raw(raw, Default::default()) } {
        Err(Error::Unsupported { what, .. }) => assert!(what.contains(needle), "{what}"),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("accepted, expected a refusal naming {needle}"),
    };
    let mut old = app.raw();
    old.api_version = vk::API_VERSION_1_0;
    unsupported(old, "Vulkan 1.1");
    let mut family = app.raw();
    family.queue_family = 99;
    unsupported(family, "queue family 99");
    // Without dynamic rendering said to be on, a dynamic target is refused at prepare.
    let mut renderer = unsafe { Renderer::from_raw(app.raw(), Default::default()) }.unwrap();
    let scene = scene("scenes/spot_inner_outer.toml");
    match renderer.prepare_for(&scene, &Target::dynamic(vk::Format::R8G8B8A8_UNORM).with_depth(vk::Format::D32_SFLOAT)) {
        Err(Error::Unsupported { what, .. }) => assert!(what.contains("dynamicRendering"), "{what}"),
        other => panic!("expected a refusal, got {:?}", other.err()),
    }
    drop(renderer);
    // The caller's pipeline cache and render pass are used and outlive the renderer: had vkshade
    // destroyed either, using them below would be a validation error. (lavapipe keeps its
    // pipelines in Mesa's disk cache, so the VkPipelineCache's data stays its 32-byte header.)
    let cache = unsafe { app.device.create_pipeline_cache(&vk::PipelineCacheCreateInfo::default(), None) }.unwrap();
    let pass = render_pass(&app.device);
    let mut renderer = unsafe { Renderer::from_raw(app.raw().with_pipeline_cache(cache), Default::default()) }.unwrap();
    drop(renderer.prepare_for(&scene, &unsafe { Target::render_pass(pass, 0, COLOUR) }.with_depth(DEPTH)).unwrap());
    drop(renderer);
    assert!(unsafe { app.device.get_pipeline_cache_data(cache) }.unwrap().len() >= 32);
    unsafe {
        app.device.destroy_pipeline_cache(cache, None);
        app.device.destroy_render_pass(pass, None);
    }
    app.assert_validation_clean();
}

/// A render pass of one colour and one depth attachment, for pipelines to be made against.
fn render_pass(device: &vkshade::ash::Device) -> vk::RenderPass {
    render_pass_with(device, vk::SampleCountFlags::TYPE_1)
}

/// The same at `samples` samples per pixel.
fn render_pass_with(device: &vkshade::ash::Device, samples: vk::SampleCountFlags) -> vk::RenderPass {
    let attachment = |format, layout| {
        vk::AttachmentDescription::default()
            .format(format)
            .samples(samples)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .final_layout(layout)
    };
    let attachments = [attachment(COLOUR, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL), attachment(DEPTH, vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL)];
    let colour = [vk::AttachmentReference { attachment: 0, layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL }];
    let depth = vk::AttachmentReference { attachment: 1, layout: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL };
    let subpasses = [vk::SubpassDescription::default().color_attachments(&colour).depth_stencil_attachment(&depth)];
    unsafe { device.create_render_pass(&vk::RenderPassCreateInfo::default().attachments(&attachments).subpasses(&subpasses), None) }.unwrap()
}

/// A drawable's uniform blocks and descriptor sets are its objects' only: an index past them is
/// refused (before, a write landed in another frame's blocks, possibly in flight), and nothing
/// is written.
#[test]
fn a_drawables_blocks_and_sets_are_only_its_objects() {
    if common::renderer().is_none() {
        return;
    }
    let app = App::new();
    let scene = scene("scenes/multiple_lights.toml");
    let objects = scene.objects.len();
    let pass = render_pass(&app.device);
    let mut renderer = unsafe { Renderer::from_raw(app.raw(), Default::default()) }.unwrap();
    let mut drawable = renderer.prepare_for(&scene, &unsafe { Target::render_pass(pass, 0, COLOUR) }.with_depth(DEPTH).with_frames_in_flight(2)).unwrap();
    assert!(drawable.descriptor_set(1, objects - 1).is_ok());
    let last = drawable.uniform_ranges(3, objects - 1).unwrap();
    assert_eq!(last, drawable.uniform_ranges(1, objects - 1).unwrap(), "frames wrap around the frames in flight");
    let refused = |result: vkshade::Result<()>| match result {
        Err(Error::InvalidArgument { message }) => assert!(message.contains(&format!("the prepared scene has {objects} objects")), "{message}"),
        other => panic!("expected Error::InvalidArgument, got {other:?}"),
    };
    refused(drawable.descriptor_set(0, objects).map(drop));
    refused(drawable.uniform_ranges(0, usize::MAX).map(drop));
    refused(drawable.write_blocks(1, objects, None, None));
    // A scene block's light count is what the uniform pipeline loops to over uLight[7]: past
    // 7 (or below 0) it is refused, not read past the buffer on the GPU.
    for lights in [8, -1, i32::MAX] {
        let block = vkshade::render::gpu::SceneBlock { num_lights: lights, ..Default::default() };
        match drawable.write_blocks(0, 0, Some(&block), None) {
            Err(Error::InvalidArgument { message }) => assert!(message.contains(&format!("num_lights = {lights}: a scene block holds 0 to 7 lights")), "{message}"),
            other => panic!("num_lights = {lights}: expected Error::InvalidArgument, got {other:?}"),
        }
    }
    let block = vkshade::render::gpu::SceneBlock { num_lights: 7, ..Default::default() };
    drawable.write_blocks(0, 0, Some(&block), None).unwrap();
    // The plan's per-object answers, past its objects.
    let plan = drawable.plan();
    assert!(plan.specialization(objects - 1).is_ok() && plan.stages(objects - 1).is_ok() && plan.vertex_normals(objects - 1).is_ok());
    for result in [plan.specialization(objects).map(drop), plan.stages(usize::MAX).map(drop), plan.vertex_normals(objects).map(drop)] {
        assert!(matches!(&result, Err(Error::InvalidArgument { message }) if message.contains(&format!("the plan has {objects} objects"))), "{result:?}");
    }
    drop((drawable, renderer));
    unsafe { app.device.destroy_render_pass(pass, None) };
    app.assert_validation_clean();
}

/// What a caller can pass that would overflow or exhaust memory is refused with a typed error
/// before anything is built: frames in flight past the most, a mesh of u32::MAX segments from
/// code (planned or prepared).
#[test]
fn what_would_overflow_is_refused_before_anything_is_built() {
    if common::renderer().is_none() {
        return;
    }
    let app = App::new();
    let scene = scene("scenes/multiple_lights.toml");
    let pass = render_pass(&app.device);
    let mut renderer = unsafe { Renderer::from_raw(app.raw(), Default::default()) }.unwrap();
    for frames in [0, vkshade::render::MAX_FRAMES_IN_FLIGHT + 1, usize::MAX] {
        let target = unsafe { Target::render_pass(pass, 0, COLOUR) }.with_depth(DEPTH).with_frames_in_flight(frames);
        match renderer.prepare_for(&scene, &target) {
            Err(Error::InvalidArgument { message }) => assert!(message.contains(&format!("{frames} frames in flight: a target has 1 to 16")), "{message}"),
            other => panic!("{frames} frames in flight: expected Error::InvalidArgument, got {:?}", other.err()),
        }
    }
    let mut huge = scene.clone();
    huge.objects[0].segments = u32::MAX;
    match renderer.plan(&huge) {
        Err(Error::Invalid { field, .. }) => assert_eq!(field, "objects[0].segments"),
        other => panic!("expected Error::Invalid, got {other:?}"),
    }
    assert!(matches!(renderer.prepare_for(&huge, &unsafe { Target::render_pass(pass, 0, COLOUR) }.with_depth(DEPTH)), Err(Error::Invalid { .. })));
    drop(renderer);
    unsafe { app.device.destroy_render_pass(pass, None) };
    app.assert_validation_clean();
}

/// A multisampled pass of the caller's: the pipelines are made at the target's sample count
/// (the validation layer checks it against the subpass's attachments), and a sample count the
/// device does not offer is refused.
#[test]
fn a_multisampled_target_gets_pipelines_of_its_sample_count() {
    if common::renderer().is_none() {
        return;
    }
    let app = App::new();
    let scene = scene("scenes/attenuation.toml");
    let pass = render_pass_with(&app.device, vk::SampleCountFlags::TYPE_4);
    let mut renderer = unsafe { Renderer::from_raw(app.raw(), Default::default()) }.unwrap();
    let drawable = renderer.prepare_for(&scene, &unsafe { Target::render_pass(pass, 0, COLOUR) }.with_depth(DEPTH).with_samples(4)).unwrap();
    assert_eq!(drawable.plan().samples, 4);
    // SAFETY: each is refused before a pipeline is made for it: none is drawn into `pass`.
    for (target, needle) in [
        (unsafe { Target::render_pass(pass, 0, COLOUR) }.with_depth(DEPTH).with_samples(3), "3 samples per pixel"),
        (unsafe { Target::render_pass(pass, 0, DEPTH) }.with_depth(DEPTH).with_samples(4), "D32_SFLOAT as a colour attachment"),
        (unsafe { Target::render_pass(pass, 0, COLOUR) }.with_depth(COLOUR).with_samples(4), "R8G8B8A8_UNORM as a depth attachment"),
        (unsafe { Target::render_pass(pass, 0, COLOUR) }.with_samples(4), "needs a depth attachment"),
    ] {
        match renderer.prepare_for(&scene, &target) {
            Err(Error::Unsupported { what, .. }) => assert!(what.contains(needle), "{what}"),
            other => panic!("expected a refusal naming {needle}, got {:?}", other.err()),
        }
    }
    drop((drawable, renderer));
    unsafe { app.device.destroy_render_pass(pass, None) };
    app.assert_validation_clean();
}

#[test]
fn an_update_the_prepared_pipelines_cannot_follow_is_refused_and_one_they_can_is_drawn() {
    let Some(mut renderer) = common::renderer() else { return };
    let scene = scene("scenes/attenuation.toml");
    let mut prepared = renderer.prepare(&scene).unwrap();
    // Lights and materials change: the same pipelines draw it, as a fresh render does.
    let mut changed = scene.clone();
    changed.lights[0].diffuse *= 0.5;
    changed.objects[1].material.shininess *= 2.0;
    changed.objects[2].translation.x += 0.25;
    prepared.update(&changed).unwrap();
    assert_eq!(prepared.draw().unwrap().pixels(), renderer.render(&changed).unwrap().pixels());
    // Another mesh, or a light that no longer reaches an object, is not what was prepared.
    let mut finer = scene.clone();
    finer.objects[1].segments *= 2;
    let refused = |result: vkshade::Result<()>| match result {
        Err(Error::Changed { what }) => what,
        other => panic!("expected Error::Changed, got {other:?}"),
    };
    assert!(refused(prepared.update(&finer)).contains("object 1's mesh"));
    let mut darker = scene.clone();
    darker.lights.iter_mut().for_each(|l| {
        l.diffuse = DVec3::ZERO;
        l.specular = DVec3::ZERO;
        l.ambient = DVec3::ZERO;
    });
    assert!(refused(prepared.update(&darker)).contains("lit by lights"));
    // After a refusal the last accepted scene is still the one drawn.
    assert_eq!(prepared.draw().unwrap().pixels(), renderer.render(&changed).unwrap().pixels());
}

#[test]
fn a_scene_built_in_code_is_validated_by_the_files_rules() {
    for entry in std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")).unwrap() {
        let path: PathBuf = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            vkshade::scene::from_path(&path).unwrap().validate().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
    let base = scene("scenes/spot_inner_outer.toml");
    let broken = |change: &dyn Fn(&mut Scene), field: &str, needle: &str| {
        let mut scene = base.clone();
        change(&mut scene);
        match scene.validate() {
            Err(Error::Invalid { field: f, message }) => {
                assert_eq!(f, field, "{message}");
                assert!(message.contains(needle), "{message}");
            }
            other => panic!("{field}: expected Error::Invalid, got {other:?}"),
        }
    };
    broken(&|s| s.lights[1].attenuation = DVec3::ZERO, "lights[1].attenuation", "must not all be zero");
    broken(&|s| s.objects[0].material.shininess = -1.0, "objects[0].material.shininess", ">= 0");
    broken(&|s| s.objects[0].scale = DVec3::new(1.0, 0.0, 1.0), "objects[0].scale", "non-zero");
    broken(&|s| s.camera.fov_y = 1e-9, "camera.fov_y", "finer than f32 resolves");
    broken(&|s| s.camera.target = s.camera.eye, "camera.target", "must differ from eye");
    broken(&|s| s.output.samples = 3, "output.samples", "1, 2, 4 or 8");
    broken(&|s| s.lights[0].diffuse = DVec3::splat(f64::NAN), "lights[0].diffuse", "finite");
    broken(&|s| s.shading.gooch.alpha = 2.0, "shading.gooch.alpha", "[0, 1]");
    // The same rule from a file says where, with the same words.
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/spot_inner_outer.toml")).unwrap();
    let from_file = vkshade::scene::from_str(&text.replacen("inner_angle = 10.0", "inner_angle = 30.0", 1), "s.toml").unwrap_err().to_string();
    let mut scene = base.clone();
    if let vkshade::scene::LightKind::Spot { cone: vkshade::scene::Cone::InnerOuter { inner, .. }, .. } = &mut scene.lights[0].kind {
        *inner = 30.0;
    }
    let from_code = scene.validate().unwrap_err().to_string();
    assert!(from_file.ends_with("inner_angle (30) must not exceed outer_angle (25)"), "{from_file}");
    assert!(from_code.ends_with("inner_angle (30) must not exceed outer_angle (25)"), "{from_code}");
}
