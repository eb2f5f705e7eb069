//! A sampled 2D texture: an RGBA8 image whose every mip level comes from the host (uploaded
//! through a staging buffer), its view, and its sampler.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::image::{image_info, subresource_range, Image};
use super::{Buffer, Commands, Device};
use crate::error::{Error, Result, VkResultExt};

/// How a texture is sampled (Vulkan's terms).
#[derive(Clone, Copy, Debug)]
pub struct SamplerDesc {
    /// Magnification filter.
    pub mag: vk::Filter,
    /// Minification filter.
    pub min: vk::Filter,
    /// None: level 0 only.
    pub mipmap: Option<vk::SamplerMipmapMode>,
    /// Address mode in u and v.
    pub address: [vk::SamplerAddressMode; 2],
}

/// A sampled image with its mips, view and sampler. Field order is drop order.
pub struct Texture {
    pub(crate) sampler: vk::Sampler,
    pub(crate) image: Image,
    device: Arc<Device>,
}

impl Texture {
    /// `levels`: each mip level's width, height and tightly packed texels of `format` (4 bytes
    /// each), level 0 first, each level half the one before (rounded down, at least 1). The
    /// copies are recorded into `upload`, from staging buffers pushed to `staging` (which must
    /// live until `upload` has run); the image ends ready for sampling in fragment shaders. No
    /// levels, or a level that is not the size it should be, is `Error::InvalidArgument`.
    pub fn new(
        device: &Arc<Device>,
        name: &str,
        format: vk::Format,
        levels: &[(u32, u32, &[u8])],
        sampler: SamplerDesc,
        upload: &Commands,
        staging: &mut Vec<Buffer>,
    ) -> Result<Self> {
        check_levels(name, levels)?;
        let (width, height, _) = levels[0];
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
        let info = image_info(vk::Extent2D { width, height }, format, levels.len() as u32, vk::SampleCountFlags::TYPE_1, vk::ImageTiling::OPTIMAL, usage);
        let image = Image::with_memory(device, name, &info, MemoryLocation::GpuOnly)?;
        staging.push(record_upload(device, &image, levels, upload)?);
        let sampler = create_sampler(device, sampler, levels.len())?;
        Ok(Texture { sampler, image, device: Arc::clone(device) })
    }
}

/// Refuses mip levels a texture cannot be made of: none, or one not half the size of the one
/// before, or one whose texels do not fill it.
fn check_levels(name: &str, levels: &[(u32, u32, &[u8])]) -> Result<()> {
    let refuse = |message: String| Err(Error::InvalidArgument { message: format!("{name}: {message}") });
    let Some(&(width, height, _)) = levels.first() else { return refuse("a texture needs at least one level".into()) };
    if width == 0 || height == 0 {
        return refuse(format!("a {width}x{height} texture has no texels"));
    }
    for (i, &(w, h, texels)) in levels.iter().enumerate() {
        let want = ((width >> i).max(1), (height >> i).max(1));
        if (w, h) != want || texels.len() as u64 != 4 * w as u64 * h as u64 {
            return refuse(format!("level {i} is {w}x{h} with {} bytes; it should be {}x{} with 4 bytes a texel", texels.len(), want.0, want.1));
        }
    }
    Ok(())
}

/// Records into `upload` the copy of every level from a staging buffer (returned: it must live
/// until `upload` has run), and the image's layouts: from undefined to a copy's destination,
/// then to what fragment shaders sample.
fn record_upload(device: &Arc<Device>, image: &Image, levels: &[(u32, u32, &[u8])], upload: &Commands) -> Result<Buffer> {
    let all_levels = subresource_range(vk::ImageAspectFlags::COLOR, levels.len() as u32);
    let barrier = |old, new, src_access, dst_access| {
        vk::ImageMemoryBarrier::default()
            .old_layout(old)
            .new_layout(new)
            .src_access_mask(src_access)
            .dst_access_mask(dst_access)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(image.raw)
            .subresource_range(all_levels)
    };
    let bytes: Vec<u8> = levels.iter().flat_map(|(_, _, texels)| texels.iter().copied()).collect();
    let source = Buffer::with_data(device, "texture staging", vk::BufferUsageFlags::TRANSFER_SRC, &bytes)?;
    let mut offset = 0u64;
    let regions: Vec<vk::BufferImageCopy> = levels
        .iter()
        .enumerate()
        .map(|(level, &(w, h, texels))| {
            let region = vk::BufferImageCopy::default()
                .buffer_offset(offset)
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: level as u32,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D { width: w, height: h, depth: 1 });
            offset += texels.len() as u64;
            region
        })
        .collect();
    let (to_transfer, to_shader) = (
        barrier(vk::ImageLayout::UNDEFINED, vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::AccessFlags::empty(), vk::AccessFlags::TRANSFER_WRITE),
        barrier(vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, vk::AccessFlags::TRANSFER_WRITE, vk::AccessFlags::SHADER_READ),
    );
    let (raw, cmd) = (&device.raw, upload.buffer);
    let none = vk::DependencyFlags::empty();
    // SAFETY: `upload` is recording; the image and the staging buffer live until it has run (the
    // caller keeps the buffer returned), and the regions lie within both.
    unsafe {
        raw.cmd_pipeline_barrier(cmd, vk::PipelineStageFlags::TOP_OF_PIPE, vk::PipelineStageFlags::TRANSFER, none, &[], &[], &[to_transfer]);
        raw.cmd_copy_buffer_to_image(cmd, source.raw, image.raw, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &regions);
        raw.cmd_pipeline_barrier(cmd, vk::PipelineStageFlags::TRANSFER, vk::PipelineStageFlags::FRAGMENT_SHADER, none, &[], &[], &[to_shader]);
    }
    Ok(source)
}

/// A sampler of `desc` over `levels` mip levels (level 0 only where it has no mipmap mode).
fn create_sampler(device: &Device, desc: SamplerDesc, levels: usize) -> Result<vk::Sampler> {
    let max_lod = if desc.mipmap.is_some() { (levels - 1) as f32 } else { 0.0 };
    let info = vk::SamplerCreateInfo::default()
        .mag_filter(desc.mag)
        .min_filter(desc.min)
        .mipmap_mode(desc.mipmap.unwrap_or(vk::SamplerMipmapMode::NEAREST))
        .address_mode_u(desc.address[0])
        .address_mode_v(desc.address[1])
        .address_mode_w(vk::SamplerAddressMode::REPEAT)
        .min_lod(0.0)
        .max_lod(max_lod);
    // SAFETY: a valid create info on a live device.
    unsafe { device.raw.create_sampler(&info, None) }.vk("vkCreateSampler")
}

impl Drop for Texture {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: the GPU is done with the texture; its image goes after the sampler.
        unsafe { self.device.raw.destroy_sampler(self.sampler, None) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_texture_needs_levels_that_halve_and_fill_themselves() {
        let texels = [0u8; 64];
        assert!(check_levels("t", &[(4, 2, &texels[..32]), (2, 1, &texels[..8]), (1, 1, &texels[..4])]).is_ok());
        let refused = |levels: &[(u32, u32, &[u8])], needle: &str| match check_levels("t", levels) {
            Err(Error::InvalidArgument { message }) => assert!(message.contains(needle), "{message}"),
            other => panic!("{other:?}"),
        };
        refused(&[], "t: a texture needs at least one level");
        refused(&[(0, 1, &[])], "a 0x1 texture has no texels");
        refused(&[(4, 2, &texels[..31])], "level 0 is 4x2 with 31 bytes");
        refused(&[(4, 2, &texels[..32]), (1, 1, &texels[..4])], "level 1 is 1x1 with 4 bytes; it should be 2x1");
    }
}
