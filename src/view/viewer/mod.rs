//! The window's life: winit's events in, one frame per redraw out. [`App`] is winit's
//! application; the window and everything on its device is made when winit says the
//! application may draw ([`Viewer::open`]), and destroyed in order when it closes.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::ActiveEventLoop;
use winit::window::{Window, WindowId};

use super::frames::{Slot, IN_FLIGHT};
use super::gpu::Gpu;
use super::state::State;
use super::swapchain::Swapchain;
use super::visible::Visibility;
use super::{Event, Summary, ViewOptions};
use crate::error::{Error, Result, VkResultExt};
use crate::scene::Scene;

mod input;
mod redraw;

type PanelRenderer = egui_ash_renderer::Renderer;

/// winit's application: the options and the scene until the window opens, then the [`Viewer`].
pub(crate) struct App<'e> {
    options: ViewOptions,
    loaded: Option<(Scene, String)>,
    events: &'e mut dyn FnMut(Event),
    viewer: Option<Viewer>,
    failure: Option<Error>,
    validation: Vec<String>,
    stats: Stats,
}

/// What the frames cost, summed.
#[derive(Default, Clone, Copy)]
struct Stats {
    /// Frames presented.
    frames: u64,
    first: Option<Instant>,
    last: Option<Instant>,
    longest: f64,
    gpu: (f64, f64, u64),
    panel_host: (f64, u64),
}

impl<'e> App<'e> {
    pub(crate) fn new(options: ViewOptions, loaded: (Scene, String), events: &'e mut dyn FnMut(Event)) -> Self {
        App { options, loaded: Some(loaded), events, viewer: None, failure: None, validation: Vec::new(), stats: Stats::default() }
    }

    /// The run's end: its first failure, or how many frames it presented.
    pub(crate) fn finish(mut self) -> Result<Summary> {
        self.close();
        match self.failure.take() {
            Some(e) => Err(e),
            None => {
                let s = self.stats;
                let seconds = s.first.zip(s.last).map_or(0.0, |(a, b)| b.duration_since(a).as_secs_f64());
                let gpu_ms = (s.gpu.2 > 0).then(|| (s.gpu.0 / s.gpu.2 as f64, s.gpu.1 / s.gpu.2 as f64));
                let panel_host_ms = if s.panel_host.1 > 0 { s.panel_host.0 / s.panel_host.1 as f64 } else { 0.0 };
                Ok(Summary { frames: s.frames, seconds, longest_frame_ms: s.longest * 1e3, gpu_ms, panel_host_ms, validation_messages: std::mem::take(&mut self.validation) })
            }
        }
    }

    fn close(&mut self) {
        if let Some(viewer) = self.viewer.take() {
            self.stats = viewer.stats;
            let log = viewer.gpu.validation_log();
            drop(viewer);
            // Read after everything is destroyed: the layer reports leaks at destruction.
            self.validation = log.messages();
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: Error) {
        self.failure.get_or_insert(error);
        self.close();
        event_loop.exit();
    }
}

impl ApplicationHandler for App<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        let Some(loaded) = self.loaded.take() else { return };
        let opened = Viewer::open(event_loop, &self.options, loaded).and_then(|mut viewer| {
            (self.events)(Event::Opened { window: viewer.x11_window(), width: viewer.size.0, height: viewer.size.1 });
            viewer.state.start(&mut viewer.gpu, &self.options, viewer.size, &mut *self.events)?;
            Ok(viewer)
        });
        match opened {
            Ok(viewer) => self.viewer = Some(viewer),
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(viewer) = self.viewer.as_mut() else { return };
        let consumed = viewer.egui_state.on_window_event(&viewer.window, &event).consumed;
        let result = match event {
            WindowEvent::CloseRequested => {
                self.close();
                event_loop.exit();
                return;
            }
            WindowEvent::Occluded(occluded) => {
                viewer.visibility.occluded = occluded;
                Ok(())
            }
            WindowEvent::Resized(size) => {
                viewer.size = (size.width, size.height);
                viewer.stale_swapchain = true;
                viewer.window.request_redraw();
                Ok(())
            }
            WindowEvent::RedrawRequested => viewer.redraw(&self.options, &mut *self.events),
            WindowEvent::KeyboardInput { event, .. } if !consumed && event.state == ElementState::Pressed => {
                if viewer.key(&event) {
                    self.close();
                    event_loop.exit();
                    return;
                }
                Ok(())
            }
            WindowEvent::MouseInput { state, button, .. } => {
                viewer.mouse_button(state, button);
                Ok(())
            }
            WindowEvent::CursorMoved { position, .. } => {
                viewer.cursor_moved(position.x, position.y);
                Ok(())
            }
            WindowEvent::MouseWheel { delta, .. } if !consumed && !viewer.egui_ctx.wants_pointer_input() => {
                viewer.wheel(delta);
                Ok(())
            }
            _ => Ok(()),
        };
        if let Err(e) = result {
            self.fail(event_loop, e);
            return;
        }
        let done = |v: &Viewer| v.state.quit || self.options.exit_after.is_some_and(|n| v.stats.frames >= n);
        if self.viewer.as_ref().is_some_and(done) {
            self.close();
            event_loop.exit();
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        use winit::event_loop::ControlFlow;
        // A window that cannot be seen (minimised, unmapped, covered, of no size) draws nothing
        // and looks again a little later.
        if let Some(viewer) = &mut self.viewer {
            if viewer.seen() {
                event_loop.set_control_flow(ControlFlow::Wait);
                viewer.window.request_redraw();
            } else {
                event_loop.set_control_flow(ControlFlow::WaitUntil(Instant::now() + Visibility::wait()));
            }
        }
    }
}

/// Everything on the window's device. Dropped in order: the panel's renderer, the scene's
/// drawable and the renderer, the swapchain and the frames, then the device, then the window.
pub(crate) struct Viewer {
    panel: Option<PanelRenderer>,
    state: State,
    chain: Option<Swapchain>,
    slots: Vec<Slot>,
    upload_pool: vk::CommandPool,
    gpu: Gpu,
    egui_state: egui_winit::State,
    egui_ctx: egui::Context,
    window: Arc<Window>,
    visibility: Visibility,
    size: (u32, u32),
    stale_swapchain: bool,
    drag: (bool, bool),
    cursor: Option<(f64, f64)>,
    next_slot: usize,
    panel_visible: bool,
    last_frame: Option<Instant>,
    fps: f64,
    stats: Stats,
}

impl Viewer {
    /// The window and its Vulkan; the scene is prepared by `State::start` once the window is
    /// announced.
    fn open(event_loop: &ActiveEventLoop, options: &ViewOptions, (scene, text): (Scene, String)) -> Result<Self> {
        let size = options.size.unwrap_or((scene.output.width, scene.output.height));
        let attributes = Window::default_attributes()
            .with_title(format!("vkshade: {}", options.scene.as_ref().map_or("the default scene".into(), |p| p.display().to_string())))
            .with_inner_size(winit::dpi::PhysicalSize::new(size.0, size.1));
        let window = Arc::new(event_loop.create_window(attributes).map_err(|e| Error::Window(format!("cannot open a window: {e}")))?);
        let gpu = Gpu::new(&window, options.validation, options.renderer.device.as_deref())?;
        let upload_info = vk::CommandPoolCreateInfo::default().queue_family_index(gpu.family).flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: a plain create, destroyed in Drop.
        let upload_pool = unsafe { gpu.device.create_command_pool(&upload_info, None) }.vk("vkCreateCommandPool")?;
        let egui_ctx = egui::Context::default();
        let egui_state = egui_winit::State::new(egui_ctx.clone(), egui::ViewportId::ROOT, &window, Some(window.scale_factor() as f32), None, None);
        let mut viewer = Viewer {
            panel: None,
            state: State::new(options, scene, text),
            chain: None,
            slots: Vec::new(),
            upload_pool,
            gpu,
            egui_state,
            egui_ctx,
            window,
            visibility: Visibility::new(0),
            size,
            stale_swapchain: true,
            drag: (false, false),
            cursor: None,
            next_slot: 0,
            panel_visible: !options.hide_panel,
            last_frame: None,
            fps: 0.0,
            stats: Stats::default(),
        };
        for _ in 0..IN_FLIGHT {
            viewer.slots.push(Slot::new(&viewer.gpu)?);
        }
        viewer.visibility = Visibility::new(viewer.x11_window());
        Ok(viewer)
    }

    fn seen(&mut self) -> bool {
        self.size.0 > 0 && self.size.1 > 0 && self.visibility.seen()
    }

    fn x11_window(&self) -> u64 {
        use winit::raw_window_handle::{HasWindowHandle, RawWindowHandle};
        match self.window.window_handle().map(|h| h.as_raw()) {
            Ok(RawWindowHandle::Xlib(h)) => h.window as u64,
            Ok(RawWindowHandle::Xcb(h)) => u64::from(h.window.get()),
            _ => 0,
        }
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        // Everything below was made on this device; the GPU is finished with it first.
        self.state.release(&self.gpu);
        self.panel = None;
        if let Some(chain) = self.chain.take() {
            chain.destroy(&self.gpu);
        }
        for slot in &mut self.slots {
            slot.destroy(&self.gpu);
        }
        // SAFETY: the device is idle; the pool's command buffers are done.
        unsafe { self.gpu.device.destroy_command_pool(self.upload_pool, None) };
    }
}
