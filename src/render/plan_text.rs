//! What a plan says: the pipeline and attachments it uses, and everything it leaves out, each
//! with its reason (`vkshade plan`, `render --plan`). It reads the same data the
//! specialisation constants are made from, so the two cannot disagree.

use std::fmt;

use super::cull::Reason;
use super::plan::{Plan, KIND_NO_SPECULAR, KIND_UNATTENUATED};
use super::target::TargetPass;
use crate::scene::{Interpolation, Model, Term};

/// The names of a slot's light type (the low bits of its kind).
fn type_name(kind: u32) -> &'static str {
    match kind & 3 {
        1 => "point",
        2 => "directional",
        _ if kind & super::plan::KIND_EXPONENT != 0 => "spot (exponent)",
        _ => "spot",
    }
}

/// "1", "1 and 3", "1, 3 and 4" (1-based, as a scene file counts its lights).
fn list(items: &[usize]) -> String {
    let names: Vec<String> = items.iter().map(|i| (i + 1).to_string()).collect();
    match names.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

impl Plan {
    /// Whether the lights are specialised (count and kinds as constants, the loop unrolled).
    fn specialised(&self) -> bool {
        !self.uber && !matches!(self.model, Model::Gooch | Model::Unlit)
    }

    /// The scene's lights (0-based) whose slot on some object has all of `bit`.
    fn lights_with(&self, bit: u32) -> Vec<usize> {
        let mut out: Vec<usize> = self.objects.iter().flat_map(|o| &o.slots).filter(|s| s.kind & bit == bit).map(|s| s.light).collect();
        out.sort();
        out.dedup();
        out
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
        if self.term == Term::Full {
            out.push("the code of single terms (no [output] term: the whole equation)".into());
        }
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
        if self.specialised() {
            self.left_out_lights(&mut out);
        }
        if !self.objects.iter().any(|o| o.two_sided) {
            out.push("back-face normal flip (two_sided = false)".into());
        }
        if self.samples == 1 {
            out.push("multisampled colour and depth, and the resolve attachment (samples = 1)".into());
        }
        let culled = self.objects.iter().filter(|o| o.cull_back_faces).count();
        if culled > 0 {
            out.push(format!("back faces of {culled} closed mesh(es) (culled)"));
        }
        if self.depth {
            out.push("depth store (depth is never read back)".into());
        } else {
            out.push("the depth attachment (one convex object, only its front faces drawn: nothing can hide anything)".into());
        }
        for (index, object) in self.objects.iter().enumerate() {
            if let (false, Some(texture)) = (object.textured, &object.texture) {
                out.push(format!("the texture {texture} of object {} (textures are drawn with Phong interpolation)", index + 1));
            }
        }
        if !self.objects.iter().any(|o| o.textured) {
            out.push("texture coordinates and samplers (no object is drawn with a texture)".into());
        }
        if !self.objects.iter().any(|o| o.vertex_colours) {
            out.push("vertex colours (no mesh has them: one white for all vertices)".into());
        }
        out
    }

    fn left_out_lights(&self, out: &mut Vec<String>) {
        out.push("the loop over uNumLights, its type switch and dynamic indexing (the light count and each slot's kind are constants: the loop unrolls)".into());
        for (bits, code) in [(1, "point-light code"), (2, "directional-light code"), (3, "spotlight code")] {
            if !self.objects.iter().flat_map(|o| &o.slots).any(|s| s.kind & 3 == bits) {
                out.push(format!("{code} (no object is lit by such a light)"));
            }
        }
        let most = self.objects.iter().map(|o| o.slots.len()).max().unwrap_or(0);
        if most < crate::scene::MAX_LIGHTS {
            out.push(format!("light slots {}..{} (at most {most} lights per object)", most + 1, crate::scene::MAX_LIGHTS));
        }
        out.push("per-light ambient, emission and global ambient (folded on the CPU into one constant per object)".into());
        let unattenuated: Vec<usize> =
            self.lights_with(KIND_UNATTENUATED).into_iter().filter(|&i| self.light_type(i) != 2).collect();
        if !unattenuated.is_empty() {
            out.push(format!("the attenuation arithmetic of light {} (a, b, c = 1, 0, 0)", list(&unattenuated)));
        }
        let no_specular = self.lights_with(KIND_NO_SPECULAR);
        if !no_specular.is_empty() {
            out.push(format!("the specular term of light {} (Ks Ls = 0)", list(&no_specular)));
        }
        for (index, object) in self.objects.iter().enumerate() {
            for c in &object.culled {
                let why = match c.reason {
                    Reason::NoDirectLight => "it has no diffuse or specular light for it".to_string(),
                    Reason::Behind => "it is behind the plane".to_string(),
                    Reason::OutsideCone => "its cone misses it".to_string(),
                    Reason::Weak => format!(
                        "it adds at most {:.3}/255 there, and the lights culled from it at most {}/255 together",
                        c.bound, self.light_cull_threshold
                    ),
                };
                out.push(format!("light {} on object {} ({}): {why}", c.light + 1, index + 1, object.mesh));
            }
        }
    }

    /// The type bits of scene light `i`, from any slot it has.
    fn light_type(&self, i: usize) -> u32 {
        self.objects.iter().flat_map(|o| &o.slots).find(|s| s.light == i).map_or(0, |s| s.kind & 3)
    }
}

impl Plan {
    /// The target's line and the samples': the caller's (a drawable's) or vkshade's own image.
    fn write_target(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(target) = &self.target {
            let pass = match target.pass {
                TargetPass::RenderPass { subpass, .. } => format!("render pass, subpass {subpass}"),
                TargetPass::Dynamic => "dynamic rendering".to_string(),
            };
            let depth = target.depth_format.map_or("no depth".to_string(), |d| format!("depth {d:?} (reversed Z)"));
            let frames = target.frames_in_flight;
            writeln!(
                f,
                "  target     the caller's ({pass}): {:?}, {depth}, {frames} frame{} in flight, at the size of the area drawn into",
                target.color_format,
                if frames == 1 { "" } else { "s" }
            )?;
            return writeln!(f, "  samples    {} (the target's)", self.samples);
        }
        let depth = if self.depth { "depth D32_SFLOAT (reversed Z)" } else { "no depth" };
        writeln!(f, "  target     {}x{} {:?}, {depth}", self.width, self.height, self.color_format())?;
        if self.samples == self.requested_samples {
            writeln!(f, "  samples    {}", self.samples)
        } else {
            writeln!(f, "  samples    {} (asked for {}; the most this device offers up to that)", self.samples, self.requested_samples)
        }
    }

    /// The shading's, the term's, the slide's and the pipeline's lines.
    fn write_shading(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (vertex, geometry, fragment) = super::plan::stage_files(self.interpolation, false, false);
        let mut stages = [Some(vertex), geometry, Some(fragment)].into_iter().flatten().collect::<Vec<_>>().join(" + ");
        if self.objects.iter().any(|o| o.textured) {
            stages += " (phong_textured.vert + phong_textured.frag for the textured objects)";
        }
        if (0..self.objects.len()).any(|i| self.draws(i).iter().any(|(constants, _)| super::plan::mixed_rate(constants))) {
            stages += " (phong_mixed.vert + phong_mixed.frag for the objects at mixed rate)";
        }
        writeln!(f, "  shading    {:?} model, {:?} interpolation", self.model, self.interpolation)?;
        if self.term != Term::Full {
            let of = if self.term.is_factor() { ", of the one light, as a grey level" } else { "" };
            writeln!(f, "  term       {} ({}){of}, not clamped", self.term.name(), self.term.symbol())?;
        }
        if self.literal {
            writeln!(f, "  literal    the slide's code as written: none of lighting.glsl's guards ([shading] literal)")?;
        }
        let how = if self.uber {
            "uber: the light count and kinds from uniforms (--uber)"
        } else if self.specialised() {
            "specialised per object: the light count and each slot's kind are constants"
        } else {
            "specialised: no loop over the lights"
        };
        writeln!(f, "  pipeline   {stages}, {how}")
    }

    /// The objects' count and the first few, each with its lights and what it has of its own.
    fn write_objects(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let triangles: usize = self.objects.iter().map(|o| o.triangles).sum();
        writeln!(f, "  objects    {} ({} triangles)", self.objects.len(), triangles)?;
        const SHOWN: usize = 8;
        for (index, object) in self.objects.iter().enumerate().take(SHOWN) {
            let lights: Vec<String> = object.slots.iter().map(|s| format!("{} {}", s.light + 1, type_name(s.kind))).collect();
            let lights = if lights.is_empty() { "none".to_string() } else { lights.join(", ") };
            let mut own = Vec::new();
            if object.model != self.model {
                own.push(format!("{:?} (its material)", object.model));
            }
            if object.two_sided && !self.two_sided {
                own.push("two-sided (its material)".to_string());
            }
            if object.interpolation != self.interpolation {
                own.push(format!("{:?} interpolation", object.interpolation));
            }
            if let (true, Some(texture)) = (object.textured, &object.texture) {
                own.push(format!("texture {texture}"));
            }
            if !object.regions.is_empty() {
                own.push(format!("{} draws, one per group of regions (the error budget's mixed rate)", object.regions.len()));
            }
            let own = if own.is_empty() { String::new() } else { format!(", {}", own.join(", ")) };
            writeln!(f, "    {} {:<7} lights: {lights}{own}", index + 1, object.mesh)?;
        }
        if self.objects.len() > SHOWN {
            writeln!(f, "    ... and {} more", self.objects.len() - SHOWN)?;
        }
        Ok(())
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "plan:")?;
        self.write_target(f)?;
        self.write_shading(f)?;
        self.write_objects(f)?;
        if !self.notes.is_empty() {
            writeln!(f, "  models:")?;
            for note in &self.notes {
                writeln!(f, "    - {note}")?;
            }
        }
        writeln!(f, "  left out:")?;
        for item in self.left_out() {
            writeln!(f, "    - {item}")?;
        }
        if let Some(budget) = &self.budget {
            write!(f, "  {budget}")?;
        }
        Ok(())
    }
}
