//! Recording and submitting: a command pool with one primary buffer, one fence per submission
//! waited on with a finite timeout, GPU timestamps, and the readback copy.

use std::sync::Arc;
use std::time::Duration;

use ash::vk;

use super::{Buffer, Device, Image};
use crate::error::{Error, Result, VkResultExt};

/// How long a submission may run, unless its owner says otherwise ([`Commands::set_timeout`]:
/// a frame's timeout scales with its work, `Plan::frame_timeout`).
pub const FENCE_TIMEOUT: Duration = Duration::from_secs(120);

/// A command pool with one primary buffer and a fence, used again and again: [`Commands::new`]
/// starts recording, [`Commands::submit_and_wait`] runs what was recorded, and
/// [`Commands::restart`] starts recording anew (a frame's commands, kept across frames).
pub struct Commands {
    pub(crate) buffer: vk::CommandBuffer,
    fence: vk::Fence,
    timeout: Duration,
    pool: vk::CommandPool,
    device: Arc<Device>,
}

impl Commands {
    /// A pool with one primary buffer and a fence, the buffer recording.
    pub fn new(device: &Arc<Device>) -> Result<Self> {
        device.check_not_lost()?;
        let info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(device.queue_family)
            .flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: a valid create info on a live device.
        let pool = unsafe { device.raw.create_command_pool(&info, None) }.vk("vkCreateCommandPool")?;
        let mut commands =
            Commands { buffer: vk::CommandBuffer::null(), fence: vk::Fence::null(), timeout: FENCE_TIMEOUT, pool, device: Arc::clone(device) };
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is live; the buffer is freed with it.
        commands.buffer = unsafe { device.raw.allocate_command_buffers(&alloc) }.vk("vkAllocateCommandBuffers")?[0];
        // SAFETY: a valid create info; the fence is destroyed in Drop.
        commands.fence = unsafe { device.raw.create_fence(&vk::FenceCreateInfo::default(), None) }.vk("vkCreateFence")?;
        commands.begin()?;
        Ok(commands)
    }

    fn begin(&self) -> Result<()> {
        let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the buffer is in the initial state (fresh, or its pool was reset).
        unsafe { self.device.raw.begin_command_buffer(self.buffer, &begin) }.vk("vkBeginCommandBuffer")
    }

    /// How long [`Commands::submit_and_wait`] waits before it gives up with `Error::Timeout`.
    pub fn set_timeout(&mut self, timeout: Duration) {
        self.timeout = timeout;
    }

    /// Starts recording again, after a [`Commands::submit_and_wait`] has returned.
    pub fn restart(&mut self) -> Result<()> {
        // A lost device may still run the last submission: its pool is not touched.
        self.device.check_not_lost()?;
        // SAFETY: the last submission was waited for, so the pool's buffer is not in use.
        unsafe { self.device.raw.reset_command_pool(self.pool, vk::CommandPoolResetFlags::empty()) }.vk("vkResetCommandPool")?;
        self.begin()
    }

    /// Ends recording, submits, and waits for the GPU with the timeout ([`FENCE_TIMEOUT`] unless
    /// [`Commands::set_timeout`] said otherwise). A submission still running when the time is up
    /// is `Error::Timeout`, and leaves the device lost ([`Device::is_lost`]): nothing waits for it.
    pub fn submit_and_wait(&mut self) -> Result<()> {
        self.device.check_not_lost()?;
        let device = &self.device.raw;
        // SAFETY: the buffer is recording; the fence is unsignalled (new, or reset below after
        // its last wait); on a timeout the device is marked lost, so nothing in use is touched
        // again; on any other failure it is waited idle (a lost or failed device answers at once).
        unsafe {
            device.end_command_buffer(self.buffer).vk("vkEndCommandBuffer")?;
            let buffers = [self.buffer];
            let submit = vk::SubmitInfo::default().command_buffers(&buffers);
            let timeout = self.timeout.as_nanos().min(u64::MAX as u128) as u64;
            let result = self.device.submit(&[submit], self.fence).and_then(|()| match device.wait_for_fences(&[self.fence], true, timeout) {
                Ok(()) => Ok(()),
                Err(vk::Result::TIMEOUT) => Err(Error::Timeout { seconds: self.timeout.as_secs_f64() }),
                Err(result) => Err(Error::Vulkan { call: "vkWaitForFences", result }),
            });
            match &result {
                Err(Error::Timeout { .. }) => self.device.mark_lost(),
                // Nothing may be destroyed while the GPU might still use it.
                Err(_) => self.device.wait_idle(),
                Ok(()) => {}
            }
            result?;
            device.reset_fences(&[self.fence]).vk("vkResetFences")
        }
    }

    /// Copies a colour image in `TRANSFER_SRC_OPTIMAL` into a host-visible buffer and makes the
    /// copy visible to the host.
    pub fn copy_image_to_buffer(&self, image: &Image, buffer: &Buffer) {
        // SAFETY: recording; the render pass left the image in TRANSFER_SRC_OPTIMAL, and the
        // buffer holds its pixels.
        unsafe { record_copy_to_host(&self.device.raw, self.buffer, image.raw, image.extent, buffer.raw) }
    }
}

/// Records the copy of mip 0, layer 0 of colour image `image` (`extent` in size, in
/// `TRANSFER_SRC_OPTIMAL`) into `buffer`, and the barrier that makes it visible to the host.
///
/// # Safety
/// `cmd` is recording on `device`, outside a render pass; the image is in
/// `TRANSFER_SRC_OPTIMAL` when the copy runs, and the buffer is a transfer destination that
/// holds its pixels.
pub(crate) unsafe fn record_copy_to_host(device: &ash::Device, cmd: vk::CommandBuffer, image: vk::Image, extent: vk::Extent2D, buffer: vk::Buffer) {
    let layers = vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, base_array_layer: 0, layer_count: 1 };
    let region = vk::BufferImageCopy::default().image_subresource(layers).image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 });
    let to_host = vk::BufferMemoryBarrier::default()
        .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
        .dst_access_mask(vk::AccessFlags::HOST_READ)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(buffer)
        .size(vk::WHOLE_SIZE);
    // SAFETY: the caller's promise.
    unsafe {
        device.cmd_copy_image_to_buffer(cmd, image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, buffer, &[region]);
        device.cmd_pipeline_barrier(cmd, vk::PipelineStageFlags::TRANSFER, vk::PipelineStageFlags::HOST, vk::DependencyFlags::empty(), &[], &[to_host], &[]);
    }
}

impl Drop for Commands {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: submit_and_wait waited for the GPU; an unsubmitted buffer was never in use.
        unsafe {
            self.device.raw.destroy_fence(self.fence, None);
            self.device.raw.destroy_command_pool(self.pool, None);
        }
    }
}

/// Two GPU timestamps around the work to be timed.
pub struct Timestamps {
    pool: vk::QueryPool,
    period_ns: f64,
    device: Arc<Device>,
}

impl Timestamps {
    /// None where the queue has no timestamps.
    pub fn new(device: &Arc<Device>) -> Result<Option<Self>> {
        let Some(period_ns) = device.timestamp_period_ns() else { return Ok(None) };
        let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(2);
        // SAFETY: a valid create info on a live device.
        let pool = unsafe { device.raw.create_query_pool(&info, None) }.vk("vkCreateQueryPool")?;
        Ok(Some(Timestamps { pool, period_ns, device: Arc::clone(device) }))
    }

    /// Records the reset of both queries.
    pub fn reset(&self, commands: &Commands) {
        // SAFETY: recording, outside a render pass.
        unsafe { self.device.raw.cmd_reset_query_pool(commands.buffer, self.pool, 0, 2) };
    }

    /// Query 0 at the top of the pipe before the work, 1 at the bottom after it.
    pub fn write(&self, commands: &Commands, index: u32) {
        let stage = if index == 0 { vk::PipelineStageFlags::TOP_OF_PIPE } else { vk::PipelineStageFlags::BOTTOM_OF_PIPE };
        // SAFETY: recording; the pool was reset earlier in this buffer.
        unsafe { self.device.raw.cmd_write_timestamp(commands.buffer, stage, self.pool, index) };
    }

    /// The time between the two stamps, once the submission has finished.
    pub fn elapsed(&self) -> Result<Duration> {
        let mut ticks = [0u64; 2];
        // SAFETY: both queries were written by a finished submission.
        unsafe {
            self.device.raw.get_query_pool_results(self.pool, 0, &mut ticks, vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT)
        }
        .vk("vkGetQueryPoolResults")?;
        let ticks = tick_span(ticks[0], ticks[1], self.device.timestamp_valid_bits);
        Ok(Duration::from_nanos((ticks as f64 * self.period_ns) as u64))
    }
}

/// The ticks from timestamp `a` to `b`, of which only the low `valid_bits` are meaningful
/// (the queue family's `timestampValidBits`): masked, and across a wrap of those bits.
pub(crate) fn tick_span(a: u64, b: u64, valid_bits: u32) -> u64 {
    let mask = if valid_bits >= 64 { u64::MAX } else { (1u64 << valid_bits) - 1 };
    (b & mask).wrapping_sub(a & mask) & mask
}

impl Drop for Timestamps {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: the queries' submission has finished.
        unsafe { self.device.raw.destroy_query_pool(self.pool, None) };
    }
}

#[cfg(test)]
mod tests {
    use super::tick_span;

    /// Only the valid low bits count, and a span across their wrap is the short way round.
    #[test]
    fn a_tick_span_masks_the_invalid_bits_and_crosses_a_wrap() {
        assert_eq!(tick_span(100, 250, 64), 150);
        // 36 valid bits: garbage above them is ignored.
        let high = 0xABCD_u64 << 40;
        assert_eq!(tick_span(high | 10, (0x1234 << 40) | 35, 36), 25);
        // The counter wrapped between the two.
        let top = (1u64 << 36) - 5;
        assert_eq!(tick_span(top, 7, 36), 12);
        assert_eq!(tick_span(5, 5, 0), 0);
    }
}
