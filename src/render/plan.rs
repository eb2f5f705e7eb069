//! What one scene needs from the GPU, decided before anything is created, and what is left out.

use std::sync::Arc;

use ash::vk;

mod kinds;

pub use kinds::*;
use kinds::{rate_bits, slot_kind, SLOT_CONSTANTS};
use super::cull::{self, Culled};
use super::gpu::LightingFrame;
use crate::lighting;
use super::target::Target;
use crate::mesh::Mesh;
use crate::pixel::{ColorEncoding, PixelFormat};
use crate::scene::{Interpolation, MeshSource, Model, Object, Scene, Term};

/// The pipeline variants and attachments a scene needs. `Display` prints it, with what was left
/// out and why.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Plan {
    /// The image's width, pixels.
    pub width: u32,
    /// The image's height, pixels.
    pub height: u32,
    /// MSAA samples the scene asked for, and what is used: the most the device offers up to that.
    pub requested_samples: u32,
    /// See `requested_samples`.
    pub samples: u32,
    /// The colour encoding.
    pub color: ColorEncoding,
    /// 8-bit or float.
    pub format: PixelFormat,
    /// The scene's reflection model.
    pub model: Model,
    /// Flat, Gouraud or Phong.
    pub interpolation: Interpolation,
    /// The scene's lights.
    pub num_lights: usize,
    /// The scene's two-sided lighting.
    pub two_sided: bool,
    /// The whole equation, or the one term of it shown (`[output] term`).
    pub term: Term,
    /// The slide's code as written (`[shading] literal`).
    pub literal: bool,
    /// The uniform-driven pipeline (the lecture's loop over `uNumLights` with its type switch),
    /// with none of what the specialised plan leaves out; kept to measure against.
    pub uber: bool,
    /// Whether the pass has a depth attachment: not for one convex object whose back faces are
    /// culled (or a plane), where nothing can hide anything.
    pub depth: bool,
    /// The most, in 8-bit steps, that the lights culled from an object may change a pixel.
    pub light_cull_threshold: f64,
    /// Per object, what its pipeline evaluates and leaves out.
    pub objects: Vec<ObjectPlan>,
    /// What loading the scene's models skipped or made up (`Scene::notes`).
    pub notes: Vec<String>,
    /// The caller's target, for a plan of [`super::Renderer::prepare_for`]: then the samples,
    /// the formats and the depth attachment are the target's, and `width` and `height` (the
    /// scene's `[output]`) are not the size drawn at: that is the area given to
    /// [`super::Drawable::update`] and [`super::Drawable::record`].
    pub target: Option<Target>,
    /// What the scene's error budget chose (`[output] error_budget`), where it has one: the
    /// objects' interpolations and segments above are these.
    pub budget: Option<super::accuracy::Choice>,
}

/// What one object is drawn with.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ObjectPlan {
    /// The mesh's name: `sphere`, `cube`, ..., or the glTF file's primitive.
    pub mesh: String,
    /// Its triangles.
    pub triangles: usize,
    /// Flat, Gouraud or Phong: the object's own (an error budget's choice), else the scene's.
    pub interpolation: Interpolation,
    /// Closed meshes seen from outside never show back faces: the rasteriser drops them.
    pub cull_back_faces: bool,
    /// A mirroring transform (det M < 0) turns the winding inside out; the indices are flipped.
    pub flip_winding: bool,
    /// The lights this object's pipeline evaluates, in slot order.
    pub slots: Vec<Slot>,
    /// Its model and two-sidedness: the scene's, or its material's own (glTF unlit,
    /// doubleSided).
    pub model: Model,
    /// See `model`.
    pub two_sided: bool,
    /// The lights left out of this object's pipeline, with their largest contribution to it.
    pub culled: Vec<Culled>,
    /// A specular exponent above 1000 (`PRECISE_EXPONENT`): cos^e from sin^2.
    pub precise_specular: bool,
    /// The mesh has vertex colours (they multiply Ka, Kd and the surface colour).
    pub vertex_colours: bool,
    /// It is drawn with its base colour texture (Phong interpolation: the texture multiplies
    /// per fragment).
    pub textured: bool,
    /// Its texture's name (`/textures/0 (image 0, 512x512)`), where it has one.
    pub texture: Option<String>,
    /// Mixed rate by region (an error budget's choice): its draws, each a range of its
    /// triangles with its slots' kinds; empty where it is drawn whole with `slots`' kinds.
    pub regions: Vec<RegionDraw>,
}

/// One draw of an object at mixed rate by region: a range of its mesh's indices, and the kind
/// of each of its slots there.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct RegionDraw {
    /// The first index.
    pub first: u32,
    /// How many indices.
    pub count: u32,
    /// Per slot, in slot order.
    pub kinds: Vec<u32>,
}

/// A light slot of an object's pipeline: which of the scene's lights, and its kind (a
/// specialisation constant, `KIND_*` in glsl/lighting.glsl).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slot {
    /// The light's index in the scene.
    pub light: usize,
    /// The slot's kind: `LightType` and the `KIND_*` bits.
    pub kind: u32,
}

impl Plan {
    /// What `scene` needs from a device with `device_samples`, through its `meshes` (one per
    /// object); `uber`: the uniform-driven pipeline, culling nothing.
    pub fn new(scene: &Scene, meshes: &[Arc<Mesh>], device_samples: vk::SampleCountFlags, uber: bool) -> Plan {
        let lights: Vec<lighting::Light> = scene.lights.iter().map(lighting::Light::from_scene).collect();
        let two_sided = scene.shading.two_sided;
        // Gooch and unlit shading have no loop over the lights: nothing to specialise or cull.
        let loops_over_lights = |model: Model| !matches!(model, Model::Gooch | Model::Unlit);
        // A factor of a light is shown however faint the light.
        let term = scene.output.term;
        let culled = if uber || term.is_factor() { vec![Vec::new(); scene.objects.len()] } else { cull::culled_lights(scene) };
        let objects: Vec<ObjectPlan> = scene
            .objects
            .iter()
            .zip(meshes)
            .zip(culled)
            .map(|((object, mesh), culled)| {
                let (model, two_sided) = (object.model(&scene.shading), object.lit_two_sided(&scene.shading));
                let culled = if loops_over_lights(model) { culled } else { Vec::new() };
                let material = lighting::Material::from_scene(&object.material);
                let bounds = cull::Bounds::of(object);
                let lit = model != Model::Unlit;
                let slots = (0..lights.len())
                    .filter(|&i| lit && !culled.iter().any(|c| c.light == i))
                    .map(|i| Slot { light: i, kind: slot_kind(&lights[i], &material, &bounds, &LightingFrame::of(object)) })
                    .collect();
                ObjectPlan {
                    mesh: match &object.mesh {
                        MeshSource::Model(data) => data.label.clone(),
                        other => other.name().to_string(),
                    },
                    triangles: mesh.triangle_count(),
                    interpolation: object.interpolation(&scene.shading),
                    cull_back_faces: mesh.closed && !two_sided,
                    flip_winding: object.model_matrix().determinant() < 0.0,
                    slots,
                    culled,
                    model,
                    two_sided,
                    precise_specular: precise_specular(model, &material),
                    vertex_colours: !mesh.colours.is_empty(),
                    textured: object.texture.is_some() && !mesh.uvs.is_empty() && object.interpolation(&scene.shading) == Interpolation::Phong,
                    texture: object.texture.as_ref().map(|t| t.label.clone()),
                    regions: Vec::new(),
                }
            })
            .collect();
        // One object cannot hide itself where it is convex and only its front faces are drawn.
        let self_hiding = |o: &Object, p: &ObjectPlan| match o.mesh {
            MeshSource::Plane => false,
            MeshSource::Sphere | MeshSource::Cube => !p.cull_back_faces,
            MeshSource::Torus | MeshSource::Model(_) => true,
        };
        let depth = uber || objects.len() > 1 || scene.objects.iter().zip(&objects).any(|(o, p)| self_hiding(o, p));
        Plan {
            width: scene.output.width,
            height: scene.output.height,
            requested_samples: scene.output.samples,
            samples: usable_samples(scene.output.samples, device_samples),
            color: scene.output.color,
            format: scene.output.format,
            model: scene.shading.model,
            interpolation: scene.shading.interpolation,
            num_lights: lights.len(),
            two_sided,
            term,
            literal: scene.shading.literal,
            uber,
            depth,
            light_cull_threshold: scene.shading.light_cull_threshold,
            objects,
            notes: scene.notes.clone(),
            target: None,
            budget: None,
        }
    }

    /// This plan under an error budget's `choice` (where there is one), drawing `meshes` (the
    /// choice's, [`super::accuracy::ObjectChoice::mesh`]): each slot gets its rate's kind bit
    /// (`KIND_VERTEX_*`, ...) in each of the object's draws ([`super::accuracy::ObjectChoice::draws`]),
    /// one per range of its mesh where it is mixed by region. The uniform-driven pipeline
    /// evaluates every light per fragment whatever the choice.
    pub(super) fn with_budget(mut self, choice: Option<super::accuracy::Choice>, meshes: &[Arc<Mesh>]) -> Plan {
        if !self.uber {
            for ((object, chosen), mesh) in self.objects.iter_mut().zip(choice.iter().flat_map(|c| &c.objects)).zip(meshes) {
                let kinds = |rates: &[super::accuracy::Rate]| object.slots.iter().map(|slot| slot.kind | rate_bits(rates.get(slot.light))).collect::<Vec<u32>>();
                match chosen.draws(mesh).as_slice() {
                    [(rates, None)] => {
                        let kinds = kinds(rates);
                        for (slot, kind) in object.slots.iter_mut().zip(kinds) {
                            slot.kind = kind;
                        }
                    }
                    draws => object.regions = draws.iter().map(|(rates, range)| {
                        let (first, count) = range.unwrap_or((0, 3 * object.triangles as u32));
                        RegionDraw { first, count, kinds: kinds(rates) }
                    }).collect(),
                }
            }
        }
        Plan { budget: choice, ..self }
    }

    /// This plan for the caller's `target`: its samples and its depth attachment.
    pub(super) fn for_target(self, target: &Target) -> Plan {
        Plan { requested_samples: target.samples, samples: target.samples, depth: target.depth_format.is_some(), target: Some(*target), ..self }
    }

    /// The MSAA sample count, as Vulkan's flag.
    pub fn sample_count(&self) -> vk::SampleCountFlags {
        sample_flag(self.samples)
    }

    /// The colour target: 8-bit (encoded to sRGB on store where asked), or linear float.
    pub fn color_format(&self) -> vk::Format {
        match (self.format, self.color) {
            (PixelFormat::Rgba32F, _) => vk::Format::R32G32B32A32_SFLOAT,
            (PixelFormat::Rgba8, ColorEncoding::Linear) => vk::Format::R8G8B8A8_UNORM,
            (PixelFormat::Rgba8, ColorEncoding::Srgb) => vk::Format::R8G8B8A8_SRGB,
        }
    }

    /// How long a frame of this plan may take before the wait for it gives up: a minute, and
    /// far more than a CPU device needs for its triangles (1 µs each) and its lit samples (100 ns
    /// a light), so only a hang or a lost device reaches it.
    pub fn frame_timeout(&self) -> std::time::Duration {
        let triangles: u64 = self.objects.iter().map(|o| o.triangles as u64).sum();
        let lights = self.objects.iter().map(|o| o.slots.len()).max().unwrap_or(0) as u64 + 1;
        let samples = self.width as u64 * self.height as u64 * self.samples as u64 * lights;
        std::time::Duration::from_secs(60) + std::time::Duration::from_nanos(triangles * 1000 + samples * 100)
    }

    /// Bytes per pixel of the colour target, as read back.
    pub fn bytes_per_pixel(&self) -> u64 {
        self.format.bytes_per_pixel()
    }

    /// The specialization constants of an object's shaders, in `constant_id` order
    /// (glsl/lighting.glsl): two-sided, the model, the light count (-1: the uber pipeline's
    /// uniforms), each slot's kind, whether the specular exponent needs pow_cos, whether Ka and
    /// Kd are multiplied by a vertex colour or texture, the term shown, the slide as written, and
    /// the samples per pixel.
    /// An object past the plan's is `Error::InvalidArgument`.
    pub fn specialization(&self, object: usize) -> crate::Result<[u32; SPECIALIZATION_CONSTANTS]> {
        self.object(object).map(|_| self.constants(object))
    }

    /// Object `object`'s plan, or why there is none.
    fn object(&self, object: usize) -> crate::Result<&ObjectPlan> {
        self.objects.get(object).ok_or_else(|| crate::Error::InvalidArgument {
            message: format!("object {object}: the plan has {} objects, counted from 0", self.objects.len()),
        })
    }

    /// [`Plan::specialization`] of an object the plan has.
    pub(crate) fn constants(&self, object: usize) -> [u32; SPECIALIZATION_CONSTANTS] {
        let model = match self.objects[object].model {
            Model::Phong => 0,
            Model::BlinnPhong => 1,
            Model::Toon => 2,
            Model::Gooch => 3,
            Model::Unlit => 4,
        };
        let mut constants = [0u32; SPECIALIZATION_CONSTANTS];
        constants[0] = self.objects[object].two_sided as u32;
        constants[1] = model;
        let slots = &self.objects[object].slots;
        constants[2] = if self.uber { -1i32 as u32 } else { slots.len() as u32 };
        for (constant, slot) in constants[SLOT_CONSTANTS].iter_mut().zip(slots) {
            *constant = if self.uber { 0 } else { slot.kind };
        }
        constants[10] = (self.uber || self.objects[object].precise_specular) as u32;
        constants[11] = (self.objects[object].vertex_colours || self.objects[object].textured) as u32;
        constants[12] = self.term.constant();
        constants[13] = self.literal as u32;
        constants[14] = self.samples;
        constants
    }

    /// The specialization constants of region `region`'s draw of object `object`
    /// (`ObjectPlan::regions`): the object's, with the region's kinds in the slots.
    pub(crate) fn region_specialization(&self, object: usize, region: usize) -> [u32; SPECIALIZATION_CONSTANTS] {
        let mut constants = self.constants(object);
        for (constant, kind) in constants[SLOT_CONSTANTS].iter_mut().zip(&self.objects[object].regions[region].kinds) {
            *constant = *kind;
        }
        constants
    }

    /// Each of object `object`'s draws: its specialization constants and its range of indices
    /// (first, count; None: all of them).
    pub(crate) fn draws(&self, object: usize) -> Vec<([u32; SPECIALIZATION_CONSTANTS], Option<(u32, u32)>)> {
        match self.objects[object].regions.len() {
            0 => vec![(self.constants(object), None)],
            n => (0..n).map(|r| (self.region_specialization(object, r), Some((self.objects[object].regions[r].first, self.objects[object].regions[r].count)))).collect(),
        }
    }

    /// The shader files of object `object`'s pipeline: vertex, geometry (if any), fragment.
    /// An object past the plan's is `Error::InvalidArgument`.
    pub fn stages(&self, object: usize) -> crate::Result<(&'static str, Option<&'static str>, &'static str)> {
        let o = self.object(object)?;
        Ok(stage_files(o.interpolation, o.textured, mixed_rate(&self.constants(object))))
    }

    /// Whether object `object`'s vertex buffer carries normals (flat shading uses face normals
    /// instead). An object past the plan's is `Error::InvalidArgument`.
    pub fn vertex_normals(&self, object: usize) -> crate::Result<bool> {
        Ok(self.object(object)?.interpolation != Interpolation::Flat)
    }

    /// Whether some object is flat shaded (which needs geometry shaders).
    pub fn any_flat(&self) -> bool {
        self.objects.iter().any(|o| o.interpolation == Interpolation::Flat)
    }

}

/// The shader files (in `glsl/`) of a pipeline: vertex, geometry (if any), fragment.
pub(crate) fn stage_files(interpolation: Interpolation, textured: bool, mixed: bool) -> (&'static str, Option<&'static str>, &'static str) {
    match interpolation {
        Interpolation::Flat => ("flat.vert", Some("flat.geom"), "flat.frag"),
        Interpolation::Gouraud => ("gouraud.vert", None, "gouraud.frag"),
        Interpolation::Phong if textured => ("phong_textured.vert", None, "phong_textured.frag"),
        Interpolation::Phong if mixed => ("phong_mixed.vert", None, "phong_mixed.frag"),
        Interpolation::Phong => ("phong.vert", None, "phong.frag"),
    }
}

/// The most samples the device offers up to `requested`.
pub(crate) fn usable_samples(requested: u32, device_samples: vk::SampleCountFlags) -> u32 {
    [8, 4, 2, 1].into_iter().find(|&n| n <= requested && device_samples.contains(sample_flag(n))).unwrap_or(1)
}

pub(crate) fn sample_flag(n: u32) -> vk::SampleCountFlags {
    match n {
        2 => vk::SampleCountFlags::TYPE_2,
        4 => vk::SampleCountFlags::TYPE_4,
        8 => vk::SampleCountFlags::TYPE_8,
        _ => vk::SampleCountFlags::TYPE_1,
    }
}
