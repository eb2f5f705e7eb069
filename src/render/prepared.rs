//! A scene's GPU resources, made once and drawn as often as wanted: the pipelines its plan
//! names, its attachments, uniforms and geometry, and the readback buffer.
//!
//! `Renderer::render` is `prepare` then [`Prepared::draw`]. Drawing one `Prepared` again costs
//! only the frame itself, which is what timing needs (the study, the stability suite, benches);
//! [`Prepared::record`] puts the render pass into any command buffer.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::geometry::{Geometry, Textured};
use super::{gpu, Frame, Plan, DEPTH_FORMAT};
use crate::error::Result;
use crate::lighting;
use crate::scene::{Mesh, Scene};
use crate::vk::{
    Buffer, Commands, DescriptorPool, DescriptorSetLayout, Device, Framebuffer, GraphicsPipeline, Image, PipelineLayout,
    RenderPass, Timestamps,
};

/// Everything one frame of a scene needs on the device. Field order is drop order; the GPU is
/// idle whenever a `Prepared` can be dropped, since [`Prepared::draw`] waits for its frame.
pub struct Prepared {
    pub plan: Plan,
    /// Wall time spent creating the pipelines this scene needed that were not cached yet: the
    /// driver's shader compile, kept out of frame times.
    pub compile_time: Duration,
    /// A frame's commands: pool, buffer and fence, kept across frames.
    commands: Mutex<Commands>,
    timestamps: Option<Timestamps>,
    /// Where the frame is copied to for the host, unless the target is read in place.
    staging: Option<Buffer>,
    /// Per object, its base colour texture where the plan draws one.
    textures: Vec<Option<Textured>>,
    geometry: Vec<Arc<Geometry>>,
    white: Buffer,
    uniforms: Uniforms,
    target: Target,
    /// Per object, the pipeline it is drawn with.
    pipelines: Vec<Arc<GraphicsPipeline>>,
    pipeline_layout: Arc<PipelineLayout>,
    textured_layout: Arc<PipelineLayout>,
    pass: Arc<RenderPass>,
    clear: [vk::ClearValue; 2],
    device: Arc<Device>,
}

/// What `Prepared::new` needs from the renderer's caches.
pub(super) struct Parts<'a> {
    /// Whether the readback image is linear and host-visible (read in place, no copy).
    pub host_read: bool,
    pub device: &'a Arc<Device>,
    pub set_layout: &'a DescriptorSetLayout,
    pub texture_layout: &'a DescriptorSetLayout,
    pub pipeline_layout: &'a Arc<PipelineLayout>,
    pub textured_layout: &'a Arc<PipelineLayout>,
    pub pass: Arc<RenderPass>,
    pub pipelines: Vec<Arc<GraphicsPipeline>>,
    pub compile_time: Duration,
    pub frame_timeout: Duration,
}

impl Prepared {
    pub(super) fn new(parts: Parts<'_>, scene: &Scene, meshes: &[Arc<Mesh>], plan: Plan) -> Result<Self> {
        let device = parts.device;
        let target = Target::new(device, &parts.pass, &plan, parts.host_read)?;
        let uniforms = Uniforms::new(device, parts.set_layout, scene, &plan)?;
        // Meshes go to device-local memory once, through staging buffers, in one submission;
        // objects drawing the same mesh the same way share its buffers.
        let mut upload = Commands::new(device)?;
        let mut staging = Vec::new();
        let mut uploaded: HashMap<(*const Mesh, bool), Arc<Geometry>> = HashMap::new();
        let mut geometry = Vec::with_capacity(meshes.len());
        for (mesh, object) in meshes.iter().zip(&plan.objects) {
            let shared = match uploaded.entry((Arc::as_ptr(mesh), object.flip_winding)) {
                std::collections::hash_map::Entry::Occupied(made) => Arc::clone(made.get()),
                std::collections::hash_map::Entry::Vacant(slot) => {
                    let made = Geometry::new(device, &upload, &mut staging, mesh, object, plan.vertex_normals())?;
                    Arc::clone(slot.insert(Arc::new(made)))
                }
            };
            geometry.push(shared);
        }
        let textures = scene
            .objects
            .iter()
            .zip(meshes)
            .zip(&plan.objects)
            .map(|((object, mesh), object_plan)| match (&object.texture, object_plan.textured) {
                (Some(texture), true) => Textured::new(device, parts.texture_layout, texture, mesh, &upload, &mut staging).map(Some),
                _ => Ok(None),
            })
            .collect::<Result<Vec<_>>>()?;
        // Binding 1 for meshes without vertex colours: one white, read by every vertex.
        let white = Buffer::device_local(device, "white", vk::BufferUsageFlags::VERTEX_BUFFER, &[[1.0f32; 3]], &upload, &mut staging)?;
        upload.set_timeout(parts.frame_timeout);
        upload.submit_and_wait()?;
        drop(staging);
        let staging = if parts.host_read {
            None
        } else {
            let size = plan.bytes_per_pixel() * plan.width as u64 * plan.height as u64;
            Some(Buffer::new(device, "readback", size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?)
        };
        let bg = scene.output.background.as_vec3();
        let clear = [
            // Alpha 0: a pixel's alpha is then the share of it the objects cover.
            vk::ClearValue { color: vk::ClearColorValue { float32: [bg.x, bg.y, bg.z, 0.0] } },
            // Reversed Z: the far plane (or infinity) is 0.
            vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } },
        ];
        Ok(Prepared {
            plan,
            compile_time: parts.compile_time,
            commands: Mutex::new(upload),
            timestamps: Timestamps::new(device)?,
            staging,
            textures,
            geometry,
            white,
            uniforms,
            target,
            pipelines: parts.pipelines,
            pipeline_layout: Arc::clone(parts.pipeline_layout),
            textured_layout: Arc::clone(parts.textured_layout),
            pass: parts.pass,
            clear,
            device: Arc::clone(device),
        })
    }

    /// Moves the camera to `scene`'s, for the next frame: `scene` must be the prepared one but
    /// for its camera (a sequence's next frame), so nothing else is made or uploaded again.
    pub fn set_camera(&mut self, scene: &Scene) {
        self.uniforms.write_objects(scene);
    }

    /// Records the render pass, begin to end, into `cmd` (outside any render pass). The target
    /// ends ready for a transfer read.
    pub fn record(&self, cmd: vk::CommandBuffer) {
        let extent = self.target.framebuffer.extent;
        let begin = vk::RenderPassBeginInfo::default()
            .render_pass(self.pass.raw)
            .framebuffer(self.target.framebuffer.raw)
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .clear_values(&self.clear);
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: extent.width as f32,
            height: extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: `cmd` is recording (the caller's promise); every handle used is owned by self,
        // which the caller keeps alive until the GPU has finished with the command buffer.
        unsafe {
            let raw = &self.device.raw;
            raw.cmd_begin_render_pass(cmd, &begin, vk::SubpassContents::INLINE);
            raw.cmd_set_viewport(cmd, 0, &[viewport]);
            raw.cmd_set_scissor(cmd, 0, &[vk::Rect2D { offset: vk::Offset2D::default(), extent }]);
            for (i, (geometry, pipeline)) in self.geometry.iter().zip(&self.pipelines).enumerate() {
                raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw);
                let uniforms = self.uniforms.pool.sets[i];
                let colours = geometry.colours.as_ref().unwrap_or(&self.white);
                match &self.textures[i] {
                    Some(textured) => {
                        let (layout, sets) = (self.textured_layout.raw, [uniforms, textured.pool.sets[0]]);
                        raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout, 0, &sets, &[]);
                        let buffers = [geometry.vertices.raw, colours.raw, textured.tex_coords.raw];
                        raw.cmd_bind_vertex_buffers(cmd, 0, &buffers, &[0, 0, 0]);
                    }
                    None => {
                        let layout = self.pipeline_layout.raw;
                        raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout, 0, &[uniforms], &[]);
                        raw.cmd_bind_vertex_buffers(cmd, 0, &[geometry.vertices.raw, colours.raw], &[0, 0]);
                    }
                }
                raw.cmd_bind_index_buffer(cmd, geometry.indices.raw, 0, vk::IndexType::UINT32);
                raw.cmd_draw_indexed(cmd, geometry.count, 1, 0, 0, 0);
            }
            raw.cmd_end_render_pass(cmd);
        }
    }

    /// Renders one frame, waits for it and reads it back, with the GPU time of the render pass.
    pub fn draw(&self) -> Result<Frame> {
        let mut frame = Frame::from_rgba8(0, 0, Vec::new());
        self.draw_into(&mut frame)?;
        Ok(frame)
    }

    /// [`Prepared::draw`] into `frame`, reusing its pixels' allocation where it is the plan's
    /// format: a sequence of frames then allocates (and faults in) host memory once.
    pub fn draw_into(&self, frame: &mut Frame) -> Result<()> {
        let mut commands = self.commands.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        commands.restart()?;
        if let Some(t) = &self.timestamps {
            t.reset(&commands);
            t.write(&commands, 0);
        }
        self.record(commands.buffer);
        if let Some(t) = &self.timestamps {
            t.write(&commands, 1);
        }
        if let Some(staging) = &self.staging {
            commands.copy_image_to_buffer(self.target.readback_image(), staging);
        }
        commands.submit_and_wait()?;
        let len = (self.plan.bytes_per_pixel() * self.plan.width as u64 * self.plan.height as u64) as usize;
        let out = frame.pixels.reuse_as(self.plan.format, len);
        match &self.staging {
            Some(staging) => out.copy_from_slice(staging.mapped()),
            None => self.target.readback_image().read_rows(self.plan.bytes_per_pixel() as usize, out),
        }
        frame.width = self.plan.width;
        frame.height = self.plan.height;
        frame.color = self.plan.color;
        frame.gpu_time = self.timestamps.as_ref().map(|t| t.elapsed()).transpose()?;
        Ok(())
    }
}

/// The attachments of one frame and their framebuffer. Field order is drop order.
struct Target {
    framebuffer: Framebuffer,
    /// The single-sample image the colour attachment resolves into, with MSAA.
    resolve: Option<Image>,
    _depth: Option<Image>,
    color: Image,
}

impl Target {
    /// `host_read`: the image read back (colour, or with MSAA the resolve target) is linear and
    /// host-visible, read in place; otherwise a copy source.
    fn new(device: &Arc<Device>, pass: &RenderPass, plan: &Plan, host_read: bool) -> Result<Self> {
        let extent = vk::Extent2D { width: plan.width, height: plan.height };
        let (format, samples, msaa) = (plan.color_format(), plan.sample_count(), plan.samples > 1);
        let readback = |name: &str| {
            let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
            if host_read {
                Image::host_readable(device, name, extent, format, usage)
            } else {
                Image::new(device, name, extent, format, vk::SampleCountFlags::TYPE_1, usage)
            }
        };
        // Multisampled images never leave the pass: transient.
        let color = if msaa {
            let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT;
            Image::new(device, "colour", extent, format, samples, usage)?
        } else {
            readback("colour")?
        };
        let depth_usage = vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT;
        let depth = plan.depth.then(|| Image::new(device, "depth", extent, DEPTH_FORMAT, samples, depth_usage)).transpose()?;
        let resolve = if msaa { Some(readback("resolve")?) } else { None };
        let mut attachments = vec![&color];
        attachments.extend(depth.as_ref());
        attachments.extend(resolve.as_ref());
        let framebuffer = Framebuffer::new(device, pass, &attachments)?;
        Ok(Target { framebuffer, resolve, _depth: depth, color })
    }

    /// What is read back: the colour image, or with MSAA the resolve target.
    fn readback_image(&self) -> &Image {
        self.resolve.as_ref().unwrap_or(&self.color)
    }
}

/// Per object, a scene block (the lights in the object's lighting frame) and an object block,
/// each at an aligned stride, and a descriptor set pointing at both.
struct Uniforms {
    pool: DescriptorPool,
    objects: Buffer,
    object_stride: u64,
    /// Per object, the scene's lights in its slot order.
    slots: Vec<Vec<usize>>,
    _scenes: Buffer,
}

impl Uniforms {
    fn new(device: &Arc<Device>, layout: &DescriptorSetLayout, scene: &Scene, plan: &Plan) -> Result<Self> {
        let lights = lighting::SceneUniforms::from_scene(scene);
        let align = device.min_uniform_offset_alignment();
        let stride = |size: usize| (size as u64).div_ceil(align) * align;
        let (scene_size, object_size) = (std::mem::size_of::<gpu::SceneBlock>(), std::mem::size_of::<gpu::ObjectBlock>());
        let count = scene.objects.len().max(1) as u64;
        let usage = vk::BufferUsageFlags::UNIFORM_BUFFER;
        let mut scenes = Buffer::new(device, "scene blocks", stride(scene_size) * count, usage, MemoryLocation::CpuToGpu)?;
        let objects = Buffer::new(device, "object blocks", stride(object_size) * count, usage, MemoryLocation::CpuToGpu)?;
        let pool = DescriptorPool::new(device, layout, scene.objects.len() as u32)?;
        let slots: Vec<Vec<usize>> = plan.objects.iter().map(|o| o.slots.iter().map(|s| s.light).collect()).collect();
        for (i, (object, slots)) in scene.objects.iter().zip(&slots).enumerate() {
            let scene_block = gpu::SceneBlock::new(&lights, slots, &gpu::LightingFrame::of(object));
            let (scene_offset, object_offset) = (i as u64 * stride(scene_size), i as u64 * stride(object_size));
            scenes.write(scene_offset as usize, bytemuck::bytes_of(&scene_block));
            pool.write(layout, i, &[(&scenes, scene_offset, scene_size as u64), (&objects, object_offset, object_size as u64)]);
        }
        let mut uniforms = Uniforms { pool, objects, object_stride: stride(object_size), slots, _scenes: scenes };
        uniforms.write_objects(scene);
        Ok(uniforms)
    }

    /// The object blocks: what depends on the camera (the matrices, the eye) and the materials.
    fn write_objects(&mut self, scene: &Scene) {
        let lights = lighting::SceneUniforms::from_scene(scene);
        let aspect = scene.output.width as f64 / scene.output.height as f64;
        let view_projection = scene.camera.projection(aspect) * scene.camera.view();
        for (i, (object, slots)) in scene.objects.iter().zip(&self.slots).enumerate() {
            let material = lighting::Material::from_scene(&object.material);
            let ambient = (lighting::folded_ambient(&lights, &material), lighting::folded_ambient_ka(&lights, &material));
            let slot_lights: Vec<&lighting::Light> = slots.iter().map(|&l| &lights.uLight[l]).collect();
            let block = gpu::ObjectBlock::new(object, view_projection, scene.camera.eye, &material, ambient, &slot_lights);
            self.objects.write((i as u64 * self.object_stride) as usize, bytemuck::bytes_of(&block));
        }
    }
}
