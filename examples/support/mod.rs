//! The examples' own Vulkan objects, as any ash application has them: a render pass with a
//! colour and a depth attachment, its images and framebuffer, and a host-visible buffer the
//! colour image is copied into. Nothing here is vkshade's.

use std::sync::{Arc, Mutex};

use vkshade::ash::{self, vk};
use vkshade::gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme, Allocator};
use vkshade::gpu_allocator::MemoryLocation;

pub type Error = Box<dyn std::error::Error>;

pub const COLOR: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const DEPTH: vk::Format = vk::Format::D32_SFLOAT;

/// A render pass: colour cleared and left ready to copy out, depth cleared (to 0.0 for
/// vkshade's reversed depth) and not kept.
pub fn render_pass(device: &ash::Device) -> Result<vk::RenderPass, Error> {
    let attachment = |format, final_layout, store_op| {
        vk::AttachmentDescription::default()
            .format(format)
            .samples(vk::SampleCountFlags::TYPE_1)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(store_op)
            .initial_layout(vk::ImageLayout::UNDEFINED)
            .final_layout(final_layout)
    };
    let attachments = [
        attachment(COLOR, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::AttachmentStoreOp::STORE),
        attachment(DEPTH, vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL, vk::AttachmentStoreOp::DONT_CARE),
    ];
    let color_ref = [vk::AttachmentReference { attachment: 0, layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL }];
    let depth_ref = vk::AttachmentReference { attachment: 1, layout: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL };
    let subpasses = [vk::SubpassDescription::default()
        .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
        .color_attachments(&color_ref)
        .depth_stencil_attachment(&depth_ref)];
    let stages = vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT | vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS;
    let dependencies = [
        // The previous frame's copy out of the colour image before this pass clears it.
        vk::SubpassDependency::default()
            .src_subpass(vk::SUBPASS_EXTERNAL)
            .dst_subpass(0)
            .src_stage_mask(stages | vk::PipelineStageFlags::TRANSFER)
            .dst_stage_mask(stages)
            .src_access_mask(vk::AccessFlags::TRANSFER_READ)
            .dst_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE),
        vk::SubpassDependency::default()
            .src_subpass(0)
            .dst_subpass(vk::SUBPASS_EXTERNAL)
            .src_stage_mask(vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)
            .src_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags::TRANSFER)
            .dst_access_mask(vk::AccessFlags::TRANSFER_READ),
    ];
    let info = vk::RenderPassCreateInfo::default().attachments(&attachments).subpasses(&subpasses).dependencies(&dependencies);
    Ok(unsafe { device.create_render_pass(&info, None)? })
}

/// One frame's images, framebuffer and readback buffer.
pub struct FrameImages {
    pub extent: vk::Extent2D,
    pub framebuffer: vk::Framebuffer,
    color: (vk::Image, vk::ImageView),
    depth: (vk::Image, vk::ImageView),
    buffer: vk::Buffer,
    memory: Vec<Allocation>,
}

impl FrameImages {
    pub fn new(device: &ash::Device, allocator: &Arc<Mutex<Allocator>>, pass: vk::RenderPass, width: u32, height: u32) -> Result<Self, Error> {
        let mut memory = Vec::new();
        let mut image = |format, usage, aspect| -> Result<(vk::Image, vk::ImageView), Error> {
            let info = vk::ImageCreateInfo::default()
                .image_type(vk::ImageType::TYPE_2D)
                .format(format)
                .extent(vk::Extent3D { width, height, depth: 1 })
                .mip_levels(1)
                .array_layers(1)
                .samples(vk::SampleCountFlags::TYPE_1)
                .usage(usage);
            let image = unsafe { device.create_image(&info, None)? };
            let requirements = unsafe { device.get_image_memory_requirements(image) };
            let scheme = AllocationScheme::GpuAllocatorManaged;
            let desc = AllocationCreateDesc { name: "image", requirements, location: MemoryLocation::GpuOnly, linear: false, allocation_scheme: scheme };
            let allocation = allocator.lock().unwrap().allocate(&desc)?;
            unsafe { device.bind_image_memory(image, allocation.memory(), allocation.offset())? };
            memory.push(allocation);
            let range = vk::ImageSubresourceRange { aspect_mask: aspect, base_mip_level: 0, level_count: 1, base_array_layer: 0, layer_count: 1 };
            let view = vk::ImageViewCreateInfo::default().image(image).view_type(vk::ImageViewType::TYPE_2D).format(format).subresource_range(range);
            Ok((image, unsafe { device.create_image_view(&view, None)? }))
        };
        let color = image(COLOR, vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC, vk::ImageAspectFlags::COLOR)?;
        let depth = image(DEPTH, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT, vk::ImageAspectFlags::DEPTH)?;
        let views = [color.1, depth.1];
        let info = vk::FramebufferCreateInfo::default().render_pass(pass).attachments(&views).width(width).height(height).layers(1);
        let framebuffer = unsafe { device.create_framebuffer(&info, None)? };
        let size = width as u64 * height as u64 * 4;
        let buffer = unsafe { device.create_buffer(&vk::BufferCreateInfo::default().size(size).usage(vk::BufferUsageFlags::TRANSFER_DST), None)? };
        let requirements = unsafe { device.get_buffer_memory_requirements(buffer) };
        let scheme = AllocationScheme::GpuAllocatorManaged;
        let desc = AllocationCreateDesc { name: "readback", requirements, location: MemoryLocation::GpuToCpu, linear: true, allocation_scheme: scheme };
        let allocation = allocator.lock().unwrap().allocate(&desc)?;
        unsafe { device.bind_buffer_memory(buffer, allocation.memory(), allocation.offset())? };
        memory.push(allocation);
        Ok(FrameImages { extent: vk::Extent2D { width, height }, framebuffer, color, depth, buffer, memory })
    }

    /// Records the copy of the colour image (left in TRANSFER_SRC_OPTIMAL by the pass) into the
    /// readback buffer, made visible to the host.
    pub fn record_copy(&self, device: &ash::Device, cmd: vk::CommandBuffer) {
        let (width, height) = (self.extent.width, self.extent.height);
        let layers = vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, base_array_layer: 0, layer_count: 1 };
        let region = vk::BufferImageCopy::default().image_subresource(layers).image_extent(vk::Extent3D { width, height, depth: 1 });
        let to_host = vk::BufferMemoryBarrier::default()
            .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
            .dst_access_mask(vk::AccessFlags::HOST_READ)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .buffer(self.buffer)
            .size(vk::WHOLE_SIZE);
        let (transfer, host) = (vk::PipelineStageFlags::TRANSFER, vk::PipelineStageFlags::HOST);
        unsafe {
            device.cmd_copy_image_to_buffer(cmd, self.color.0, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, self.buffer, &[region]);
            device.cmd_pipeline_barrier(cmd, transfer, host, vk::DependencyFlags::empty(), &[], &[to_host], &[]);
        }
    }

    /// The RGBA8 pixels last copied out (after the frame's fence).
    pub fn pixels(&self) -> &[u8] {
        self.memory.last().and_then(|m| m.mapped_slice()).expect("a mapped readback buffer")
    }

    pub fn destroy(self, device: &ash::Device, allocator: &Arc<Mutex<Allocator>>) -> Result<(), Error> {
        unsafe {
            device.destroy_framebuffer(self.framebuffer, None);
            for (image, view) in [self.color, self.depth] {
                device.destroy_image_view(view, None);
                device.destroy_image(image, None);
            }
            device.destroy_buffer(self.buffer, None);
        }
        let mut allocator = allocator.lock().unwrap();
        for allocation in self.memory {
            allocator.free(allocation)?;
        }
        Ok(())
    }
}

/// A command pool with `count` primary buffers, each with a fence that starts signalled.
pub fn command_buffers(device: &ash::Device, family: u32, count: u32) -> Result<(vk::CommandPool, Vec<(vk::CommandBuffer, vk::Fence)>), Error> {
    let info = vk::CommandPoolCreateInfo::default().queue_family_index(family).flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
    let pool = unsafe { device.create_command_pool(&info, None)? };
    let alloc = vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(count);
    let buffers = unsafe { device.allocate_command_buffers(&alloc)? };
    let signalled = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
    let frames = buffers.into_iter().map(|cmd| Ok((cmd, unsafe { device.create_fence(&signalled, None)? }))).collect::<Result<_, Error>>()?;
    Ok((pool, frames))
}

/// Writes RGBA8 pixels as a PNG.
pub fn save_png(path: &str, pixels: &[u8], extent: vk::Extent2D) -> Result<(), Error> {
    image::save_buffer(path, pixels, extent.width, extent.height, image::ColorType::Rgba8)?;
    Ok(())
}
