//! Memory as messages and budgets speak of it: the estimate of what a scene takes (computed from
//! the scene by `render`; here as plain figures, so that the error that refuses a scene can hold
//! them) and the one way vkshade writes a size in MiB.

use std::fmt;

/// Bytes a frame needs, host and device together (on a CPU device they are the same memory).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// Each distinct mesh: tessellated on the host, staged, and in device memory.
    pub meshes: u64,
    /// The attachments, the readback, the frame in host memory and its encoding.
    pub targets: u64,
    /// Per object: uniform blocks, descriptor sets, the draw's driver state, the scene's own.
    pub objects: u64,
}

impl MemoryEstimate {
    /// All of it, in bytes.
    pub fn total(&self) -> u64 {
        self.meshes.saturating_add(self.targets).saturating_add(self.objects)
    }
}

impl fmt::Display for MemoryEstimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "about {} (meshes {}, images {}, objects {})", mib(self.total()), mib(self.meshes), mib(self.targets), mib(self.objects))
    }
}

/// `bytes` in whole MiB, rounded up: "17 MiB".
pub fn mib(bytes: u64) -> String {
    format!("{} MiB", bytes.div_ceil(1 << 20))
}
