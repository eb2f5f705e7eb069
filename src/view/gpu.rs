//! The window's Vulkan, made as an engine makes its own: an instance with the window system's
//! surface extensions, the surface, and a device that can present to it, with the swapchain
//! extension, dynamic rendering and (where offered) geometry shaders. vkshade's renderer is
//! then made on it with [`crate::Renderer::from_raw`], like any engine's.

use std::ffi::CStr;
use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex};

use ash::{khr, vk};
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use crate::error::{Error, Result, VkResultExt};
use crate::vk::{Instance, RawVulkan, Validation, ValidationLog};

/// The instance, surface, device and queue of one window. Dropped after everything made on it
/// (the renderer, the swapchain, the panel's renderer): it waits for the device, then destroys
/// the allocator, the device, the surface and the instance, in that order.
pub(crate) struct Gpu {
    pub(crate) allocator: ManuallyDrop<Arc<Mutex<Allocator>>>,
    pub(crate) device: ash::Device,
    pub(crate) physical: vk::PhysicalDevice,
    pub(crate) family: u32,
    pub(crate) queue: vk::Queue,
    pub(crate) surface: vk::SurfaceKHR,
    pub(crate) surface_loader: khr::surface::Instance,
    pub(crate) swapchain_loader: khr::swapchain::Device,
    pub(crate) geometry_shader: bool,
    /// Nanoseconds per timestamp tick; None where the queue has no timestamps.
    pub(crate) timestamp_period: Option<f64>,
    /// The queue family's meaningful low bits of a timestamp.
    pub(crate) timestamp_valid_bits: u32,
    pub(crate) name: String,
    /// The renderer's device (vkshade's view of this one), once there is a renderer: its queue
    /// lock is the one every use of the queue holds, the renderer's preparing thread's included.
    pub(crate) shared: Option<Arc<crate::vk::Device>>,
    instance: ManuallyDrop<Instance>,
}

impl Gpu {
    /// The Vulkan of `window`: Vulkan 1.3 (dynamic rendering) on the first device whose graphics
    /// queue can present to the window's surface (of those `wanted` names, by index in
    /// enumeration order or part of its name, where it names some).
    pub(crate) fn new(window: &winit::window::Window, validation: Validation, wanted: Option<&str>) -> Result<Self> {
        let display = window.display_handle().map_err(|e| Error::Window(format!("no display handle: {e}")))?.as_raw();
        let handle = window.window_handle().map_err(|e| Error::Window(format!("no window handle: {e}")))?.as_raw();
        let extensions = ash_window::enumerate_required_extensions(display).vk("vkEnumerateInstanceExtensionProperties")?;
        let instance = Instance::with_extensions(validation, vk::API_VERSION_1_3, extensions)?;
        let entry = instance.entry().expect("vkshade's own instance has its loader");
        // SAFETY: the handles are the live window's, which outlives the surface (the viewer drops
        // its Gpu before the window).
        let surface = unsafe { ash_window::create_surface(entry, instance.raw(), display, handle, None) }.vk("vkCreate*SurfaceKHR")?;
        let surface_loader = khr::surface::Instance::new(entry, instance.raw());
        let destroy_surface = |error: Error| {
            // SAFETY: nothing was made from the surface.
            unsafe { surface_loader.destroy_surface(surface, None) };
            error
        };
        let (physical, family, properties) = choose(&instance, &surface_loader, surface, wanted).map_err(destroy_surface)?;
        // SAFETY: `physical` belongs to this instance.
        let supported = unsafe { instance.raw().get_physical_device_features(physical) };
        let geometry_shader = supported.geometry_shader == vk::TRUE;
        let features = vk::PhysicalDeviceFeatures::default().geometry_shader(geometry_shader);
        let mut vulkan13 = vk::PhysicalDeviceVulkan13Features::default().dynamic_rendering(true);
        let priorities = [1.0];
        let queues = [vk::DeviceQueueCreateInfo::default().queue_family_index(family).queue_priorities(&priorities)];
        let extensions = [khr::swapchain::NAME.as_ptr()];
        let info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queues)
            .enabled_extension_names(&extensions)
            .enabled_features(&features)
            .push_next(&mut vulkan13);
        // SAFETY: `info` points at locals that outlive the call.
        let device = unsafe { instance.raw().create_device(physical, &info, None) }.vk("vkCreateDevice").map_err(destroy_surface)?;
        // SAFETY: queue 0 of `family` was asked for above.
        let queue = unsafe { device.get_device_queue(family, 0) };
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.raw().clone(),
            device: device.clone(),
            physical_device: physical,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        });
        let allocator = match allocator {
            Ok(a) => Arc::new(Mutex::new(a)),
            Err(e) => {
                // SAFETY: nothing was made from the device.
                unsafe { device.destroy_device(None) };
                return Err(destroy_surface(e.into()));
            }
        };
        let swapchain_loader = khr::swapchain::Device::new(instance.raw(), &device);
        // SAFETY: plain query on this instance's physical device.
        let families = unsafe { instance.raw().get_physical_device_queue_family_properties(physical) };
        let valid_bits = families.get(family as usize).map_or(0, |f| f.timestamp_valid_bits);
        let timestamps = valid_bits > 0;
        let period = f64::from(properties.limits.timestamp_period);
        let name = properties.device_name_as_c_str().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        Ok(Gpu {
            allocator: ManuallyDrop::new(allocator),
            device,
            physical,
            family,
            queue,
            surface,
            surface_loader,
            swapchain_loader,
            geometry_shader,
            timestamp_period: (timestamps && period > 0.0).then_some(period),
            timestamp_valid_bits: valid_bits,
            name,
            shared: None,
            instance: ManuallyDrop::new(instance),
        })
    }

    /// The handles for [`crate::Renderer::from_raw`]: this device, its queue and allocator.
    pub(crate) fn raw(&self) -> RawVulkan {
        RawVulkan::new(self.instance.raw().clone(), vk::API_VERSION_1_3, self.physical, self.device.clone(), self.family, self.queue)
            .with_allocator(Arc::clone(&self.allocator))
            .with_features(self.geometry_shader, true)
    }

    /// Runs `f` with the queue, under the renderer's queue lock where there is a renderer.
    pub(crate) fn with_queue<R>(&self, f: impl FnOnce(vk::Queue) -> R) -> R {
        match &self.shared {
            Some(device) => device.with_queue(f),
            None => f(self.queue),
        }
    }

    /// Waits until the device is idle (every queue use is held off meanwhile).
    pub(crate) fn wait_idle(&self) {
        // SAFETY: the device is live; the queue lock keeps submissions out while it waits.
        self.with_queue(|_| unsafe {
            let _ = self.device.device_wait_idle();
        });
    }

    /// What the validation layer reported on this instance.
    pub(crate) fn validation_log(&self) -> Arc<ValidationLog> {
        self.instance.log()
    }

    /// The surface's capabilities now (its size follows the window's).
    pub(crate) fn capabilities(&self) -> Result<vk::SurfaceCapabilitiesKHR> {
        // SAFETY: the surface and physical device are this Gpu's.
        unsafe { self.surface_loader.get_physical_device_surface_capabilities(self.physical, self.surface) }
            .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")
    }

    /// The surface format for a frame stored `srgb` (encoded on store) or linear: B8G8R8A8 or
    /// R8G8B8A8, whichever the surface offers.
    pub(crate) fn surface_format(&self, srgb: bool) -> Result<vk::SurfaceFormatKHR> {
        // SAFETY: as in `capabilities`.
        let formats = unsafe { self.surface_loader.get_physical_device_surface_formats(self.physical, self.surface) }
            .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?;
        let wanted: &[vk::Format] = if srgb {
            &[vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB]
        } else {
            &[vk::Format::B8G8R8A8_UNORM, vk::Format::R8G8B8A8_UNORM]
        };
        wanted
            .iter()
            .find_map(|w| formats.iter().find(|f| f.format == *w && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR).copied())
            .ok_or_else(|| Error::Unsupported {
                device: self.name.clone(),
                what: format!("the window's surface offers none of {wanted:?} (it offers {:?})", formats.iter().map(|f| f.format).collect::<Vec<_>>()),
            })
    }
}

impl Drop for Gpu {
    fn drop(&mut self) {
        // SAFETY: everything made on the device is gone (the viewer drops them first) but what
        // the GPU may still be finishing: waited for. The allocator's last clone is this one.
        unsafe {
            let _ = self.device.device_wait_idle();
            self.shared = None;
            ManuallyDrop::drop(&mut self.allocator);
            self.device.destroy_device(None);
            self.surface_loader.destroy_surface(self.surface, None);
            ManuallyDrop::drop(&mut self.instance);
        }
    }
}

/// The first device with Vulkan 1.3 whose graphics queue family can present to `surface`, of
/// those `wanted` names.
fn choose(instance: &Instance, loader: &khr::surface::Instance, surface: vk::SurfaceKHR, wanted: Option<&str>) -> Result<(vk::PhysicalDevice, u32, vk::PhysicalDeviceProperties)> {
    // SAFETY: plain queries on a live instance.
    let physicals = unsafe { instance.raw().enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
    let (mut seen, mut others) = (Vec::new(), Vec::new());
    for (index, physical) in physicals.into_iter().enumerate() {
        // SAFETY: as above.
        let (properties, families) = unsafe {
            (instance.raw().get_physical_device_properties(physical), instance.raw().get_physical_device_queue_family_properties(physical))
        };
        let name = properties.device_name_as_c_str().unwrap_or(c"unnamed device").to_string_lossy().into_owned();
        if let Some(wanted) = wanted.filter(|w| !w.is_empty()) {
            if wanted.parse::<usize>() != Ok(index) && !name.to_lowercase().contains(&wanted.to_lowercase()) {
                others.push(format!("{index}: {name}"));
                continue;
            }
        }
        if vk::api_version_minor(properties.api_version) < 3 && vk::api_version_major(properties.api_version) == 1 {
            seen.push(format!("{name}: Vulkan 1.{} (the window needs 1.3)", vk::api_version_minor(properties.api_version)));
            continue;
        }
        for (index, family) in families.iter().enumerate() {
            // SAFETY: the family index is in range; the surface is this instance's.
            let presents = unsafe { loader.get_physical_device_surface_support(physical, index as u32, surface) }.unwrap_or(false);
            if family.queue_flags.contains(vk::QueueFlags::GRAPHICS) && presents && has_swapchain(instance, physical) {
                return Ok((physical, index as u32, properties));
            }
        }
        seen.push(format!("{name}: cannot present to this window"));
    }
    match wanted {
        Some(wanted) if seen.is_empty() && !others.is_empty() => Err(Error::NoDevice(format!("the device \"{wanted}\" matches none of: {}", others.join(", ")))),
        _ => Err(Error::NoDevice(if seen.is_empty() { "no Vulkan device".into() } else { seen.join("; ") })),
    }
}

fn has_swapchain(instance: &Instance, physical: vk::PhysicalDevice) -> bool {
    // SAFETY: plain query.
    let extensions = unsafe { instance.raw().enumerate_device_extension_properties(physical) }.unwrap_or_default();
    extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(khr::swapchain::NAME as &CStr))
}
