//! The frames in flight and what one frame records: the scene drawn by vkshade into the
//! swapchain image (through the multisampled image where the scene asks for samples), the panel
//! drawn over it, and the image handed to the presentation engine. A screenshot copies the
//! image out before the panel (the scene's frame alone) or after it (the window as shown).
//! Timestamps around the scene and the panel give their GPU times.

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use super::gpu::Gpu;
use super::swapchain::Swapchain;
use crate::error::{Error, Result, VkResultExt};

/// Frames the host may be ahead of the GPU.
pub(crate) const IN_FLIGHT: usize = 2;

/// The GPU's time for one frame's scene and its panel.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct GpuTimes {
    pub(crate) scene_ms: f64,
    pub(crate) panel_ms: f64,
}

/// A screenshot read back: RGBA8, rows from the top, as stored (sRGB-encoded for an sRGB
/// swapchain).
pub(crate) struct Shot {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) rgba: Vec<u8>,
}

struct Readback {
    buffer: vk::Buffer,
    allocation: Option<Allocation>,
    extent: vk::Extent2D,
}

/// One frame in flight: its command buffer, its fence, the semaphore its image is acquired
/// with, its timestamps and (while a screenshot is wanted) a host-visible buffer.
pub(crate) struct Slot {
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    pub(crate) fence: vk::Fence,
    pub(crate) acquired: vk::Semaphore,
    queries: vk::QueryPool,
    timed: bool,
    readback: Option<Readback>,
    shot_pending: bool,
}

/// Which pixels a screenshot takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Capture {
    /// The scene's frame alone, before the panel: what `vkshade render` writes.
    Scene,
    /// The window as shown, the panel included.
    Window,
}

/// What the scene pass draws and over what.
pub(crate) struct SceneDraw<'a> {
    pub(crate) drawable: &'a crate::Drawable,
    pub(crate) background: [f32; 3],
}

impl Slot {
    pub(crate) fn new(gpu: &Gpu) -> Result<Self> {
        let d = &gpu.device;
        let pool_info = vk::CommandPoolCreateInfo::default().queue_family_index(gpu.family).flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: plain creates on a live device; destroyed in `destroy`.
        unsafe {
            let pool = d.create_command_pool(&pool_info, None).vk("vkCreateCommandPool")?;
            let mut slot = Slot {
                pool,
                cmd: vk::CommandBuffer::null(),
                fence: vk::Fence::null(),
                acquired: vk::Semaphore::null(),
                queries: vk::QueryPool::null(),
                timed: false,
                readback: None,
                shot_pending: false,
            };
            let made = (|| {
                let info = vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(1);
                slot.cmd = d.allocate_command_buffers(&info).vk("vkAllocateCommandBuffers")?[0];
                slot.fence = d.create_fence(&vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED), None).vk("vkCreateFence")?;
                slot.acquired = d.create_semaphore(&vk::SemaphoreCreateInfo::default(), None).vk("vkCreateSemaphore")?;
                if gpu.timestamp_period.is_some() {
                    let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(3);
                    slot.queries = d.create_query_pool(&info, None).vk("vkCreateQueryPool")?;
                }
                Ok::<_, Error>(())
            })();
            if let Err(e) = made {
                slot.destroy(gpu);
                return Err(e);
            }
            Ok(slot)
        }
    }

    /// Waits until the GPU has finished this slot's last frame; then its times, and its
    /// screenshot where it took one.
    pub(crate) fn wait(&mut self, gpu: &Gpu) -> Result<(Option<GpuTimes>, Option<Shot>)> {
        // SAFETY: the fence is this slot's; a frame is at most a few seconds on any device.
        unsafe { gpu.device.wait_for_fences(&[self.fence], true, 60_000_000_000) }.vk("vkWaitForFences")?;
        let times = match (self.timed, gpu.timestamp_period) {
            (true, Some(period)) => {
                let mut ticks = [0u64; 3];
                // SAFETY: the three queries were written by the finished frame.
                unsafe { gpu.device.get_query_pool_results(self.queries, 0, &mut ticks, vk::QueryResultFlags::TYPE_64) }
                    .vk("vkGetQueryPoolResults")?;
                let ms = |a: u64, b: u64| crate::vk::tick_span(a, b, gpu.timestamp_valid_bits) as f64 * period * 1e-6;
                Some(GpuTimes { scene_ms: ms(ticks[0], ticks[1]), panel_ms: ms(ticks[1], ticks[2]) })
            }
            _ => None,
        };
        let shot = match (&self.readback, std::mem::take(&mut self.shot_pending)) {
            (Some(r), true) => r.allocation.as_ref().and_then(|a| a.mapped_slice()).map(|bytes| Shot {
                width: r.extent.width,
                height: r.extent.height,
                rgba: bytes[..(r.extent.width * r.extent.height * 4) as usize].to_vec(),
            }),
            _ => None,
        };
        Ok((times, shot))
    }

    /// Records the frame into swapchain image `index`: the scene, then `panel` (the panel's own
    /// draws, recorded inside a pass on the swapchain image), with the copy out that `shot` asks.
    pub(crate) fn record(
        &mut self,
        gpu: &Gpu,
        chain: &Swapchain,
        index: usize,
        slot: usize,
        scene: &SceneDraw<'_>,
        shot: Option<Capture>,
        panel: &mut dyn FnMut(vk::CommandBuffer) -> Result<()>,
    ) -> Result<()> {
        let d = &gpu.device;
        let (cmd, image, extent) = (self.cmd, chain.images[index], chain.extent);
        if shot.is_some() {
            self.ensure_readback(gpu, extent)?;
        }
        // SAFETY: the slot's fence has signalled (`wait`), so its command buffer is free; every
        // handle recorded is live until the frame finishes (the viewer waits before destroying).
        unsafe {
            d.reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty()).vk("vkResetCommandBuffer")?;
            d.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT))
                .vk("vkBeginCommandBuffer")?;
            self.timed = self.queries != vk::QueryPool::null();
            if self.timed {
                d.cmd_reset_query_pool(cmd, self.queries, 0, 3);
                d.cmd_write_timestamp(cmd, vk::PipelineStageFlags::TOP_OF_PIPE, self.queries, 0);
            }
            record_to_draw(d, cmd, chain, image);
            record_scene(d, cmd, chain, index, slot, scene);
            if self.timed {
                d.cmd_write_timestamp(cmd, vk::PipelineStageFlags::BOTTOM_OF_PIPE, self.queries, 1);
            }
            if shot == Some(Capture::Scene) {
                self.record_copy(gpu, image, extent);
            }
            record_panel(d, cmd, chain, index, panel)?;
            if self.timed {
                d.cmd_write_timestamp(cmd, vk::PipelineStageFlags::BOTTOM_OF_PIPE, self.queries, 2);
            }
            if shot == Some(Capture::Window) {
                self.record_copy(gpu, image, extent);
            }
            let present = barrier(image, vk::ImageAspectFlags::COLOR, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::PRESENT_SRC_KHR, vk::AccessFlags::COLOR_ATTACHMENT_WRITE, vk::AccessFlags::NONE);
            d.cmd_pipeline_barrier(cmd, COLOUR_OUT, vk::PipelineStageFlags::BOTTOM_OF_PIPE, vk::DependencyFlags::empty(), &[], &[], &[present]);
            d.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
        }
        self.shot_pending = shot.is_some();
        Ok(())
    }

    /// Submits the recorded frame: after the image is acquired, signalling `drawn` and the fence.
    pub(crate) fn submit(&self, gpu: &Gpu, drawn: vk::Semaphore) -> Result<()> {
        let waits = [self.acquired];
        let stages = [vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT];
        let cmds = [self.cmd];
        let signals = [drawn];
        let submit = vk::SubmitInfo::default().wait_semaphores(&waits).wait_dst_stage_mask(&stages).command_buffers(&cmds).signal_semaphores(&signals);
        // SAFETY: the fence is unsignalled only by this call's reset; the submission is held
        // to the queue lock.
        unsafe {
            gpu.device.reset_fences(&[self.fence]).vk("vkResetFences")?;
            gpu.with_queue(|queue| gpu.device.queue_submit(queue, &[submit], self.fence)).vk("vkQueueSubmit")
        }
    }

    fn ensure_readback(&mut self, gpu: &Gpu, extent: vk::Extent2D) -> Result<()> {
        if self.readback.as_ref().is_some_and(|r| r.extent == extent) {
            return Ok(());
        }
        self.free_readback(gpu);
        let size = u64::from(extent.width) * u64::from(extent.height) * 4;
        let info = vk::BufferCreateInfo::default().size(size).usage(vk::BufferUsageFlags::TRANSFER_DST);
        // SAFETY: a plain create; freed in `free_readback`.
        let buffer = unsafe { gpu.device.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        let mut readback = Readback { buffer, allocation: None, extent };
        // SAFETY: the buffer is live.
        let requirements = unsafe { gpu.device.get_buffer_memory_requirements(buffer) };
        let desc = AllocationCreateDesc { name: "screenshot", requirements, location: MemoryLocation::GpuToCpu, linear: true, allocation_scheme: AllocationScheme::GpuAllocatorManaged };
        let allocated = gpu.allocator.lock().map_err(|_| Error::Window("the allocator's lock is poisoned".into()))?.allocate(&desc);
        let result = allocated.map_err(Error::from).and_then(|a| {
            // SAFETY: fresh memory of the buffer's requirements.
            let bound = unsafe { gpu.device.bind_buffer_memory(buffer, a.memory(), a.offset()) };
            readback.allocation = Some(a);
            bound.vk("vkBindBufferMemory")
        });
        self.readback = Some(readback);
        if result.is_err() {
            self.free_readback(gpu);
        }
        result
    }

    /// The scene's pixels, before the panel, into the readback buffer.
    unsafe fn record_copy(&self, gpu: &Gpu, image: vk::Image, extent: vk::Extent2D) {
        let Some(readback) = &self.readback else { return };
        let d = &gpu.device;
        let transfer = vk::PipelineStageFlags::TRANSFER;
        let to_copy = barrier(image, vk::ImageAspectFlags::COLOR, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::AccessFlags::COLOR_ATTACHMENT_WRITE, vk::AccessFlags::TRANSFER_READ);
        let back = barrier(image, vk::ImageAspectFlags::COLOR, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::AccessFlags::TRANSFER_READ, vk::AccessFlags::COLOR_ATTACHMENT_READ | vk::AccessFlags::COLOR_ATTACHMENT_WRITE);
        // SAFETY: recording, outside a pass; the image is the frame's, moved to TRANSFER_SRC
        // first; the buffer is large enough (ensure_readback).
        unsafe {
            d.cmd_pipeline_barrier(self.cmd, COLOUR_OUT, transfer, vk::DependencyFlags::empty(), &[], &[], &[to_copy]);
            crate::vk::record_copy_to_host(d, self.cmd, image, extent, readback.buffer);
            d.cmd_pipeline_barrier(self.cmd, transfer, COLOUR_OUT, vk::DependencyFlags::empty(), &[], &[], &[back]);
        }
    }

    fn free_readback(&mut self, gpu: &Gpu) {
        if let Some(mut r) = self.readback.take() {
            // SAFETY: the slot's frame has finished (called after `wait`, or on destruction).
            unsafe { gpu.device.destroy_buffer(r.buffer, None) };
            if let (Some(a), Ok(mut allocator)) = (r.allocation.take(), gpu.allocator.lock()) {
                let _ = allocator.free(a);
            }
        }
    }

    /// Destroys the slot, after the device has finished its frame.
    pub(crate) fn destroy(&mut self, gpu: &Gpu) {
        self.free_readback(gpu);
        // SAFETY: the caller waited for the device; null handles are ignored by Vulkan.
        unsafe {
            gpu.device.destroy_query_pool(self.queries, None);
            gpu.device.destroy_semaphore(self.acquired, None);
            gpu.device.destroy_fence(self.fence, None);
            gpu.device.destroy_command_pool(self.pool, None);
        }
    }
}

fn barrier(image: vk::Image, aspect: vk::ImageAspectFlags, old: vk::ImageLayout, new: vk::ImageLayout, src: vk::AccessFlags, dst: vk::AccessFlags) -> vk::ImageMemoryBarrier<'static> {
    vk::ImageMemoryBarrier::default()
        .image(image)
        .old_layout(old)
        .new_layout(new)
        .src_access_mask(src)
        .dst_access_mask(dst)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .subresource_range(vk::ImageSubresourceRange { aspect_mask: aspect, base_mip_level: 0, level_count: 1, base_array_layer: 0, layer_count: 1 })
}

const COLOUR_OUT: vk::PipelineStageFlags = vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT;

/// The barriers before a frame's draws: the previous frame's writes to the shared depth and
/// multisampled images come first (their barriers order the write after write); the swapchain
/// image's old contents are not needed.
///
/// # Safety
/// `cmd` is recording, and every image of `chain` is live until the frame finishes.
unsafe fn record_to_draw(d: &ash::Device, cmd: vk::CommandBuffer, chain: &Swapchain, image: vk::Image) {
    let tests = vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS | vk::PipelineStageFlags::LATE_FRAGMENT_TESTS;
    let depth_access = vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_READ;
    let mut to_draw = vec![
        barrier(image, vk::ImageAspectFlags::COLOR, vk::ImageLayout::UNDEFINED, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::AccessFlags::NONE, vk::AccessFlags::COLOR_ATTACHMENT_WRITE),
        barrier(chain.depth.image, vk::ImageAspectFlags::DEPTH, vk::ImageLayout::UNDEFINED, vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL, vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE, depth_access),
    ];
    if let Some(msaa) = &chain.msaa {
        to_draw.push(barrier(msaa.image, vk::ImageAspectFlags::COLOR, vk::ImageLayout::UNDEFINED, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::AccessFlags::COLOR_ATTACHMENT_WRITE, vk::AccessFlags::COLOR_ATTACHMENT_WRITE));
    }
    // SAFETY: the caller's.
    unsafe { d.cmd_pipeline_barrier(cmd, COLOUR_OUT | tests, COLOUR_OUT | tests, vk::DependencyFlags::empty(), &[], &[], &to_draw) };
}

/// The scene: vkshade's draws (in frame slot `slot`), between a clear to the background and
/// the resolve into swapchain image `index`.
///
/// # Safety
/// As [`record_to_draw`], after it.
unsafe fn record_scene(d: &ash::Device, cmd: vk::CommandBuffer, chain: &Swapchain, index: usize, slot: usize, scene: &SceneDraw<'_>) {
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: chain.extent };
    let [r, g, b] = scene.background;
    let clear = vk::ClearValue { color: vk::ClearColorValue { float32: [r, g, b, 0.0] } };
    let colour = vk::RenderingAttachmentInfo::default().image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL).load_op(vk::AttachmentLoadOp::CLEAR).clear_value(clear);
    let colour = match &chain.msaa {
        Some(msaa) => colour
            .image_view(msaa.view)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .resolve_mode(vk::ResolveModeFlags::AVERAGE)
            .resolve_image_view(chain.views[index])
            .resolve_image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
        None => colour.image_view(chain.views[index]).store_op(vk::AttachmentStoreOp::STORE),
    };
    let depth = vk::RenderingAttachmentInfo::default()
        .image_view(chain.depth.view)
        .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::DONT_CARE)
        .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } });
    let colours = [colour];
    let rendering = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&colours).depth_attachment(&depth);
    // SAFETY: the caller's.
    unsafe {
        d.cmd_begin_rendering(cmd, &rendering);
        scene.drawable.record(cmd, slot, area);
        d.cmd_end_rendering(cmd);
    }
}

/// The panel over the scene on swapchain image `index`, in a pass of its own that loads it.
///
/// # Safety
/// As [`record_scene`], after it.
unsafe fn record_panel(d: &ash::Device, cmd: vk::CommandBuffer, chain: &Swapchain, index: usize, panel: &mut dyn FnMut(vk::CommandBuffer) -> Result<()>) -> Result<()> {
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: chain.extent };
    let ui = [vk::RenderingAttachmentInfo::default()
        .image_view(chain.views[index])
        .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::LOAD)
        .store_op(vk::AttachmentStoreOp::STORE)];
    let image = chain.images[index];
    let loaded = barrier(image, vk::ImageAspectFlags::COLOR, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::AccessFlags::COLOR_ATTACHMENT_WRITE, vk::AccessFlags::COLOR_ATTACHMENT_READ | vk::AccessFlags::COLOR_ATTACHMENT_WRITE);
    // SAFETY: the caller's.
    unsafe {
        d.cmd_pipeline_barrier(cmd, COLOUR_OUT, COLOUR_OUT, vk::DependencyFlags::empty(), &[], &[], &[loaded]);
        d.cmd_begin_rendering(cmd, &vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&ui));
        let drawn = panel(cmd);
        d.cmd_end_rendering(cmd);
        drawn
    }
}
