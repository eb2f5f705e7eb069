//! Where a scene meets Vulkan: [`Plan`] decides what the scene needs, [`Renderer`] executes it.

use std::collections::HashMap;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::{Error, Result};
use crate::lighting;
use crate::scene::{Interpolation, Mesh, Scene};
use crate::vk::{
    shaders, Buffer, Commands, DescriptorPool, DescriptorSetLayout, Device, Framebuffer, GraphicsPipeline,
    GraphicsPipelineDesc, Image, PipelineLayout, RenderPass, Timestamps, Validation, ValidationLog,
};

mod frame;
pub mod gpu;
mod plan;
pub mod probe;

pub use frame::Frame;
pub use plan::{ObjectPlan, Plan};

const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// How to set up a [`Renderer`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    pub validation: Validation,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct PassKey {
    format: vk::Format,
    samples: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct PipelineKey {
    pass: PassKey,
    interpolation: Interpolation,
    specialization: [u32; 5],
    cull_back_faces: bool,
}

/// Renders scenes offscreen on one Vulkan device. Render passes and pipelines are kept for the
/// next frame that needs the same variant.
pub struct Renderer {
    pipelines: HashMap<PipelineKey, GraphicsPipeline>,
    passes: HashMap<PassKey, RenderPass>,
    pipeline_layout: PipelineLayout,
    set_layout: DescriptorSetLayout,
    device: Arc<Device>,
}

impl Renderer {
    pub fn new(options: Options) -> Result<Self> {
        let device = Arc::new(Device::new(options.validation)?);
        let mut stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        if device.has_geometry_shader() {
            stages |= vk::ShaderStageFlags::GEOMETRY;
        }
        let set_layout = DescriptorSetLayout::new(
            &device,
            &[(vk::DescriptorType::UNIFORM_BUFFER, stages), (vk::DescriptorType::UNIFORM_BUFFER, stages)],
        )?;
        let pipeline_layout = PipelineLayout::new(&device, &[&set_layout])?;
        Ok(Renderer { pipelines: HashMap::new(), passes: HashMap::new(), pipeline_layout, set_layout, device })
    }

    pub fn device(&self) -> &Arc<Device> {
        &self.device
    }

    /// "llvmpipe (LLVM 15.0.6, 256 bits) (CPU)"
    pub fn device_description(&self) -> String {
        format!("{} ({})", self.device.name(), self.device.kind())
    }

    /// The validation layer's warnings and errors so far (it outlives the renderer, so messages
    /// about leaks at destruction can be checked after a drop).
    pub fn validation_log(&self) -> Arc<ValidationLog> {
        self.device.validation_log()
    }

    /// What rendering `scene` would use and leave out.
    pub fn plan(&self, scene: &Scene) -> Plan {
        self.meshes_and_plan(scene).1
    }

    /// The scene's meshes, and the plan made from them for this device.
    fn meshes_and_plan(&self, scene: &Scene) -> (Vec<Mesh>, Plan) {
        let meshes: Vec<Mesh> = scene.objects.iter().map(|o| o.mesh()).collect();
        let plan = Plan::new(scene, &meshes, self.device.framebuffer_sample_counts());
        (meshes, plan)
    }

    pub fn render(&mut self, scene: &Scene) -> Result<Frame> {
        let (meshes, plan) = self.meshes_and_plan(scene);
        let max = self.device.max_image_dimension();
        if plan.width > max || plan.height > max {
            return Err(Error::Unsupported {
                device: self.device_description(),
                what: format!("{}x{} exceeds the largest image, {max}x{max}", plan.width, plan.height),
            });
        }
        if plan.interpolation == Interpolation::Flat && !self.device.has_geometry_shader() {
            return Err(Error::Unsupported {
                device: self.device_description(),
                what: "flat shading needs geometry shaders (the geometryShader feature)".into(),
            });
        }
        self.execute(scene, &meshes, &plan)
    }

    fn pass(&mut self, key: PassKey) -> Result<&RenderPass> {
        if !self.passes.contains_key(&key) {
            let pass = RenderPass::offscreen(&self.device, key.format, DEPTH_FORMAT, plan::sample_flag(key.samples))?;
            self.passes.insert(key, pass);
        }
        Ok(&self.passes[&key])
    }

    fn pipeline(&mut self, key: PipelineKey) -> Result<&GraphicsPipeline> {
        self.pass(key.pass)?;
        let (device, pass) = (&self.device, &self.passes[&key.pass]);
        if !self.pipelines.contains_key(&key) {
            let (vertex, geometry, fragment) = match key.interpolation {
                Interpolation::Flat => (shaders::FLAT_VERT, Some(shaders::FLAT_GEOM), shaders::FLAT_FRAG),
                Interpolation::Gouraud => (shaders::GOURAUD_VERT, None, shaders::GOURAUD_FRAG),
                Interpolation::Phong => (shaders::PHONG_VERT, None, shaders::PHONG_FRAG),
            };
            let position = (0, vk::Format::R32G32B32_SFLOAT, 0);
            let normal = (1, vk::Format::R32G32B32_SFLOAT, 12);
            let (vertex_stride, attributes): (u32, &[_]) =
                if key.interpolation == Interpolation::Flat { (12, &[position]) } else { (24, &[position, normal]) };
            let desc = GraphicsPipelineDesc {
                vertex,
                geometry,
                fragment,
                specialization: &key.specialization,
                vertex_stride,
                attributes,
                cull_back_faces: key.cull_back_faces,
                depth_compare: vk::CompareOp::GREATER,
            };
            let pipeline = GraphicsPipeline::new(device, &self.pipeline_layout, pass, &desc)?;
            self.pipelines.insert(key, pipeline);
        }
        Ok(&self.pipelines[&key])
    }

    fn execute(&mut self, scene: &Scene, meshes: &[Mesh], plan: &Plan) -> Result<Frame> {
        let device = Arc::clone(&self.device);
        let pass_key = PassKey { format: plan.color_format(), samples: plan.samples };
        let key = |cull_back_faces| PipelineKey {
            pass: pass_key,
            interpolation: plan.interpolation,
            specialization: plan.specialization(),
            cull_back_faces,
        };
        // The pass and pipelines first (they borrow self mutably), then the frame's resources.
        for object in &plan.objects {
            self.pipeline(key(object.cull_back_faces))?;
        }
        let target = Target::new(&device, self.pass(pass_key)?, plan)?;
        let uniforms = Uniforms::new(&device, &self.set_layout, scene)?;
        let geometry = meshes
            .iter()
            .zip(&plan.objects)
            .map(|(mesh, object)| Geometry::new(&device, mesh, object, plan.vertex_normals()))
            .collect::<Result<Vec<_>>>()?;
        let staging = Buffer::new(
            &device,
            "readback",
            4 * plan.width as u64 * plan.height as u64,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        let timestamps = Timestamps::new(&device)?;

        let commands = Commands::new(&device)?;
        let cmd = commands.buffer;
        if let Some(t) = &timestamps {
            t.reset(&commands);
            t.write(&commands, 0);
        }
        let extent = target.framebuffer.extent;
        let bg = scene.output.background.as_vec3();
        let clear = [
            vk::ClearValue { color: vk::ClearColorValue { float32: [bg.x, bg.y, bg.z, 1.0] } },
            // Reversed Z: the far plane (or infinity) is 0.
            vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } },
        ];
        let begin = vk::RenderPassBeginInfo::default()
            .render_pass(self.passes[&pass_key].raw)
            .framebuffer(target.framebuffer.raw)
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .clear_values(&clear);
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: extent.width as f32,
            height: extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: recording into a fresh command buffer; every handle used is alive until
        // submit_and_wait has returned, since all of them are locals or owned by self.
        unsafe {
            let raw = &device.raw;
            raw.cmd_begin_render_pass(cmd, &begin, vk::SubpassContents::INLINE);
            raw.cmd_set_viewport(cmd, 0, &[viewport]);
            raw.cmd_set_scissor(cmd, 0, &[vk::Rect2D { offset: vk::Offset2D::default(), extent }]);
            for (i, (geometry, object)) in geometry.iter().zip(&plan.objects).enumerate() {
                let pipeline = &self.pipelines[&key(object.cull_back_faces)];
                raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw);
                raw.cmd_bind_descriptor_sets(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    self.pipeline_layout.raw,
                    0,
                    &[uniforms.pool.sets[i]],
                    &[],
                );
                raw.cmd_bind_vertex_buffers(cmd, 0, &[geometry.vertices.raw], &[0]);
                raw.cmd_bind_index_buffer(cmd, geometry.indices.raw, 0, vk::IndexType::UINT32);
                raw.cmd_draw_indexed(cmd, geometry.count, 1, 0, 0, 0);
            }
            raw.cmd_end_render_pass(cmd);
        }
        if let Some(t) = &timestamps {
            t.write(&commands, 1);
        }
        commands.copy_image_to_buffer(target.readback_image(), &staging);
        commands.submit_and_wait()?;

        Ok(Frame {
            width: plan.width,
            height: plan.height,
            pixels: staging.mapped().to_vec(),
            gpu_time: timestamps.map(|t| t.elapsed()).transpose()?,
        })
    }
}

/// The attachments of one frame and their framebuffer. Field order is drop order.
struct Target {
    framebuffer: Framebuffer,
    /// The single-sample image the colour attachment resolves into, with MSAA.
    resolve: Option<Image>,
    _depth: Image,
    color: Image,
}

impl Target {
    fn new(device: &Arc<Device>, pass: &RenderPass, plan: &Plan) -> Result<Self> {
        let extent = vk::Extent2D { width: plan.width, height: plan.height };
        let (format, samples, msaa) = (plan.color_format(), plan.sample_count(), plan.samples > 1);
        // Multisampled images never leave the pass: transient. The one read back is a copy source.
        let color_usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
            | if msaa { vk::ImageUsageFlags::TRANSIENT_ATTACHMENT } else { vk::ImageUsageFlags::TRANSFER_SRC };
        let color = Image::new(device, "colour", extent, format, samples, color_usage)?;
        let depth_usage = vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT;
        let depth = Image::new(device, "depth", extent, DEPTH_FORMAT, samples, depth_usage)?;
        let resolve = if msaa {
            let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
            Some(Image::new(device, "resolve", extent, format, vk::SampleCountFlags::TYPE_1, usage)?)
        } else {
            None
        };
        let mut attachments = vec![&color, &depth];
        attachments.extend(resolve.as_ref());
        let framebuffer = Framebuffer::new(device, pass, &attachments)?;
        Ok(Target { framebuffer, resolve, _depth: depth, color })
    }

    /// What is read back: the colour image, or with MSAA the resolve target.
    fn readback_image(&self) -> &Image {
        self.resolve.as_ref().unwrap_or(&self.color)
    }
}

/// The scene block once and one ObjectBlock per object at an aligned stride, with a descriptor
/// set per object pointing at both.
struct Uniforms {
    pool: DescriptorPool,
    _objects: Buffer,
    _scene: Buffer,
}

impl Uniforms {
    fn new(device: &Arc<Device>, layout: &DescriptorSetLayout, scene: &Scene) -> Result<Self> {
        let block = gpu::SceneBlock::from(&lighting::SceneUniforms::from_scene(scene));
        let scene_buffer = Buffer::with_data(device, "scene", vk::BufferUsageFlags::UNIFORM_BUFFER, std::slice::from_ref(&block))?;
        let aspect = scene.output.width as f64 / scene.output.height as f64;
        let view_projection = scene.camera.projection(aspect) * scene.camera.view();
        let align = device.min_uniform_offset_alignment();
        let block_size = std::mem::size_of::<gpu::ObjectBlock>() as u64;
        let stride = block_size.div_ceil(align) * align;
        let size = stride * scene.objects.len().max(1) as u64;
        let mut objects = Buffer::new(device, "objects", size, vk::BufferUsageFlags::UNIFORM_BUFFER, MemoryLocation::CpuToGpu)?;
        let pool = DescriptorPool::new(device, layout, scene.objects.len() as u32)?;
        for (i, object) in scene.objects.iter().enumerate() {
            let block = gpu::ObjectBlock::new(
                view_projection,
                object.model_matrix(),
                object.normal_matrix(),
                scene.camera.eye,
                &lighting::Material::from_scene(&object.material),
            );
            let offset = i as u64 * stride;
            objects.write(offset as usize, bytemuck::bytes_of(&block));
            pool.write(layout, i, &[(&scene_buffer, 0, scene_buffer.size), (&objects, offset, block_size)]);
        }
        Ok(Uniforms { pool, _objects: objects, _scene: scene_buffer })
    }
}

/// One object's vertex and index buffers.
struct Geometry {
    vertices: Buffer,
    indices: Buffer,
    count: u32,
}

impl Geometry {
    /// Positions with normals, or (flat shading) positions only; indices rewound for mirrors.
    fn new(device: &Arc<Device>, mesh: &Mesh, object: &ObjectPlan, normals: bool) -> Result<Self> {
        let mut indices = mesh.indices.clone();
        if object.flip_winding {
            indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
        }
        let usage = vk::BufferUsageFlags::VERTEX_BUFFER;
        let vertices = if normals {
            Buffer::with_data(device, "vertices", usage, &mesh.interleaved())?
        } else {
            Buffer::with_data(device, "positions", usage, &mesh.positions)?
        };
        let count = indices.len() as u32;
        let indices = Buffer::with_data(device, "indices", vk::BufferUsageFlags::INDEX_BUFFER, &indices)?;
        Ok(Geometry { vertices, indices, count })
    }
}
