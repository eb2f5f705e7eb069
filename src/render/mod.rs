//! Where a scene meets Vulkan: [`Plan`] decides what the scene needs, [`Renderer::prepare`]
//! makes it ([`Prepared`]), and [`Prepared::draw`] renders a frame of it.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use ash::vk;

use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::memory::{mib, MemoryEstimate};
use crate::scene::{Interpolation, Scene};
use crate::vk::{
    DescriptorSetLayout, Device, GraphicsPipeline, PipelineCache, PipelineLayout, RenderPass, ValidationLog,
};

pub mod accuracy;
mod memory_estimate;
mod chosen;
mod cull;
mod drawable;
mod geometry;
pub mod gpu;
mod options;
mod plan;
mod plan_text;
mod prepared;
pub mod probe;
mod target;
pub mod timing;
mod variants;

pub use cull::{culled_lights, Bounds, Culled, Reason};
pub use plan::{ObjectPlan, Plan, Slot, SPECIALIZATION_CONSTANTS};
pub use drawable::Drawable;
pub use options::Options;
pub use prepared::Prepared;
pub use target::{Target, TargetPass, MAX_FRAMES_IN_FLIGHT};

const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct PassKey {
    format: vk::Format,
    samples: u32,
    depth: bool,
    /// The image read back is linear and read by the host in place (see `Prepared`).
    host_read: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct PipelineKey {
    /// The target, with one frame in flight (the pipelines do not depend on it).
    target: Target,
    interpolation: Interpolation,
    specialization: [u32; plan::SPECIALIZATION_CONSTANTS],
    cull_back_faces: bool,
    /// Vertex colours in binding 1 (else one white for all), and a base colour texture (its
    /// coordinates in binding 2, its sampler in set 1).
    vertex_colours: bool,
    textured: bool,
}

/// Renders scenes offscreen on one Vulkan device. Render passes and pipelines are kept for the
/// next scene that needs the same variant.
pub struct Renderer {
    uber: bool,
    memory_budget: Option<u64>,
    frame_timeout: Option<Duration>,
    notes: Vec<String>,
    /// Where the pipeline cache is saved, and the cache.
    cache_file: Option<PathBuf>,
    pipelines: HashMap<PipelineKey, Arc<GraphicsPipeline>>,
    /// Each stage's module, made the first time a pipeline needs it.
    modules: HashMap<&'static str, Arc<crate::vk::ShaderModule>>,
    /// GLSL compiled at run time in place of the embedded SPIR-V ([`Renderer::set_shaders`]).
    #[cfg(feature = "runtime-glsl")]
    shaders: Option<crate::vk::Folder>,
    cache: PipelineCache,
    passes: HashMap<PassKey, Arc<RenderPass>>,
    pipeline_layout: Arc<PipelineLayout>,
    /// Textured pipelines': the uniforms (set 0) and the base colour texture (set 1).
    textured_layout: Arc<PipelineLayout>,
    texture_layout: DescriptorSetLayout,
    set_layout: DescriptorSetLayout,
    /// The error budgets' choices made so far ([`Renderer::choose`]).
    choices: accuracy::Kept,
    device: Arc<Device>,
}

impl Renderer {
    /// A renderer on a device of its own: its instance (with validation where the options ask),
    /// the device chosen by `options.device`, one graphics queue and its allocator.
    pub fn new(options: Options) -> Result<Self> {
        let device = Arc::new(Device::new(options.validation, options.device.as_deref())?);
        Renderer::on(device, vk::PipelineCache::null(), options)
    }

    /// A renderer on the caller's Vulkan: their instance, device, queue, and (where `raw` has
    /// them) allocator and pipeline cache, checked for what vkshade needs
    /// ([`crate::vk::RawVulkan`]); vkshade destroys none of them. `options.validation` and
    /// `options.device` do not apply: the instance and device are the caller's.
    ///
    /// # Safety
    /// As [`Device::from_raw`]: the handles are valid and outlive the renderer and everything
    /// prepared with it, and the caller's own submissions to the queue do not overlap
    /// vkshade's.
    pub unsafe fn from_raw(raw: crate::vk::RawVulkan, options: Options) -> Result<Self> {
        let cache = raw.pipeline_cache;
        // SAFETY: the caller's promise, passed on.
        let device = Arc::new(unsafe { Device::from_raw(raw) }?);
        Renderer::on(device, cache, options)
    }

    /// The renderer on `device`, with the caller's pipeline cache where it is not null.
    fn on(device: Arc<Device>, external_cache: vk::PipelineCache, options: Options) -> Result<Self> {
        let mut stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        if device.has_geometry_shader() {
            stages |= vk::ShaderStageFlags::GEOMETRY;
        }
        let set_layout = DescriptorSetLayout::new(
            &device,
            &[(vk::DescriptorType::UNIFORM_BUFFER, stages), (vk::DescriptorType::UNIFORM_BUFFER, stages)],
        )?;
        let pipeline_layout = Arc::new(PipelineLayout::new(&device, &[&set_layout])?);
        let texture_layout = DescriptorSetLayout::new(&device, &[(vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::FRAGMENT)])?;
        let textured_layout = Arc::new(PipelineLayout::new(&device, &[&set_layout, &texture_layout])?);
        let mut notes = Vec::new();
        let cache_file = match external_cache == vk::PipelineCache::null() {
            true => options.pipeline_cache_dir.map(|dir| dir.join(format!("pipelines-{}.bin", device.pipeline_cache_uuid()))),
            false => None,
        };
        let saved = match &cache_file {
            Some(file) if file.exists() => match std::fs::read(file) {
                Ok(data) => Some(data),
                Err(e) => {
                    notes.push(format!("pipeline cache {} is not readable ({e}): starting without it", file.display()));
                    None
                }
            },
            _ => None,
        };
        let (cache, refused) = match external_cache == vk::PipelineCache::null() {
            true => PipelineCache::new(&device, saved.as_deref())?,
            false => (PipelineCache::borrowed(&device, external_cache), None),
        };
        if let (Some(why), Some(file)) = (refused, &cache_file) {
            notes.push(format!("pipeline cache {} is {why}: ignored, and replaced when saved", file.display()));
        }
        Ok(Renderer {
            uber: options.uber,
            memory_budget: options.memory_budget,
            frame_timeout: options.frame_timeout,
            notes,
            cache_file,
            pipelines: HashMap::new(),
            modules: HashMap::new(),
            #[cfg(feature = "runtime-glsl")]
            shaders: None,
            cache,
            passes: HashMap::new(),
            pipeline_layout,
            textured_layout,
            texture_layout,
            set_layout,
            choices: accuracy::Kept::default(),
            device,
        })
    }

    /// Draws with the GLSL of `folder` from now on (`None`: the SPIR-V built in), compiled when
    /// a scene first needs a stage: a student's edited `lighting.glsl` without a rebuild
    /// (`vkshade watch --shaders`). The pipelines made so far are dropped (what was prepared with
    /// them keeps its own); a GLSL error is `Error::Glsl` from the `prepare` or `render` that
    /// compiles it.
    ///
    /// # Safety
    /// glslang checks the GLSL, not that it still fits what vkshade binds: every stage the folder
    /// changes keeps `glsl/`'s interface (its inputs and outputs at their locations, its uniform
    /// blocks at their bindings with their layout, no new descriptor or push constant:
    /// `docs/engine.md`). A stage that reads past what vkshade binds is undefined behaviour on
    /// the GPU; the validation layer reports most such mismatches when the pipeline is made.
    #[cfg(feature = "runtime-glsl")]
    pub unsafe fn set_shaders(&mut self, folder: Option<crate::vk::Folder>) {
        self.shaders = folder;
        self.pipelines.clear();
        self.modules.clear();
    }

    /// vkshade's device: its raw handles, allocator and queue (`Device::raw`, `Device::submit`).
    pub fn device(&self) -> &Arc<Device> {
        &self.device
    }

    /// The descriptor set layouts every pipeline is made with: set 0 (binding 0 the
    /// `SceneBlock`, binding 1 the `ObjectBlock`) and set 1 of the textured pipelines (binding 0
    /// the base colour texture), for an engine's own pipelines to share (`docs/engine.md`).
    pub fn descriptor_set_layouts(&self) -> (vk::DescriptorSetLayout, vk::DescriptorSetLayout) {
        (self.set_layout.raw(), self.texture_layout.raw())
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

    /// What the renderer noticed and worked around (an unusable pipeline cache file, ...), for
    /// its user to tell.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// Writes the pipeline cache to its file (whole or not at all), where the options named a
    /// folder; returns the file.
    pub fn save_pipeline_cache(&self) -> Result<Option<PathBuf>> {
        let Some(file) = &self.cache_file else { return Ok(None) };
        let data = self.cache.data()?;
        let dir = file.parent().expect("a file in a folder");
        std::fs::create_dir_all(dir).map_err(|error| Error::Io { path: dir.to_path_buf(), error })?;
        crate::output::write(file, |w| std::io::Write::write_all(w, &data).map_err(|error| Error::Io { path: file.clone(), error }))?;
        Ok(Some(file.clone()))
    }

    /// The MSAA sample counts the device offers for colour and depth together, ascending.
    pub fn sample_counts(&self) -> Vec<u32> {
        let offered = self.device.framebuffer_sample_counts();
        [1, 2, 4, 8].into_iter().filter(|&n| offered.contains(plan::sample_flag(n))).collect()
    }

    /// Where in a pixel the device puts its samples when a scene asks for `requested` (it uses
    /// the most it offers up to that): x right, y down, in [0, 1).
    pub fn sample_positions(&self, requested: u32) -> Result<&'static [(f64, f64)]> {
        let samples = plan::usable_samples(requested, self.device.framebuffer_sample_counts());
        let standard = if samples == 1 || self.device.standard_sample_locations() {
            crate::pixel::standard_sample_positions(samples)
        } else {
            None
        };
        standard.ok_or_else(|| Error::Unsupported {
            device: self.device_description(),
            what: format!("{samples}x MSAA at Vulkan's standard sample positions"),
        })
    }

    /// What `scene` will take in memory, refused (`Error::OverBudget`) where that is more than
    /// the options' memory budget. Building the plan builds the meshes: check this first. It
    /// takes the scene as it is: `prepare` checks a scene with an error budget as the budget
    /// chooses it (its segments, and a mesh of its own for an object mixed by region).
    pub fn check_memory(&self, scene: &Scene) -> Result<MemoryEstimate> {
        MemoryEstimate::check(scene, self.memory_budget)
    }

    /// Makes everything a frame of `scene` needs on the device, compiling the pipelines that are
    /// not cached yet (the time that takes is [`Prepared::compile_time`]). The scene is
    /// validated first ([`Scene::validate`]): one built in code is held to a file's rules. An
    /// error budget the scene names chooses for its camera, for as many frames as wanted
    /// ([`accuracy::Choice::for_scene`]); the format's default budget is the command line's and
    /// the window's ([`Renderer::choose`] and [`Renderer::prepare_chosen`] apply it).
    pub fn prepare(&mut self, scene: &Scene) -> Result<Prepared> {
        let choice = self.named(scene)?;
        self.prepare_chosen(scene, choice)
    }

    /// [`Renderer::prepare`] as an error budget's `choice` chose (made for this scene with
    /// [`accuracy::Choice::new`]: for a sequence's cameras, one frame, ...; None: as the scene
    /// is). A choice that does not hold for the scene is refused (`Error::Changed`).
    pub fn prepare_chosen(&mut self, scene: &Scene, choice: Option<accuracy::Choice>) -> Result<Prepared> {
        let (scene, meshes, plan) = self.checked_plan(scene, choice)?;
        let scene = &*scene;
        let max = self.device.max_image_dimension();
        if plan.width > max || plan.height > max {
            return Err(Error::Unsupported {
                device: self.device_description(),
                what: format!("{}x{} exceeds the largest image, {max}x{max}", plan.width, plan.height),
            });
        }
        let image_bytes = plan.width as u64 * plan.height as u64 * plan.bytes_per_pixel() * plan.samples as u64;
        if let Some(max) = self.device.max_image_bytes(plan.color_format()).filter(|&max| image_bytes > max) {
            let fewer = if plan.samples > 1 { "use fewer samples (--samples 1) or a smaller image" } else { "use a smaller image" };
            return Err(Error::Unsupported {
                device: self.device_description(),
                what: format!(
                    "a {}x{} image at {} sample(s) takes {}, more than its largest image ({}): {fewer}",
                    plan.width,
                    plan.height,
                    plan.samples,
                    mib(image_bytes),
                    mib(max)
                ),
            });
        }
        let host_read = self.device.linear_color_attachment(plan.color_format());
        let pass = self.pass(PassKey { format: plan.color_format(), samples: plan.samples, depth: plan.depth, host_read })?;
        let target = Target {
            depth_format: plan.depth.then_some(DEPTH_FORMAT),
            samples: plan.samples,
            // SAFETY: the renderer's own pass, made for this plan's formats and samples, kept
            // in its pass cache for as long as the renderer lives.
            ..unsafe { Target::render_pass(pass.raw, 0, plan.color_format()) }
        };
        let frame_timeout = self.frame_timeout.unwrap_or_else(|| plan.frame_timeout());
        let drawable = self.drawable(scene, meshes, plan, target)?;
        Prepared::new(drawable, pass, host_read, scene, frame_timeout)
    }

    /// Makes everything `scene`'s draws need on the device, for the caller's `target`: the
    /// meshes in device-local memory (uploaded now, in one submission waited for), the uniform
    /// buffers and descriptor sets of each frame in flight, and the pipelines for the target's
    /// pass. What the returned [`Drawable`] records then draws into the caller's frame.
    ///
    /// The scene is validated first ([`Scene::validate`]). Refused (`Error::Unsupported`) where
    /// the target cannot show the scene: flat shading
    /// without geometry shaders, dynamic rendering where the device does not have it on, a
    /// sample count the device does not offer, formats that cannot be the attachments they are
    /// given as, no depth attachment for objects that can hide each other.
    pub fn prepare_for(&mut self, scene: &Scene, target: &Target) -> Result<Drawable> {
        let choice = self.named(scene)?;
        self.prepare_for_chosen(scene, target, choice)
    }

    /// [`Renderer::prepare_for`] as an error budget's `choice` chose (made for this scene with
    /// [`accuracy::Choice::new`]: for an orbit about the target, say; None: as the scene is).
    /// A choice that does not hold for the scene is refused (`Error::Changed`).
    pub fn prepare_for_chosen(&mut self, scene: &Scene, target: &Target, choice: Option<accuracy::Choice>) -> Result<Drawable> {
        let (scene, meshes, plan) = self.checked_plan(scene, choice)?;
        let scene = &*scene;
        let refuse = |what: String| Err(Error::Unsupported { device: self.device_description(), what });
        if target.pass == TargetPass::Dynamic && !self.device.has_dynamic_rendering() {
            return refuse("a dynamic-rendering target needs the dynamicRendering feature on".into());
        }
        if !self.sample_counts().contains(&target.samples) {
            return refuse(format!("{} samples per pixel (it offers {:?})", target.samples, self.sample_counts()));
        }
        if !(1..=target::MAX_FRAMES_IN_FLIGHT).contains(&target.frames_in_flight) {
            let message = format!("{} frames in flight: a target has 1 to {}", target.frames_in_flight, target::MAX_FRAMES_IN_FLIGHT);
            return Err(Error::InvalidArgument { message });
        }
        if !self.device.optimal_format_feature(target.color_format, vk::FormatFeatureFlags::COLOR_ATTACHMENT) {
            return refuse(format!("{:?} as a colour attachment", target.color_format));
        }
        let depth_feature = vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT;
        if let Some(depth) = target.depth_format.filter(|&f| !self.device.optimal_format_feature(f, depth_feature)) {
            return refuse(format!("{depth:?} as a depth attachment"));
        }
        if plan.depth && target.depth_format.is_none() {
            return refuse("this scene's objects can hide each other: the target needs a depth attachment".into());
        }
        self.drawable(scene, meshes, plan.for_target(target), *target)
    }

    /// Lets go of the pipelines cached for `target`'s render pass (before the caller destroys
    /// it): the next [`Renderer::prepare_for`] with that pass creates them again.
    pub fn forget_target(&mut self, target: &Target) {
        self.pipelines.retain(|key, _| key.target.pass != target.pass);
    }

    /// Renders one frame of `scene`: [`Renderer::prepare`], then [`Prepared::draw`].
    pub fn render(&mut self, scene: &Scene) -> Result<Frame> {
        self.prepare(scene)?.draw()
    }
}
