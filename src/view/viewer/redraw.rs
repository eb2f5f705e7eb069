//! One frame of the window: the files looked at, the panel run, the scene updated (or a
//! prepared one taken up), drawn, presented, and what was asked saved.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use super::{PanelRenderer, Viewer};
use crate::error::{Error, Result};
use crate::view::frames::{Capture, SceneDraw, IN_FLIGHT};
use crate::view::swapchain::Swapchain;
use crate::view::{panel, Event, ViewOptions};

impl Viewer {
    /// The swapchain (and the panel's renderer, for its format) as the window and scene need.
    pub(super) fn ensure_swapchain(&mut self) -> Result<()> {
        let srgb = self.state.srgb();
        let format = self.gpu.surface_format(srgb)?;
        let samples = self.state.samples();
        let fits = self.chain.as_ref().is_some_and(|c| c.format == format.format && c.samples == samples);
        if fits && !self.stale_swapchain {
            return Ok(());
        }
        let extent = vk::Extent2D { width: self.size.0, height: self.size.1 };
        let old_format = self.chain.as_ref().map(|c| c.format);
        self.chain = Some(Swapchain::new(&self.gpu, format, extent, samples, self.chain.take())?);
        self.stale_swapchain = false;
        if old_format != Some(format.format) || self.panel.is_none() {
            self.panel = None;
            let mode = egui_ash_renderer::DynamicRendering { color_attachment_format: format.format, depth_attachment_format: None };
            let options = egui_ash_renderer::Options { in_flight_frames: IN_FLIGHT, srgb_framebuffer: srgb, ..Default::default() };
            let renderer = PanelRenderer::with_gpu_allocator(Arc::clone(&self.gpu.allocator), self.gpu.device.clone(), mode, options)
                .map_err(|e| Error::Window(format!("the panel's renderer: {e}")))?;
            self.panel = Some(renderer);
        }
        Ok(())
    }

    /// One frame: the files looked at, the panel run, the scene updated (or prepared again),
    /// drawn and presented (counted in the stats).
    pub(super) fn redraw(&mut self, options: &ViewOptions, events: &mut dyn FnMut(Event)) -> Result<()> {
        if !self.seen() {
            return Ok(());
        }
        self.count_frame_rate();
        self.state.look_at_files(&self.gpu, options, events);
        let panel_start = Instant::now();
        let (output, shot_path) = self.run_panel(options, events);
        if let Some(old) = self.state.poll_prepared(events) {
            // Its buffers may still be read by the frames in flight.
            self.gpu.wait_idle();
            drop(old);
        }
        self.ensure_swapchain()?;
        let primitives = self.egui_ctx.tessellate(output.shapes, output.pixels_per_point);
        self.stats.panel_host.0 += panel_start.elapsed().as_secs_f64() * 1e3;
        self.stats.panel_host.1 += 1;
        let slot_index = self.next_slot;
        self.take_gpu_times(slot_index)?;
        self.upload_panel_textures(&output.textures_delta)?;
        let Some(index) = self.acquire(slot_index)? else { return Ok(()) };
        let extent = self.chain.as_ref().expect("made above").extent;
        self.state.update(&self.gpu, slot_index, extent, events)?;
        let capture = self.take_saves(shot_path.is_some(), events);
        self.record_and_submit(slot_index, index, capture, output.pixels_per_point, &primitives)?;
        self.present(index)?;
        self.next_slot = (slot_index + 1) % IN_FLIGHT;
        self.count_presented();
        if capture.is_some() {
            // The frame's own pixels: waited for now (a key press, or the last frame).
            let (_, shot) = self.slots[slot_index].wait(&self.gpu)?;
            if let Some(shot) = shot {
                let format = self.chain.as_ref().expect("made above").format;
                self.state.write_shot(shot, format, shot_path.as_deref(), events)?;
            }
        }
        Ok(())
    }

    /// The frame rate the panel shows, smoothed.
    fn count_frame_rate(&mut self) {
        let now = Instant::now();
        if let Some(last) = self.last_frame.replace(now) {
            let seconds = now.duration_since(last).as_secs_f64();
            self.fps = if self.fps == 0.0 { 1.0 / seconds } else { 0.9 * self.fps + 0.1 / seconds.max(1e-6) };
        }
    }

    /// The panel run, its edits applied to the scene before it is drawn: what it draws, and
    /// where `--screenshot` saves this frame (the last one).
    fn run_panel(&mut self, options: &ViewOptions, events: &mut dyn FnMut(Event)) -> (egui::FullOutput, Option<std::path::PathBuf>) {
        let input = self.egui_state.take_egui_input(&self.window);
        let mut actions = Vec::new();
        let visible = self.panel_visible;
        let before = self.state.snapshot();
        let (state, fps) = (&mut self.state, self.fps);
        let mut output = self.egui_ctx.run(input, |ctx| {
            let (info, scene, switches) = state.panel_parts(fps, visible);
            actions = panel::show(ctx, &info, scene, switches);
        });
        self.egui_state.handle_platform_output(&self.window, std::mem::take(&mut output.platform_output));
        for action in actions {
            self.state.queue(action);
        }
        if self.state.take_panel_toggle() {
            self.panel_visible = !self.panel_visible;
        }
        let last = options.exit_after.is_some_and(|n| self.stats.frames + 1 >= n);
        let shot_path = if last { options.screenshot.clone() } else { None };
        self.state.apply(&self.gpu, &before, events);
        (output, shot_path)
    }

    /// Waits for frame slot `slot_index`'s last frame, and counts its GPU times.
    fn take_gpu_times(&mut self, slot_index: usize) -> Result<()> {
        let (times, _) = self.slots[slot_index].wait(&self.gpu)?;
        if let Some(times) = times {
            self.state.gpu_times = Some(times);
            self.stats.gpu.0 += times.scene_ms;
            self.stats.gpu.1 += times.panel_ms;
            self.stats.gpu.2 += 1;
        }
        Ok(())
    }

    /// The panel's textures (rare: the font atlas, at the start) set and freed, once the frames
    /// still drawing with them have finished.
    fn upload_panel_textures(&mut self, delta: &egui::TexturesDelta) -> Result<()> {
        if delta.set.is_empty() && delta.free.is_empty() {
            return Ok(());
        }
        self.gpu.wait_idle();
        let panel = self.panel.as_mut().expect("made with the swapchain");
        // It submits its upload and waits: under the queue lock.
        self.gpu
            .with_queue(|queue| panel.set_textures(queue, self.upload_pool, &delta.set))
            .map_err(|e| Error::Window(format!("the panel's font: {e}")))?;
        panel.free_textures(&delta.free).map_err(|e| Error::Window(format!("the panel's font: {e}")))
    }

    /// The swapchain image frame slot `slot_index` draws into; None where the swapchain is out
    /// of date (made again before the next frame).
    fn acquire(&mut self, slot_index: usize) -> Result<Option<usize>> {
        let chain = self.chain.as_ref().expect("made above");
        // SAFETY: the swapchain and semaphore are live; the semaphore is unsignalled (its last
        // wait was the slot's previous submission, which has finished).
        let acquired = unsafe { self.gpu.swapchain_loader.acquire_next_image(chain.handle, u64::MAX, self.slots[slot_index].acquired, vk::Fence::null()) };
        match acquired {
            Ok((index, suboptimal)) => {
                self.stale_swapchain |= suboptimal;
                Ok(Some(index as usize))
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                self.stale_swapchain = true;
                Ok(None)
            }
            Err(result) => Err(Error::Vulkan { call: "vkAcquireNextImageKHR", result }),
        }
    }

    /// S writes the scene file now; P takes this frame's scene (a scene file renders it), and
    /// `--screenshot` (`screenshot`) the window as shown: what this frame copies out.
    fn take_saves(&mut self, screenshot: bool, events: &mut dyn FnMut(Event)) -> Option<Capture> {
        let (save_scene, save_image) = self.state.take_saves();
        if save_scene {
            self.state.save(None, events);
        }
        match (screenshot, save_image) {
            (true, _) => Some(Capture::Window),
            (false, true) => Some(Capture::Scene),
            (false, false) => None,
        }
    }

    /// Records the frame (the scene, then the panel's `primitives`) into swapchain image
    /// `index` in frame slot `slot_index`, and submits it.
    fn record_and_submit(&mut self, slot_index: usize, index: usize, capture: Option<Capture>, ppp: f32, primitives: &[egui::ClippedPrimitive]) -> Result<()> {
        let chain = self.chain.as_ref().expect("made above");
        let scene = SceneDraw { drawable: self.state.drawable(), background: self.state.background() };
        let panel = self.panel.as_mut().expect("made with the swapchain");
        let extent = chain.extent;
        let mut draw_panel = |cmd: vk::CommandBuffer| panel.cmd_draw(cmd, extent, ppp, primitives).map_err(|e| Error::Window(format!("the panel: {e}")));
        let slot = &mut self.slots[slot_index];
        slot.record(&self.gpu, chain, index, slot_index, &scene, capture, &mut draw_panel)?;
        slot.submit(&self.gpu, chain.drawn[index])
    }

    /// Presents swapchain image `index` once its frame is drawn.
    fn present(&mut self, index: usize) -> Result<()> {
        let chain = self.chain.as_ref().expect("made above");
        let waits = [chain.drawn[index]];
        let swapchains = [chain.handle];
        let indices = [index as u32];
        let present = vk::PresentInfoKHR::default().wait_semaphores(&waits).swapchains(&swapchains).image_indices(&indices);
        // SAFETY: the image was acquired and its frame submitted, signalling `drawn`.
        match self.gpu.with_queue(|queue| unsafe { self.gpu.swapchain_loader.queue_present(queue, &present) }) {
            Ok(suboptimal) => self.stale_swapchain |= suboptimal,
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => self.stale_swapchain = true,
            Err(result) => return Err(Error::Vulkan { call: "vkQueuePresentKHR", result }),
        }
        Ok(())
    }

    /// A frame presented: counted, with the longest gap between two.
    fn count_presented(&mut self) {
        self.stats.frames += 1;
        let now = Instant::now();
        self.stats.first.get_or_insert(now);
        if let Some(last) = self.stats.last.replace(now) {
            self.stats.longest = self.stats.longest.max(now.duration_since(last).as_secs_f64());
        }
    }
}
