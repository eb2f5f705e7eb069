//! `[[lights]]`: point, directional and spot lights, and a spot's cone.

use glam::DVec3;

/// How a spotlight's intensity falls off away from its axis. Angles are half-angles in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Cone {
    /// Full inside `inner`, none outside `outer`, linear in the angle between.
    InnerOuter {
        /// Half-angle of the full-intensity cone, degrees.
        inner: f64,
        /// Half-angle beyond which it is dark, degrees, at most 90.
        outer: f64,
    },
    /// `cos(phi)^exponent` inside `cutoff`, none outside; `cutoff = 180` is a point light.
    Exponent {
        /// Half-angle of the lit cone, degrees ([0, 90], or 180).
        cutoff: f64,
        /// The spot exponent, >= 0.
        exponent: f64,
    },
}

/// What kind of light, and where it is or points.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum LightKind {
    /// At `position`, in every direction.
    Point {
        /// World position.
        position: DVec3,
    },
    /// From infinitely far, along `direction`.
    Directional {
        /// The direction the light travels (not necessarily unit length).
        direction: DVec3,
    },
    /// At `position`, along `direction`, within `cone`.
    Spot {
        /// World position.
        position: DVec3,
        /// The cone's axis.
        direction: DVec3,
        /// How it falls off away from the axis.
        cone: Cone,
    },
}

/// A `[[lights]]` entry.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Light {
    /// Point, directional or spot, and where.
    pub kind: LightKind,
    /// `Iaᵢ`, its ambient colour.
    pub ambient: DVec3,
    /// `Idᵢ` (Ld), its diffuse colour.
    pub diffuse: DVec3,
    /// `Isᵢ` (Ls), its specular colour.
    pub specular: DVec3,
    /// a, b, c of 1/(a + b d + c d^2); [1, 0, 0] for directional lights.
    pub attenuation: DVec3,
}

impl Light {
    /// A light of `kind` with the format's default colours: no ambient, white diffuse and
    /// specular, no attenuation.
    pub fn new(kind: LightKind) -> Light {
        Light { kind, ambient: DVec3::ZERO, diffuse: DVec3::ONE, specular: DVec3::ONE, attenuation: DVec3::X }
    }
}
