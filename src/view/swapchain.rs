//! The swapchain and the attachments drawn with it: FIFO presentation, images the size of the
//! window, a depth image and (with MSAA) a multisampled colour image resolved into the
//! swapchain's. Made again when the window's size or the scene's samples change, or when
//! presenting says the swapchain is out of date.

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use super::gpu::Gpu;
use crate::error::{Result, VkResultExt};

/// vkshade's depth: reversed, cleared to 0.0.
pub(crate) const DEPTH: vk::Format = vk::Format::D32_SFLOAT;

/// An image with its memory and one view.
pub(crate) struct Attachment {
    pub(crate) image: vk::Image,
    pub(crate) view: vk::ImageView,
    allocation: Option<Allocation>,
}

impl Attachment {
    fn new(gpu: &Gpu, format: vk::Format, extent: vk::Extent2D, samples: vk::SampleCountFlags, usage: vk::ImageUsageFlags, aspect: vk::ImageAspectFlags) -> Result<Self> {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 })
            .mip_levels(1)
            .array_layers(1)
            .samples(samples)
            .usage(usage);
        // SAFETY: a valid create info; the image is destroyed in `destroy`.
        let image = unsafe { gpu.device.create_image(&info, None) }.vk("vkCreateImage")?;
        let mut made = Attachment { image, view: vk::ImageView::null(), allocation: None };
        // SAFETY: the image is live.
        let requirements = unsafe { gpu.device.get_image_memory_requirements(image) };
        let desc = AllocationCreateDesc { name: "window attachment", requirements, location: MemoryLocation::GpuOnly, linear: false, allocation_scheme: AllocationScheme::GpuAllocatorManaged };
        let allocation = gpu.allocator.lock().map_err(|_| crate::Error::Window("the allocator's lock is poisoned".into()))?.allocate(&desc);
        let allocation = match allocation {
            Ok(a) => a,
            Err(e) => {
                made.destroy(gpu);
                return Err(e.into());
            }
        };
        // SAFETY: fresh memory of the image's requirements.
        let bound = unsafe { gpu.device.bind_image_memory(image, allocation.memory(), allocation.offset()) };
        made.allocation = Some(allocation);
        let view = bound.vk("vkBindImageMemory").and_then(|()| view(gpu, image, format, aspect));
        match view {
            Ok(view) => made.view = view,
            Err(e) => {
                made.destroy(gpu);
                return Err(e);
            }
        }
        Ok(made)
    }

    fn destroy(&mut self, gpu: &Gpu) {
        // SAFETY: the GPU has finished with the image (the swapchain waits for the device first).
        unsafe {
            if self.view != vk::ImageView::null() {
                gpu.device.destroy_image_view(self.view, None);
            }
            gpu.device.destroy_image(self.image, None);
        }
        if let (Some(allocation), Ok(mut allocator)) = (self.allocation.take(), gpu.allocator.lock()) {
            let _ = allocator.free(allocation);
        }
    }
}

fn view(gpu: &Gpu, image: vk::Image, format: vk::Format, aspect: vk::ImageAspectFlags) -> Result<vk::ImageView> {
    let range = vk::ImageSubresourceRange { aspect_mask: aspect, base_mip_level: 0, level_count: 1, base_array_layer: 0, layer_count: 1 };
    let info = vk::ImageViewCreateInfo::default().image(image).view_type(vk::ImageViewType::TYPE_2D).format(format).subresource_range(range);
    // SAFETY: a live image of `format`.
    unsafe { gpu.device.create_image_view(&info, None) }.vk("vkCreateImageView")
}

/// The swapchain, its images' views, one semaphore per image (signalled when its frame is drawn,
/// waited for by its present), and the depth and multisampled colour attachments.
pub(crate) struct Swapchain {
    pub(crate) handle: vk::SwapchainKHR,
    pub(crate) format: vk::Format,
    pub(crate) extent: vk::Extent2D,
    pub(crate) samples: u32,
    pub(crate) images: Vec<vk::Image>,
    pub(crate) views: Vec<vk::ImageView>,
    pub(crate) drawn: Vec<vk::Semaphore>,
    pub(crate) depth: Attachment,
    pub(crate) msaa: Option<Attachment>,
}

impl Swapchain {
    /// A swapchain of `format` for the surface's size now (`wanted` where the surface leaves
    /// the size to the application), replacing `old` (destroyed here, after the device is idle).
    pub(crate) fn new(gpu: &Gpu, format: vk::SurfaceFormatKHR, wanted: vk::Extent2D, samples: u32, old: Option<Swapchain>) -> Result<Self> {
        let capabilities = gpu.capabilities()?;
        let extent = if capabilities.current_extent.width != u32::MAX {
            capabilities.current_extent
        } else {
            vk::Extent2D {
                width: wanted.width.clamp(capabilities.min_image_extent.width, capabilities.max_image_extent.width),
                height: wanted.height.clamp(capabilities.min_image_extent.height, capabilities.max_image_extent.height),
            }
        };
        let count = match capabilities.max_image_count {
            0 => capabilities.min_image_count + 1,
            max => (capabilities.min_image_count + 1).min(max),
        };
        let old_handle = old.as_ref().map_or(vk::SwapchainKHR::null(), |o| o.handle);
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(gpu.surface)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            // Drawn into, and copied out of for a screenshot.
            .image_usage(vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(capabilities.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(vk::PresentModeKHR::FIFO)
            .clipped(true)
            .old_swapchain(old_handle);
        // SAFETY: the surface is live; `old_handle` is the surface's current swapchain or null.
        let made = unsafe { gpu.swapchain_loader.create_swapchain(&info, None) };
        if let Some(old) = old {
            old.destroy(gpu);
        }
        let handle = made.vk("vkCreateSwapchainKHR")?;
        let mut chain = Swapchain {
            handle,
            format: format.format,
            extent,
            samples,
            images: Vec::new(),
            views: Vec::new(),
            drawn: Vec::new(),
            depth: Attachment { image: vk::Image::null(), view: vk::ImageView::null(), allocation: None },
            msaa: None,
        };
        if let Err(e) = chain.fill(gpu) {
            chain.destroy(gpu);
            return Err(e);
        }
        Ok(chain)
    }

    fn fill(&mut self, gpu: &Gpu) -> Result<()> {
        // SAFETY: the swapchain is live.
        self.images = unsafe { gpu.swapchain_loader.get_swapchain_images(self.handle) }.vk("vkGetSwapchainImagesKHR")?;
        for &image in &self.images {
            self.views.push(view(gpu, image, self.format, vk::ImageAspectFlags::COLOR)?);
            // SAFETY: a plain create.
            self.drawn.push(unsafe { gpu.device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }.vk("vkCreateSemaphore")?);
        }
        let samples = vk::SampleCountFlags::from_raw(self.samples);
        let depth_usage = vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT;
        self.depth = Attachment::new(gpu, DEPTH, self.extent, samples, depth_usage, vk::ImageAspectFlags::DEPTH)?;
        if self.samples > 1 {
            let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT;
            self.msaa = Some(Attachment::new(gpu, self.format, self.extent, samples, usage, vk::ImageAspectFlags::COLOR)?);
        }
        Ok(())
    }

    /// Destroys it all, after the device has finished with it.
    pub(crate) fn destroy(mut self, gpu: &Gpu) {
        // Waiting first: the GPU may still read the images or wait on the semaphores.
        gpu.wait_idle();
        // SAFETY: the device is idle.
        unsafe {
            for &semaphore in &self.drawn {
                gpu.device.destroy_semaphore(semaphore, None);
            }
            for &view in &self.views {
                gpu.device.destroy_image_view(view, None);
            }
        }
        if self.depth.image != vk::Image::null() {
            self.depth.destroy(gpu);
        }
        if let Some(mut msaa) = self.msaa.take() {
            msaa.destroy(gpu);
        }
        // SAFETY: no image of it is acquired and unpresented that the GPU still uses (idle).
        unsafe { gpu.swapchain_loader.destroy_swapchain(self.handle, None) };
    }
}
