//! A sampled 2D texture: an RGBA8 image whose every mip level comes from the host (uploaded
//! through a staging buffer), its view, and its sampler.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;

use super::{Buffer, Commands, Device};
use crate::error::{Result, VkResultExt};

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

/// A sampled RGBA8 sRGB image with its mips, view and sampler.
pub struct Texture {
    pub(crate) sampler: vk::Sampler,
    pub(crate) view: vk::ImageView,
    raw: vk::Image,
    allocation: Option<Allocation>,
    device: Arc<Device>,
}

impl Texture {
    /// `levels`: each mip level's width, height and tightly packed texels of `format` (4 bytes
    /// each), level 0 first. The copies are recorded into `upload`, from staging buffers pushed
    /// to `staging` (which must live until `upload` has run); the image ends ready for sampling
    /// in fragment shaders.
    pub fn new(
        device: &Arc<Device>,
        name: &str,
        format: vk::Format,
        levels: &[(u32, u32, &[u8])],
        sampler: SamplerDesc,
        upload: &Commands,
        staging: &mut Vec<Buffer>,
    ) -> Result<Self> {
        let (width, height, _) = levels[0];
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D { width, height, depth: 1 })
            .mip_levels(levels.len() as u32)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { device.raw.create_image(&info, None) }.vk("vkCreateImage")?;
        let mut texture = Texture {
            sampler: vk::Sampler::null(),
            view: vk::ImageView::null(),
            raw,
            allocation: None,
            device: Arc::clone(device),
        };
        // SAFETY: `raw` is a live image of this device.
        let requirements = unsafe { device.raw.get_image_memory_requirements(raw) };
        let allocation = device.allocate(name, requirements, MemoryLocation::GpuOnly, false)?;
        // SAFETY: the allocation satisfies the image's requirements and is not bound elsewhere.
        let bound = unsafe { device.raw.bind_image_memory(raw, allocation.memory(), allocation.offset()) };
        texture.allocation = Some(allocation);
        bound.vk("vkBindImageMemory")?;

        let all_levels = vk::ImageSubresourceRange {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            base_mip_level: 0,
            level_count: levels.len() as u32,
            base_array_layer: 0,
            layer_count: 1,
        };
        let barrier = |old, new, src_access, dst_access| {
            vk::ImageMemoryBarrier::default()
                .old_layout(old)
                .new_layout(new)
                .src_access_mask(src_access)
                .dst_access_mask(dst_access)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .image(raw)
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
        // SAFETY: `upload` is recording; the image and the staging buffer live until it has run.
        unsafe {
            let raw_device = &device.raw;
            let to_transfer = barrier(vk::ImageLayout::UNDEFINED, vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::AccessFlags::empty(), vk::AccessFlags::TRANSFER_WRITE);
            raw_device.cmd_pipeline_barrier(upload.buffer, vk::PipelineStageFlags::TOP_OF_PIPE, vk::PipelineStageFlags::TRANSFER, vk::DependencyFlags::empty(), &[], &[], &[to_transfer]);
            raw_device.cmd_copy_buffer_to_image(upload.buffer, source.raw, raw, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &regions);
            let to_shader = barrier(
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                vk::AccessFlags::TRANSFER_WRITE,
                vk::AccessFlags::SHADER_READ,
            );
            raw_device.cmd_pipeline_barrier(upload.buffer, vk::PipelineStageFlags::TRANSFER, vk::PipelineStageFlags::FRAGMENT_SHADER, vk::DependencyFlags::empty(), &[], &[], &[to_shader]);
        }
        staging.push(source);

        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(all_levels);
        // SAFETY: the image is bound to memory and the view matches its format and levels.
        texture.view = unsafe { device.raw.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
        let max_lod = if sampler.mipmap.is_some() { (levels.len() - 1) as f32 } else { 0.0 };
        let sampler_info = vk::SamplerCreateInfo::default()
            .mag_filter(sampler.mag)
            .min_filter(sampler.min)
            .mipmap_mode(sampler.mipmap.unwrap_or(vk::SamplerMipmapMode::NEAREST))
            .address_mode_u(sampler.address[0])
            .address_mode_v(sampler.address[1])
            .address_mode_w(vk::SamplerAddressMode::REPEAT)
            .min_lod(0.0)
            .max_lod(max_lod);
        // SAFETY: a valid create info on a live device.
        texture.sampler = unsafe { device.raw.create_sampler(&sampler_info, None) }.vk("vkCreateSampler")?;
        Ok(texture)
    }
}

impl Drop for Texture {
    fn drop(&mut self) {
        // SAFETY: the GPU is done with the texture; null handles are ignored.
        unsafe {
            self.device.raw.destroy_sampler(self.sampler, None);
            self.device.raw.destroy_image_view(self.view, None);
            self.device.raw.destroy_image(self.raw, None);
        }
        if let Some(allocation) = self.allocation.take() {
            let _ = self.device.allocator().free(allocation);
        }
    }
}
