//! Which physical device: the caller's choice (an index in enumeration order or part of the
//! device's name: the CLI's `VKSHADE_DEVICE`), else discrete > integrated > virtual > CPU.

use std::fmt;

use ash::vk;

use super::Instance;
use crate::error::{Error, Result, VkResultExt};

/// What kind of device answered, in order of preference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum DeviceKind {
    /// A discrete GPU.
    Discrete,
    /// An integrated GPU.
    Integrated,
    /// A virtual GPU.
    Virtual,
    /// A CPU implementation (lavapipe, SwiftShader).
    Cpu,
    /// Anything else.
    Other,
}

impl DeviceKind {
    pub(super) fn of(ty: vk::PhysicalDeviceType) -> Self {
        match ty {
            vk::PhysicalDeviceType::DISCRETE_GPU => Self::Discrete,
            vk::PhysicalDeviceType::INTEGRATED_GPU => Self::Integrated,
            vk::PhysicalDeviceType::VIRTUAL_GPU => Self::Virtual,
            vk::PhysicalDeviceType::CPU => Self::Cpu,
            _ => Self::Other,
        }
    }
}

impl fmt::Display for DeviceKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Discrete => "discrete GPU",
            Self::Integrated => "integrated GPU",
            Self::Virtual => "virtual GPU",
            Self::Cpu => "CPU",
            Self::Other => "other",
        })
    }
}

pub(super) fn choose_physical_device(instance: &Instance, wanted: Option<&str>) -> Result<(vk::PhysicalDevice, u32)> {
    // SAFETY: plain queries on a live instance.
    let physicals = unsafe { instance.raw.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
    let mut candidates = Vec::new();
    for (index, &physical) in physicals.iter().enumerate() {
        // SAFETY: as above.
        let (props, families) = unsafe {
            (
                instance.raw.get_physical_device_properties(physical),
                instance.raw.get_physical_device_queue_family_properties(physical),
            )
        };
        let name = props.device_name_as_c_str().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let family = families.iter().position(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS));
        if let Some(family) = family {
            candidates.push((index, name, DeviceKind::of(props.device_type), physical, family as u32));
        }
    }
    if candidates.is_empty() {
        return Err(Error::NoDevice(
            "no device with a graphics queue; on Debian: apt-get install mesa-vulkan-drivers \
             (lavapipe, a CPU implementation)"
                .into(),
        ));
    }
    let chosen = match wanted {
        Some(wanted) if !wanted.is_empty() => {
            let wanted_lower = wanted.to_lowercase();
            candidates
                .iter()
                .find(|c| wanted.parse::<usize>() == Ok(c.0) || c.1.to_lowercase().contains(&wanted_lower))
                .ok_or_else(|| {
                    let list: Vec<String> = candidates.iter().map(|c| format!("{}: {} ({})", c.0, c.1, c.2)).collect();
                    Error::NoDevice(format!("the device \"{wanted}\" matches none of: {}", list.join(", ")))
                })?
        }
        _ => candidates.iter().min_by_key(|c| (c.2, c.0)).expect("not empty"),
    };
    Ok((chosen.3, chosen.4))
}

