//! The lecture's comparison pictures as labelled grids: each cell a small scene of its own,
//! rendered, then laid out with its label under it and the sheet's title on top.
//!
//! `vkshade sheet` writes them all; [`all`] lists them.

use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::render::Renderer;
use crate::scene::{self, Scene};

mod teaching;

pub use teaching::{robustness, terms, TERMS_SCENE};

/// One picture in a sheet.
pub struct Cell {
    /// The caption under it.
    pub label: String,
    /// What it shows.
    pub scene: Scene,
}

/// A contact sheet: labelled renders of one lecture topic side by side (`vkshade sheet`).
pub struct Sheet {
    /// File-name friendly: `interpolation`, `shininess`, ...
    pub name: &'static str,
    /// The heading above the pictures.
    pub title: String,
    /// Pictures in a row.
    pub columns: usize,
    /// The pictures, row by row.
    pub cells: Vec<Cell>,
}

const BACKGROUND: [u8; 3] = [24, 24, 28];
const INK: [u8; 3] = [230, 230, 230];
/// Glyphs are the 8x8 public-domain font of `font8x8`, drawn at this scale.
const LABEL_SCALE: usize = 2;
const TITLE_SCALE: usize = 2;
const GAP: usize = 8;

impl Sheet {
    /// Renders every cell (with one renderer, so pipelines are shared).
    pub fn render_cells(&self, renderer: &mut Renderer) -> Result<Vec<Frame>> {
        self.cells.iter().map(|cell| renderer.render(&cell.scene)).collect()
    }

    /// Lays rendered cells out in the grid, with labels and the title. Refused
    /// (`Error::InvalidArgument`): no frames, frames of more than one size, or no columns.
    pub fn compose(&self, frames: &[Frame]) -> Result<Frame> {
        let refuse = |message: String| Err(Error::InvalidArgument { message });
        let Some(first) = frames.first() else { return refuse(format!("sheet {}: no frames to lay out", self.name)) };
        if let Some(other) = frames.iter().find(|f| (f.width, f.height) != (first.width, first.height)) {
            let (a, b) = ((first.width, first.height), (other.width, other.height));
            return refuse(format!("sheet {}: its frames are {}x{} and {}x{}; a sheet's cells are one size", self.name, a.0, a.1, b.0, b.1));
        }
        if self.columns == 0 {
            return refuse(format!("sheet {}: 0 columns", self.name));
        }
        let (cw, ch) = (first.width as usize, first.height as usize);
        let label_h = 8 * LABEL_SCALE + 2 * GAP;
        let title_h = 8 * TITLE_SCALE + 2 * GAP;
        let rows = frames.len().div_ceil(self.columns);
        let width = self.columns * (cw + GAP) + GAP;
        let height = title_h + rows * (ch + label_h);
        let mut canvas = Canvas { width, pixels: BACKGROUND.repeat(width * height) };
        // A title too long for the sheet at TITLE_SCALE is drawn smaller.
        let scale = if self.title.chars().count() * 8 * TITLE_SCALE + 2 * GAP <= width { TITLE_SCALE } else { 1 };
        canvas.text(&self.title, GAP, GAP + (TITLE_SCALE - scale) * 4, scale);
        // One label size for the sheet: smaller where a label would not fit under its cell
        // (and cut if it still does not).
        let longest = self.cells.iter().map(|c| c.label.chars().count()).max().unwrap_or(0);
        let scale = if longest * 8 * LABEL_SCALE <= cw { LABEL_SCALE } else { 1 };
        for (i, (frame, cell)) in frames.iter().zip(&self.cells).enumerate() {
            let (x, y) = (GAP + (i % self.columns) * (cw + GAP), title_h + (i / self.columns) * (ch + label_h));
            for row in 0..ch {
                for col in 0..cw {
                    let p = frame.pixel_at(col as u32, row as u32);
                    canvas.set(x + col, y + row, [p[0], p[1], p[2]]);
                }
            }
            let label: String = cell.label.chars().take(cw / (8 * scale)).collect();
            let text_w = label.chars().count() * 8 * scale;
            let text_y = y + ch + GAP + (LABEL_SCALE - scale) * 4;
            canvas.text(&label, x + cw.saturating_sub(text_w) / 2, text_y, scale);
        }
        let pixels = canvas.pixels.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
        let sheet = Frame::from_rgba8(width as u32, height as u32, pixels)?;
        Ok(Frame { gpu_time: frames.iter().map(|f| f.gpu_time).sum(), ..sheet })
    }

    /// Renders every cell and composes the sheet, captions and heading included.
    pub fn render(&self, renderer: &mut Renderer) -> Result<Frame> {
        self.compose(&self.render_cells(renderer)?)
    }
}

struct Canvas {
    width: usize,
    pixels: Vec<u8>,
}

impl Canvas {
    fn set(&mut self, x: usize, y: usize, rgb: [u8; 3]) {
        let i = 3 * (y * self.width + x);
        if x < self.width && i + 3 <= self.pixels.len() {
            self.pixels[i..i + 3].copy_from_slice(&rgb);
        }
    }

    fn text(&mut self, text: &str, x: usize, y: usize, scale: usize) {
        for (k, c) in text.chars().enumerate() {
            let glyph = font8x8::legacy::BASIC_LEGACY.get(c as usize).copied().unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits >> col & 1 == 1 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                self.set(x + (8 * k + col) * scale + dx, y + row * scale + dy, INK);
                            }
                        }
                    }
                }
            }
        }
    }
}

/// The names of every sheet, in the order of the lecture.
pub const NAMES: &[&str] =
    &["lighting", "interpolation", "shininess", "blinn-phong", "toon", "gooch", "materials", "terms", "robustness"];

/// Every sheet.
pub fn all() -> Vec<Sheet> {
    NAMES.iter().map(|n| by_name(n).expect("listed")).collect()
}

/// The sheet called `name` (one of [`NAMES`]), or None.
pub fn by_name(name: &str) -> Option<Sheet> {
    Some(match name {
        "lighting" => lighting(),
        "interpolation" => interpolation(),
        "shininess" => shininess(),
        "blinn-phong" => blinn_phong(),
        "toon" => toon(),
        "gooch" => gooch(),
        "materials" => materials(),
        "terms" => terms(&scene::from_str(TERMS_SCENE, "scenes/terms.toml").expect("the terms scene is valid"), "scenes/terms.toml")
            .expect("the terms scene has the equation's terms"),
        "robustness" => robustness(),
        _ => return None,
    })
}

/// A cell's scene: `size` pixels square, a camera on +Z, the given TOML for the rest.
fn cell(label: impl Into<String>, size: u32, rest: &str) -> Cell {
    let text = format!(
        "format = 1\n[output]\nwidth = {size}\nheight = {size}\nbackground = [0.12, 0.12, 0.14]\n\
         [camera]\neye = [0.0, 0.0, 3.6]\ntarget = [0.0, 0.0, 0.0]\nfov_y = 40.0\n{rest}"
    );
    let scene = scene::from_str(&text, "<sheet>").expect("sheet scenes are valid");
    Cell { label: label.into(), scene }
}

const KEY_LIGHT: &str = "[[lights]]\ntype = \"point\"\nposition = [2.5, 2.5, 4.0]\nambient = [0.05, 0.05, 0.05]\n";

fn sphere(material: &str, segments: u32) -> String {
    format!("[[objects]]\nmesh = \"sphere\"\nsegments = {segments}\nmaterial = \"{material}\"\n")
}

fn lighting() -> Sheet {
    let objects = "[[objects]]\nmesh = \"sphere\"\nmaterial = \"ruby\"\ntranslation = [-0.55, 0.4, -0.3]\nscale = [0.5, 0.5, 0.5]\n\
                   [[objects]]\nmesh = \"cube\"\nmaterial = \"turquoise\"\ntranslation = [0.6, 0.4, 0.0]\nrotation = [25.0, 35.0, 0.0]\nscale = [0.32, 0.32, 0.32]\n\
                   [[objects]]\nmesh = \"torus\"\nmaterial = \"gold\"\ntranslation = [0.0, -0.45, 0.0]\nrotation = [70.0, 0.0, 0.0]\nscale = [0.55, 0.55, 0.55]\n";
    Sheet {
        name: "lighting",
        title: "Without and with lighting".into(),
        columns: 2,
        cells: vec![
            cell("without", 280, &format!("[shading]\nmodel = \"unlit\"\n{KEY_LIGHT}{objects}")),
            cell("with (Phong)", 280, &format!("[shading]\nglobal_ambient = [0.1, 0.1, 0.1]\n{KEY_LIGHT}{objects}")),
        ],
    }
}

fn interpolation() -> Sheet {
    let mut cells = Vec::new();
    for segments in [12, 32] {
        for interpolation in ["flat", "gouraud", "phong"] {
            cells.push(cell(
                format!("{interpolation}, {segments} seg"),
                220,
                &format!("[shading]\ninterpolation = \"{interpolation}\"\n{KEY_LIGHT}{}", sphere("polished_gold", segments)),
            ));
        }
    }
    Sheet { name: "interpolation", title: "Flat, Gouraud and Phong shading, same sphere".into(), columns: 3, cells }
}

fn shininess() -> Sheet {
    let cells = [1.0, 5.0, 10.0, 25.0, 50.0, 100.0, 250.0, 500.0]
        .iter()
        .map(|alpha| {
            let material = format!(
                "[materials.m]\nambient = [0.1, 0.1, 0.25]\ndiffuse = [0.2, 0.25, 0.7]\nspecular = [0.8, 0.8, 0.8]\nshininess = {alpha:?}\n"
            );
            cell(format!("alpha = {alpha}"), 180, &format!("{material}{KEY_LIGHT}{}", sphere("m", 96)))
        })
        .collect();
    Sheet { name: "shininess", title: "Specular exponent alpha, 1 to 500".into(), columns: 4, cells }
}

fn blinn_phong() -> Sheet {
    let mut cells = Vec::new();
    for alpha in [10.0, 50.0, 200.0] {
        let material = |beta: f64| {
            format!(
                "[materials.m]\nambient = [0.2, 0.2, 0.2]\ndiffuse = [0.5, 0.5, 0.5]\nspecular = [0.8, 0.8, 0.8]\nshininess = {alpha:?}\nblinn_shininess = {beta:?}\n"
            )
        };
        for (label, model, beta) in
            [("Phong", "phong", alpha), ("Blinn b=a", "blinn-phong", alpha), ("Blinn b=4a", "blinn-phong", 4.0 * alpha)]
        {
            cells.push(cell(
                format!("{label} a={alpha}"),
                200,
                &format!("[shading]\nmodel = \"{model}\"\n{}{KEY_LIGHT}{}", material(beta), sphere("m", 96)),
            ));
        }
    }
    Sheet { name: "blinn-phong", title: "Phong (alpha = a), Blinn-Phong (beta = b)".into(), columns: 3, cells }
}

fn toon() -> Sheet {
    let torus = "[[objects]]\nmesh = \"torus\"\nmaterial = \"red_plastic\"\nrotation = [60.0, 0.0, 0.0]\nscale = [1.1, 1.1, 1.1]\n";
    let light = "[[lights]]\ntype = \"point\"\nposition = [2.5, 2.5, 4.0]\n";
    let cells = [
        ("2 bands", 2, 0.2, 0.5),
        ("3 bands", 3, 0.2, 0.5),
        ("5 bands", 5, 0.2, 0.5),
        ("no outline", 4, 0.0, 0.5),
        ("edge 0.35", 4, 0.35, 0.5),
        ("cutoff 0.95", 4, 0.2, 0.95),
    ]
    .iter()
    .map(|&(label, bands, edge, cutoff)| {
            let shading = format!(
                "[shading]\nmodel = \"toon\"\n[shading.toon]\nbands = {bands}\nedge_thickness = {edge:?}\nspecular_cutoff = {cutoff:?}\n"
            );
            cell(label, 220, &format!("{shading}{light}{torus}"))
        })
        .collect();
    Sheet { name: "toon", title: "Toon: bands (edge 0.2, cutoff 0.5), then 4 bands".into(), columns: 3, cells }
}

fn gooch() -> Sheet {
    let light = "[[lights]]\ntype = \"directional\"\ndirection = [1.0, -0.6, -0.2]\n";
    let mut cells = Vec::new();
    for mix in ["paper", "lecture"] {
        for material in ["white_plastic", "gold", "jade"] {
            let shading = format!("[shading]\nmodel = \"gooch\"\n[shading.gooch]\nmix = \"{mix}\"\n");
            cells.push(cell(format!("{} {mix}", material.replace('_', " ")), 220, &format!("{shading}{light}{}", sphere(material, 96))));
        }
    }
    Sheet { name: "gooch", title: "Gooch: cool to warm, t = (1 + l.n)/2 (paper) or max(l.n, 0) (lecture)".into(), columns: 3, cells }
}

fn materials() -> Sheet {
    let light = "[[lights]]\ntype = \"point\"\nposition = [-2.5, 3.0, 4.0]\nambient = [1.0, 1.0, 1.0]\n";
    let cells = scene::materials::names()
        .map(|name| cell(name.replace('_', " "), 150, &format!("{light}{}", sphere(name, 64))))
        .collect();
    Sheet { name: "materials", title: "The classic OpenGL materials".into(), columns: 6, cells }
}
