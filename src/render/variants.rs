//! The renderer's caches of what scenes are drawn with: a scene's pipelines for a target (each
//! compiled once per variant), vkshade's own offscreen render passes, and the drawable made of
//! them.

use std::sync::Arc;
use std::time::{Duration, Instant};

use ash::vk;

use super::{drawable, plan, Drawable, PassKey, PipelineKey, Plan, Renderer, Target, TargetPass, DEPTH_FORMAT};
use crate::error::Result;
use crate::mesh::Mesh;
use crate::scene::{Interpolation, Scene};
use crate::vk::{shaders, GraphicsPipeline, GraphicsPipelineDesc, RenderPass, Rendering, ShaderModule};

impl Renderer {
    /// The pipelines of `plan` for `target` (compiling those not cached), and the drawable.
    pub(super) fn drawable(&mut self, scene: &Scene, meshes: Vec<Arc<Mesh>>, plan: Plan, target: Target) -> Result<Drawable> {
        let mut compile_time = Duration::ZERO;
        let mut pipelines = Vec::with_capacity(plan.objects.len());
        for (index, object) in plan.objects.iter().enumerate() {
            let mut draws = Vec::new();
            for (specialization, range) in plan.draws(index) {
                let key = PipelineKey {
                    target: target.pipeline_key(),
                    interpolation: object.interpolation,
                    specialization,
                    cull_back_faces: object.cull_back_faces,
                    vertex_colours: object.vertex_colours,
                    textured: object.textured,
                };
                let started = Instant::now();
                let (pipeline, compiled) = self.pipeline(key)?;
                if compiled {
                    compile_time += started.elapsed();
                }
                draws.push((pipeline, range));
            }
            pipelines.push(draws);
        }
        let parts = drawable::Parts {
            device: &self.device,
            set_layout: &self.set_layout,
            texture_layout: &self.texture_layout,
            pipeline_layout: &self.pipeline_layout,
            textured_layout: &self.textured_layout,
            pipelines,
            compile_time,
            upload_timeout: self.frame_timeout.unwrap_or_else(|| plan.frame_timeout()),
        };
        Drawable::new(parts, scene, meshes, plan, target)
    }


    pub(super) fn pass(&mut self, key: PassKey) -> Result<Arc<RenderPass>> {
        if !self.passes.contains_key(&key) {
            let depth = key.depth.then_some(DEPTH_FORMAT);
            let pass = RenderPass::offscreen(&self.device, key.format, depth, plan::sample_flag(key.samples), key.host_read)?;
            self.passes.insert(key, Arc::new(pass));
        }
        Ok(Arc::clone(&self.passes[&key]))
    }

    /// The pipeline for `key`, and whether it had to be created now.
    fn pipeline(&mut self, key: PipelineKey) -> Result<(Arc<GraphicsPipeline>, bool)> {
        if let Some(pipeline) = self.pipelines.get(&key) {
            return Ok((Arc::clone(pipeline), false));
        }
        let target = key.target;
        let (vertex, geometry, fragment) = plan::stage_files(key.interpolation, key.textured, plan::mixed_rate(&key.specialization));
        let (vertex, fragment) = (self.module(vertex)?, self.module(fragment)?);
        let geometry = geometry.map(|g| self.module(g)).transpose()?;
        let (bindings, attributes) = vertex_layout(key.interpolation, key.vertex_colours, key.textured);
        let rendering = match target.pass {
            TargetPass::RenderPass { render_pass, subpass } => Rendering::Pass(render_pass, subpass),
            TargetPass::Dynamic => Rendering::Dynamic { color: target.color_format, depth: target.depth_format },
        };
        let desc = GraphicsPipelineDesc {
            rendering,
            samples: plan::sample_flag(target.samples),
            vertex: &vertex,
            geometry: geometry.as_deref(),
            fragment: &fragment,
            specialization: &key.specialization,
            bindings: &bindings,
            attributes: &attributes,
            cull_back_faces: key.cull_back_faces,
            depth_compare: target.depth_format.is_some().then_some(vk::CompareOp::GREATER),
        };
        let layout = if key.textured { &self.textured_layout } else { &self.pipeline_layout };
        let pipeline = Arc::new(GraphicsPipeline::new(&self.device, layout, Some(&self.cache), &desc)?);
        self.pipelines.insert(key, Arc::clone(&pipeline));
        Ok((pipeline, true))
    }

    /// The module of stage `name`, made once: from the shader folder's GLSL where there is a
    /// folder, else the SPIR-V built in.
    fn module(&mut self, name: &'static str) -> Result<Arc<ShaderModule>> {
        if let Some(module) = self.modules.get(name) {
            return Ok(Arc::clone(module));
        }
        #[cfg(feature = "runtime-glsl")]
        let compiled = match &mut self.shaders {
            Some(folder) => Some(folder.stage(name)?),
            None => None,
        };
        #[cfg(not(feature = "runtime-glsl"))]
        let compiled: Option<Arc<Vec<u32>>> = None;
        let code = match &compiled {
            Some(words) => words.as_slice(),
            None => shaders::embedded(name).expect("every stage is built in"),
        };
        // SAFETY: glslang's SPIR-V of one of glsl/'s stages (built in, or the folder's GLSL
        // compiled with build.rs's options), whose interface the pipelines below declare.
        let module = Arc::new(unsafe { ShaderModule::new(&self.device, code) }?);
        self.modules.insert(name, Arc::clone(&module));
        Ok(module)
    }
}

/// The vertex buffers a pipeline reads, as `Drawable::record` binds them (docs/engine.md):
/// binding 0 the positions (location 0) with, but for flat shading, the normals (location 1)
/// interleaved; binding 1 the vertex colours (location 2), one per vertex, or one white for
/// all (stride 0); binding 2, for a textured object, its texture coordinates (location 3).
fn vertex_layout(interpolation: Interpolation, vertex_colours: bool, textured: bool) -> (Vec<(u32, u32)>, Vec<(u32, u32, vk::Format, u32)>) {
    let vec3 = vk::Format::R32G32B32_SFLOAT;
    let flat = interpolation == Interpolation::Flat;
    let mut bindings = vec![(0, if flat { 12 } else { 24 }), (1, if vertex_colours { 12 } else { 0 })];
    let mut attributes = vec![(0, 0, vec3, 0)];
    if !flat {
        attributes.push((1, 0, vec3, 12));
    }
    attributes.push((2, 1, vec3, 0));
    if textured {
        bindings.push((2, 8));
        attributes.push((3, 2, vk::Format::R32G32_SFLOAT, 0));
    }
    (bindings, attributes)
}
