//! A scene's GPU resources, made once and drawn as often as wanted: the pipelines its plan
//! names, its attachments, uniforms and geometry, and the readback buffer.
//!
//! `Renderer::render` is `prepare` then [`Prepared::draw`]. Drawing one `Prepared` again costs
//! only the frame itself, which is what timing needs (the study, the stability suite, benches);
//! [`Prepared::record`] puts the render pass into any command buffer. The draws inside the pass
//! are a [`Drawable`]'s, the same an engine records into its own pass.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::{Drawable, Plan, DEPTH_FORMAT};
use crate::frame::Frame;
use crate::error::Result;
use crate::scene::Scene;
use crate::vk::{Buffer, Commands, Device, Framebuffer, Image, RenderPass, Timestamps};

/// A scene's offscreen frame: its [`Drawable`] (recorded into vkshade's own render pass) and
/// the pass's attachments, the frame's commands and the readback buffer. Field order is drop
/// order; the GPU is idle whenever a `Prepared` can be dropped, since [`Prepared::draw`] waits
/// for its frame.
pub struct Prepared {
    /// What was made, and what left out: what `draw` reads the frame back by, so only `update`
    /// changes it.
    plan: Plan,
    compile_time: Duration,
    /// A frame's commands: pool, buffer and fence, kept across frames.
    commands: Mutex<Commands>,
    timestamps: Option<Timestamps>,
    /// Where the frame is copied to for the host, unless the target is read in place.
    staging: Option<Buffer>,
    drawable: Drawable,
    attachments: Attachments,
    pass: Arc<RenderPass>,
    clear: [vk::ClearValue; 2],
    device: Arc<Device>,
}

impl Prepared {
    /// `host_read`: whether the readback image is linear and host-visible (read in place, no
    /// copy).
    pub(super) fn new(drawable: Drawable, pass: Arc<RenderPass>, host_read: bool, scene: &Scene, frame_timeout: Duration) -> Result<Self> {
        let device = &Arc::clone(drawable.device());
        let plan = drawable.plan().clone();
        let attachments = Attachments::new(device, &pass, &plan, host_read)?;
        let staging = if host_read {
            None
        } else {
            let size = plan.bytes_per_pixel() * plan.width as u64 * plan.height as u64;
            Some(Buffer::new(device, "readback", size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?)
        };
        let bg = scene.output.background.as_vec3();
        let clear = [
            // Alpha 0: a pixel's alpha is then the share of it the objects cover.
            vk::ClearValue { color: vk::ClearColorValue { float32: [bg.x, bg.y, bg.z, 0.0] } },
            // Reversed Z: the far plane (or infinity) is 0.
            vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } },
        ];
        let mut commands = Commands::new(device)?;
        commands.set_timeout(frame_timeout);
        Ok(Prepared {
            compile_time: drawable.compile_time(),
            plan,
            commands: Mutex::new(commands),
            timestamps: Timestamps::new(device)?,
            staging,
            drawable,
            attachments,
            pass,
            clear,
            device: Arc::clone(device),
        })
    }

    /// Changes the scene for the next frame, as [`Drawable::update`] does: its camera, lights,
    /// materials or object transforms; its output (size, format, background) stays as prepared.
    pub fn update(&mut self, scene: &Scene) -> Result<()> {
        let o = &scene.output;
        let background = o.background.as_vec3();
        // SAFETY: a colour clear value, written as float32 in `new`.
        let cleared = unsafe { self.clear[0].color.float32 };
        if (o.width, o.height, o.format, o.color, o.samples) != (self.plan.width, self.plan.height, self.plan.format, self.plan.color, self.plan.budget.as_ref().map_or(self.plan.requested_samples, |c| c.requested_samples))
            || background.to_array() != cleared[..3]
        {
            return Err(crate::Error::Changed { what: "the output (size, format, colour encoding, samples or background) is another".into() });
        }
        self.drawable.update(0, scene, vk::Extent2D { width: scene.output.width, height: scene.output.height })?;
        self.plan = self.drawable.plan().clone();
        Ok(())
    }

    /// What was made, and what left out.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Wall time spent creating the pipelines this scene needed that were not cached yet: the
    /// driver's shader compile, kept out of frame times.
    pub fn compile_time(&self) -> Duration {
        self.compile_time
    }

    /// The scene's draws, as recorded into this frame's pass.
    pub fn drawable(&self) -> &Drawable {
        &self.drawable
    }

    /// The render pass, its framebuffer, and the image read back (colour, or with MSAA the
    /// resolve target), which the pass leaves in `TRANSFER_SRC_OPTIMAL` (or in `GENERAL` where
    /// it is a linear image the host reads in place).
    pub fn raw(&self) -> (vk::RenderPass, vk::Framebuffer, vk::Image, vk::ImageView) {
        let image = self.attachments.readback_image();
        (self.pass.raw, self.attachments.framebuffer.raw, image.raw, image.view)
    }

    /// Records the render pass, begin to end, into `cmd` (outside any render pass). The image
    /// read back ends in `TRANSFER_SRC_OPTIMAL`, or in `GENERAL` where the host reads it in place
    /// (see [`Prepared::raw`]).
    ///
    /// # Safety
    /// `cmd` is a command buffer of this renderer's device, recording, outside a render pass;
    /// `self` outlives the GPU's use of it; and no [`Prepared::draw`] or [`Prepared::update`]
    /// of `self` runs until that use has ended (they reuse the same attachments and uniforms).
    pub unsafe fn record(&self, cmd: vk::CommandBuffer) {
        let extent = self.attachments.framebuffer.extent;
        let area = vk::Rect2D { offset: vk::Offset2D::default(), extent };
        let begin = vk::RenderPassBeginInfo::default()
            .render_pass(self.pass.raw)
            .framebuffer(self.attachments.framebuffer.raw)
            .render_area(area)
            .clear_values(&self.clear);
        // SAFETY: the caller's promise above; every handle used is owned by self, and the
        // drawable was prepared for this pass.
        unsafe {
            self.device.raw.cmd_begin_render_pass(cmd, &begin, vk::SubpassContents::INLINE);
            self.drawable.record(cmd, 0, area);
            self.device.raw.cmd_end_render_pass(cmd);
        }
    }
    /// Renders one frame, waits for it and reads it back, with the GPU time of the render pass.
    pub fn draw(&self) -> Result<Frame> {
        let mut frame = Frame::empty();
        self.draw_into(&mut frame)?;
        Ok(frame)
    }

    /// [`Prepared::draw`] into `frame`, reusing its pixels' allocation where it is the plan's
    /// format: a sequence of frames then allocates (and faults in) host memory once.
    pub fn draw_into(&self, frame: &mut Frame) -> Result<()> {
        let mut commands = self.commands.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        commands.restart()?;
        if let Some(t) = &self.timestamps {
            t.reset(&commands);
            t.write(&commands, 0);
        }
        // SAFETY: the frame's own command buffer, recording outside a pass; it is submitted and
        // waited for below, while `self` is borrowed and its commands' lock held.
        unsafe { self.record(commands.buffer) };
        if let Some(t) = &self.timestamps {
            t.write(&commands, 1);
        }
        if let Some(staging) = &self.staging {
            commands.copy_image_to_buffer(self.attachments.readback_image(), staging);
        }
        commands.submit_and_wait()?;
        let len = (self.plan.bytes_per_pixel() * self.plan.width as u64 * self.plan.height as u64) as usize;
        let out = frame.pixels.reuse_as(self.plan.format, len);
        match &self.staging {
            Some(staging) => out.copy_from_slice(staging.mapped()),
            None => self.attachments.readback_image().read_rows(self.plan.bytes_per_pixel() as usize, out),
        }
        frame.width = self.plan.width;
        frame.height = self.plan.height;
        frame.color = self.plan.color;
        frame.gpu_time = self.timestamps.as_ref().map(|t| t.elapsed()).transpose()?;
        Ok(())
    }
}

/// The attachments of one frame and their framebuffer. Field order is drop order.
struct Attachments {
    framebuffer: Framebuffer,
    /// The single-sample image the colour attachment resolves into, with MSAA.
    resolve: Option<Image>,
    _depth: Option<Image>,
    color: Image,
}

impl Attachments {
    /// `host_read`: the image read back (colour, or with MSAA the resolve target) is linear and
    /// host-visible, read in place; otherwise a copy source.
    fn new(device: &Arc<Device>, pass: &RenderPass, plan: &Plan, host_read: bool) -> Result<Self> {
        let extent = vk::Extent2D { width: plan.width, height: plan.height };
        let (format, samples, msaa) = (plan.color_format(), plan.sample_count(), plan.samples > 1);
        let readback = |name: &str| {
            let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
            if host_read {
                Image::host_readable(device, name, extent, format, usage)
            } else {
                Image::new(device, name, extent, format, vk::SampleCountFlags::TYPE_1, usage)
            }
        };
        // Multisampled images never leave the pass: transient.
        let color = if msaa {
            let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT;
            Image::new(device, "colour", extent, format, samples, usage)?
        } else {
            readback("colour")?
        };
        let depth_usage = vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT;
        let depth = plan.depth.then(|| Image::new(device, "depth", extent, DEPTH_FORMAT, samples, depth_usage)).transpose()?;
        let resolve = if msaa { Some(readback("resolve")?) } else { None };
        let mut attachments = vec![&color];
        attachments.extend(depth.as_ref());
        attachments.extend(resolve.as_ref());
        let framebuffer = Framebuffer::new(device, pass, &attachments)?;
        Ok(Attachments { framebuffer, resolve, _depth: depth, color })
    }

    /// What is read back: the colour image, or with MSAA the resolve target.
    fn readback_image(&self) -> &Image {
        self.resolve.as_ref().unwrap_or(&self.color)
    }
}
