//! The panel (egui): the switches the keys change, and sliders for every light, every
//! material and the global ambient, beside what the plan leaves out, the frame's GPU time and
//! the camera as a scene file's `[camera]` lines. A broken edit's message is shown over the
//! scene whether or not the panel is.

use egui::{Color32, ComboBox, Context, DragValue, RichText, Slider, Ui};
use glam::DVec3;

use super::controls::{self, Action, Switches};
use crate::scene::{materials, Cone, Light, LightKind, MeshSource, Scene, INTERPOLATIONS, MODELS, TERMS};

/// What the panel shows besides what it edits.
pub(crate) struct Info<'a> {
    pub(crate) shown: &'a Scene,
    pub(crate) left_out: &'a [String],
    pub(crate) gpu: Option<super::frames::GpuTimes>,
    pub(crate) fps: f64,
    pub(crate) camera: &'a str,
    pub(crate) error: Option<&'a str>,
    pub(crate) note: Option<&'a str>,
    pub(crate) samples: &'a [u32],
    pub(crate) visible: bool,
}

/// Draws the panel; edits `scene` (the scene as read, with the panel's edits) and `switches`;
/// returns the buttons pressed.
pub(crate) fn show(ctx: &Context, info: &Info<'_>, scene: &mut Scene, switches: &mut Switches) -> Vec<Action> {
    let mut actions = Vec::new();
    if let Some(error) = info.error {
        egui::Area::new(egui::Id::new("error")).anchor(egui::Align2::LEFT_BOTTOM, [8.0, -8.0]).show(ctx, |ui| {
            egui::Frame::popup(ui.style()).fill(Color32::from_rgb(90, 0, 0)).show(ui, |ui| {
                ui.label(RichText::new(error).color(Color32::WHITE).monospace());
                ui.label(RichText::new("the last good frame stays; save the file again to retry").color(Color32::LIGHT_GRAY));
            });
        });
    }
    if !info.visible {
        return actions;
    }
    let height = (ctx.content_rect().height() - 24.0).max(100.0);
    egui::Window::new("vkshade").default_pos([8.0, 8.0]).default_width(290.0).default_height(height).max_height(height).vscroll(true).show(ctx, |ui| {
        {
            status(ui, info);
            switches_ui(ui, info, switches);
            ui.horizontal(|ui| {
                for (label, action) in [("Save scene (S)", Action::SaveScene), ("Save PNG (P)", Action::SaveImage), ("Reset camera (R)", Action::ResetCamera)] {
                    if ui.button(label).clicked() {
                        actions.push(action);
                    }
                }
            });
            egui::CollapsingHeader::new("Lights").default_open(true).show(ui, |ui| lights_ui(ui, scene));
            ui.collapsing("Materials", |ui| materials_ui(ui, scene));
            ui.collapsing("Camera", |ui| {
                ui.monospace(info.camera);
            });
            ui.collapsing(format!("Left out ({})", info.left_out.len()), |ui| {
                for line in info.left_out {
                    ui.label(line);
                }
            });
        }
    });
    actions
}

fn status(ui: &mut Ui, info: &Info<'_>) {
    ui.label(controls::describe(info.shown, None));
    match info.gpu {
        Some(t) => ui.label(format!("GPU: scene {:.2} ms, panel {:.2} ms; {:.0} frames/s", t.scene_ms, t.panel_ms, info.fps)),
        None => ui.label(format!("{:.0} frames/s", info.fps)),
    };
    if let Some(note) = info.note {
        ui.label(RichText::new(note).italics());
    }
}

fn switches_ui(ui: &mut Ui, info: &Info<'_>, s: &mut Switches) {
    let shown = info.shown;
    egui::Grid::new("switches").num_columns(2).show(ui, |ui| {
        let mut model = shown.shading.model;
        combo(ui, "model", &mut model, MODELS);
        if model != shown.shading.model {
            s.model = Some(model);
        }
        let mut interpolation = shown.shading.interpolation;
        combo(ui, "interpolation", &mut interpolation, INTERPOLATIONS);
        if interpolation != shown.shading.interpolation {
            s.interpolation = Some(interpolation);
        }
        let mut term = shown.output.term;
        combo(ui, "term", &mut term, TERMS);
        if term != shown.output.term {
            s.term = Some(term);
        }
        ui.label("samples");
        let mut samples = shown.output.samples;
        ui.horizontal(|ui| {
            for &n in info.samples {
                ui.selectable_value(&mut samples, n, n.to_string());
            }
        });
        ui.end_row();
        if samples != shown.output.samples {
            s.samples = Some(samples);
        }
        if shown.objects.iter().any(|o| !matches!(o.mesh, MeshSource::Model(_))) {
            ui.label("segments");
            let now = shown.objects.iter().filter(|o| !matches!(o.mesh, MeshSource::Model(_))).map(|o| o.segments).max().unwrap_or(64);
            let mut segments = now;
            ui.add(Slider::new(&mut segments, 6..=1024).logarithmic(true));
            ui.end_row();
            if segments != now {
                s.segments = Some(segments);
            }
        }
        let mut literal = shown.shading.literal;
        ui.label("literal");
        ui.checkbox(&mut literal, "the slide's code as written");
        ui.end_row();
        if literal != shown.shading.literal {
            s.literal = Some(literal);
        }
    });
}

fn combo<T: Copy + PartialEq>(ui: &mut Ui, label: &str, value: &mut T, list: &[(&str, T)]) {
    ui.label(label);
    let name = list.iter().find(|e| e.1 == *value).map_or("?", |e| e.0);
    ComboBox::from_id_salt(label).selected_text(name).show_ui(ui, |ui| {
        for (n, v) in list {
            ui.selectable_value(value, *v, *n);
        }
    });
    ui.end_row();
}

fn colour(ui: &mut Ui, label: &str, value: &mut DVec3) {
    ui.horizontal(|ui| {
        let mut rgb = value.as_vec3().to_array();
        ui.label(label);
        if ui.color_edit_button_rgb(&mut rgb).changed() {
            *value = glam::Vec3::from_array(rgb).as_dvec3();
        }
        for c in [&mut value.x, &mut value.y, &mut value.z] {
            ui.add(DragValue::new(c).speed(0.01).range(0.0..=1.0).max_decimals(3));
        }
    });
}

fn vector(ui: &mut Ui, label: &str, value: &mut DVec3) {
    ui.horizontal(|ui| {
        ui.label(label);
        for c in [&mut value.x, &mut value.y, &mut value.z] {
            ui.add(DragValue::new(c).speed(0.05).max_decimals(3));
        }
    });
}

fn lights_ui(ui: &mut Ui, scene: &mut Scene) {
    ui.horizontal(|ui| {
        ui.label("global ambient");
    });
    colour(ui, "I_a'", &mut scene.shading.global_ambient);
    for (i, light) in scene.lights.iter_mut().enumerate() {
        ui.separator();
        ui.push_id(i, |ui| light_ui(ui, i, light));
    }
}

fn light_ui(ui: &mut Ui, index: usize, light: &mut Light) {
    let kinds = ["point", "directional", "spot"];
    let now = match light.kind {
        LightKind::Point { .. } => 0,
        LightKind::Directional { .. } => 1,
        LightKind::Spot { .. } => 2,
    };
    let mut chosen = now;
    ui.horizontal(|ui| {
        ui.label(RichText::new(format!("light {}", index + 1)).strong());
        for (k, name) in kinds.iter().enumerate() {
            ui.selectable_value(&mut chosen, k, *name);
        }
    });
    if chosen != now {
        light.kind = another_kind(light.kind, chosen);
    }
    match &mut light.kind {
        LightKind::Point { position } => vector(ui, "position", position),
        LightKind::Directional { direction } => vector(ui, "direction", direction),
        LightKind::Spot { position, direction, cone } => {
            vector(ui, "position", position);
            vector(ui, "direction", direction);
            match cone {
                Cone::InnerOuter { inner, outer } => {
                    ui.add(Slider::new(outer, 0.0..=90.0).text("outer angle"));
                    ui.add(Slider::new(inner, 0.0..=90.0).text("inner angle"));
                    *inner = inner.min(*outer);
                }
                Cone::Exponent { cutoff, exponent } => {
                    ui.add(Slider::new(cutoff, 0.0..=90.0).text("cutoff"));
                    ui.add(Slider::new(exponent, 0.0..=1000.0).logarithmic(true).text("exponent"));
                }
            }
        }
    }
    // A zero direction is not a direction: kept as it was.
    if let LightKind::Directional { direction } | LightKind::Spot { direction, .. } = &mut light.kind {
        if direction.length_squared() == 0.0 {
            *direction = DVec3::NEG_Y;
        }
    }
    colour(ui, "La", &mut light.ambient);
    colour(ui, "Ld", &mut light.diffuse);
    colour(ui, "Ls", &mut light.specular);
    if !matches!(light.kind, LightKind::Directional { .. }) {
        ui.horizontal(|ui| {
            ui.label("attenuation a, b, c");
            for c in [&mut light.attenuation.x, &mut light.attenuation.y, &mut light.attenuation.z] {
                ui.add(DragValue::new(c).speed(0.005).range(0.0..=100.0).max_decimals(4));
            }
        });
        if light.attenuation == DVec3::ZERO {
            light.attenuation = DVec3::X;
        }
    }
}

/// The light made `kind` (0 point, 1 directional, 2 spot), keeping what carries over.
fn another_kind(old: LightKind, kind: usize) -> LightKind {
    let (position, direction) = match old {
        LightKind::Point { position } => (position, -position.normalize_or(DVec3::Y)),
        LightKind::Directional { direction } => (-direction.normalize_or(DVec3::NEG_Y) * 4.0, direction),
        LightKind::Spot { position, direction, .. } => (position, direction),
    };
    match kind {
        0 => LightKind::Point { position },
        1 => LightKind::Directional { direction },
        _ => LightKind::Spot { position, direction, cone: Cone::InnerOuter { inner: 12.5, outer: 17.5 } },
    }
}

fn materials_ui(ui: &mut Ui, scene: &mut Scene) {
    for (i, object) in scene.objects.iter_mut().enumerate() {
        ui.push_id(i, |ui| {
            ui.separator();
            ui.label(RichText::new(format!("object {}: {} ({})", i + 1, object.mesh.name(), object.material_name)).strong());
            if matches!(object.mesh, MeshSource::Model(_)) {
                ui.label("a glTF primitive's material is its file's");
                return;
            }
            ComboBox::from_id_salt("classic").selected_text("from the classic table").show_ui(ui, |ui| {
                for name in materials::names() {
                    if ui.selectable_label(false, name).clicked() {
                        if let Some(m) = materials::classic(name) {
                            object.material = m;
                            object.material_name = name.to_string();
                        }
                    }
                }
            });
            let m = &mut object.material;
            colour(ui, "Ka", &mut m.ambient);
            colour(ui, "Kd", &mut m.diffuse);
            colour(ui, "Ks", &mut m.specular);
            colour(ui, "Ke", &mut m.emission);
            ui.add(Slider::new(&mut m.shininess, 0.0..=10000.0).logarithmic(true).text("shininess"));
        });
    }
}
