//! The logical device with one graphics queue, and its memory allocator (or the caller's device,
//! queue and allocator: `external.rs`); which physical device is `physical.rs`.

use std::mem::ManuallyDrop;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme, Allocator, AllocatorCreateDesc};
use gpu_allocator::MemoryLocation;

use super::instance::{Instance, Validation, ValidationLog};
use super::physical::{choose_physical_device, DeviceKind};
use crate::error::{Error, Result, VkResultExt};

/// The logical device: vkshade's own, or the caller's ([`Device::from_raw`]), with the memory
/// allocator. Field order is drop order: the allocator goes (by hand, in Drop) before vkshade's
/// own device is destroyed, and the instance is dropped last. A borrowed device, its instance
/// and the caller's allocator are never destroyed here.
///
/// A submission that has not finished within its timeout leaves the device *lost* to vkshade
/// ([`Device::is_lost`]): the GPU may still be running it, and Vulkan offers no way to stop it,
/// so from then on nothing is submitted to the device, waited for, or destroyed on it (every
/// vkshade object on it is leaked when dropped, the device and its instance too), and every
/// call that would submit returns `Error::DeviceLost` at once.
pub struct Device {
    allocator: ManuallyDrop<Arc<Mutex<Allocator>>>,
    pub(crate) raw: ash::Device,
    /// The queue, behind a lock: Vulkan requires submissions to one queue (and waiting for the
    /// device to be idle) to be externally synchronised, and a `Device` is shared across threads.
    queue: Mutex<vk::Queue>,
    pub(crate) queue_family: u32,
    pub(crate) properties: vk::PhysicalDeviceProperties,
    pub(crate) timestamp_valid_bits: u32,
    physical: vk::PhysicalDevice,
    geometry_shader: bool,
    dynamic_rendering: bool,
    /// Whether vkshade created the device (and destroys it).
    owned: bool,
    /// A submission outlived its timeout: see the type's note.
    lost: AtomicBool,
    name: String,
    kind: DeviceKind,
    pub(crate) instance: ManuallyDrop<Instance>,
}

/// What [`Device::assemble`] puts together.
pub(super) struct Parts {
    pub instance: Instance,
    pub physical: vk::PhysicalDevice,
    pub raw: ash::Device,
    pub queue_family: u32,
    pub queue: vk::Queue,
    pub geometry_shader: bool,
    pub dynamic_rendering: bool,
    pub allocator: Option<Arc<Mutex<Allocator>>>,
    pub owned: bool,
}

impl Device {
    /// `wanted`: a device by its index in enumeration order or part of its name, else the best.
    pub fn new(validation: Validation, wanted: Option<&str>) -> Result<Self> {
        let instance = Instance::new(validation)?;
        let (physical, queue_family) = choose_physical_device(&instance, wanted)?;
        // SAFETY: `physical` was enumerated from this instance.
        let supported = unsafe { instance.raw.get_physical_device_features(physical) };
        // Flat shading computes face normals in a geometry shader; everything else needs nothing.
        // Robust buffer access where offered: a read out of a buffer's bounds (an engine's
        // uniform block, say) returns zeros or in-bounds values, never another allocation's.
        let features = vk::PhysicalDeviceFeatures::default()
            .geometry_shader(supported.geometry_shader == vk::TRUE)
            .robust_buffer_access(supported.robust_buffer_access == vk::TRUE);
        let priorities = [1.0];
        let queue_info = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(queue_family)
            .queue_priorities(&priorities)];
        let create_info = vk::DeviceCreateInfo::default().queue_create_infos(&queue_info).enabled_features(&features);
        // SAFETY: create_info points at locals that outlive the call.
        let raw = unsafe { instance.raw.create_device(physical, &create_info, None) }.vk("vkCreateDevice")?;
        // SAFETY: queue 0 of this family was requested above.
        let queue = unsafe { raw.get_device_queue(queue_family, 0) };
        let geometry_shader = features.geometry_shader == vk::TRUE;
        Device::assemble(Parts { instance, physical, raw, queue_family, queue, geometry_shader, dynamic_rendering: false, allocator: None, owned: true })
    }

    /// The device around its parts, with a new allocator unless the parts bring one. Where that
    /// fails, a device vkshade created is destroyed again.
    pub(super) fn assemble(parts: Parts) -> Result<Self> {
        let Parts { instance, physical, raw, queue_family, queue, geometry_shader, dynamic_rendering, allocator, owned } = parts;
        let allocator = match allocator {
            Some(allocator) => allocator,
            None => {
                let made = Allocator::new(&AllocatorCreateDesc {
                    instance: instance.raw.clone(),
                    device: raw.clone(),
                    physical_device: physical,
                    debug_settings: Default::default(),
                    buffer_device_address: false,
                    allocation_sizes: Default::default(),
                });
                match made {
                    Ok(a) => Arc::new(Mutex::new(a)),
                    Err(e) => {
                        if owned {
                            // SAFETY: nothing was created from the device yet.
                            unsafe { raw.destroy_device(None) };
                        }
                        return Err(e.into());
                    }
                }
            }
        };
        // SAFETY: `physical` belongs to this instance (the caller's promise where it is theirs).
        let (properties, families) = unsafe {
            (
                instance.raw.get_physical_device_properties(physical),
                instance.raw.get_physical_device_queue_family_properties(physical),
            )
        };
        let name = properties
            .device_name_as_c_str()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|_| "unnamed device".into());
        Ok(Device {
            allocator: ManuallyDrop::new(allocator),
            raw,
            queue: Mutex::new(queue),
            queue_family,
            properties,
            timestamp_valid_bits: families.get(queue_family as usize).map_or(0, |f| f.timestamp_valid_bits),
            physical,
            geometry_shader,
            dynamic_rendering,
            owned,
            lost: AtomicBool::new(false),
            kind: DeviceKind::of(properties.device_type),
            name,
            instance: ManuallyDrop::new(instance),
        })
    }

    /// The device's name, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub fn name(&self) -> &str {
        &self.name
    }

    /// What kind of device it is.
    pub fn kind(&self) -> DeviceKind {
        self.kind
    }

    /// The validation layer's warnings and errors on this device's instance.
    pub fn validation_log(&self) -> std::sync::Arc<ValidationLog> {
        self.instance.log()
    }

    /// Whether the validation layer is on (vkshade's own instance only).
    pub fn validated(&self) -> bool {
        self.instance.validated()
    }

    /// Memory for one buffer (`linear`) or optimally tiled image; the owner frees it in Drop.
    pub(crate) fn allocate(
        &self,
        name: &str,
        requirements: vk::MemoryRequirements,
        location: MemoryLocation,
        linear: bool,
    ) -> Result<Allocation> {
        let desc = AllocationCreateDesc {
            name,
            requirements,
            location,
            linear,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        };
        Ok(self.allocator().allocate(&desc)?)
    }

    pub(crate) fn allocator(&self) -> MutexGuard<'_, Allocator> {
        // A panic while holding the lock leaves the allocator itself consistent.
        self.allocator.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Sample counts usable for both a colour and a depth attachment.
    pub fn framebuffer_sample_counts(&self) -> vk::SampleCountFlags {
        let limits = &self.properties.limits;
        limits.framebuffer_color_sample_counts & limits.framebuffer_depth_sample_counts
    }

    /// The alignment of a uniform buffer's offset in a descriptor.
    pub fn min_uniform_offset_alignment(&self) -> u64 {
        self.properties.limits.min_uniform_buffer_offset_alignment.max(1)
    }

    /// Submits `submits` to the queue, signalling `fence`, holding the queue's lock (Vulkan's
    /// external synchronisation of the queue): how an application submits to vkshade's own
    /// device alongside it.
    ///
    /// # Safety
    /// `submits` and `fence` are valid for `vkQueueSubmit` on this device: command buffers of
    /// it, fully recorded and not pending elsewhere, semaphores and the fence unsignalled as
    /// Vulkan requires, and every object they use alive until the submission has finished.
    pub unsafe fn submit(&self, submits: &[vk::SubmitInfo<'_>], fence: vk::Fence) -> Result<()> {
        let queue = self.queue.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        // SAFETY: the queue is this device's and externally synchronised by the lock; the
        // caller's promise covers the rest.
        unsafe { self.raw.queue_submit(*queue, submits, fence) }.vk("vkQueueSubmit")
    }

    /// Runs `f` with the queue, holding the lock vkshade's own submissions hold (Vulkan's
    /// external synchronisation of the queue): for what an application does with a queue it
    /// shares with vkshade besides submitting (presenting, waiting for it or for the device),
    /// while another thread may be preparing a scene.
    pub fn with_queue<R>(&self, f: impl FnOnce(vk::Queue) -> R) -> R {
        let queue = self.queue.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        f(*queue)
    }

    /// Whether a submission did not finish within its timeout, so the device takes no more work
    /// from vkshade (see the type's note).
    pub fn is_lost(&self) -> bool {
        self.lost.load(Ordering::Acquire)
    }

    /// Marks the device lost: a submission did not finish within its timeout.
    pub(crate) fn mark_lost(&self) {
        if !self.lost.swap(true, Ordering::AcqRel) {
            log::error!("{}: a submission did not finish in time; the device takes no more work from vkshade, and what is on it is left as it is", self.name);
        }
    }

    /// `Error::DeviceLost` where the device is lost, for every call about to submit.
    pub(crate) fn check_not_lost(&self) -> Result<()> {
        if self.is_lost() {
            return Err(Error::DeviceLost { device: self.name.clone() });
        }
        Ok(())
    }

    /// Waits until the device is idle, holding the queue's lock (vkDeviceWaitIdle needs every
    /// queue externally synchronised).
    pub(crate) fn wait_idle(&self) {
        let _queue = self.queue.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        // SAFETY: a live device; the lock keeps submissions out while it waits.
        let _ = unsafe { self.raw.device_wait_idle() };
    }

    /// Nanoseconds per timestamp tick, or None where the queue cannot time.
    pub fn timestamp_period_ns(&self) -> Option<f64> {
        (self.timestamp_valid_bits > 0 && self.properties.limits.timestamp_period > 0.0)
            .then_some(self.properties.limits.timestamp_period as f64)
    }

    /// Whether geometry shaders are on (flat shading needs them).
    pub fn has_geometry_shader(&self) -> bool {
        self.geometry_shader
    }

    /// Whether dynamic rendering is on (a [`crate::render::Target::dynamic`] needs it).
    pub fn has_dynamic_rendering(&self) -> bool {
        self.dynamic_rendering
    }

    /// The allocator every vkshade buffer and image comes from: the caller's where they gave one.
    /// Let go of it before the last renderer on vkshade's own device: that device is not
    /// destroyed while its allocator is held.
    pub fn allocator_handle(&self) -> Arc<Mutex<Allocator>> {
        Arc::clone(&self.allocator)
    }

    /// The raw handles: the `ash` device, the physical device and the queue's family. The queue
    /// itself is reached through [`Device::submit`], under its lock.
    pub fn raw(&self) -> (&ash::Device, vk::PhysicalDevice, u32) {
        (&self.raw, self.physical, self.queue_family)
    }

    /// Whether `format` can be a colour attachment in linear tiling (rendered into, then read
    /// by the host in place).
    pub fn linear_color_attachment(&self, format: vk::Format) -> bool {
        self.format_properties(format).linear_tiling_features.contains(vk::FormatFeatureFlags::COLOR_ATTACHMENT)
    }

    fn format_properties(&self, format: vk::Format) -> vk::FormatProperties {
        // SAFETY: a plain query about this device's physical device.
        unsafe { self.instance.raw.get_physical_device_format_properties(self.physical, format) }
    }

    /// Whether `format` offers `feature` in optimal tiling (a colour or a depth attachment).
    pub fn optimal_format_feature(&self, format: vk::Format, feature: vk::FormatFeatureFlags) -> bool {
        self.format_properties(format).optimal_tiling_features.contains(feature)
    }

    /// The driver's pipeline-cache UUID, in hex: what a saved pipeline cache must match.
    pub fn pipeline_cache_uuid(&self) -> String {
        self.properties.pipeline_cache_uuid.iter().map(|b| format!("{b:02x}")).collect()
    }

    /// Whether multisampled images use Vulkan's standard sample positions.
    pub fn standard_sample_locations(&self) -> bool {
        self.properties.limits.standard_sample_locations == vk::TRUE
    }

    /// The most bytes one optimal-tiling colour attachment of `format` may take (the driver's
    /// maxResourceSize), or None where the driver does not say.
    pub fn max_image_bytes(&self, format: vk::Format) -> Option<u64> {
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
        // SAFETY: a plain query about this device's physical device.
        let properties = unsafe {
            self.instance.raw.get_physical_device_image_format_properties(
                self.physical,
                format,
                vk::ImageType::TYPE_2D,
                vk::ImageTiling::OPTIMAL,
                usage,
                vk::ImageCreateFlags::empty(),
            )
        };
        properties.ok().map(|p| p.max_resource_size).filter(|&size| size > 0)
    }

    /// The largest 2D image side.
    pub fn max_image_dimension(&self) -> u32 {
        self.properties.limits.max_image_dimension2_d
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: every resource holds an Arc<Device>, so none is left when this runs; waiting for
        // idle makes sure the GPU no longer uses any of them. A borrowed device is the caller's
        // to wait for and destroy; only this device's share of the allocator goes.
        unsafe {
            if self.is_lost() {
                // The GPU may still run the submission that timed out: its memory, the device
                // and the instance stay as they are (leaked) rather than be freed under it.
                return;
            }
            let allocator = ManuallyDrop::take(&mut self.allocator);
            if !self.owned {
                ManuallyDrop::drop(&mut self.instance);
                return;
            }
            let _ = self.raw.device_wait_idle(); // no other owner is left: no lock needed
            // The allocator frees its memory blocks on this device: it must go first. Where
            // someone still holds it (`allocator_handle`), the device is left, not destroyed
            // under it.
            if Arc::try_unwrap(allocator).is_err() {
                log::error!("the allocator of device {} is still held: the device is not destroyed", self.name);
                return;
            }
            self.raw.destroy_device(None);
            ManuallyDrop::drop(&mut self.instance);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    // These two provoke validation errors on purpose, so they stay out of the suite (which must
    // run without a single validation message): `cargo test --release --lib -- --ignored`.

    /// The messenger works: a deliberately invalid call lands in this device's log.
    #[test]
    #[ignore = "provokes a validation error on purpose"]
    fn the_validation_layer_reports_into_the_devices_log() {
        let device = match Device::new(Validation::Required, None) {
            Ok(d) => d,
            Err(Error::NoDevice(why)) if std::env::var_os("CI").is_none() => {
                eprintln!("SKIPPED: no Vulkan device ({why})");
                return;
            }
            Err(e) => panic!("{e}"),
        };
        let log = device.validation_log();
        assert!(log.messages().is_empty());
        let info = vk::BufferCreateInfo::default().size(0).usage(vk::BufferUsageFlags::UNIFORM_BUFFER);
        // SAFETY: deliberately invalid (size 0, VUID-VkBufferCreateInfo-size-00912); a buffer the
        // driver creates anyway is destroyed at once.
        if let Ok(buffer) = unsafe { device.raw.create_buffer(&info, None) } {
            unsafe { device.raw.destroy_buffer(buffer, None) };
        }
        let messages = log.messages();
        assert!(messages.iter().any(|m| m.contains("VUID-VkBufferCreateInfo-size-00912")), "{messages:?}");
    }

    /// Leaks are reported too, at destruction: the reason tests check the log after the drop.
    #[test]
    #[ignore = "provokes a validation error on purpose"]
    fn a_leaked_object_is_reported_when_the_device_goes() {
        let device = match Device::new(Validation::Required, None) {
            Ok(d) => d,
            Err(Error::NoDevice(_)) if std::env::var_os("CI").is_none() => return,
            Err(e) => panic!("{e}"),
        };
        let log = device.validation_log();
        let info = vk::BufferCreateInfo::default().size(16).usage(vk::BufferUsageFlags::UNIFORM_BUFFER);
        // SAFETY: a valid create info; the buffer is leaked on purpose.
        unsafe { device.raw.create_buffer(&info, None) }.unwrap();
        assert!(log.messages().is_empty());
        drop(device);
        let messages = log.messages();
        assert!(messages.iter().any(|m| m.contains("VUID-vkDestroyDevice-device-00378") && m.contains("VK_OBJECT_TYPE_BUFFER")), "{messages:?}");
    }
}
