//! The Vulkan instance, with the Khronos validation layer and a `VK_EXT_debug_utils` messenger.
//!
//! Validation messages of warning or error severity are counted in a [`ValidationLog`] that
//! belongs to this instance (not to a global), so tests can fail on any of them.

use std::ffi::{c_void, CStr};
use std::sync::{Arc, Mutex};

use ash::{ext::debug_utils, vk};

use crate::error::{Error, Result, VkResultExt};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// Whether to run with the Khronos validation layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Validation {
    /// On when the layer is installed.
    IfInstalled,
    /// On, and an error if the layer is missing (tests).
    Required,
    /// Off (the default: a library's user turns it on while developing).
    #[default]
    Off,
}

/// The warnings and errors the validation layer reported on one instance.
#[derive(Debug, Default)]
pub struct ValidationLog {
    messages: Mutex<Vec<String>>,
}

impl ValidationLog {
    /// All warning- and error-severity messages so far.
    pub fn messages(&self) -> Vec<String> {
        self.messages.lock().map(|m| m.clone()).unwrap_or_default()
    }

    fn push(&self, message: String) {
        if let Ok(mut messages) = self.messages.lock() {
            messages.push(message);
        }
    }
}

/// The instance: vkshade's own (with the loader entry, destroyed with its messenger in Drop), or
/// the caller's (borrowed: never destroyed here).
pub struct Instance {
    debug: Option<(debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    pub(crate) raw: ash::Instance,
    /// The loader, for vkshade's own instance: dropping it would unload libvulkan.
    entry: Option<ash::Entry>,
    /// The messenger's user data: kept alive as long as the messenger.
    log: Arc<ValidationLog>,
    validated: bool,
}

impl Instance {
    /// vkshade's own instance (Vulkan 1.1), with the validation layer as `validation` says.
    pub fn new(validation: Validation) -> Result<Self> {
        Self::with_extensions(validation, vk::API_VERSION_1_1, &[])
    }

    /// vkshade's own instance of `api_version`, with `extensions` enabled too (a window's
    /// surface extensions).
    pub(crate) fn with_extensions(validation: Validation, api_version: u32, extensions: &[*const std::ffi::c_char]) -> Result<Self> {
        // SAFETY: loading the system's Vulkan loader runs its initialisers; nothing else holds it.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| {
            Error::NoDevice(format!(
                "cannot load the Vulkan loader ({e}); on Debian: apt-get install libvulkan1 mesa-vulkan-drivers"
            ))
        })?;

        // SAFETY: plain queries on a loaded entry.
        let layers = unsafe { entry.enumerate_instance_layer_properties() }
            .vk("vkEnumerateInstanceLayerProperties")?;
        let has_layer = layers.iter().any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER));
        let validated = match validation {
            Validation::Off => false,
            Validation::IfInstalled => has_layer,
            Validation::Required if has_layer => true,
            Validation::Required => return Err(Error::NoValidationLayer),
        };

        let log = Arc::new(ValidationLog::default());
        let app_info = vk::ApplicationInfo::default()
            .application_name(c"vkshade")
            .engine_name(c"vkshade")
            .api_version(api_version);
        let layer_names = [VALIDATION_LAYER.as_ptr()];
        let mut extension_names = extensions.to_vec();
        let with_debug: Vec<_> = extensions.iter().copied().chain([debug_utils::NAME.as_ptr()]).collect();
        let mut messenger_info = messenger_create_info(&log);
        // Synchronization validation too: hazards between commands and with the host.
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        if validated {
            extension_names = with_debug;
        }
        let mut create_info = vk::InstanceCreateInfo::default().application_info(&app_info).enabled_extension_names(&extension_names);
        if validated {
            // Chaining the messenger also reports problems of vkCreateInstance itself.
            create_info = create_info
                .enabled_layer_names(&layer_names)
                .push_next(&mut messenger_info)
                .push_next(&mut features);
        }
        // SAFETY: every pointer in create_info refers to locals that outlive the call.
        let raw = unsafe { entry.create_instance(&create_info, None) }.map_err(|result| match result {
            vk::Result::ERROR_INCOMPATIBLE_DRIVER => Error::NoDevice(
                "no Vulkan driver answered; on Debian: apt-get install mesa-vulkan-drivers".into(),
            ),
            result => Error::Vulkan { call: "vkCreateInstance", result },
        })?;

        let loader = validated.then(|| debug_utils::Instance::new(&entry, &raw));
        let mut instance = Instance { debug: None, raw, entry: Some(entry), log, validated };
        if let Some(loader) = loader {
            let info = messenger_create_info(&instance.log);
            // SAFETY: the user-data pointer is the log's Arc, which this Instance keeps alive
            // until after the messenger is destroyed in Drop.
            let messenger = unsafe { loader.create_debug_utils_messenger(&info, None) }
                .vk("vkCreateDebugUtilsMessengerEXT")?;
            instance.debug = Some((loader, messenger));
        }
        Ok(instance)
    }

    /// The caller's instance, borrowed: vkshade never destroys it, and its validation (if any)
    /// reports to the caller's own messenger, not to this instance's log.
    pub(crate) fn borrowed(raw: ash::Instance) -> Self {
        Instance { debug: None, raw, entry: None, log: Arc::default(), validated: false }
    }

    /// The loader (vkshade's own instance only).
    #[cfg(feature = "viewer")]
    pub(crate) fn entry(&self) -> Option<&ash::Entry> {
        self.entry.as_ref()
    }

    /// The instance's handles.
    #[cfg(feature = "viewer")]
    pub(crate) fn raw(&self) -> &ash::Instance {
        &self.raw
    }

    /// Whether the validation layer is on.
    pub fn validated(&self) -> bool {
        self.validated
    }

    /// The warnings and errors of the validation layer on this instance.
    pub fn log(&self) -> Arc<ValidationLog> {
        Arc::clone(&self.log)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.entry.is_none() {
            return; // the caller's
        }
        // SAFETY: every child object (the device) is gone: Device owns its Instance and drops it last.
        unsafe {
            if let Some((loader, messenger)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(messenger, None);
            }
            self.raw.destroy_instance(None);
        }
    }
}

fn messenger_create_info(log: &Arc<ValidationLog>) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(on_message))
        .user_data(Arc::as_ptr(log) as *mut c_void)
}

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data for the duration of the call, and user_data
    // is the ValidationLog that the owning Instance keeps alive.
    let (log, message) = unsafe {
        let message = (*data).message_as_c_str().map(|m| m.to_string_lossy().into_owned());
        (&*(user_data as *const ValidationLog), message.unwrap_or_default())
    };
    // GENERAL alone is the loader's (or a layer's own housekeeping), not a finding about vkshade's
    // use of Vulkan: logged, but kept out of the validation log.
    let from_validation = kind.intersects(vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE);
    let level = if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) { log::Level::Error } else { log::Level::Warn };
    if from_validation {
        log::log!(target: "vulkan validation", level, "{message}");
        log.push(format!("{severity:?} {kind:?}: {message}"));
    } else {
        log::log!(target: "vulkan loader", level, "{message}");
    }
    vk::FALSE
}
