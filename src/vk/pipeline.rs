//! Pipeline layouts, graphics pipelines and compute pipelines.
//!
//! Specialization constants carry what a scene needs (light types present, two-sided lighting),
//! so the driver compiles a variant without the code a scene does not use.

use std::sync::Arc;

use ash::vk;

use super::{DescriptorSetLayout, Device, PipelineCache};
use crate::error::{Result, VkResultExt};

/// A pipeline layout of some descriptor set layouts (no push constants).
pub struct PipelineLayout {
    pub(crate) raw: vk::PipelineLayout,
    device: Arc<Device>,
}

impl PipelineLayout {
    /// The layout of `set_layouts`, set 0 first.
    pub fn new(device: &Arc<Device>, set_layouts: &[&DescriptorSetLayout]) -> Result<Self> {
        let raw_layouts: Vec<_> = set_layouts.iter().map(|l| l.raw).collect();
        let info = vk::PipelineLayoutCreateInfo::default().set_layouts(&raw_layouts);
        // SAFETY: info points at locals that outlive the call.
        let raw = unsafe { device.raw.create_pipeline_layout(&info, None) }.vk("vkCreatePipelineLayout")?;
        Ok(PipelineLayout { raw, device: Arc::clone(device) })
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: no pipeline made with it is in use.
        unsafe { self.device.raw.destroy_pipeline_layout(self.raw, None) };
    }
}

/// A shader module: one stage's SPIR-V, made once and used by every pipeline of that stage (the
/// validation layer checks a module's SPIR-V when it is made, which costs as much as the
/// pipeline's compile on lavapipe). Pipelines keep what they need: it may go once they are made.
pub struct ShaderModule {
    pub(crate) raw: vk::ShaderModule,
    device: Arc<Device>,
}

impl ShaderModule {
    /// The module of `code`.
    ///
    /// # Safety
    /// `code` is valid SPIR-V for Vulkan 1.1 (glslang's output: the stages built in, or GLSL
    /// compiled at run time with the same options), whose interface is what the pipelines made
    /// with it declare.
    pub unsafe fn new(device: &Arc<Device>, code: &[u32]) -> Result<Self> {
        let info = vk::ShaderModuleCreateInfo::default().code(code);
        // SAFETY: the caller's promise.
        let raw = unsafe { device.raw.create_shader_module(&info, None) }.vk("vkCreateShaderModule")?;
        Ok(ShaderModule { raw, device: Arc::clone(device) })
    }
}

impl Drop for ShaderModule {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: pipelines keep what they need; the module may go once they are created.
        unsafe { self.device.raw.destroy_shader_module(self.raw, None) };
    }
}

/// Specialization constants `constant_id = 0, 1, ...` as 32-bit values (a bool is a VkBool32).
struct Specialization {
    entries: Vec<vk::SpecializationMapEntry>,
    data: Vec<u8>,
}

impl Specialization {
    fn new(values: &[u32]) -> Self {
        let entries = (0..values.len() as u32)
            .map(|i| vk::SpecializationMapEntry { constant_id: i, offset: 4 * i, size: 4 })
            .collect();
        Specialization { entries, data: bytemuck::cast_slice(values).to_vec() }
    }

    fn info(&self) -> vk::SpecializationInfo<'_> {
        vk::SpecializationInfo::default().map_entries(&self.entries).data(&self.data)
    }
}

/// Where a pipeline draws: a subpass of a render pass, or dynamic rendering with these formats.
#[derive(Clone, Copy, Debug)]
pub enum Rendering {
    /// The render pass and subpass.
    Pass(vk::RenderPass, u32),
    /// Dynamic rendering: the colour attachment's format and the depth attachment's, if any.
    Dynamic {
        /// The colour attachment's format.
        color: vk::Format,
        /// The depth attachment's format, if there is one.
        depth: Option<vk::Format>,
    },
}

/// What differs between the graphics pipelines vkshade makes.
pub struct GraphicsPipelineDesc<'a> {
    /// Where it draws, and at how many samples.
    pub rendering: Rendering,
    /// Samples per pixel.
    pub samples: vk::SampleCountFlags,
    /// The vertex stage.
    pub vertex: &'a ShaderModule,
    /// The geometry stage, if any.
    pub geometry: Option<&'a ShaderModule>,
    /// The fragment stage.
    pub fragment: &'a ShaderModule,
    /// Values of constant_id 0, 1, ... shared by all stages.
    pub specialization: &'a [u32],
    /// Each vertex buffer binding's number and stride (per vertex; a stride of 0 reads one
    /// element for every vertex).
    pub bindings: &'a [(u32, u32)],
    /// Each vertex attribute: (location, binding, format, offset).
    pub attributes: &'a [(u32, u32, vk::Format, u32)],
    /// Cull back faces (counter-clockwise is front).
    pub cull_back_faces: bool,
    /// The depth test, where the pass has a depth attachment. Reversed Z: depth 1 at the near
    /// plane, 0 at the far one; nearer is greater.
    pub depth_compare: Option<vk::CompareOp>,
}

/// A graphics pipeline.
pub struct GraphicsPipeline {
    pub(crate) raw: vk::Pipeline,
    device: Arc<Device>,
}

impl GraphicsPipeline {
    /// A graphics pipeline of `desc`, through `cache` where given.
    pub fn new(
        device: &Arc<Device>,
        layout: &PipelineLayout,
        cache: Option<&PipelineCache>,
        desc: &GraphicsPipelineDesc<'_>,
    ) -> Result<Self> {
        let specialization = Specialization::new(desc.specialization);
        let spec_info = specialization.info();
        let mut modules = vec![(vk::ShaderStageFlags::VERTEX, desc.vertex)];
        if let Some(geometry) = desc.geometry {
            modules.push((vk::ShaderStageFlags::GEOMETRY, geometry));
        }
        modules.push((vk::ShaderStageFlags::FRAGMENT, desc.fragment));
        let stages: Vec<_> = modules
            .iter()
            .map(|(stage, module)| {
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(*stage)
                    .module(module.raw)
                    .name(c"main")
                    .specialization_info(&spec_info)
            })
            .collect();
        let bindings: Vec<_> = desc
            .bindings
            .iter()
            .map(|&(binding, stride)| vk::VertexInputBindingDescription { binding, stride, input_rate: vk::VertexInputRate::VERTEX })
            .collect();
        let attributes: Vec<_> = desc
            .attributes
            .iter()
            .map(|&(location, binding, format, offset)| vk::VertexInputAttributeDescription { location, binding, format, offset })
            .collect();
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&bindings)
            .vertex_attribute_descriptions(&attributes);
        let input_assembly =
            vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        // The projection flips Y (Vulkan's framebuffer Y points down), which keeps the picture's
        // handedness, so a triangle counter-clockwise from outside is still counter-clockwise.
        let rasterization = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(if desc.cull_back_faces { vk::CullModeFlags::BACK } else { vk::CullModeFlags::NONE })
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(desc.samples);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(desc.depth_compare.is_some())
            .depth_write_enable(desc.depth_compare.is_some())
            .depth_compare_op(desc.depth_compare.unwrap_or(vk::CompareOp::ALWAYS));
        let blend_attachments = [vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA)];
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let colour_formats = match desc.rendering {
            Rendering::Dynamic { color, .. } => [color],
            Rendering::Pass(..) => [vk::Format::UNDEFINED],
        };
        let mut dynamic_rendering = vk::PipelineRenderingCreateInfo::default().color_attachment_formats(&colour_formats);
        let mut info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&rasterization)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout.raw);
        match desc.rendering {
            Rendering::Pass(pass, subpass) => info = info.render_pass(pass).subpass(subpass),
            Rendering::Dynamic { depth, .. } => {
                dynamic_rendering = dynamic_rendering.depth_attachment_format(depth.unwrap_or(vk::Format::UNDEFINED));
                info = info.push_next(&mut dynamic_rendering);
            }
        }
        // SAFETY: every state struct and module is alive for the call.
        let cache = cache.map_or(vk::PipelineCache::null(), |c| c.raw);
        let raw = unsafe { device.raw.create_graphics_pipelines(cache, &[info], None) }
            .map_err(|(_, result)| result)
            .vk("vkCreateGraphicsPipelines")?[0];
        Ok(GraphicsPipeline { raw, device: Arc::clone(device) })
    }
}

impl Drop for GraphicsPipeline {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: the GPU is done with it.
        unsafe { self.device.raw.destroy_pipeline(self.raw, None) };
    }
}

/// A compute pipeline.
pub struct ComputePipeline {
    pub(crate) raw: vk::Pipeline,
    device: Arc<Device>,
}

impl ComputePipeline {
    /// The compute pipeline of `module` (entry point `main`).
    pub fn new(device: &Arc<Device>, layout: &PipelineLayout, module: &ShaderModule) -> Result<Self> {
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module.raw)
            .name(c"main");
        let info = vk::ComputePipelineCreateInfo::default().stage(stage).layout(layout.raw);
        // SAFETY: the module is alive for the call.
        let raw = unsafe { device.raw.create_compute_pipelines(vk::PipelineCache::null(), &[info], None) }
            .map_err(|(_, result)| result)
            .vk("vkCreateComputePipelines")?[0];
        Ok(ComputePipeline { raw, device: Arc::clone(device) })
    }
}

impl Drop for ComputePipeline {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: the GPU is done with it.
        unsafe { self.device.raw.destroy_pipeline(self.raw, None) };
    }
}
