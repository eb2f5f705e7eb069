//! A rendered frame in host memory, and writing it as a PNG, whole or not at all.

use std::io::Write;
use std::path::Path;
use std::time::Duration;

use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};

use crate::error::{Error, Result};

#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// RGBA8, row 0 at the top.
    pub pixels: Vec<u8>,
    /// GPU time of the render pass (timestamps), where the device can tell.
    pub gpu_time: Option<Duration>,
}

impl Frame {
    /// The RGBA8 value at (x, y), y = 0 at the top.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        [self.pixels[i], self.pixels[i + 1], self.pixels[i + 2], self.pixels[i + 3]]
    }

    /// RGB8 rows, top first (the alpha channel is always opaque).
    pub fn rgb(&self) -> Vec<u8> {
        self.pixels.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
    }

    /// Writes an RGB PNG (fast compression) to a temporary file beside `path` and renames it
    /// into place, so `path` is either the old file or the complete new one, never a part.
    pub fn save_png(&self, path: &Path) -> Result<()> {
        let io_error = |source| Error::Io { path: path.to_path_buf(), source };
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".vkshade-").suffix(".png.part");
        #[cfg(unix)]
        {
            // As a plain create would make it (the temporary file's own default is 0600).
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let mut file = builder.tempfile_in(dir).map_err(io_error)?;
        {
            let mut writer = std::io::BufWriter::new(file.as_file_mut());
            PngEncoder::new_with_quality(&mut writer, CompressionType::Fast, FilterType::Adaptive)
                .write_image(&self.rgb(), self.width, self.height, ExtendedColorType::Rgb8)
                .map_err(|source| Error::Image { path: path.to_path_buf(), source })?;
            writer.flush().map_err(io_error)?;
        }
        file.as_file().sync_all().map_err(io_error)?;
        file.persist(path).map_err(|e| io_error(e.error))?;
        Ok(())
    }
}
