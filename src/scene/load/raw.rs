//! The scene file as TOML gives it: every table and value with its position in the file, for
//! the loader to check and turn into a [`crate::scene::Scene`].

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

pub(super) type S<T> = Spanned<T>;
pub(super) type Vec3 = Three;

/// Three numbers, `[x, y, z]`: fewer or more is an error at the value (serde's arrays would let
/// a fourth pass unread).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Three(pub(super) [f64; 3]);

impl<'de> Deserialize<'de> for Three {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        let values = Vec::<f64>::deserialize(deserializer)?;
        let count = values.len();
        let three: [f64; 3] = values
            .try_into()
            .map_err(|_| serde::de::Error::custom(format!("expected three numbers [x, y, z], got {count}")))?;
        Ok(Three(three))
    }
}

impl std::ops::Deref for Three {
    type Target = [f64; 3];
    fn deref(&self) -> &[f64; 3] {
        &self.0
    }
}


#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub(super) format: S<i64>,
    pub(super) output: Option<RawOutput>,
    pub(super) camera: Option<RawCamera>,
    pub(super) shading: Option<RawShading>,
    #[serde(default)]
    pub(super) lights: Vec<S<RawLight>>,
    #[serde(default)]
    pub(super) materials: BTreeMap<String, RawMaterial>,
    #[serde(default)]
    pub(super) objects: Vec<S<RawObject>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutput {
    pub(super) width: Option<S<i64>>,
    pub(super) height: Option<S<i64>>,
    pub(super) samples: Option<S<i64>>,
    pub(super) background: Option<S<Vec3>>,
    pub(super) color: Option<S<String>>,
    pub(super) format: Option<S<String>>,
    pub(super) term: Option<S<String>>,
    pub(super) light: Option<S<i64>>,
    pub(super) error_budget: Option<S<RawBudget>>,
    pub(super) silhouette_budget: Option<S<f64>>,
}

/// `error_budget`: steps, or a word (`"off"`).
#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum RawBudget {
    Steps(f64),
    Word(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCamera {
    pub(super) eye: S<Vec3>,
    pub(super) target: S<Vec3>,
    pub(super) up: Option<S<Vec3>>,
    pub(super) projection: Option<S<String>>,
    pub(super) fov_y: Option<S<f64>>,
    pub(super) ymag: Option<S<f64>>,
    pub(super) near: Option<S<f64>>,
    pub(super) far: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawShading {
    pub(super) model: Option<S<String>>,
    pub(super) interpolation: Option<S<String>>,
    pub(super) global_ambient: Option<S<Vec3>>,
    pub(super) two_sided: Option<bool>,
    pub(super) light_cull_threshold: Option<S<f64>>,
    pub(super) literal: Option<bool>,
    pub(super) toon: Option<RawToon>,
    pub(super) gooch: Option<RawGooch>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawToon {
    pub(super) bands: Option<S<i64>>,
    pub(super) edge_thickness: Option<S<f64>>,
    pub(super) specular_cutoff: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGooch {
    pub(super) cool: Option<S<Vec3>>,
    pub(super) warm: Option<S<Vec3>>,
    pub(super) alpha: Option<S<f64>>,
    pub(super) beta: Option<S<f64>>,
    pub(super) mix: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLight {
    #[serde(rename = "type")]
    pub(super) kind: S<String>,
    pub(super) position: Option<S<Vec3>>,
    pub(super) direction: Option<S<Vec3>>,
    pub(super) ambient: Option<S<Vec3>>,
    pub(super) diffuse: Option<S<Vec3>>,
    pub(super) specular: Option<S<Vec3>>,
    pub(super) attenuation: Option<S<Vec3>>,
    pub(super) inner_angle: Option<S<f64>>,
    pub(super) outer_angle: Option<S<f64>>,
    pub(super) cutoff: Option<S<f64>>,
    pub(super) exponent: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMaterial {
    pub(super) ambient: S<Vec3>,
    pub(super) diffuse: S<Vec3>,
    pub(super) specular: S<Vec3>,
    pub(super) shininess: S<f64>,
    pub(super) blinn_shininess: Option<S<f64>>,
    pub(super) emission: Option<S<Vec3>>,
    pub(super) surface: Option<S<Vec3>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObject {
    pub(super) mesh: S<String>,
    /// A glTF mesh: only the nodes of this name, or this scene of the file.
    pub(super) node: Option<S<String>>,
    pub(super) scene: Option<S<i64>>,
    pub(super) segments: Option<S<i64>>,
    pub(super) interpolation: Option<S<String>>,
    pub(super) material: Option<S<String>>,
    pub(super) translation: Option<S<Vec3>>,
    pub(super) rotation: Option<S<Vec3>>,
    pub(super) scale: Option<S<Vec3>>,
}
