//! Reads the uniform blocks back through the GPU: `glsl/layout_probe.comp` writes every field it
//! sees, in declaration order, as floats. The layout test compares them with the host structs.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::gpu::{SceneBlock, ObjectBlock};
use crate::error::Result;
use crate::vk::{shaders, Buffer, Commands, ComputePipeline, DescriptorPool, DescriptorSetLayout, Device, PipelineLayout, ShaderModule};

/// Floats the probe writes: 7 lights x 27 and the scene block's 16 more, then the object block:
/// two mat4, a mat3, the viewpoint, the material's 4 + 4 + 3 + 3 + 3 and the folded ambient,
/// with and without the emission, and each slot's Kd Ld and Ks Ls.
pub const PROBE_LEN: usize = 7 * 27 + 16 + 16 + 16 + 9 + 3 + 4 + 4 + 3 + 3 + 3 + 3 + 3 + 7 * 3 * 2;

/// Runs `glsl/layout_probe.comp` over the two blocks and returns the floats it read, in
/// [`PROBE_LEN`] order: what the shader sees where the host wrote each field.
pub fn read_back(device: &Arc<Device>, lights: &SceneBlock, object: &ObjectBlock) -> Result<Vec<f32>> {
    let stage = vk::ShaderStageFlags::COMPUTE;
    let set_layout = DescriptorSetLayout::new(
        device,
        &[
            (vk::DescriptorType::UNIFORM_BUFFER, stage),
            (vk::DescriptorType::UNIFORM_BUFFER, stage),
            (vk::DescriptorType::STORAGE_BUFFER, stage),
        ],
    )?;
    let layout = PipelineLayout::new(device, &[&set_layout])?;
    // SAFETY: glslang's SPIR-V of glsl/layout_probe.comp, whose bindings the layout above declares.
    let module = unsafe { ShaderModule::new(device, shaders::LAYOUT_PROBE_COMP) }?;
    let pipeline = ComputePipeline::new(device, &layout, &module)?;
    let light_buffer = Buffer::with_data(device, "probe lights", vk::BufferUsageFlags::UNIFORM_BUFFER, std::slice::from_ref(lights))?;
    let object_buffer = Buffer::with_data(device, "probe object", vk::BufferUsageFlags::UNIFORM_BUFFER, std::slice::from_ref(object))?;
    let out = Buffer::new(device, "probe out", 4 * PROBE_LEN as u64, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuToCpu)?;
    let pool = DescriptorPool::new(device, &set_layout, 1)?;
    pool.write(
        &set_layout,
        0,
        &[(&light_buffer, 0, light_buffer.size), (&object_buffer, 0, object_buffer.size), (&out, 0, out.size)],
    );
    let mut commands = Commands::new(device)?;
    let to_host = vk::MemoryBarrier::default().src_access_mask(vk::AccessFlags::SHADER_WRITE).dst_access_mask(vk::AccessFlags::HOST_READ);
    // SAFETY: recording; every handle lives until submit_and_wait returns.
    unsafe {
        let raw = &device.raw;
        raw.cmd_bind_pipeline(commands.buffer, vk::PipelineBindPoint::COMPUTE, pipeline.raw);
        raw.cmd_bind_descriptor_sets(commands.buffer, vk::PipelineBindPoint::COMPUTE, layout.raw, 0, &[pool.sets[0]], &[]);
        raw.cmd_dispatch(commands.buffer, 1, 1, 1);
        raw.cmd_pipeline_barrier(
            commands.buffer,
            vk::PipelineStageFlags::COMPUTE_SHADER,
            vk::PipelineStageFlags::HOST,
            vk::DependencyFlags::empty(),
            &[to_host],
            &[],
            &[],
        );
    }
    commands.submit_and_wait()?;
    Ok(bytemuck::pod_collect_to_vec(out.mapped()))
}
