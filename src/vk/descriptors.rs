//! Descriptor set layouts and pools for uniform (and storage) buffers and sampled textures.

use std::sync::Arc;

use ash::vk;

use super::{Buffer, Device, Texture};
use crate::error::{Result, VkResultExt};

/// A descriptor set layout: binding i of `types[i]`, for the given stages.
pub struct DescriptorSetLayout {
    pub(crate) raw: vk::DescriptorSetLayout,
    pub(crate) types: Vec<vk::DescriptorType>,
    device: Arc<Device>,
}

impl DescriptorSetLayout {
    /// The Vulkan handle.
    pub fn raw(&self) -> vk::DescriptorSetLayout {
        self.raw
    }

    /// One binding per entry, numbered from 0, each a single descriptor.
    pub fn new(device: &Arc<Device>, bindings: &[(vk::DescriptorType, vk::ShaderStageFlags)]) -> Result<Self> {
        let raw_bindings: Vec<_> = bindings
            .iter()
            .enumerate()
            .map(|(i, &(ty, stages))| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(i as u32)
                    .descriptor_type(ty)
                    .descriptor_count(1)
                    .stage_flags(stages)
            })
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&raw_bindings);
        // SAFETY: info points at locals that outlive the call.
        let raw = unsafe { device.raw.create_descriptor_set_layout(&info, None) }.vk("vkCreateDescriptorSetLayout")?;
        Ok(DescriptorSetLayout { raw, types: bindings.iter().map(|b| b.0).collect(), device: Arc::clone(device) })
    }
}

impl Drop for DescriptorSetLayout {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: pipelines layouts and sets made with it are no longer in use.
        unsafe { self.device.raw.destroy_descriptor_set_layout(self.raw, None) };
    }
}

/// A pool sized for `count` sets of one layout; the sets are freed with the pool.
pub struct DescriptorPool {
    raw: vk::DescriptorPool,
    pub(crate) sets: Vec<vk::DescriptorSet>,
    device: Arc<Device>,
}

impl DescriptorPool {
    /// A pool with `count` sets of `layout`, allocated.
    pub fn new(device: &Arc<Device>, layout: &DescriptorSetLayout, count: u32) -> Result<Self> {
        let count = count.max(1);
        let sizes: Vec<_> = layout
            .types
            .iter()
            .map(|&ty| vk::DescriptorPoolSize { ty, descriptor_count: count })
            .collect();
        let info = vk::DescriptorPoolCreateInfo::default().max_sets(count).pool_sizes(&sizes);
        // SAFETY: info points at locals that outlive the call.
        let raw = unsafe { device.raw.create_descriptor_pool(&info, None) }.vk("vkCreateDescriptorPool")?;
        let mut pool = DescriptorPool { raw, sets: Vec::new(), device: Arc::clone(device) };
        let layouts = vec![layout.raw; count as usize];
        let alloc = vk::DescriptorSetAllocateInfo::default().descriptor_pool(raw).set_layouts(&layouts);
        // SAFETY: the pool has room for exactly these sets.
        pool.sets = unsafe { device.raw.allocate_descriptor_sets(&alloc) }.vk("vkAllocateDescriptorSets")?;
        Ok(pool)
    }

    /// Points set `set`'s bindings at `(buffer, offset, range)`, binding i at `buffers[i]`.
    pub fn write(&self, layout: &DescriptorSetLayout, set: usize, buffers: &[(&Buffer, u64, u64)]) {
        let infos: Vec<[vk::DescriptorBufferInfo; 1]> =
            buffers.iter().map(|&(b, offset, range)| [b.descriptor(offset, range)]).collect();
        let writes: Vec<_> = infos
            .iter()
            .enumerate()
            .map(|(i, info)| {
                vk::WriteDescriptorSet::default()
                    .dst_set(self.sets[set])
                    .dst_binding(i as u32)
                    .descriptor_type(layout.types[i])
                    .buffer_info(info)
            })
            .collect();
        // SAFETY: the set is not in use by the GPU while it is written (recorded later).
        unsafe { self.device.raw.update_descriptor_sets(&writes, &[]) };
    }
}

impl DescriptorPool {
    /// Points binding 0 of set `set` at `texture` (a combined image sampler).
    pub fn write_texture(&self, layout: &DescriptorSetLayout, set: usize, texture: &Texture) {
        let info = [vk::DescriptorImageInfo {
            sampler: texture.sampler,
            image_view: texture.image.view,
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(self.sets[set])
            .dst_binding(0)
            .descriptor_type(layout.types[0])
            .image_info(&info);
        // SAFETY: the set is not in use by the GPU while it is written (recorded later).
        unsafe { self.device.raw.update_descriptor_sets(&[write], &[]) };
    }
}

impl Drop for DescriptorPool {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: the GPU is done with the sets.
        unsafe { self.device.raw.destroy_descriptor_pool(self.raw, None) };
    }
}
