//! The nodes of a glTF scene: which draw (the whole scene, or the nodes of a name and their
//! children), their world matrices, and the cameras and lights they hold.

use glam::{DMat4, DVec3};

use super::{Failure, LoadOptions};

/// A camera node of the chosen scene.
#[derive(Clone, Debug)]
pub struct ModelCamera {
    /// The camera's index in the file and its name (or its node's).
    pub index: usize,
    /// The camera's name in the file, or its node's.
    pub name: Option<String>,
    /// The node's world matrix: the camera looks down its -Z with +Y up.
    pub transform: DMat4,
    /// Perspective: the vertical field of view (radians), near and far (None: infinite).
    /// Orthographic: None, and `ymag` its half-height.
    pub yfov: Option<f64>,
    /// See `yfov`.
    pub ymag: Option<f64>,
    /// See `yfov`.
    pub znear: f64,
    /// See `yfov`.
    pub zfar: Option<f64>,
}

/// A punctual light's type; a spot's cone half-angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// Along the node's -Z.
    Directional,
    /// From the node's origin.
    Point,
    /// From the node's origin along its -Z, within a cone.
    Spot {
        /// Half-angle of the full cone, radians.
        inner: f64,
        /// Half-angle beyond which it is dark, radians.
        outer: f64,
    },
}

/// A `KHR_lights_punctual` light of the chosen scene, where its node puts it.
#[derive(Clone, Debug)]
pub struct ModelLight {
    /// Its node's index (lights are in node order).
    pub node: usize,
    /// The light's name in the file.
    pub name: Option<String>,
    /// Its type.
    pub kind: LightKind,
    /// Its linear RGB colour.
    pub color: DVec3,
    /// Its intensity (candela, or lux for a directional light).
    pub intensity: f64,
    /// Where it ends (None: nowhere).
    pub range: Option<f64>,
    /// Its node's world matrix.
    pub transform: DMat4,
}

/// What walking a scene found.
pub(super) struct Walk<'a> {
    /// The nodes to draw, in node order, with their world matrices.
    pub drawn: Vec<(gltf::Node<'a>, DMat4)>,
    pub cameras: Vec<ModelCamera>,
    pub lights: Vec<ModelLight>,
}

/// The deepest node hierarchy followed (a deeper one is taken for a cycle or an attack).
const MAX_DEPTH: usize = 256;

/// The most node instances a scene may have, counting a node once under each parent.
const MAX_VISITS: usize = 100_000;

/// Walks `scene` from its roots, depth first, up to [`MAX_DEPTH`].
pub(super) fn walk<'a>(scene: &gltf::Scene<'a>, options: &LoadOptions, fail: &Failure) -> Result<Walk<'a>, crate::Error> {
    let mut drawn: Vec<(gltf::Node, DMat4)> = Vec::new();
    let mut stack: Vec<(gltf::Node, DMat4, usize, bool)> = scene.nodes().map(|n| (n, DMat4::IDENTITY, 0, options.node.is_none())).collect();
    let mut found = options.node.is_none();
    let (mut cameras, mut lights) = (Vec::new(), Vec::new());
    let mut visits = 0usize;
    while let Some((node, parent, depth, chosen)) = stack.pop() {
        if depth > MAX_DEPTH {
            return Err(fail.at(&format!("/nodes/{}", node.index()), format!("node hierarchy deeper than {MAX_DEPTH} (a cycle?)")));
        }
        // A node that is the child of many nodes is drawn under each: a few levels of that
        // multiply into more draws than any scene needs.
        visits += 1;
        if visits > MAX_VISITS {
            return Err(fail.at(&format!("/nodes/{}", node.index()), format!("the hierarchy draws more than {MAX_VISITS} nodes (nodes shared by many parents?)")));
        }
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        if !local.is_finite() {
            return Err(fail.at(&format!("/nodes/{}", node.index()), "its transform is not finite"));
        }
        let world = parent * local;
        if let Some(camera) = node.camera() {
            let (yfov, ymag, znear, zfar) = match camera.projection() {
                gltf::camera::Projection::Perspective(p) => (Some(p.yfov() as f64), None, p.znear() as f64, p.zfar().map(f64::from)),
                gltf::camera::Projection::Orthographic(o) => (None, Some(o.ymag() as f64), o.znear() as f64, Some(o.zfar() as f64)),
            };
            let name = camera.name().or(node.name()).map(str::to_string);
            cameras.push(ModelCamera { index: camera.index(), name, transform: world, yfov, ymag, znear, zfar });
        }
        if let Some(light) = node.light() {
            lights.push(ModelLight {
                node: node.index(),
                name: light.name().or(node.name()).map(str::to_string),
                kind: match light.kind() {
                    gltf::khr_lights_punctual::Kind::Directional => LightKind::Directional,
                    gltf::khr_lights_punctual::Kind::Point => LightKind::Point,
                    gltf::khr_lights_punctual::Kind::Spot { inner_cone_angle, outer_cone_angle } => {
                        LightKind::Spot { inner: inner_cone_angle as f64, outer: outer_cone_angle as f64 }
                    }
                },
                color: DVec3::from_array(light.color().map(f64::from)),
                intensity: light.intensity() as f64,
                range: light.range().map(f64::from),
                transform: world,
            });
        }
        let chosen = chosen || options.node.as_deref().is_some_and(|name| node.name() == Some(name));
        found |= chosen;
        if chosen {
            drawn.push((node.clone(), world));
        }
        for child in node.children() {
            stack.push((child, world, depth + 1, chosen));
        }
    }
    if !found {
        let name = options.node.as_deref().unwrap_or_default();
        return Err(fail.at("/nodes", format!("no node named \"{name}\" in scene {}", scene.index())));
    }
    drawn.sort_by_key(|(node, _)| node.index());
    Ok(Walk { drawn, cameras, lights })
}
