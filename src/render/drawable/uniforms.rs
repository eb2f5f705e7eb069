//! A drawable's uniforms: per frame in flight and per object, the scene block and the object
//! block in host-visible memory, and the descriptor set that points at both.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::super::{gpu, Plan};
use crate::error::Result;
use crate::lighting;
use crate::scene::Scene;
use crate::vk::{Buffer, DescriptorPool, DescriptorSetLayout, Device};

/// Per frame in flight and per object, a scene block (the lights in the object's lighting
/// frame) and an object block, each at an aligned stride, and a descriptor set pointing at both.
pub(super) struct Uniforms {
    pool: DescriptorPool,
    scenes: Buffer,
    objects: Buffer,
    scene_stride: u64,
    object_stride: u64,
    /// Objects per frame.
    pub(super) count: usize,
}

const SCENE_SIZE: usize = std::mem::size_of::<gpu::SceneBlock>();
const OBJECT_SIZE: usize = std::mem::size_of::<gpu::ObjectBlock>();

impl Uniforms {
    pub(super) fn new(device: &Arc<Device>, layout: &DescriptorSetLayout, count: usize, frames: usize) -> Result<Self> {
        let align = device.min_uniform_offset_alignment();
        let stride = |size: usize| (size as u64).div_ceil(align) * align;
        let blocks = (count * frames).max(1) as u64;
        let usage = vk::BufferUsageFlags::UNIFORM_BUFFER;
        let scenes = Buffer::new(device, "scene blocks", stride(SCENE_SIZE) * blocks, usage, MemoryLocation::CpuToGpu)?;
        let objects = Buffer::new(device, "object blocks", stride(OBJECT_SIZE) * blocks, usage, MemoryLocation::CpuToGpu)?;
        let pool = DescriptorPool::new(device, layout, (count * frames) as u32)?;
        let uniforms = Uniforms { pool, scenes, objects, scene_stride: stride(SCENE_SIZE), object_stride: stride(OBJECT_SIZE), count };
        for set in 0..count * frames {
            let (scene_offset, object_offset) = (set as u64 * uniforms.scene_stride, set as u64 * uniforms.object_stride);
            let buffers = [(&uniforms.scenes, scene_offset, SCENE_SIZE as u64), (&uniforms.objects, object_offset, OBJECT_SIZE as u64)];
            uniforms.pool.write(layout, set, &buffers);
        }
        Ok(uniforms)
    }

    pub(super) fn set(&self, frame: usize, object: usize) -> vk::DescriptorSet {
        self.pool.sets[frame * self.count + object]
    }

    pub(super) fn ranges(&self, frame: usize, object: usize) -> [(vk::Buffer, u64, u64); 2] {
        let set = (frame * self.count + object) as u64;
        [(self.scenes.raw, set * self.scene_stride, SCENE_SIZE as u64), (self.objects.raw, set * self.object_stride, OBJECT_SIZE as u64)]
    }

    /// Frame `frame`'s blocks of every object of `scene`, planned by `plan`, projected at
    /// `aspect` (width / height).
    pub(super) fn write(&mut self, frame: usize, scene: &Scene, plan: &Plan, aspect: f64) {
        let lights = lighting::SceneUniforms::from_scene(scene);
        let view_projection = scene.camera.projection(aspect) * scene.camera.view();
        for (i, (object, object_plan)) in scene.objects.iter().zip(&plan.objects).enumerate() {
            let slots: Vec<usize> = object_plan.slots.iter().map(|s| s.light).collect();
            let scene_block = gpu::SceneBlock::new(&lights, &slots, &gpu::LightingFrame::of(object));
            let material = lighting::Material::from_scene(&object.material);
            let ambient = (lighting::folded_ambient(&lights, &material), lighting::folded_ambient_ka(&lights, &material));
            let slot_lights: Vec<&lighting::Light> = slots.iter().map(|&l| &lights.uLight[l]).collect();
            let block = gpu::ObjectBlock::new(object, view_projection, scene.camera.eye, &material, ambient, &slot_lights);
            self.write_blocks(frame, i, Some(&scene_block), Some(&block));
        }
    }

    pub(super) fn write_blocks(&mut self, frame: usize, object: usize, scene: Option<&gpu::SceneBlock>, block: Option<&gpu::ObjectBlock>) {
        let set = frame * self.count + object;
        if let Some(scene) = scene {
            self.scenes.write(set * self.scene_stride as usize, bytemuck::bytes_of(scene));
        }
        if let Some(block) = block {
            self.objects.write(set * self.object_stride as usize, bytemuck::bytes_of(block));
        }
    }
}
