//! Where a glTF file's bytes come from: the file itself, its GLB binary chunk, `data:` URIs and
//! files beside it. A model may come from anyone, so a URI resolves only inside the model's own
//! folder unless the caller allows more, and every size is checked against the memory budget
//! before anything that large is allocated.

use std::path::{Component, Path, PathBuf};

use base64::Engine as _;

use super::Failure;

/// Reads a file whole, refusing one larger than `budget` bytes before reading it.
pub(super) fn read_bounded(path: &Path, budget: u64, fail: &Failure) -> Result<Vec<u8>, crate::Error> {
    let metadata = std::fs::metadata(path).map_err(|error| crate::Error::Io { path: path.to_path_buf(), error })?;
    if !metadata.is_file() {
        return Err(fail.at("", format!("{} is not a regular file", path.display())));
    }
    if metadata.len() > budget {
        return Err(fail.at("", format!("{} is {} bytes, over what is left of the memory budget ({budget} bytes)", path.display(), metadata.len())));
    }
    std::fs::read(path).map_err(|error| crate::Error::Io { path: path.to_path_buf(), error })
}

/// The bytes a buffer's or image's `uri` names, at most `budget` of them; `pointer` names the
/// buffer or image in errors.
pub(super) fn resolve(uri: &str, folder: &Path, allow_outside: bool, budget: u64, pointer: &str, fail: &Failure) -> Result<Vec<u8>, crate::Error> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let Some((_, payload)) = rest.split_once(";base64,") else {
            return Err(fail.at(pointer, "a data: URI that is not base64 (data:...;base64,...)"));
        };
        // Base64 holds 3 bytes in 4 characters: the size is known before decoding.
        let size = payload.len() as u64 / 4 * 3;
        if size > budget {
            return Err(fail.at(pointer, format!("its data: URI holds about {size} bytes, over what is left of the memory budget ({budget} bytes)")));
        }
        return base64::engine::general_purpose::STANDARD
            .decode(payload.trim_end())
            .map_err(|e| fail.at(pointer, format!("its data: URI is not valid base64: {e}")));
    }
    let path = local_path(uri, folder, allow_outside).map_err(|why| fail.at(pointer, format!("uri \"{uri}\" {why}")))?;
    read_bounded(&path, budget, fail).map_err(|e| match e {
        crate::Error::Io { path, error: source } => fail.at(pointer, format!("cannot read {} (uri \"{uri}\"): {source}", path.display())),
        other => other,
    })
}

/// The files beside the model that its buffers and images name (what a run must not overwrite).
pub(super) fn local_files(document: &gltf::Document, folder: &Path, allow_outside: bool) -> Vec<PathBuf> {
    let buffers = document.buffers().filter_map(|b| match b.source() {
        gltf::buffer::Source::Uri(uri) => Some(uri),
        gltf::buffer::Source::Bin => None,
    });
    let images = document.images().filter_map(|i| match i.source() {
        gltf::image::Source::Uri { uri, .. } => Some(uri),
        gltf::image::Source::View { .. } => None,
    });
    buffers.chain(images).filter(|uri| !uri.starts_with("data:")).filter_map(|uri| local_path(uri, folder, allow_outside).ok()).collect()
}

/// The file a relative URI names in `folder`: percent-decoded, with no scheme, no absolute path
/// and no `..` that leaves the folder (unless `allow_outside`).
fn local_path(uri: &str, folder: &Path, allow_outside: bool) -> Result<PathBuf, String> {
    let decoded = percent_decode(uri).ok_or("is not valid percent-encoded UTF-8")?;
    let scheme = decoded.split_once(':').map(|(s, _)| s).filter(|s| s.chars().all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c)));
    if let Some(scheme) = scheme {
        // One letter is a Windows drive (C:), which is absolute too.
        if !allow_outside || scheme.len() > 1 {
            return Err(format!("has a scheme ({scheme}:); only data: URIs and paths inside the model's folder are read"));
        }
    }
    let relative = Path::new(&decoded);
    if allow_outside {
        return Ok(folder.join(relative));
    }
    let mut depth = 0i32;
    for component in relative.components() {
        match component {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir => {
                depth -= 1;
                if depth < 0 {
                    return Err("leaves the model's folder (..); pass --allow-outside-uris to read it".into());
                }
            }
            Component::RootDir | Component::Prefix(_) => {
                return Err("is an absolute path; only paths inside the model's folder are read (--allow-outside-uris)".into())
            }
        }
    }
    let path = folder.join(relative);
    // A symbolic link inside the folder may still point out of it.
    if let (Ok(real), Ok(root)) = (path.canonicalize(), folder.canonicalize()) {
        if !real.starts_with(&root) {
            return Err(format!("resolves outside the model's folder (to {}); pass --allow-outside-uris to read it", real.display()));
        }
    }
    Ok(path)
}

/// RFC 3986 percent-decoding; None for a bad escape or bytes that are not UTF-8.
fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris_stay_in_the_folder_unless_allowed() {
        let folder = Path::new("/models/duck");
        assert_eq!(local_path("Duck0.bin", folder, false).unwrap(), folder.join("Duck0.bin"));
        assert_eq!(local_path("tex/a%20b.png", folder, false).unwrap(), folder.join("tex/a b.png"));
        assert_eq!(local_path("tex/../Duck0.bin", folder, false).unwrap(), folder.join("tex/../Duck0.bin"));
        for bad in ["../secret.bin", "/etc/passwd", "file:///etc/passwd", "http://example.com/x.bin", "a/../../x", "%2e%2e/x", "C:/x"] {
            assert!(local_path(bad, folder, false).is_err(), "{bad} was accepted");
        }
        assert!(local_path("../shared.bin", folder, true).is_ok());
        assert!(local_path("http://example.com/x.bin", folder, true).is_err());
        assert!(local_path("%zz", folder, false).is_err());
    }
}
