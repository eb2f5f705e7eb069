//! The pipeline cache: compiled pipelines kept between processes, so a second run starts warm.
//!
//! Data from a file is checked before the driver sees it: its header must name this driver's
//! vendor, device and pipeline-cache UUID (`VK_PIPELINE_CACHE_HEADER_VERSION_ONE`). A corrupt or
//! foreign file is not trusted; the cache starts empty, with a note saying why.

use std::sync::Arc;

use ash::vk;

use super::Device;
use crate::error::{Result, VkResultExt};

/// A `VkPipelineCache`: vkshade's own (made from saved data where its header matches the device), or the caller's, borrowed.
pub struct PipelineCache {
    pub(crate) raw: vk::PipelineCache,
    /// Whether vkshade created it (and destroys it).
    owned: bool,
    device: Arc<Device>,
}

/// Why saved cache data is not used, or None when it can be.
pub fn check_header(data: &[u8], properties: &vk::PhysicalDeviceProperties) -> Option<String> {
    const HEADER: usize = 16 + vk::UUID_SIZE;
    if data.len() < HEADER {
        return Some(format!("{} bytes, shorter than a pipeline cache header", data.len()));
    }
    let word = |i: usize| u32::from_le_bytes(data[4 * i..4 * i + 4].try_into().expect("4 bytes"));
    let (length, version, vendor, device) = (word(0), word(1), word(2), word(3));
    if (length as usize) < HEADER || version != vk::PipelineCacheHeaderVersion::ONE.as_raw() as u32 {
        return Some(format!("not a pipeline cache (header length {length}, version {version})"));
    }
    if vendor != properties.vendor_id || device != properties.device_id || data[16..HEADER] != properties.pipeline_cache_uuid {
        return Some("made by another driver or device".into());
    }
    None
}

impl PipelineCache {
    /// A cache holding `data` where its header is this device's, else an empty one and why.
    pub fn new(device: &Arc<Device>, data: Option<&[u8]>) -> Result<(Self, Option<String>)> {
        let refused = data.and_then(|d| check_header(d, &device.properties));
        let initial = match (data, &refused) {
            (Some(d), None) => d,
            _ => &[],
        };
        let info = vk::PipelineCacheCreateInfo::default().initial_data(initial);
        // SAFETY: a valid create info; the initial data's header was checked against this device.
        let raw = unsafe { device.raw.create_pipeline_cache(&info, None) }.vk("vkCreatePipelineCache")?;
        Ok((PipelineCache { raw, owned: true, device: Arc::clone(device) }, refused))
    }

    /// The caller's cache, borrowed: used, never destroyed here.
    pub fn borrowed(device: &Arc<Device>, raw: vk::PipelineCache) -> Self {
        PipelineCache { raw, owned: false, device: Arc::clone(device) }
    }

    /// What the cache holds, to save.
    pub fn data(&self) -> Result<Vec<u8>> {
        // SAFETY: a live cache of this device.
        unsafe { self.device.raw.get_pipeline_cache_data(self.raw) }.vk("vkGetPipelineCacheData")
    }
}

impl Drop for PipelineCache {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: no pipeline creation using it is in progress (creation is synchronous).
        if self.owned {
            unsafe { self.device.raw.destroy_pipeline_cache(self.raw, None) };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(vendor: u32, device: u32, uuid: [u8; vk::UUID_SIZE]) -> Vec<u8> {
        let mut data = Vec::new();
        for word in [32u32, 1, vendor, device] {
            data.extend(word.to_le_bytes());
        }
        data.extend(uuid);
        data
    }

    #[test]
    fn only_this_devices_cache_is_trusted() {
        let properties = vk::PhysicalDeviceProperties { vendor_id: 0x10005, device_id: 7, pipeline_cache_uuid: [3; 16], ..Default::default() };
        assert_eq!(check_header(&header(0x10005, 7, [3; 16]), &properties), None);
        let foreign = check_header(&header(0x10de, 7, [3; 16]), &properties).unwrap();
        assert!(foreign.contains("another driver"), "{foreign}");
        assert!(check_header(&header(0x10005, 7, [4; 16]), &properties).unwrap().contains("another driver"));
        assert!(check_header(b"garbage", &properties).unwrap().contains("shorter than"));
        let mut wrong_version = header(0x10005, 7, [3; 16]);
        wrong_version[4] = 9;
        assert!(check_header(&wrong_version, &properties).unwrap().contains("not a pipeline cache"));
    }
}
