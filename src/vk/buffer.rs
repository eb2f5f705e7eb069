//! Buffers with their memory from the device's allocator.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;

use super::{Commands, Device};
use crate::error::{Result, VkResultExt};

/// A buffer and its memory (host-visible and mapped, or device-local).
pub struct Buffer {
    pub(crate) raw: vk::Buffer,
    allocation: Option<Allocation>,
    /// Bytes.
    pub size: u64,
    device: Arc<Device>,
}

impl Buffer {
    /// A buffer of `size` bytes for `usage` in memory at `location` (mapped where the host sees it).
    pub fn new(
        device: &Arc<Device>,
        name: &str,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Self> {
        let info = vk::BufferCreateInfo::default()
            .size(size.max(4))
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: a valid create info on a live device.
        let raw = unsafe { device.raw.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        // From here on, Drop frees whatever was created if a later step fails.
        let mut buffer = Buffer { raw, allocation: None, size, device: Arc::clone(device) };
        // SAFETY: `raw` is a live buffer of this device.
        let requirements = unsafe { device.raw.get_buffer_memory_requirements(raw) };
        let allocation = device.allocate(name, requirements, location, true)?;
        // SAFETY: the allocation satisfies the buffer's requirements and is not bound elsewhere.
        let bound = unsafe { device.raw.bind_buffer_memory(raw, allocation.memory(), allocation.offset()) };
        buffer.allocation = Some(allocation);
        bound.vk("vkBindBufferMemory")?;
        Ok(buffer)
    }

    /// A host-visible buffer filled with `data`.
    pub fn with_data<T: bytemuck::Pod>(
        device: &Arc<Device>,
        name: &str,
        usage: vk::BufferUsageFlags,
        data: &[T],
    ) -> Result<Self> {
        let bytes: &[u8] = bytemuck::cast_slice(data);
        let mut buffer = Self::new(device, name, bytes.len() as u64, usage, MemoryLocation::CpuToGpu)?;
        buffer.write(0, bytes);
        Ok(buffer)
    }

    /// A device-local buffer holding `data`: the copy from a staging buffer (pushed to `staging`,
    /// which must live until `commands` has run) is recorded into `commands`, with the barrier
    /// that makes it visible to vertex input.
    pub fn device_local<T: bytemuck::Pod>(
        device: &Arc<Device>,
        name: &str,
        usage: vk::BufferUsageFlags,
        data: &[T],
        commands: &Commands,
        staging: &mut Vec<Buffer>,
    ) -> Result<Self> {
        let source = Self::with_data(device, "staging", vk::BufferUsageFlags::TRANSFER_SRC, data)?;
        let buffer = Self::new(device, name, source.size, usage | vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuOnly)?;
        let region = vk::BufferCopy { src_offset: 0, dst_offset: 0, size: source.size.max(4) };
        let to_vertex_input = vk::BufferMemoryBarrier::default()
            .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
            .dst_access_mask(vk::AccessFlags::VERTEX_ATTRIBUTE_READ | vk::AccessFlags::INDEX_READ)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .buffer(buffer.raw)
            .size(vk::WHOLE_SIZE);
        // SAFETY: `commands` is recording; both buffers live until it has run (the caller keeps
        // the staging buffer; the destination is returned).
        unsafe {
            device.raw.cmd_copy_buffer(commands.buffer, source.raw, buffer.raw, &[region]);
            device.raw.cmd_pipeline_barrier(
                commands.buffer,
                vk::PipelineStageFlags::TRANSFER,
                vk::PipelineStageFlags::VERTEX_INPUT,
                vk::DependencyFlags::empty(),
                &[],
                &[to_vertex_input],
                &[],
            );
        }
        staging.push(source);
        Ok(buffer)
    }

    /// Copies `bytes` into the mapped memory at `offset`. Host-visible memory from
    /// gpu-allocator is coherent, so no flush is needed.
    pub fn write(&mut self, offset: usize, bytes: &[u8]) {
        let mapped = self.mapped_mut();
        mapped[offset..offset + bytes.len()].copy_from_slice(bytes);
    }

    /// The mapped contents (host-visible buffers only).
    pub fn mapped(&self) -> &[u8] {
        let allocation = self.allocation.as_ref().expect("allocated in new()");
        let slice = allocation.mapped_slice().expect("buffer is not host-visible");
        &slice[..self.size as usize]
    }

    fn mapped_mut(&mut self) -> &mut [u8] {
        let size = self.size as usize;
        let allocation = self.allocation.as_mut().expect("allocated in new()");
        &mut allocation.mapped_slice_mut().expect("buffer is not host-visible")[..size]
    }

    /// Binding info for `range` bytes from `offset`.
    pub fn descriptor(&self, offset: u64, range: u64) -> vk::DescriptorBufferInfo {
        vk::DescriptorBufferInfo { buffer: self.raw, offset, range }
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: the GPU is done with the buffer: every submission that uses it is waited for
        // before its owner lets it go.
        unsafe { self.device.raw.destroy_buffer(self.raw, None) };
        if let Some(allocation) = self.allocation.take() {
            let _ = self.device.allocator().free(allocation);
        }
    }
}
