//! The sheets a student reads beside the slides: the equation taken apart term by term
//! (`terms`), and the slide's code as written against vkshade's for each numerical hazard
//! (`robustness`).

use super::{cell, Cell, Sheet};
use crate::error::Result;
use crate::scene::{Model, Scene, Term, SUMMANDS};

/// `scenes/terms.toml`, the default scene of `vkshade sheet terms`.
pub const TERMS_SCENE: &str = include_str!("../../scenes/terms.toml");

/// Pixels across each cell of the terms sheet.
const TERM_CELL: u32 = 200;

/// The decomposition of `scene` (read from `name`): the full image and the five terms that add
/// up to it, then for each light its own ambient, factors and diffuse and specular parts, each
/// labelled with the lecture's symbol. A scene whose model has no such terms (Gooch, unlit), or
/// that is not valid, is refused.
pub fn terms(scene: &Scene, name: &str) -> Result<Sheet> {
    let mut base = scene.clone();
    base.output.width = TERM_CELL;
    base.output.height = ((TERM_CELL as f64 * scene.output.height as f64 / scene.output.width as f64).round() as u32).max(1);
    let with = |term: Term, light: Option<usize>, label: String| -> Result<Cell> {
        let mut scene = base.clone();
        scene.output.term = term;
        if let Some(light) = light {
            scene.only_light(light)?;
        }
        scene.validate()?;
        Ok(Cell { label, scene })
    };
    let mut cells = vec![with(Term::Full, None, "I, the sum".into())?];
    for term in SUMMANDS {
        cells.push(with(term, None, term.symbol().into())?);
    }
    cells.push(with(Term::Normal, None, "n as 0.5 + 0.5 n".into())?);
    let highlight = if matches!(scene.shading.model, Model::BlinnPhong | Model::Toon) { Term::NDotH } else { Term::RDotV };
    for light in 0..scene.lights.len() {
        let k = light + 1;
        for (term, label) in [
            (Term::Ambient, format!("Ka La, light {k}")),
            (Term::Attenuation, format!("att, light {k}")),
            (Term::Spot, format!("spot, light {k}")),
            (Term::NDotL, format!("n.l, light {k}")),
            (highlight, format!("{}, light {k}", highlight.symbol())),
            (Term::Diffuse, format!("att spot Id, light {k}")),
            (Term::Specular, format!("att spot Is, light {k}")),
        ] {
            cells.push(with(term, Some(light), label)?);
        }
    }
    Ok(Sheet {
        name: "terms",
        title: format!("{name}: I = Ke + Ka I_a' + sum (Ka La + att spot (Id + Is))"),
        columns: 7,
        cells,
    })
}

/// Each hazard of the slide's code, as written (`[shading] literal`) above vkshade's guarded
/// code: specular leaking past the terminator, `pow(0, 0)`, `acos` of a cosine rounded past 1
/// in a tiny cone, and a spotlight with inner == outer.
pub fn robustness() -> Sheet {
    let sphere = "[[objects]]\nmesh = \"sphere\"\nsegments = 96\nmaterial = \"m\"\n";
    let material = |shininess: f64| {
        format!("[materials.m]\nambient = [0.1, 0.1, 0.1]\ndiffuse = [0.5, 0.3, 0.2]\nspecular = [0.8, 0.8, 0.8]\nshininess = {shininess:?}\n")
    };
    // The light behind the sphere: the side the eye sees faces away from it, and the slide's
    // r.v lights a rim along the silhouette.
    let leak = format!("{}[[lights]]\ntype = \"point\"\nposition = [1.0, 1.5, -4.0]\n{sphere}", material(3.0));
    // shininess 0: (r.v)^0 is 1 on the whole lit side, and pow(0, 0) where r.v <= 0.
    let pow00 = format!("{}[[lights]]\ntype = \"point\"\nposition = [3.0, 2.0, 2.0]\n{sphere}", material(0.0));
    // A cone of 0.01 degrees seen from close by: cos of its angles rounds to 1 in f32, and the
    // slide's acos(dot) has no angle below ~0.02 degrees (and none at all past 1).
    let plane = "[[objects]]\nmesh = \"plane\"\nsegments = 8\nmaterial = \"white_plastic\"\nscale = [0.01, 1.0, 0.01]\n";
    let tiny = format!(
        "[camera]\neye = [0.0, 0.05, 0.0]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, -1.0]\nfov_y = 1.5\nnear = 0.001\n\
         [[lights]]\ntype = \"spot\"\nposition = [0.0, 3.0, 0.0]\ndirection = [0.0, -1.0, 0.0]\ninner_angle = 0.005\nouter_angle = 0.01\n{plane}"
    );
    // inner == outer: the slide's ramp divides by zero.
    let hard = "[camera]\neye = [0.0, 5.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\nfov_y = 40.0\n\
         [[lights]]\ntype = \"spot\"\nposition = [0.0, 3.0, 0.0]\ndirection = [0.0, -1.0, 0.0]\ninner_angle = 20.0\nouter_angle = 20.0\n\
         [[objects]]\nmesh = \"plane\"\nsegments = 32\nmaterial = \"white_plastic\"\nscale = [3.0, 1.0, 3.0]\n"
        .to_string();
    let hazards = [
        ("specular leak", "gated on n.l > 0", leak),
        ("pow(0, 0)", "taken as 1", pow00),
        ("acos, tiny cone", "atan(|l x a|, l.a)", tiny),
        ("inner == outer", "a hard edge", hard),
    ];
    let mut cells = Vec::new();
    for (literal, side) in [(true, "slide"), (false, "vkshade")] {
        for (hazard, fix, rest) in &hazards {
            let label = if literal { format!("{side}: {hazard}") } else { format!("{side}: {fix}") };
            let shading = format!("[shading]\nliteral = {literal}\n");
            cells.push(robustness_cell(label, &format!("{shading}{rest}")));
        }
    }
    Sheet { name: "robustness", title: "The slide's code as written (top) and with lighting.glsl's guards (below)".into(), columns: 4, cells }
}

/// A robustness cell: the sheet's cell, with the scene's own camera where it has one.
fn robustness_cell(label: String, rest: &str) -> Cell {
    if !rest.contains("[camera]") {
        return cell(label, 240, rest);
    }
    let text = format!("format = 1\n[output]\nwidth = 240\nheight = 240\nbackground = [0.12, 0.12, 0.14]\n{rest}");
    Cell { label, scene: crate::scene::from_str(&text, "<sheet>").expect("sheet scenes are valid") }
}
