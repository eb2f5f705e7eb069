//! Where output goes, and writing it so that nothing is lost: a regular file is written whole or
//! not at all (into a temporary file beside it, then renamed over it), through any symbolic
//! link to it, keeping an existing file's permission bits; standard output (`-`), a character
//! device (`/dev/null`) or a FIFO is written into as a stream; nothing else is written, and no
//! input of the run is ever replaced.
//!
//! Temporary files are registered while they exist, so that a program stopped by a signal can
//! remove them first ([`remove_partial_files`]; the library installs no signal handler itself).

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::{Error, Result};

mod temporary;

pub use temporary::{remove_partial_files, remove_stale_partial_files};
use temporary::Temporary;

/// The image formats, chosen by the output's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileFormat {
    /// 8-bit RGB PNG.
    Png,
    /// RGBA32F OpenEXR (linear).
    Exr,
}

impl FileFormat {
    /// `.png` or `.exr` (any case); None for anything else.
    pub fn of(path: &Path) -> Option<FileFormat> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "png" => Some(FileFormat::Png),
            "exr" => Some(FileFormat::Exr),
            _ => None,
        }
    }
}

/// Where one output goes, checked before anything is rendered.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Destination {
    /// The path as the user gave it (what messages name).
    pub path: PathBuf,
    /// What is written there (from the extension).
    pub format: FileFormat,
    kind: Kind,
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum Kind {
    Stdout,
    /// A character device or FIFO (which, in words), opened and written into.
    Stream(&'static str),
    /// A regular file (or none yet) at `target`: `path` with its symbolic links followed.
    File { target: PathBuf },
}

impl Destination {
    /// Checks `path` as an image output: `-` is standard output; a character device or FIFO is
    /// written into (PNG unless its name ends in `.exr`); otherwise it must be, or become, a
    /// regular file named `.png` or `.exr`, in an existing folder, and not one of `inputs` (by
    /// identity: a hard link or symbolic link to an input is that input).
    pub fn resolve(path: &Path, inputs: &[PathBuf]) -> Result<Destination> {
        let refuse = |message: String| Err(Error::Output { path: path.to_path_buf(), message });
        let stream_format = FileFormat::of(path).unwrap_or(FileFormat::Png);
        // Standard output by any of its names: written through the process's own handle.
        if ["-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"].iter().any(|name| path.as_os_str() == *name) {
            return Ok(Destination { path: path.to_path_buf(), format: stream_format, kind: Kind::Stdout });
        }
        let kind = match std::fs::metadata(path) {
            Ok(m) if m.file_type().is_char_device() || m.file_type().is_fifo() => {
                let what = if m.file_type().is_fifo() { "a FIFO" } else { "a character device" };
                return Ok(Destination { path: path.to_path_buf(), format: stream_format, kind: Kind::Stream(what) });
            }
            Ok(m) if m.is_dir() => return refuse("is a folder; name a file in it".into()),
            Ok(m) if !m.is_file() => {
                return refuse("is not a regular file, a character device or a FIFO; vkshade writes only those".into());
            }
            Ok(m) => {
                if let Some(input) = inputs.iter().find(|i| std::fs::metadata(i).is_ok_and(|im| im.dev() == m.dev() && im.ino() == m.ino())) {
                    let same = if input.as_path() == path { String::new() } else { format!(" ({})", input.display()) };
                    return refuse(format!("is an input of this run{same}; it is not overwritten: choose another output"));
                }
                Kind::File { target: follow_links(path)? }
            }
            Err(e) if matches!(e.kind(), std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory) => {
                let target = follow_links(path)?;
                let folder = folder_of(&target);
                match std::fs::metadata(folder) {
                    Ok(m) if m.is_dir() => {}
                    Ok(_) => return refuse(format!("{} is not a folder", folder.display())),
                    Err(_) => return refuse(format!("the folder {} does not exist", folder.display())),
                }
                Kind::File { target }
            }
            Err(e) => return refuse(format!("cannot be checked: {e}")),
        };
        let Some(format) = FileFormat::of(path) else {
            return refuse("unknown image format; the extension decides: .png (8-bit) or .exr (RGBA32F)".into());
        };
        // Whether a file can be made there at all (a read-only or special file system), before
        // anything is rendered: a temporary file, made and removed, once per folder (a sequence
        // has thousands of frames in one).
        if let Kind::File { target } = &kind {
            static WRITABLE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
            let folder = folder_of(target).to_path_buf();
            let mut writable = WRITABLE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
            if !writable.contains(&folder) {
                if let Err(e) = Temporary::create(target) {
                    return refuse(format!("cannot be written: {e}"));
                }
                writable.push(folder);
            }
        }
        Ok(Destination { path: path.to_path_buf(), format, kind })
    }

    /// Whether this is standard output.
    pub fn is_stdout(&self) -> bool {
        self.kind == Kind::Stdout
    }

    /// Where this is a character device or FIFO written into: which, in words (`a FIFO`).
    pub fn stream(&self) -> Option<&'static str> {
        match self.kind {
            Kind::Stream(what) => Some(what),
            _ => None,
        }
    }

    /// Writes the output with `write`: a file atomically, a stream straight. `seekable`: the
    /// encoder needs to seek (OpenEXR), so for a stream it writes into memory first.
    pub(crate) fn write(&self, seekable: bool, write: impl FnOnce(&mut dyn WriteSeek) -> Result<()>) -> Result<()> {
        let io_error = |error| Error::Io { path: self.path.clone(), error };
        match &self.kind {
            Kind::File { target } => write_file(target, &self.path, |w| write(w)),
            Kind::Stdout | Kind::Stream(_) => {
                let mut memory = std::io::Cursor::new(Vec::new());
                let mut stream: Box<dyn Write> = match self.kind {
                    Kind::Stdout => Box::new(std::io::stdout().lock()),
                    _ => Box::new(OpenOptions::new().write(true).open(&self.path).map_err(io_error)?),
                };
                if seekable {
                    write(&mut memory)?;
                    stream.write_all(memory.get_ref()).map_err(io_error)?;
                } else {
                    let mut writer = Seekless(BufWriter::new(&mut stream));
                    write(&mut writer)?;
                    writer.0.flush().map_err(io_error)?;
                }
                stream.flush().map_err(io_error)
            }
        }
    }
}

/// What an encoder writes into.
pub(crate) trait WriteSeek: Write + std::io::Seek {}
impl<T: Write + std::io::Seek> WriteSeek for T {}

/// A stream given to an encoder that does not seek.
struct Seekless<W: Write>(W);

impl<W: Write> Write for Seekless<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.0.flush()
    }
}

impl<W: Write> std::io::Seek for Seekless<W> {
    fn seek(&mut self, _: std::io::SeekFrom) -> std::io::Result<u64> {
        Err(std::io::Error::new(std::io::ErrorKind::Unsupported, "a stream cannot seek"))
    }
}

/// `path` with its symbolic links followed, to the file a rename must replace (a link to a
/// link, or one whose target does not exist yet, included).
fn follow_links(path: &Path) -> Result<PathBuf> {
    let mut path = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&path) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&path).map_err(|error| Error::Io { path: path.clone(), error })?;
                path = if link.is_absolute() { link } else { folder_of(&path).join(link) };
            }
            _ => return Ok(path),
        }
    }
    Err(Error::Output { path, message: "has more than 40 symbolic links in a row".into() })
}

fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Writes the regular file `path` (no symbolic link) atomically; `shown` is the path that
/// messages name. A new file gets the permissions a plain create would (0666 less the umask),
/// a replaced one keeps its own.
fn write_file(path: &Path, shown: &Path, write: impl FnOnce(&mut BufWriter<&mut File>) -> Result<()>) -> Result<()> {
    let io_error = |error| Error::Io { path: shown.to_path_buf(), error };
    let existing = std::fs::metadata(path).ok().filter(|m| m.is_file()).map(|m| m.permissions().mode() & 0o7777);
    let mut temp = Temporary::create(path).map_err(io_error)?;
    {
        let mut writer = BufWriter::new(&mut temp.file);
        write(&mut writer)?;
        writer.flush().map_err(io_error)?;
    }
    if let Some(mode) = existing {
        temp.file.set_permissions(std::fs::Permissions::from_mode(mode)).map_err(io_error)?;
    }
    temp.file.sync_all().map_err(io_error)?;
    std::fs::rename(&temp.path, path).map_err(io_error)?;
    temp.persisted = true;
    Ok(())
}

/// Writes `path` with `write`, atomically (a report, a cache file).
pub fn write(path: &Path, write: impl FnOnce(&mut BufWriter<&mut File>) -> Result<()>) -> Result<()> {
    write_file(&follow_links(path)?, path, write)
}

/// Writes `text` to `path`, atomically.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    write(path, |w| w.write_all(text.as_bytes()).map_err(|error| Error::Io { path: path.to_path_buf(), error }))
}
