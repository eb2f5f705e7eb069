//! An object's geometry on the device: its vertex, colour and index buffers, and its base
//! colour texture with its coordinates and descriptor set.

use std::sync::Arc;

use ash::vk;

use super::ObjectPlan;
use crate::error::Result;
use crate::mesh::Mesh;
use crate::vk::{Buffer, Commands, DescriptorPool, DescriptorSetLayout, Device};

/// An object's base colour texture on the device: the image with its mip chain and sampler,
/// its texture coordinates (binding 2), and the descriptor set (set 1) pointing at it. Field
/// order is drop order.
pub(super) struct Textured {
    pub(super) pool: DescriptorPool,
    _texture: crate::vk::Texture,
    pub(super) tex_coords: Buffer,
}

impl Textured {
    pub(super) fn new(
        device: &Arc<Device>,
        layout: &DescriptorSetLayout,
        texture: &crate::model::texture::Texture,
        mesh: &Mesh,
        upload: &Commands,
        staging: &mut Vec<Buffer>,
    ) -> Result<Self> {
        use crate::model::texture::{Mipmap, Wrap};
        let filter = |linear: bool| if linear { vk::Filter::LINEAR } else { vk::Filter::NEAREST };
        let address = |wrap: Wrap| match wrap {
            Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
            Wrap::Clamp => vk::SamplerAddressMode::CLAMP_TO_EDGE,
            Wrap::Mirror => vk::SamplerAddressMode::MIRRORED_REPEAT,
        };
        let s = texture.sampler;
        let sampler = crate::vk::SamplerDesc {
            mag: filter(s.mag_linear),
            min: filter(s.min_linear),
            mipmap: match s.mipmap {
                Mipmap::None => None,
                Mipmap::Nearest => Some(vk::SamplerMipmapMode::NEAREST),
                Mipmap::Linear => Some(vk::SamplerMipmapMode::LINEAR),
            },
            address: [address(s.wrap[0]), address(s.wrap[1])],
        };
        let levels: Vec<(u32, u32, &[u8])> = texture.levels.iter().map(|l| (l.width, l.height, l.rgba.as_slice())).collect();
        let image = crate::vk::Texture::new(device, "base colour texture", vk::Format::R8G8B8A8_SRGB, &levels, sampler, upload, staging)?;
        let tex_coords = Buffer::device_local(device, "texture coordinates", vk::BufferUsageFlags::VERTEX_BUFFER, &mesh.uvs, upload, staging)?;
        let pool = DescriptorPool::new(device, layout, 1)?;
        pool.write_texture(layout, 0, &image);
        Ok(Textured { pool, _texture: image, tex_coords })
    }
}

/// One object's vertex and index buffers.
pub(super) struct Geometry {
    pub(super) vertices: Buffer,
    /// The vertex colours (binding 1), where the mesh has them.
    pub(super) colours: Option<Buffer>,
    pub(super) indices: Buffer,
    pub(super) count: u32,
}

impl Geometry {
    /// Positions with normals, or (flat shading) positions only; indices rewound for mirrors.
    /// The buffers are device-local, their copies recorded into `upload` from staging buffers
    /// pushed to `staging` (which must live until `upload` has run).
    pub(super) fn new(
        device: &Arc<Device>,
        upload: &Commands,
        staging: &mut Vec<Buffer>,
        mesh: &Mesh,
        object: &ObjectPlan,
        normals: bool,
    ) -> Result<Self> {
        let mut indices = mesh.indices.clone();
        if object.flip_winding {
            indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
        }
        let usage = vk::BufferUsageFlags::VERTEX_BUFFER;
        let vertices = if normals {
            Buffer::device_local(device, "vertices", usage, &mesh.interleaved(), upload, staging)?
        } else {
            Buffer::device_local(device, "positions", usage, &mesh.positions, upload, staging)?
        };
        let colours = if mesh.colours.is_empty() {
            None
        } else {
            Some(Buffer::device_local(device, "vertex colours", usage, &mesh.colours, upload, staging)?)
        };
        let count = indices.len() as u32;
        let indices = Buffer::device_local(device, "indices", vk::BufferUsageFlags::INDEX_BUFFER, &indices, upload, staging)?;
        Ok(Geometry { vertices, colours, indices, count })
    }
}
