//! 2D images (colour and depth attachments) with a view and their memory.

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
    /// Its format.
    pub format: vk::Format,
    /// Its size.
    pub extent: vk::Extent2D,
    device: Arc<Device>,
}

impl Image {
    /// The Vulkan image and its view.
    pub fn raw(&self) -> (vk::Image, vk::ImageView) {
        (self.raw, self.view)
    }

    /// An optimally tiled, device-local image of `samples` samples for `usage`.
    pub fn new(
        device: &Arc<Device>,
        name: &str,
        extent: vk::Extent2D,
        format: vk::Format,
        samples: vk::SampleCountFlags,
        usage: vk::ImageUsageFlags,
    ) -> Result<Self> {
        Self::with_tiling(device, name, extent, format, samples, usage, vk::ImageTiling::OPTIMAL)
    }

    /// A single-sample image in linear tiling and host-visible memory: rendered into, then read
    /// by the host where it lies (in `GENERAL` layout), with no copy.
    pub fn host_readable(device: &Arc<Device>, name: &str, extent: vk::Extent2D, format: vk::Format, usage: vk::ImageUsageFlags) -> Result<Self> {
        Self::with_tiling(device, name, extent, format, vk::SampleCountFlags::TYPE_1, usage, vk::ImageTiling::LINEAR)
    }

    fn with_tiling(
        device: &Arc<Device>,
        name: &str,
        extent: vk::Extent2D,
        format: vk::Format,
        samples: vk::SampleCountFlags,
        usage: vk::ImageUsageFlags,
        tiling: vk::ImageTiling,
    ) -> Result<Self> {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 })
            .mip_levels(1)
            .array_layers(1)
            .samples(samples)
            .tiling(tiling)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { device.raw.create_image(&info, None) }.vk("vkCreateImage")?;
        let mut image =
            Image { view: vk::ImageView::null(), raw, allocation: None, format, extent, device: Arc::clone(device) };
        // SAFETY: `raw` is a live image of this device.
        let requirements = unsafe { device.raw.get_image_memory_requirements(raw) };
        let (location, linear) = match tiling {
            vk::ImageTiling::LINEAR => (MemoryLocation::GpuToCpu, true),
            _ => (MemoryLocation::GpuOnly, false),
        };
        let allocation = device.allocate(name, requirements, location, linear)?;
        // SAFETY: the allocation satisfies the image's requirements and is not bound elsewhere.
        let bound = unsafe { device.raw.bind_image_memory(raw, allocation.memory(), allocation.offset()) };
        image.allocation = Some(allocation);
        bound.vk("vkBindImageMemory")?;

        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(subresource_range(aspect_of(format)));
        // SAFETY: the image is bound to memory and the view matches its format.
        image.view = unsafe { device.raw.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
        Ok(image)
    }
}

impl Image {
    /// The rows of a host-readable image, top first, each `width * bytes_per_pixel` bytes long,
    /// packed into one vector (the image's own rows may be padded).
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

pub(crate) fn subresource_range(aspect: vk::ImageAspectFlags) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange { aspect_mask: aspect, base_mip_level: 0, level_count: 1, base_array_layer: 0, layer_count: 1 }
}
