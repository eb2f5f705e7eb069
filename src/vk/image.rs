//! 2D images (colour and depth attachments, and the textures of `texture.rs`) with a view and
//! their memory.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;

use super::Device;
use crate::error::{Result, VkResultExt};

/// A 2D image with its view and memory.
pub struct Image {
    pub(crate) view: vk::ImageView,
    pub(crate) raw: vk::Image,
    allocation: Option<Allocation>,
    /// Its size.
    pub extent: vk::Extent2D,
    device: Arc<Device>,
}

impl Image {
    /// An optimally tiled, device-local image of `samples` samples for `usage`.
    pub fn new(
        device: &Arc<Device>,
        name: &str,
        extent: vk::Extent2D,
        format: vk::Format,
        samples: vk::SampleCountFlags,
        usage: vk::ImageUsageFlags,
    ) -> Result<Self> {
        let info = image_info(extent, format, 1, samples, vk::ImageTiling::OPTIMAL, usage);
        Image::with_memory(device, name, &info, MemoryLocation::GpuOnly)
    }

    /// A single-sample image in linear tiling and host-visible memory: rendered into, then read
    /// by the host where it lies (in `GENERAL` layout), with no copy.
    pub fn host_readable(device: &Arc<Device>, name: &str, extent: vk::Extent2D, format: vk::Format, usage: vk::ImageUsageFlags) -> Result<Self> {
        let info = image_info(extent, format, 1, vk::SampleCountFlags::TYPE_1, vk::ImageTiling::LINEAR, usage);
        Image::with_memory(device, name, &info, MemoryLocation::GpuToCpu)
    }

    /// The image of `info`, bound to memory of its own at `location`, with a view of all its
    /// mip levels. Where a step fails, what was made so far is destroyed again.
    pub(crate) fn with_memory(device: &Arc<Device>, name: &str, info: &vk::ImageCreateInfo, location: MemoryLocation) -> Result<Self> {
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { device.raw.create_image(info, None) }.vk("vkCreateImage")?;
        let extent = vk::Extent2D { width: info.extent.width, height: info.extent.height };
        let mut image = Image { view: vk::ImageView::null(), raw, allocation: None, extent, device: Arc::clone(device) };
        // SAFETY: `raw` is a live image of this device.
        let requirements = unsafe { device.raw.get_image_memory_requirements(raw) };
        let allocation = device.allocate(name, requirements, location, info.tiling == vk::ImageTiling::LINEAR)?;
        // SAFETY: the allocation satisfies the image's requirements and is not bound elsewhere.
        let bound = unsafe { device.raw.bind_image_memory(raw, allocation.memory(), allocation.offset()) };
        image.allocation = Some(allocation);
        bound.vk("vkBindImageMemory")?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(info.format)
            .subresource_range(subresource_range(aspect_of(info.format), info.mip_levels));
        // SAFETY: the image is bound to memory and the view matches its format and levels.
        image.view = unsafe { device.raw.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
        Ok(image)
    }
}

/// A 2D image of one layer, exclusive to one queue family, its contents undefined at first.
pub(crate) fn image_info(
    extent: vk::Extent2D,
    format: vk::Format,
    mip_levels: u32,
    samples: vk::SampleCountFlags,
    tiling: vk::ImageTiling,
    usage: vk::ImageUsageFlags,
) -> vk::ImageCreateInfo<'static> {
    vk::ImageCreateInfo::default()
        .image_type(vk::ImageType::TYPE_2D)
        .format(format)
        .extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 })
        .mip_levels(mip_levels)
        .array_layers(1)
        .samples(samples)
        .tiling(tiling)
        .usage(usage)
        .sharing_mode(vk::SharingMode::EXCLUSIVE)
        .initial_layout(vk::ImageLayout::UNDEFINED)
}

impl Image {
    /// Copies the rows of an image made by [`Image::host_readable`] into `out`, top first, each
    /// `width * bytes_per_pixel` bytes long and packed (the image's own rows may be padded).
    pub fn read_rows(&self, bytes_per_pixel: usize, out: &mut [u8]) {
        let subresource = vk::ImageSubresource { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, array_layer: 0 };
        // SAFETY: a live linear image of this device.
        let layout = unsafe { self.device.raw.get_image_subresource_layout(self.raw, subresource) };
        let mapped = self.allocation.as_ref().and_then(|a| a.mapped_slice()).expect("a host-readable image is mapped");
        let row = self.extent.width as usize * bytes_per_pixel;
        for (y, dst) in out.chunks_exact_mut(row).take(self.extent.height as usize).enumerate() {
            let start = layout.offset as usize + y * layout.row_pitch as usize;
            dst.copy_from_slice(&mapped[start..start + row]);
        }
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: the GPU is done with the image (see Buffer's Drop); a null view is ignored.
        unsafe {
            self.device.raw.destroy_image_view(self.view, None);
            self.device.raw.destroy_image(self.raw, None);
        }
        if let Some(allocation) = self.allocation.take() {
            let _ = self.device.allocator().free(allocation);
        }
    }
}

pub(crate) fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D32_SFLOAT | vk::Format::D16_UNORM => vk::ImageAspectFlags::DEPTH,
        _ => vk::ImageAspectFlags::COLOR,
    }
}

/// `levels` mip levels from the first, of one layer.
pub(crate) fn subresource_range(aspect: vk::ImageAspectFlags, levels: u32) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange { aspect_mask: aspect, base_mip_level: 0, level_count: levels, base_array_layer: 0, layer_count: 1 }
}
