//! Resuming a capture: which of its files are already there, whole (`--skip-existing`).

use std::path::Path;

use image::ImageDecoder as _;

use super::Request;
use crate::output::FileFormat;

/// Whether the request's file is already whole: a regular file (or a link to one) that decodes
/// to the end, at the frame's size, in the format its name says (RGB8 PNG, RGBA32F OpenEXR). A
/// file cut short, of another size or format, or that is not an image is not.
pub fn is_whole(request: &Request) -> bool {
    let (width, height) = (request.scene.output.width, request.scene.output.height);
    decodes(&request.path, width, height).unwrap_or(false)
}

fn decodes(path: &Path, width: u32, height: u32) -> Option<bool> {
    let expected = match FileFormat::of(path)? {
        FileFormat::Png => image::ColorType::Rgb8,
        FileFormat::Exr => image::ColorType::Rgba32F,
    };
    if !std::fs::metadata(path).ok()?.is_file() {
        return Some(false);
    }
    let decoder = image::ImageReader::open(path).ok()?.with_guessed_format().ok()?.into_decoder().ok()?;
    if decoder.dimensions() != (width, height) || decoder.color_type() != expected {
        return Some(false);
    }
    let mut pixels = vec![0; usize::try_from(decoder.total_bytes()).ok()?];
    Some(decoder.read_image(&mut pixels).is_ok())
}

/// [`is_whole`] of each request, on `threads` threads (at least one).
pub fn whole(requests: &[Request], threads: usize) -> Vec<bool> {
    let chunk = requests.len().div_ceil(threads.max(1)).max(1);
    std::thread::scope(|scope| {
        let parts: Vec<_> =
            requests.chunks(chunk).map(|part| (part.len(), scope.spawn(move || part.iter().map(is_whole).collect::<Vec<_>>()))).collect();
        // A decoder that panicked has checked nothing: its files are rendered again.
        parts.into_iter().flat_map(|(len, part)| part.join().unwrap_or_else(|_| vec![false; len])).collect()
    })
}
