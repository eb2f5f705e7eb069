//! What a scene will take in memory ([`MemoryEstimate`]), estimated from the scene alone (mesh
//! sizes follow from their segments; nothing is tessellated), so a scene too large for its budget
//! is refused before anything is allocated.

use std::collections::HashSet;

use crate::error::{Error, Result};
use crate::memory::MemoryEstimate;
use crate::scene::{MeshSource, Object, Scene};

/// Host bytes of a mesh per vertex (position and normal), interleaved again for the upload, in
/// a staging buffer and in device memory: 4 copies of 24 bytes.
const BYTES_PER_VERTEX: u64 = 4 * 24;
/// An index triangle (3 u32) in the mesh, the staging buffer and device memory.
const BYTES_PER_TRIANGLE: u64 = 3 * 12;
/// Per object, measured on lavapipe (40 000 small cubes: about 11 KB each, all told).
const BYTES_PER_OBJECT: u64 = 16 << 10;

/// What makes two objects' meshes one: a built-in mesh's kind and segments, a model's data.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum MeshKey {
    Builtin(&'static str, u32),
    Model(usize),
}

impl MeshKey {
    pub(crate) fn of(object: &Object) -> MeshKey {
        match &object.mesh {
            MeshSource::Model(data) => MeshKey::Model(std::sync::Arc::as_ptr(data) as usize),
            builtin => MeshKey::Builtin(builtin.name(), object.segments),
        }
    }
}

impl MemoryEstimate {
    /// What `scene` takes, computed from its sizes without building a mesh.
    pub fn of(scene: &Scene) -> MemoryEstimate {
        MemoryEstimate::of_drawn(scene, |_| false)
    }

    /// [`MemoryEstimate::of`], where the objects `own` names also have a mesh of their own (an
    /// error budget's mixed rate by region draws a copy with its triangles ordered by region).
    pub(crate) fn of_drawn(scene: &Scene, own: impl Fn(usize) -> bool) -> MemoryEstimate {
        let mut seen = HashSet::new();
        let mut meshes = 0u64;
        for (i, object) in scene.objects.iter().enumerate() {
            let (vertices, triangles) = object.mesh.size(object.segments);
            let bytes = vertices.saturating_mul(BYTES_PER_VERTEX).saturating_add(triangles.saturating_mul(BYTES_PER_TRIANGLE));
            let copies = u64::from(seen.insert(MeshKey::of(object))) + u64::from(own(i));
            meshes = meshes.saturating_add(bytes.saturating_mul(copies));
        }
        let output = &scene.output;
        let pixels = output.width as u64 * output.height as u64;
        let bytes = output.format.bytes_per_pixel();
        let samples = output.samples.max(1) as u64;
        // Colour and depth at the sample count, the resolve (with MSAA), the image read back, the
        // frame's pixels, its RGB copy for the encoder and the encoded file.
        let targets = pixels * (samples * (bytes + 4) + if samples > 1 { bytes } else { 0 } + 2 * bytes + 3 + 3);
        MemoryEstimate { meshes, targets, objects: scene.objects.len() as u64 * BYTES_PER_OBJECT }
    }

    /// `scene`'s estimate, or `Error::OverBudget` where it is more than `budget` bytes.
    pub fn check(scene: &Scene, budget: Option<u64>) -> Result<MemoryEstimate> {
        MemoryEstimate::check_drawn(scene, budget, |_| false)
    }

    /// [`MemoryEstimate::check`] of [`MemoryEstimate::of_drawn`].
    pub(crate) fn check_drawn(scene: &Scene, budget: Option<u64>, own: impl Fn(usize) -> bool) -> Result<MemoryEstimate> {
        let estimate = MemoryEstimate::of_drawn(scene, own);
        match budget {
            Some(budget) if estimate.total() > budget => Err(Error::OverBudget { estimate, budget }),
            _ => Ok(estimate),
        }
    }
}
