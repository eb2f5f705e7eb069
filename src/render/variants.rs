//! The renderer's caches of what scenes are drawn with: a scene's pipelines for a target (each
//! compiled once per variant), vkshade's own offscreen render passes, and the drawable made of
//! them.

use std::sync::Arc;
use std::time::{Duration, Instant};

use ash::vk;

use super::{drawable, plan, Drawable, PassKey, PipelineKey, Plan, Renderer, Target, TargetPass, DEPTH_FORMAT};
use crate::error::Result;
use crate::scene::{Interpolation, Mesh, Scene};
use crate::vk::{shaders, GraphicsPipeline, GraphicsPipelineDesc, RenderPass, Rendering};

impl Renderer {
    /// The pipelines of `plan` for `target` (compiling those not cached), and the drawable.
    pub(super) fn drawable(&mut self, scene: &Scene, meshes: Vec<Arc<Mesh>>, plan: Plan, target: Target) -> Result<Drawable> {
        let mut compile_time = Duration::ZERO;
        let mut pipelines = Vec::with_capacity(plan.objects.len());
        for (index, object) in plan.objects.iter().enumerate() {
            let key = PipelineKey {
                target: target.pipeline_key(),
                interpolation: plan.interpolation,
                specialization: plan.specialization(index),
                cull_back_faces: object.cull_back_faces,
                vertex_colours: object.vertex_colours,
                textured: object.textured,
            };
            let started = Instant::now();
            let (pipeline, compiled) = self.pipeline(key)?;
            if compiled {
                compile_time += started.elapsed();
            }
            pipelines.push(pipeline);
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
        let (vertex, geometry, fragment) = plan::stage_files(key.interpolation, key.textured);
        let (vertex, fragment) = (self.stage(vertex)?, self.stage(fragment)?);
        let geometry = geometry.map(|g| self.stage(g)).transpose()?;
        let position = (0, vk::Format::R32G32B32_SFLOAT, 0);
        let normal = (1, vk::Format::R32G32B32_SFLOAT, 12);
        let (vertex_stride, attributes): (u32, &[_]) =
            if key.interpolation == Interpolation::Flat { (12, &[position]) } else { (24, &[position, normal]) };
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
            vertex_stride,
            // With vertex colours, one per vertex; without, one white for all (stride 0).
            colour_stride: if key.vertex_colours { 12 } else { 0 },
            tex_coords: key.textured,
            attributes,
            cull_back_faces: key.cull_back_faces,
            depth_compare: target.depth_format.is_some().then_some(vk::CompareOp::GREATER),
        };
        let layout = if key.textured { &self.textured_layout } else { &self.pipeline_layout };
        let pipeline = Arc::new(GraphicsPipeline::new(&self.device, layout, Some(&self.cache), &desc)?);
        self.pipelines.insert(key, Arc::clone(&pipeline));
        Ok((pipeline, true))
    }

    /// The SPIR-V of stage `name`: from the shader folder where there is one, else built in.
    fn stage(&mut self, name: &str) -> Result<std::borrow::Cow<'static, [u32]>> {
        match &mut self.shaders {
            Some(folder) => Ok(std::borrow::Cow::Owned(folder.stage(name)?.to_vec())),
            None => Ok(std::borrow::Cow::Borrowed(shaders::embedded(name).expect("every stage is built in"))),
        }
    }
}
