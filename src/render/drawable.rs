//! A scene's draws, ready to be recorded into a pass: its pipelines, device-local geometry and
//! textures, and per frame in flight its uniform buffers and descriptor sets.
//!
//! [`Drawable::record`] binds and draws, nothing else: no submission, no wait, no allocation.
//! [`Drawable::update`] writes one frame's uniforms from a changed scene (camera, lights,
//! materials, transforms), refusing a change the pipelines cannot follow.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Duration;

use ash::vk;

use super::memory_estimate::MeshKey;
use uniforms::Uniforms;

mod uniforms;
use super::geometry::{Geometry, Textured};
use super::{gpu, Plan, Target};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Scene;
use crate::vk::{Buffer, Commands, DescriptorSetLayout, Device, GraphicsPipeline, PipelineLayout};

/// A scene prepared for the caller's [`Target`] by [`super::Renderer::prepare_for`]. Field order
/// is drop order. Dropping it destroys its buffers, images and descriptor pools at once: the
/// caller first makes sure the GPU has finished every command buffer it was recorded into.
pub struct Drawable {
    /// What was made, and what left out (its samples are the target's): what `update` plans
    /// the next frame against, so only `update` changes it.
    plan: Plan,
    compile_time: Duration,
    /// Per object, its base colour texture where the plan draws one.
    textures: Vec<Option<Textured>>,
    geometry: Vec<Arc<Geometry>>,
    white: Buffer,
    uniforms: Uniforms,
    /// Per object, its draws: the pipeline, and the range of its indices (None: all).
    pipelines: Vec<Vec<(Arc<GraphicsPipeline>, Option<(u32, u32)>)>>,
    pipeline_layout: Arc<PipelineLayout>,
    textured_layout: Arc<PipelineLayout>,
    /// The scene's meshes (what [`Drawable::update`] plans with), and per object what its mesh
    /// and texture were made from.
    meshes: Vec<Arc<Mesh>>,
    sources: Vec<Sources>,
    target: Target,
    device: Arc<Device>,
}

/// What `Drawable::new` needs from the renderer's caches.
pub(super) struct Parts<'a> {
    pub device: &'a Arc<Device>,
    pub set_layout: &'a DescriptorSetLayout,
    pub texture_layout: &'a DescriptorSetLayout,
    pub pipeline_layout: &'a Arc<PipelineLayout>,
    pub textured_layout: &'a Arc<PipelineLayout>,
    pub pipelines: Vec<Vec<(Arc<GraphicsPipeline>, Option<(u32, u32)>)>>,
    pub compile_time: Duration,
    pub upload_timeout: Duration,
}

impl Drawable {
    pub(super) fn new(parts: Parts<'_>, scene: &Scene, meshes: Vec<Arc<Mesh>>, plan: Plan, target: Target) -> Result<Self> {
        let device = parts.device;
        let mut uniforms = Uniforms::new(device, parts.set_layout, scene.objects.len(), target.frames_in_flight)?;
        // Until the first update, at the scene's own aspect ratio.
        let aspect = scene.output.width as f64 / scene.output.height as f64;
        for frame in 0..target.frames_in_flight {
            uniforms.write(frame, scene, &plan, aspect);
        }
        // Meshes go to device-local memory once, through staging buffers, in one submission;
        // objects drawing the same mesh the same way share its buffers.
        let mut upload = Commands::new(device)?;
        upload.set_timeout(parts.upload_timeout);
        let mut staging = Vec::new();
        let mut uploaded: HashMap<(*const Mesh, bool, bool), Arc<Geometry>> = HashMap::new();
        let mut geometry = Vec::with_capacity(meshes.len());
        for (index, (mesh, object)) in meshes.iter().zip(&plan.objects).enumerate() {
            let normals = plan.vertex_normals(index)?;
            let shared = match uploaded.entry((Arc::as_ptr(mesh), object.flip_winding, normals)) {
                std::collections::hash_map::Entry::Occupied(made) => Arc::clone(made.get()),
                std::collections::hash_map::Entry::Vacant(slot) => {
                    let made = Geometry::new(device, &upload, &mut staging, mesh, object, normals)?;
                    Arc::clone(slot.insert(Arc::new(made)))
                }
            };
            geometry.push(shared);
        }
        let textures = scene
            .objects
            .iter()
            .zip(&meshes)
            .zip(&plan.objects)
            .map(|((object, mesh), object_plan)| match (&object.texture, object_plan.textured) {
                (Some(texture), true) => Textured::new(device, parts.texture_layout, texture, mesh, &upload, &mut staging).map(Some),
                _ => Ok(None),
            })
            .collect::<Result<Vec<_>>>()?;
        // Binding 1 for meshes without vertex colours: one white, read by every vertex.
        let white = Buffer::device_local(device, "white", vk::BufferUsageFlags::VERTEX_BUFFER, &[[1.0f32; 3]], &upload, &mut staging)?;
        upload.submit_and_wait()?;
        drop(staging);
        Ok(Drawable {
            plan,
            compile_time: parts.compile_time,
            textures,
            geometry,
            white,
            uniforms,
            pipelines: parts.pipelines,
            pipeline_layout: Arc::clone(parts.pipeline_layout),
            textured_layout: Arc::clone(parts.textured_layout),
            sources: scene.objects.iter().map(Sources::of).collect(),
            meshes,
            target,
            device: Arc::clone(device),
        })
    }

    pub(super) fn device(&self) -> &Arc<Device> {
        &self.device
    }

    /// The target it was prepared for.
    pub fn target(&self) -> &Target {
        &self.target
    }

    /// What was made and what left out, as of the last [`Drawable::update`] (its samples are the
    /// target's).
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Wall time spent creating the pipelines this scene needed that were not cached yet.
    pub fn compile_time(&self) -> Duration {
        self.compile_time
    }

    /// Object `object`'s index in the uniform buffers of frame `frame` (modulo the frames in
    /// flight), or why there is no such object.
    fn slot(&self, frame: usize, object: usize) -> Result<(usize, usize)> {
        if object >= self.uniforms.count {
            let message = format!("object {object}: the prepared scene has {} objects, counted from 0", self.uniforms.count);
            return Err(Error::InvalidArgument { message });
        }
        Ok((frame % self.target.frames_in_flight, object))
    }

    /// Records the scene's draws into `cmd`, reading frame `frame`'s uniforms (`frame` modulo the
    /// frames in flight): per object, its pipeline, descriptor sets, vertex and index buffers,
    /// and one indexed draw; the viewport and scissor are set to `area` first. Nothing is
    /// submitted, waited for or allocated.
    ///
    /// # Safety
    /// `cmd` is a command buffer of this renderer's device, recording, inside the target's pass
    /// (the subpass [`Target`] names, or dynamic rendering with its formats). `self` outlives
    /// the GPU's use of `cmd`, and frame `frame`'s uniforms are not updated until that use ends.
    pub unsafe fn record(&self, cmd: vk::CommandBuffer, frame: usize, area: vk::Rect2D) {
        let viewport = vk::Viewport {
            x: area.offset.x as f32,
            y: area.offset.y as f32,
            width: area.extent.width as f32,
            height: area.extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        let frame = frame % self.target.frames_in_flight;
        // SAFETY: the caller's promise above; every handle used is owned by self.
        unsafe {
            let raw = &self.device.raw;
            raw.cmd_set_viewport(cmd, 0, &[viewport]);
            raw.cmd_set_scissor(cmd, 0, &[area]);
            for (i, (geometry, draws)) in self.geometry.iter().zip(&self.pipelines).enumerate() {
                let uniforms = self.uniforms.set(frame, i);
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
                for (pipeline, range) in draws {
                    raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw);
                    let (first, count) = range.unwrap_or((0, geometry.count));
                    raw.cmd_draw_indexed(cmd, count, 1, first, 0, 0);
                }
            }
        }
    }

    /// Writes frame `frame`'s uniforms (modulo the frames in flight) from `scene` (validated
    /// first, [`Scene::validate`]), with the projection's aspect ratio that of `extent`, the
    /// size of the area this frame is recorded into (the window's, say; the scene's `[output]`
    /// width and height are not used): the prepared scene with its camera, lights, materials
    /// or object transforms changed. A change the prepared pipelines or meshes cannot follow
    /// (another mesh, a light culled or no longer culled, a light's kind, a material's model)
    /// is refused with `Error::Changed`, an empty extent with `Error::InvalidArgument`, and
    /// nothing is written: prepare the scene again (`Options::uber` culls and specialises
    /// nothing). Until a frame's first update, its uniforms are the scene's at its own aspect.
    ///
    /// Synchronisation: the GPU must have finished every command buffer that read frame
    /// `frame`'s uniforms (wait for that frame's fence first); other frames' are untouched.
    pub fn update(&mut self, frame: usize, scene: &Scene, extent: vk::Extent2D) -> Result<()> {
        self.device.check_not_lost()?;
        if extent.width == 0 || extent.height == 0 {
            let message = format!("an extent of {}x{} has no aspect ratio: give the area drawn into", extent.width, extent.height);
            return Err(Error::InvalidArgument { message });
        }
        // The meshes and textures drawn are those prepared (`replan` checks they are the
        // scene's), so their contents need no second look.
        scene.validate_with(crate::scene::rules::Contents::AsPrepared)?;
        // An error budget's choice holds for the views and the scene it was made for, at the
        // scene's size.
        if let Some(choice) = &self.plan.budget {
            if !choice.holds_for(scene) {
                let what = format!("the error budget's choice was made for {} of the scene as prepared: this camera or scene is another (choose again)", choice.views.said());
                return Err(Error::Changed { what });
            }
            if (extent.width, extent.height) != (scene.output.width, scene.output.height) {
                let what = format!(
                    "the error budget chose for {}x{} pixels ([output]), the area drawn is {}x{} (choose again at its size)",
                    scene.output.width, scene.output.height, extent.width, extent.height
                );
                return Err(Error::Changed { what });
            }
        }
        let scene = &*super::accuracy::Choice::drawn(self.plan.budget.as_ref(), scene);
        let plan = self.replan(scene)?;
        self.uniforms.write(frame % self.target.frames_in_flight, scene, &plan, extent.width as f64 / extent.height as f64);
        self.plan = plan;
        Ok(())
    }

    /// `scene`'s plan, where it draws with what was prepared; else what changed.
    pub(super) fn replan(&self, scene: &Scene) -> Result<Plan> {
        let changed = |what: String| Err(Error::Changed { what });
        if scene.objects.len() != self.sources.len() {
            return changed(format!("{} objects were prepared, the scene has {}", self.sources.len(), scene.objects.len()));
        }
        if let Some(i) = scene.objects.iter().zip(&self.sources).position(|(o, sources)| Sources::of(o) != *sources) {
            return changed(format!("object {i}'s mesh or texture is another one"));
        }
        let mut plan = Plan::new(scene, &self.meshes, self.device.framebuffer_sample_counts(), self.plan.uber).with_budget(self.plan.budget.clone(), &self.meshes);
        if plan.depth && !self.plan.depth {
            return changed("its objects can now hide each other: a depth test is needed".into());
        }
        (plan.requested_samples, plan.samples, plan.depth, plan.target) = (self.plan.requested_samples, self.plan.samples, self.plan.depth, self.plan.target);
        for (i, (old, new)) in self.plan.objects.iter().zip(&plan.objects).enumerate() {
            let lights = |p: &super::ObjectPlan| p.slots.iter().map(|s| s.light).collect::<Vec<_>>();
            if lights(old) != lights(new) {
                return changed(format!("object {i} is lit by lights {:?}, prepared with {:?}", lights(new), lights(old)));
            }
            let same = self.plan.draws(i) == plan.draws(i)
                && (old.cull_back_faces, old.flip_winding, old.textured, old.vertex_colours)
                    == (new.cull_back_faces, new.flip_winding, new.textured, new.vertex_colours);
            if !same {
                return changed(format!("object {i}'s pipeline would be another (its lights' kinds, its model or its faces)"));
            }
        }
        if let Some(i) = plan.objects.iter().zip(&self.plan.objects).position(|(new, old)| new.interpolation != old.interpolation) {
            return changed(format!("object {i}'s interpolation is another"));
        }
        Ok(plan)
    }

    /// Writes object `object`'s uniform blocks of frame `frame` as given, for an engine that
    /// fills them itself (`gpu::SceneBlock`, `gpu::ObjectBlock`; their layout is documented in
    /// `docs/engine.md`). The lights must stay those of the object's slots (`plan().objects`).
    /// An object past the scene's, or a `num_lights` outside 0 to `MAX_LIGHTS` (the uniform
    /// pipeline loops to it over `uLight[MAX_LIGHTS]`), is `Error::InvalidArgument`, and nothing
    /// is written.
    ///
    /// Synchronisation: as [`Drawable::update`]'s, for this frame's blocks of this object.
    pub fn write_blocks(&mut self, frame: usize, object: usize, scene: Option<&gpu::SceneBlock>, block: Option<&gpu::ObjectBlock>) -> Result<()> {
        let (frame, object) = self.slot(frame, object)?;
        if let Some(lights) = scene.map(|s| s.num_lights).filter(|&n| !(0..=crate::scene::MAX_LIGHTS as i32).contains(&n)) {
            let message = format!("num_lights = {lights}: a scene block holds 0 to {} lights", crate::scene::MAX_LIGHTS);
            return Err(Error::InvalidArgument { message });
        }
        self.uniforms.write_blocks(frame, object, scene, block);
        Ok(())
    }

    /// Whether [`Drawable::update`] follows any camera: not under an error budget, whose
    /// choice holds for the views it was made for ([`super::accuracy::Choice::holds_for`]):
    /// another camera is refused with `Error::Changed` (choose and prepare again).
    pub fn follows_camera(&self) -> bool {
        self.plan.budget.is_none()
    }

    /// The Vulkan pipeline each object is drawn with, in scene order (an object an error
    /// budget mixes by region: its first draw's; see [`Drawable::draws`]).
    pub fn pipelines(&self) -> Vec<vk::Pipeline> {
        self.pipelines.iter().filter_map(|draws| draws.first()).map(|(p, _)| p.raw).collect()
    }

    /// Each object's draws, in scene order: the pipeline, the first index and how many
    /// indices. One draw of all its indices, but for an object an error budget mixes by region
    /// (`ObjectPlan::regions`), which has one per region.
    pub fn draws(&self) -> Vec<Vec<(vk::Pipeline, u32, u32)>> {
        self.pipelines
            .iter()
            .zip(&self.geometry)
            .map(|(draws, geometry)| draws.iter().map(|(p, range)| {
                let (first, count) = range.unwrap_or((0, geometry.count));
                (p.raw, first, count)
            }).collect())
            .collect()
    }

    /// The pipeline layouts: untextured (set 0: the uniforms), and textured (set 0, and set 1
    /// the base colour texture).
    pub fn pipeline_layouts(&self) -> (vk::PipelineLayout, vk::PipelineLayout) {
        (self.pipeline_layout.raw, self.textured_layout.raw)
    }

    /// Object `object`'s descriptor set 0 for frame `frame`: binding 0 its `SceneBlock`, binding 1
    /// its `ObjectBlock`. An object past the scene's is `Error::InvalidArgument`.
    pub fn descriptor_set(&self, frame: usize, object: usize) -> Result<vk::DescriptorSet> {
        let (frame, object) = self.slot(frame, object)?;
        Ok(self.uniforms.set(frame, object))
    }

    /// Where object `object`'s blocks of frame `frame` are: (buffer, offset, size) of its
    /// `SceneBlock` and of its `ObjectBlock`, in host-visible, coherent memory. An object past
    /// the scene's is `Error::InvalidArgument`.
    pub fn uniform_ranges(&self, frame: usize, object: usize) -> Result<[(vk::Buffer, u64, u64); 2]> {
        let (frame, object) = self.slot(frame, object)?;
        Ok(self.uniforms.ranges(frame, object))
    }
}

/// What an object's mesh and texture were made from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Sources {
    mesh: MeshKey,
    /// The texture's address, where it has one.
    texture: Option<usize>,
}

impl Sources {
    fn of(object: &crate::scene::Object) -> Sources {
        Sources { mesh: MeshKey::of(object), texture: object.texture.as_ref().map(|t| Arc::as_ptr(t) as usize) }
    }
}
