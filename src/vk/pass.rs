//! The offscreen render pass and its framebuffer.
//!
//! Attachments: colour, then depth (where the scene needs a depth test), then with MSAA the
//! single-sample resolve target. The image that is read back (colour, or the resolve target)
//! ends in `GENERAL` where it is a linear, host-visible image the host reads in place, else in
//! `TRANSFER_SRC_OPTIMAL`, ready for a copy; nothing else is stored (depth and multisampled
//! colour are `DONT_CARE`).

use std::sync::Arc;

use ash::vk;

use super::{Device, Image};
use crate::error::{Error, Result, VkResultExt};

/// vkshade's offscreen render pass.
pub struct RenderPass {
    pub(crate) raw: vk::RenderPass,
    device: Arc<Device>,
}

impl RenderPass {
    /// `host_read`: the image read back is a linear, host-visible one, left in `GENERAL` for the
    /// host to read in place; otherwise it ends in `TRANSFER_SRC_OPTIMAL` for a copy.
    pub fn offscreen(
        device: &Arc<Device>,
        color_format: vk::Format,
        depth_format: Option<vk::Format>,
        samples: vk::SampleCountFlags,
        host_read: bool,
    ) -> Result<Self> {
        let msaa = samples != vk::SampleCountFlags::TYPE_1;
        let readback_layout = if host_read { vk::ImageLayout::GENERAL } else { vk::ImageLayout::TRANSFER_SRC_OPTIMAL };
        let color = vk::AttachmentDescription::default()
            .format(color_format)
            .samples(samples)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(if msaa { vk::AttachmentStoreOp::DONT_CARE } else { vk::AttachmentStoreOp::STORE })
            .initial_layout(vk::ImageLayout::UNDEFINED)
            .final_layout(if msaa { vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL } else { readback_layout });
        let depth = vk::AttachmentDescription::default()
            .format(depth_format.unwrap_or(vk::Format::UNDEFINED))
            .samples(samples)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .initial_layout(vk::ImageLayout::UNDEFINED)
            .final_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL);
        let resolve = vk::AttachmentDescription::default()
            .format(color_format)
            .samples(vk::SampleCountFlags::TYPE_1)
            .load_op(vk::AttachmentLoadOp::DONT_CARE)
            .store_op(vk::AttachmentStoreOp::STORE)
            .initial_layout(vk::ImageLayout::UNDEFINED)
            .final_layout(readback_layout);
        let mut attachments = vec![color];
        if depth_format.is_some() {
            attachments.push(depth);
        }
        let resolve_index = attachments.len() as u32;
        if msaa {
            attachments.push(resolve);
        }

        let color_ref = [vk::AttachmentReference { attachment: 0, layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL }];
        let depth_ref =
            vk::AttachmentReference { attachment: 1, layout: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL };
        let resolve_ref =
            [vk::AttachmentReference { attachment: resolve_index, layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL }];
        let mut subpass =
            vk::SubpassDescription::default().pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS).color_attachments(&color_ref);
        if depth_format.is_some() {
            subpass = subpass.depth_stencil_attachment(&depth_ref);
        }
        if msaa {
            subpass = subpass.resolve_attachments(&resolve_ref);
        }

        let attachment_stages =
            vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT | vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS;
        let dependencies = [
            // Earlier work on these attachments (a previous frame's copy or host read) before
            // this pass writes.
            vk::SubpassDependency::default()
                .src_subpass(vk::SUBPASS_EXTERNAL)
                .dst_subpass(0)
                .src_stage_mask(attachment_stages | vk::PipelineStageFlags::TRANSFER | vk::PipelineStageFlags::HOST)
                .dst_stage_mask(attachment_stages)
                .dst_access_mask(
                    vk::AccessFlags::COLOR_ATTACHMENT_WRITE | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE,
                ),
            // Colour writes and the resolve before the copy to the staging buffer (or the host)
            // reads them.
            vk::SubpassDependency::default()
                .src_subpass(0)
                .dst_subpass(vk::SUBPASS_EXTERNAL)
                .src_stage_mask(vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)
                .src_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE)
                .dst_stage_mask(if host_read { vk::PipelineStageFlags::HOST } else { vk::PipelineStageFlags::TRANSFER })
                .dst_access_mask(if host_read { vk::AccessFlags::HOST_READ } else { vk::AccessFlags::TRANSFER_READ }),
        ];
        let subpasses = [subpass];
        let info = vk::RenderPassCreateInfo::default()
            .attachments(&attachments)
            .subpasses(&subpasses)
            .dependencies(&dependencies);
        // SAFETY: info points at locals that outlive the call.
        let raw = unsafe { device.raw.create_render_pass(&info, None) }.vk("vkCreateRenderPass")?;
        Ok(RenderPass { raw, device: Arc::clone(device) })
    }
}

impl Drop for RenderPass {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: framebuffers and pipelines made from it are dropped before (they are owned by
        // the same frame or cache, declared earlier) and the GPU is idle.
        unsafe { self.device.raw.destroy_render_pass(self.raw, None) };
    }
}

/// A framebuffer of the offscreen pass.
pub struct Framebuffer {
    pub(crate) raw: vk::Framebuffer,
    /// Its size.
    pub extent: vk::Extent2D,
    device: Arc<Device>,
}

impl Framebuffer {
    /// `attachments` in the render pass's order: colour, depth if any, then the resolve target
    /// if any, all of one size; none, or two sizes, is `Error::InvalidArgument`.
    pub fn new(device: &Arc<Device>, pass: &RenderPass, attachments: &[&Image]) -> Result<Self> {
        let Some(first) = attachments.first() else {
            return Err(Error::InvalidArgument { message: "a framebuffer needs at least one attachment".into() });
        };
        let extent = first.extent;
        if let Some(other) = attachments.iter().find(|a| a.extent != extent) {
            let message = format!("framebuffer attachments of two sizes: {:?} and {:?}", extent, other.extent);
            return Err(Error::InvalidArgument { message });
        }
        let views: Vec<vk::ImageView> = attachments.iter().map(|a| a.view).collect();
        let info = vk::FramebufferCreateInfo::default()
            .render_pass(pass.raw)
            .attachments(&views)
            .width(extent.width)
            .height(extent.height)
            .layers(1);
        // SAFETY: the views are live and match the pass's attachments.
        let raw = unsafe { device.raw.create_framebuffer(&info, None) }.vk("vkCreateFramebuffer")?;
        Ok(Framebuffer { raw, extent, device: Arc::clone(device) })
    }
}

impl Drop for Framebuffer {
    fn drop(&mut self) {
        if self.device.is_lost() {
            return; // the GPU may still use it: left as it is (see `Device`)
        }
        // SAFETY: the GPU is done with it.
        unsafe { self.device.raw.destroy_framebuffer(self.raw, None) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vk::{Validation, Device};

    #[test]
    fn a_framebuffer_needs_attachments_of_one_size() {
        let device = match Device::new(Validation::Required, None) {
            Ok(d) => Arc::new(d),
            Err(Error::NoDevice(why)) if std::env::var_os("CI").is_none() => return eprintln!("SKIPPED: no Vulkan device ({why})"),
            Err(e) => panic!("{e}"),
        };
        let log = device.validation_log();
        let format = vk::Format::R8G8B8A8_UNORM;
        let pass = RenderPass::offscreen(&device, format, None, vk::SampleCountFlags::TYPE_1, false).unwrap();
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
        let image = |width| Image::new(&device, "test", vk::Extent2D { width, height: 4 }, format, vk::SampleCountFlags::TYPE_1, usage).unwrap();
        let (small, large) = (image(4), image(8));
        let refused = |attachments: &[&Image], needle: &str| match Framebuffer::new(&device, &pass, attachments) {
            Err(Error::InvalidArgument { message }) => assert!(message.contains(needle), "{message}"),
            other => panic!("{:?}", other.map(|f| f.extent)),
        };
        refused(&[], "at least one attachment");
        refused(&[&small, &large], "attachments of two sizes");
        assert_eq!(Framebuffer::new(&device, &pass, &[&small]).unwrap().extent, vk::Extent2D { width: 4, height: 4 });
        drop((small, large, pass, device));
        assert!(log.messages().is_empty(), "{:?}", log.messages());
    }
}
