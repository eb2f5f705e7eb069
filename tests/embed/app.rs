//! The application of `tests/embed.rs`'s own ash programs: its own instance (Vulkan 1.3, the
//! validation layer with synchronisation checks and a messenger of its own), a device with
//! dynamic rendering, a queue, and frames drawn into its own images.

use vkshade::ash::{self, vk};
use vkshade::gpu_allocator::vulkan::{AllocationCreateDesc, AllocationScheme};
use vkshade::gpu_allocator::MemoryLocation;
use vkshade::{RawVulkan, Renderer};

/// The application: its instance, device and queue, and what its validation layer said.
pub struct App {
    pub messages: Box<std::sync::Mutex<Vec<String>>>,
    messenger: vk::DebugUtilsMessengerEXT,
    debug: ash::ext::debug_utils::Instance,
    queue: vk::Queue,
    pub family: u32,
    pub device: ash::Device,
    physical: vk::PhysicalDevice,
    instance: ash::Instance,
    _entry: ash::Entry,
}

unsafe extern "system" fn collect(
    _: vk::DebugUtilsMessageSeverityFlagsEXT,
    _: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut std::ffi::c_void,
) -> vk::Bool32 {
    let messages = unsafe { &*(user as *const std::sync::Mutex<Vec<String>>) };
    let text = unsafe { (*data).message_as_c_str() }.map(|m| m.to_string_lossy().into_owned()).unwrap_or_default();
    messages.lock().unwrap().push(text);
    vk::FALSE
}

impl App {
    pub fn new() -> App {
        let entry = unsafe { ash::Entry::load() }.unwrap();
        let app = vk::ApplicationInfo::default().api_version(vk::API_VERSION_1_3);
        let layers = [c"VK_LAYER_KHRONOS_validation".as_ptr()];
        let extensions = [ash::ext::debug_utils::NAME.as_ptr()];
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        let info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions)
            .push_next(&mut features);
        let instance = unsafe { entry.create_instance(&info, None) }.unwrap();
        let messages = Box::new(std::sync::Mutex::new(Vec::new()));
        let debug = ash::ext::debug_utils::Instance::new(&entry, &instance);
        let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
            .message_type(vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE)
            .pfn_user_callback(Some(collect))
            .user_data(&*messages as *const _ as *mut std::ffi::c_void);
        let messenger = unsafe { debug.create_debug_utils_messenger(&info, None) }.unwrap();
        let physical = unsafe { instance.enumerate_physical_devices() }.unwrap()[0];
        let family = unsafe { instance.get_physical_device_queue_family_properties(physical) }
            .iter()
            .position(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS))
            .unwrap() as u32;
        let mut dynamic = vk::PhysicalDeviceVulkan13Features::default().dynamic_rendering(true).synchronization2(true);
        let queues = [vk::DeviceQueueCreateInfo::default().queue_family_index(family).queue_priorities(&[1.0])];
        let info = vk::DeviceCreateInfo::default().queue_create_infos(&queues).push_next(&mut dynamic);
        let device = unsafe { instance.create_device(physical, &info, None) }.unwrap();
        let queue = unsafe { device.get_device_queue(family, 0) };
        App { messages, messenger, debug, queue, family, device, physical, instance, _entry: entry }
    }

    pub fn raw(&self) -> RawVulkan {
        RawVulkan::new(self.instance.clone(), vk::API_VERSION_1_3, self.physical, self.device.clone(), self.family, self.queue)
    }
}

impl Drop for App {
    fn drop(&mut self) {
        unsafe {
            self.device.destroy_device(None);
            self.debug.destroy_debug_utils_messenger(self.messenger, None);
            self.instance.destroy_instance(None);
        }
    }
}

pub const COLOUR: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const DEPTH: vk::Format = vk::Format::D32_SFLOAT;

impl App {
    /// Records `frames` frames of `width` x `height` into the application's own images with
    /// dynamic rendering (colour cleared to transparent black, depth to 0), `record(cmd, frame)`
    /// inside each, submits them together, waits, and returns each frame's RGBA8 pixels.
    /// Memory comes from `renderer`'s allocator; everything is destroyed before it returns.
    pub fn draw_frames(&self, renderer: &Renderer, (width, height): (u32, u32), frames: usize, record: impl Fn(vk::CommandBuffer, usize)) -> Vec<Vec<u8>> {
        let device = &self.device;
        let allocator = renderer.device().allocator_handle();
        let extent = vk::Extent3D { width, height, depth: 1 };
        let mut allocations = Vec::new();
        let mut bind = |requirements, location, linear| {
            let desc = AllocationCreateDesc { name: "app", requirements, location, linear, allocation_scheme: AllocationScheme::GpuAllocatorManaged };
            let allocation = allocator.lock().unwrap().allocate(&desc).unwrap();
            let place = unsafe { (allocation.memory(), allocation.offset()) };
            allocations.push(allocation);
            place
        };
        let mut images = Vec::new();
        let mut image = |format, usage, aspect| {
            let info = vk::ImageCreateInfo::default()
                .image_type(vk::ImageType::TYPE_2D)
                .format(format)
                .extent(extent)
                .mip_levels(1)
                .array_layers(1)
                .samples(vk::SampleCountFlags::TYPE_1)
                .usage(usage);
            let image = unsafe { device.create_image(&info, None) }.unwrap();
            let (memory, offset) = bind(unsafe { device.get_image_memory_requirements(image) }, MemoryLocation::GpuOnly, false);
            unsafe { device.bind_image_memory(image, memory, offset) }.unwrap();
            let range = vk::ImageSubresourceRange { aspect_mask: aspect, base_mip_level: 0, level_count: 1, base_array_layer: 0, layer_count: 1 };
            let view = vk::ImageViewCreateInfo::default().image(image).view_type(vk::ImageViewType::TYPE_2D).format(format).subresource_range(range);
            let view = unsafe { device.create_image_view(&view, None) }.unwrap();
            images.push((image, view));
            (image, view, range)
        };
        let colour_usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
        let targets: Vec<_> = (0..frames)
            .map(|_| (image(COLOUR, colour_usage, vk::ImageAspectFlags::COLOR), image(DEPTH, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT, vk::ImageAspectFlags::DEPTH)))
            .collect();
        let size = width as u64 * height as u64 * 4;
        let buffers: Vec<_> = (0..frames)
            .map(|_| {
                let buffer = unsafe { device.create_buffer(&vk::BufferCreateInfo::default().size(size).usage(vk::BufferUsageFlags::TRANSFER_DST), None) }.unwrap();
                let (memory, offset) = bind(unsafe { device.get_buffer_memory_requirements(buffer) }, MemoryLocation::GpuToCpu, true);
                unsafe { device.bind_buffer_memory(buffer, memory, offset) }.unwrap();
                buffer
            })
            .collect();
        let pool = unsafe { device.create_command_pool(&vk::CommandPoolCreateInfo::default().queue_family_index(self.family), None) }.unwrap();
        let alloc = vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(frames as u32);
        let commands = unsafe { device.allocate_command_buffers(&alloc) }.unwrap();
        let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: vk::Extent2D { width, height } };
        use vk::{AccessFlags2 as A, ImageLayout as L, PipelineStageFlags2 as P};
        for (frame, &cmd) in commands.iter().enumerate() {
            let ((colour, colour_view, range), (depth, depth_view, depth_range)) = targets[frame];
            let barrier = |image, range, (old, new), (src_stage, src), (dst_stage, dst)| {
                vk::ImageMemoryBarrier2::default()
                    .image(image)
                    .subresource_range(range)
                    .old_layout(old)
                    .new_layout(new)
                    .src_stage_mask(src_stage)
                    .src_access_mask(src)
                    .dst_stage_mask(dst_stage)
                    .dst_access_mask(dst)
            };
            let depth_access = A::DEPTH_STENCIL_ATTACHMENT_WRITE | A::DEPTH_STENCIL_ATTACHMENT_READ;
            let before = [
                barrier(colour, range, (L::UNDEFINED, L::COLOR_ATTACHMENT_OPTIMAL), (P::NONE, A::NONE), (P::COLOR_ATTACHMENT_OUTPUT, A::COLOR_ATTACHMENT_WRITE)),
                barrier(depth, depth_range, (L::UNDEFINED, L::DEPTH_ATTACHMENT_OPTIMAL), (P::NONE, A::NONE), (P::EARLY_FRAGMENT_TESTS | P::LATE_FRAGMENT_TESTS, depth_access)),
            ];
            let after = [barrier(colour, range, (L::COLOR_ATTACHMENT_OPTIMAL, L::TRANSFER_SRC_OPTIMAL), (P::COLOR_ATTACHMENT_OUTPUT, A::COLOR_ATTACHMENT_WRITE), (P::COPY, A::TRANSFER_READ))];
            let colour_attachment = [vk::RenderingAttachmentInfo::default()
                .image_view(colour_view)
                .image_layout(L::COLOR_ATTACHMENT_OPTIMAL)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::STORE)
                .clear_value(vk::ClearValue { color: vk::ClearColorValue { float32: [0.0; 4] } })];
            let depth_attachment = vk::RenderingAttachmentInfo::default()
                .image_view(depth_view)
                .image_layout(L::DEPTH_ATTACHMENT_OPTIMAL)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::DONT_CARE)
                .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } });
            let rendering = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&colour_attachment).depth_attachment(&depth_attachment);
            let layers = vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, base_array_layer: 0, layer_count: 1 };
            let region = vk::BufferImageCopy::default().image_subresource(layers).image_extent(extent);
            let to_host = [vk::MemoryBarrier2::default().src_stage_mask(P::COPY).src_access_mask(A::TRANSFER_WRITE).dst_stage_mask(P::HOST).dst_access_mask(A::HOST_READ)];
            unsafe {
                device.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default()).unwrap();
                device.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&before));
                device.cmd_begin_rendering(cmd, &rendering);
                record(cmd, frame);
                device.cmd_end_rendering(cmd);
                device.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&after));
                device.cmd_copy_image_to_buffer(cmd, colour, L::TRANSFER_SRC_OPTIMAL, buffers[frame], &[region]);
                device.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().memory_barriers(&to_host));
                device.end_command_buffer(cmd).unwrap();
            }
        }
        let fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) }.unwrap();
        // SAFETY: the command buffers are recorded and the fence is new; all live until the wait.
        unsafe { renderer.device().submit(&[vk::SubmitInfo::default().command_buffers(&commands)], fence) }.unwrap();
        unsafe { device.wait_for_fences(&[fence], true, u64::MAX) }.unwrap();
        let pixels = (0..frames).map(|frame| allocations[2 * frames + frame].mapped_slice().unwrap().to_vec()).collect();
        unsafe {
            device.destroy_fence(fence, None);
            device.destroy_command_pool(pool, None);
            for (image, view) in images {
                device.destroy_image_view(view, None);
                device.destroy_image(image, None);
            }
            for buffer in buffers {
                device.destroy_buffer(buffer, None);
            }
        }
        for allocation in allocations {
            allocator.lock().unwrap().free(allocation).unwrap();
        }
        pixels
    }

    pub fn assert_validation_clean(&self) {
        let messages = self.messages.lock().unwrap().clone();
        assert!(messages.is_empty(), "validation: {messages:#?}");
    }
}
