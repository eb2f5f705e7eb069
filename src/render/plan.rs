//! What one scene needs from the GPU, decided before anything is created, and what is left out.

use std::fmt;

use ash::vk;

use crate::lighting::{self, LightType};
use crate::scene::{ColorEncoding, Interpolation, Mesh, Model, PixelFormat, Scene};

/// The pipeline variant and attachments a scene needs. `Display` prints it, with what was left
/// out and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    pub width: u32,
    pub height: u32,
    /// MSAA samples the scene asked for, and what is used: the most the device offers up to that.
    pub requested_samples: u32,
    pub samples: u32,
    pub color: ColorEncoding,
    pub format: PixelFormat,
    pub model: Model,
    pub interpolation: Interpolation,
    pub num_lights: usize,
    pub point_lights: bool,
    pub directional_lights: bool,
    pub spotlights: bool,
    pub two_sided: bool,
    pub objects: Vec<ObjectPlan>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ObjectPlan {
    pub triangles: usize,
    /// Closed meshes seen from outside never show back faces: the rasteriser drops them.
    pub cull_back_faces: bool,
    /// A mirroring transform (det M < 0) turns the winding inside out; the indices are flipped.
    pub flip_winding: bool,
}

impl Plan {
    pub fn new(scene: &Scene, meshes: &[Mesh], device_samples: vk::SampleCountFlags) -> Plan {
        let lights: Vec<lighting::Light> = scene.lights.iter().map(lighting::Light::from_scene).collect();
        let has = |kind| lights.iter().any(|l| l.kind == kind);
        let samples = usable_samples(scene.output.samples, device_samples);
        let two_sided = scene.shading.two_sided;
        let objects = scene
            .objects
            .iter()
            .zip(meshes)
            .map(|(object, mesh)| ObjectPlan {
                triangles: mesh.triangle_count(),
                cull_back_faces: mesh.closed && !two_sided,
                flip_winding: object.model_matrix().determinant() < 0.0,
            })
            .collect();
        Plan {
            width: scene.output.width,
            height: scene.output.height,
            requested_samples: scene.output.samples,
            samples,
            color: scene.output.color,
            format: scene.output.format,
            model: scene.shading.model,
            interpolation: scene.shading.interpolation,
            num_lights: lights.len(),
            point_lights: has(LightType::Point),
            directional_lights: has(LightType::Directional),
            spotlights: has(LightType::Spot),
            two_sided,
            objects,
        }
    }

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

    /// Bytes per pixel of the colour target, as read back.
    pub fn bytes_per_pixel(&self) -> u64 {
        match self.format {
            PixelFormat::Rgba8 => 4,
            PixelFormat::Rgba32F => 16,
        }
    }

    /// The specialization constants of the shaders, in `constant_id` order (glsl/lighting.glsl).
    pub fn specialization(&self) -> [u32; 5] {
        let model = match self.model {
            Model::Phong => 0,
            Model::BlinnPhong => 1,
            Model::Toon => 2,
            Model::Gooch => 3,
            Model::Unlit => 4,
        };
        [self.point_lights as u32, self.directional_lights as u32, self.spotlights as u32, self.two_sided as u32, model]
    }

    /// The shader files of the pipeline: vertex, geometry (if any), fragment.
    pub fn stages(&self) -> (&'static str, Option<&'static str>, &'static str) {
        match self.interpolation {
            Interpolation::Flat => ("flat.vert", Some("flat.geom"), "flat.frag"),
            Interpolation::Gouraud => ("gouraud.vert", None, "gouraud.frag"),
            Interpolation::Phong => ("phong.vert", None, "phong.frag"),
        }
    }

    /// Whether the vertex buffer carries normals (flat shading uses face normals instead).
    pub fn vertex_normals(&self) -> bool {
        self.interpolation != Interpolation::Flat
    }

    /// What this scene does not pay for.
    pub fn left_out(&self) -> Vec<String> {
        let mut out = Vec::new();
        let others: Vec<&str> = [
            (Model::Phong, "Phong"),
            (Model::BlinnPhong, "Blinn-Phong"),
            (Model::Toon, "toon"),
            (Model::Gooch, "Gooch"),
            (Model::Unlit, "unlit"),
        ]
        .into_iter()
        .filter(|(m, _)| *m != self.model)
        .map(|(_, name)| name)
        .collect();
        out.push(format!("the {} code (not this scene's model)", others.join(", ")));
        match self.interpolation {
            Interpolation::Flat => {
                out.push("vertex normals (flat shading uses each polygon's face normal)".into());
                out.push("per-fragment and per-vertex lighting (once per polygon, at its first vertex)".into());
            }
            Interpolation::Gouraud => out.push("per-fragment lighting (Gouraud lights the vertices)".into()),
            Interpolation::Phong => {}
        }
        match self.model {
            Model::Unlit => out.push("all lighting (unlit draws the surface colour only)".into()),
            Model::Gooch if self.num_lights > 1 => {
                out.push(format!("lights 2..{} (Gooch shading uses the key light, light 1)", self.num_lights))
            }
            _ => {}
        }
        for (present, what) in [
            (self.point_lights, "point-light code"),
            (self.directional_lights, "directional-light code"),
            (self.spotlights, "spotlight code"),
        ] {
            if !present {
                out.push(format!("{what} (no such light in the scene)"));
            }
        }
        if self.num_lights < lighting::MAX_LIGHTS {
            out.push(format!("light slots {}..{} (uNumLights = {})", self.num_lights, lighting::MAX_LIGHTS, self.num_lights));
        }
        if !self.two_sided {
            out.push("back-face normal flip (two_sided = false)".into());
        }
        if self.samples == 1 {
            out.push("multisampled colour and depth, and the resolve attachment (samples = 1)".into());
        }
        let culled = self.objects.iter().filter(|o| o.cull_back_faces).count();
        if culled > 0 {
            out.push(format!("back faces of {culled} closed mesh(es) (culled)"));
        }
        out.push("depth store (depth is never read back)".into());
        out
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

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kinds: Vec<&str> = [(self.point_lights, "point"), (self.directional_lights, "directional"), (self.spotlights, "spot")]
            .into_iter()
            .filter_map(|(on, name)| on.then_some(name))
            .collect();
        writeln!(f, "plan:")?;
        writeln!(f, "  target     {}x{} {:?}, depth D32_SFLOAT (reversed Z)", self.width, self.height, self.color_format())?;
        if self.samples == self.requested_samples {
            writeln!(f, "  samples    {}", self.samples)?;
        } else {
            writeln!(f, "  samples    {} (asked for {}; the most this device offers up to that)", self.samples, self.requested_samples)?;
        }
        let (vertex, geometry, fragment) = self.stages();
        let stages = [Some(vertex), geometry, Some(fragment)].into_iter().flatten().collect::<Vec<_>>().join(" + ");
        writeln!(f, "  shading    {:?} model, {:?} interpolation", self.model, self.interpolation)?;
        writeln!(f, "  pipeline   {stages}, lights: {} of {} [{}]", self.num_lights, lighting::MAX_LIGHTS, kinds.join(", "))?;
        let triangles: usize = self.objects.iter().map(|o| o.triangles).sum();
        writeln!(f, "  objects    {} ({} triangles)", self.objects.len(), triangles)?;
        writeln!(f, "  left out:")?;
        for item in self.left_out() {
            writeln!(f, "    - {item}")?;
        }
        Ok(())
    }
}
