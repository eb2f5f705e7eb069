//! The caller's Vulkan: their instance, physical device, device, queue and (optionally) memory
//! allocator, checked for what vkshade needs and never destroyed by it.
//!
//! vkshade needs Vulkan 1.1 (the instance's `apiVersion` and the device's), a queue with
//! graphics, and no extension. Two device features are used where the caller enabled them:
//! `geometryShader` (flat shading's face normals) and `dynamicRendering` (Vulkan 1.3 or
//! `VK_KHR_dynamic_rendering`: drawing into a [`crate::render::Target::dynamic`] instead of a
//! render pass).

use std::sync::{Arc, Mutex};

use ash::vk;
use gpu_allocator::vulkan::Allocator;

use super::device::Parts;
use super::{Device, Instance};
use crate::error::{Error, Result};

/// The caller's Vulkan objects, for [`crate::Renderer::from_raw`]: made with [`RawVulkan::new`]
/// and the builder methods (fields may be added, so it is not built literally).
#[non_exhaustive]
#[derive(Clone)]
pub struct RawVulkan {
    /// The caller's instance (created with `api_version`).
    pub instance: ash::Instance,
    /// The `apiVersion` the instance was created with: at least Vulkan 1.1.
    pub api_version: u32,
    /// The physical device `device` was created from.
    pub physical_device: vk::PhysicalDevice,
    /// The caller's device.
    pub device: ash::Device,
    /// The queue vkshade submits its uploads (and offscreen frames) to, and its family, which
    /// must support graphics.
    pub queue_family: u32,
    /// See `queue_family`.
    pub queue: vk::Queue,
    /// The caller's `gpu-allocator` (this crate's version, re-exported as
    /// `vkshade::gpu_allocator`); None: vkshade makes its own on the caller's device.
    pub allocator: Option<Arc<Mutex<Allocator>>>,
    /// The caller's pipeline cache, used for every pipeline vkshade creates; null: none (or
    /// vkshade's own, where `Options::pipeline_cache_dir` names a folder).
    pub pipeline_cache: vk::PipelineCache,
    /// Whether the caller enabled `geometryShader` on the device (flat shading needs it).
    pub geometry_shader: bool,
    /// Whether the caller enabled `dynamicRendering` (Vulkan 1.3, or `VK_KHR_dynamic_rendering`).
    pub dynamic_rendering: bool,
}

impl RawVulkan {
    /// The caller's instance (made with `api_version`), physical device, device and a queue of a
    /// family with graphics; no allocator, no pipeline cache and no optional feature, until the
    /// builder methods say otherwise.
    pub fn new(
        instance: ash::Instance,
        api_version: u32,
        physical_device: vk::PhysicalDevice,
        device: ash::Device,
        queue_family: u32,
        queue: vk::Queue,
    ) -> Self {
        RawVulkan {
            instance,
            api_version,
            physical_device,
            device,
            queue_family,
            queue,
            allocator: None,
            pipeline_cache: vk::PipelineCache::null(),
            geometry_shader: false,
            dynamic_rendering: false,
        }
    }

    /// Allocates every buffer and image from the caller's allocator.
    pub fn with_allocator(mut self, allocator: Arc<Mutex<Allocator>>) -> Self {
        self.allocator = Some(allocator);
        self
    }

    /// Creates every pipeline through the caller's pipeline cache.
    pub fn with_pipeline_cache(mut self, cache: vk::PipelineCache) -> Self {
        self.pipeline_cache = cache;
        self
    }

    /// Says which of the optional features the caller enabled on the device.
    pub fn with_features(mut self, geometry_shader: bool, dynamic_rendering: bool) -> Self {
        self.geometry_shader = geometry_shader;
        self.dynamic_rendering = dynamic_rendering;
        self
    }
}

impl Device {
    /// The caller's device, checked for what vkshade needs (see the module's documentation).
    ///
    /// # Safety
    /// Every handle in `raw` is valid, the device was made from `raw.physical_device` of
    /// `raw.instance` with the features `raw` claims enabled, and all of them outlive this
    /// `Device` and everything made from it. Submissions to `raw.queue` from outside vkshade
    /// must not overlap vkshade's own (its uploads in `prepare`, its offscreen frames).
    pub unsafe fn from_raw(raw: RawVulkan) -> Result<Device> {
        let instance = &raw.instance;
        // SAFETY: the caller's promise that the handles are valid.
        let (properties, families, supported) = unsafe {
            (
                instance.get_physical_device_properties(raw.physical_device),
                instance.get_physical_device_queue_family_properties(raw.physical_device),
                instance.get_physical_device_features(raw.physical_device),
            )
        };
        let name = properties.device_name_as_c_str().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let unsupported = |what: String| Error::Unsupported { device: name.clone(), what };
        let version = |v: u32| format!("{}.{}", vk::api_version_major(v), vk::api_version_minor(v));
        let needed = vk::API_VERSION_1_1;
        if properties.api_version < needed || raw.api_version < needed {
            return Err(unsupported(format!(
                "vkshade needs Vulkan 1.1; the device offers {} and the instance was created with apiVersion {}",
                version(properties.api_version),
                version(raw.api_version)
            )));
        }
        let graphics = families.get(raw.queue_family as usize).is_some_and(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS));
        if !graphics {
            return Err(unsupported(format!("queue family {} has no graphics (or does not exist)", raw.queue_family)));
        }
        if raw.geometry_shader && supported.geometry_shader != vk::TRUE {
            return Err(unsupported("geometryShader is said to be enabled, but the device does not offer it".into()));
        }
        if raw.dynamic_rendering && !offers_dynamic_rendering(instance, raw.physical_device, properties.api_version) {
            return Err(unsupported(
                "dynamicRendering is said to be enabled, but the device offers neither Vulkan 1.3 nor VK_KHR_dynamic_rendering with the feature".into(),
            ));
        }
        Device::assemble(Parts {
            instance: Instance::borrowed(raw.instance),
            physical: raw.physical_device,
            raw: raw.device,
            queue_family: raw.queue_family,
            queue: raw.queue,
            geometry_shader: raw.geometry_shader,
            dynamic_rendering: raw.dynamic_rendering,
            allocator: raw.allocator,
            owned: false,
        })
    }
}

/// Whether the physical device can do dynamic rendering: core in 1.3, else the KHR extension,
/// and the feature either way.
fn offers_dynamic_rendering(instance: &ash::Instance, physical: vk::PhysicalDevice, api_version: u32) -> bool {
    // SAFETY: plain queries about a valid physical device.
    let extension = unsafe { instance.enumerate_device_extension_properties(physical) }
        .unwrap_or_default()
        .iter()
        .any(|e| e.extension_name_as_c_str() == Ok(ash::khr::dynamic_rendering::NAME));
    if api_version < vk::API_VERSION_1_3 && !extension {
        return false;
    }
    let mut dynamic = vk::PhysicalDeviceDynamicRenderingFeatures::default();
    let mut features = vk::PhysicalDeviceFeatures2::default().push_next(&mut dynamic);
    // SAFETY: as above; vkGetPhysicalDeviceFeatures2 is core in Vulkan 1.1, which was checked.
    unsafe { instance.get_physical_device_features2(physical, &mut features) };
    dynamic.dynamic_rendering == vk::TRUE
}
