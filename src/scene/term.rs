//! `[output] term`: one part of the lecture's equation, rendered on its own.

/// What the image shows: the whole equation
/// `I = Ke + Ka·I_a' + Σᵢ (Iaᵢ + attᵢ·spotᵢ·(Idᵢ + Isᵢ))`, or one part of it (`vkshade render
/// --term`). The five sums (`emission` to `specular`) add up to the whole, unclamped: in float
/// output their images sum to the full image wherever it is below 1. The factors (`attenuation`
/// to `n.h`) are of one light, as grey levels; `normal` is the unit normal as a colour,
/// `0.5 + 0.5 n`. The lighting function computes them (`TERM` in `glsl/lighting.glsl`, `Term` in
/// the twin), so they are exactly the parts the full image is made of.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Term {
    /// The whole equation, clamped to [0, 1].
    #[default]
    Full,
    /// `Ke`.
    Emission,
    /// `Ka·I_a'`.
    GlobalAmbient,
    /// `Σᵢ Iaᵢ = Σᵢ Ka·Laᵢ`.
    Ambient,
    /// `Σᵢ attᵢ·spotᵢ·Idᵢ`, with `Id = Kd·Ld·max(n·l, 0)`.
    Diffuse,
    /// `Σᵢ attᵢ·spotᵢ·Isᵢ`, with `Is = Ks·Ls·max(r·v, 0)^α` (or `(n·h)^β`).
    Specular,
    /// `att = 1/(a + b·d + c·d²)` of one light (1 for a directional light).
    Attenuation,
    /// The spotlight's falloff of one light (1 for a point or directional light).
    Spot,
    /// `n·l` of one light, not clamped.
    NDotL,
    /// `r·v` of one light, with `r = 2(n·l)n − l`, not clamped.
    RDotV,
    /// `n·h` of one light, with `h = (l + v)/|l + v|`, not clamped.
    NDotH,
    /// The unit normal the equation uses, `0.5 + 0.5 n`.
    Normal,
}

/// The scene file's (and `--term`'s) names of the terms, in the equation's order.
pub const TERMS: &[(&str, Term)] = &[
    ("full", Term::Full),
    ("emission", Term::Emission),
    ("global-ambient", Term::GlobalAmbient),
    ("ambient", Term::Ambient),
    ("diffuse", Term::Diffuse),
    ("specular", Term::Specular),
    ("attenuation", Term::Attenuation),
    ("spot", Term::Spot),
    ("n.l", Term::NDotL),
    ("r.v", Term::RDotV),
    ("n.h", Term::NDotH),
    ("normal", Term::Normal),
];

/// The terms that add up to the whole equation.
pub const SUMMANDS: [Term; 5] = [Term::Emission, Term::GlobalAmbient, Term::Ambient, Term::Diffuse, Term::Specular];

impl Term {
    /// The scene file's name (`global-ambient`).
    pub fn name(self) -> &'static str {
        TERMS.iter().find(|t| t.1 == self).expect("every term is listed").0
    }

    /// The lecture's symbol for it (`Ka·I_a'`), as `vkshade sheet terms` labels it.
    pub fn symbol(self) -> &'static str {
        match self {
            Term::Full => "I",
            Term::Emission => "Ke",
            Term::GlobalAmbient => "Ka I_a'",
            Term::Ambient => "sum Ka La",
            Term::Diffuse => "sum att spot Id",
            Term::Specular => "sum att spot Is",
            Term::Attenuation => "att",
            Term::Spot => "spot",
            Term::NDotL => "n.l",
            Term::RDotV => "r.v",
            Term::NDotH => "n.h",
            Term::Normal => "n",
        }
    }

    /// `TERM` in `glsl/lighting.glsl`: the term's index in [`TERMS`].
    pub fn constant(self) -> u32 {
        TERMS.iter().position(|t| t.1 == self).expect("every term is listed") as u32
    }

    /// A factor of one light (attenuation to `n.h`): the scene must have at most one light, and
    /// no light is left out of an object for being faint.
    pub fn is_factor(self) -> bool {
        matches!(self, Term::Attenuation | Term::Spot | Term::NDotL | Term::RDotV | Term::NDotH)
    }
}
