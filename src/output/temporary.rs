//! The temporary files outputs are written into before they are renamed into place: named
//! `.NAME.PID-N@HOST.part` beside their target, registered while they exist so that a signal
//! handler can remove them ([`remove_partial_files`]), and, where a process was killed before
//! it could (SIGKILL, a lost node), removed by a later run ([`remove_stale_partial_files`]).

use std::collections::HashMap;
use std::ffi::{OsStr, OsString};
use std::fs::{File, OpenOptions};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, SystemTime};

use super::{folder_of, follow_links};

/// The temporary files that exist now, and whether new ones may still be made.
struct Pending {
    paths: Vec<PathBuf>,
    closed: bool,
}

static PENDING: Mutex<Pending> = Mutex::new(Pending { paths: Vec::new(), closed: false });
static COUNTER: AtomicU64 = AtomicU64::new(0);

fn pending() -> std::sync::MutexGuard<'static, Pending> {
    PENDING.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Removes every temporary file this process is writing and lets no new one be made: for a
/// signal handler's thread to call before the process ends. A write in progress then fails.
pub fn remove_partial_files() {
    let mut pending = pending();
    for path in pending.paths.drain(..) {
        let _ = std::fs::remove_file(path);
    }
    pending.closed = true;
}

/// A temporary file beside its target, removed unless it was renamed into place.
pub(super) struct Temporary {
    pub(super) path: PathBuf,
    pub(super) file: File,
    pub(super) persisted: bool,
}

impl Temporary {
    /// Made while the registry is held, so that `remove_partial_files` either finds it or runs
    /// before it exists (and then forbids it).
    pub(super) fn create(target: &Path) -> std::io::Result<Temporary> {
        let mut name = OsString::from(".");
        name.push(target.file_name().unwrap_or_default());
        name.push(format!(".{}-{}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed)));
        // The host, where the name has room for it (a file name is at most 255 bytes).
        let host = this_host();
        if !host.is_empty() && name.len() + host.len() + 6 <= 255 {
            name.push(format!("@{host}"));
        }
        name.push(".part");
        let path = folder_of(target).join(name);
        let mut pending = pending();
        if pending.closed {
            return Err(std::io::Error::new(std::io::ErrorKind::Interrupted, "the program is stopping"));
        }
        let file = OpenOptions::new().write(true).create_new(true).mode(0o666).open(&path)?;
        pending.paths.push(path.clone());
        Ok(Temporary { path, file, persisted: false })
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        let mut pending = pending();
        if let Some(i) = pending.paths.iter().position(|p| *p == self.path) {
            pending.paths.swap_remove(i);
            if !self.persisted {
                let _ = std::fs::remove_file(&self.path);
            }
        }
    }
}

/// How long a temporary file of another host must have been left unchanged before a run takes
/// its writer for gone: its process cannot be asked, and a live writer keeps writing.
pub const FOREIGN_TEMPORARY_AGE: Duration = Duration::from_secs(3600);

/// Removes the temporary files that other runs, now gone, left beside `targets` (a capture's
/// outputs) and returns how many it removed. A temporary file of this host is left while its
/// process lives; one of another host (in a shared folder) until it has been unchanged for
/// [`FOREIGN_TEMPORARY_AGE`]. Only temporaries of the targets' own names are looked at, in
/// one listing of each folder.
pub fn remove_stale_partial_files(targets: &[PathBuf]) -> usize {
    let mut folders: HashMap<PathBuf, Vec<OsString>> = HashMap::new();
    for target in targets {
        let target = follow_links(target).unwrap_or_else(|_| target.clone());
        if let Some(name) = target.file_name() {
            folders.entry(folder_of(&target).to_path_buf()).or_default().push(name.to_os_string());
        }
    }
    let mut removed = 0;
    for (folder, mut names) in folders {
        names.sort();
        let Ok(entries) = std::fs::read_dir(&folder) else { continue };
        for entry in entries.flatten() {
            let file_name = entry.file_name();
            let Some(writer) = Writer::of(&file_name) else { continue };
            if names.binary_search(&OsString::from(writer.target)).is_err() || std::fs::symlink_metadata(entry.path()).is_ok_and(|m| !m.is_file()) {
                continue;
            }
            let modified = entry.metadata().and_then(|m| m.modified()).ok();
            if writer.is_gone(modified) && std::fs::remove_file(entry.path()).is_ok() {
                removed += 1;
            }
        }
    }
    removed
}

/// Who wrote a temporary file, from its name.
struct Writer<'a> {
    target: &'a str,
    pid: u32,
    /// None: a name from before hosts were named, taken for this host's.
    host: Option<&'a str>,
}

impl<'a> Writer<'a> {
    /// `.NAME.PID-N@HOST.part` or `.NAME.PID-N.part`.
    fn of(file_name: &'a OsStr) -> Option<Writer<'a>> {
        let rest = file_name.to_str()?.strip_prefix('.')?.strip_suffix(".part")?;
        let (rest, host) = match rest.rsplit_once('@') {
            Some((rest, host)) => (rest, Some(host)),
            None => (rest, None),
        };
        let (target, number) = rest.rsplit_once('.')?;
        let (pid, counter) = number.split_once('-')?;
        counter.parse::<u64>().ok()?;
        Some(Writer { target, pid: pid.parse().ok()?, host })
    }

    /// Whether the process that wrote the file (last changed at `modified`) is gone.
    fn is_gone(&self, modified: Option<SystemTime>) -> bool {
        let here = self.host.is_none_or(|h| h == this_host());
        if !here {
            return modified.and_then(|m| m.elapsed().ok()).is_some_and(|age| age > FOREIGN_TEMPORARY_AGE);
        }
        if self.pid == std::process::id() {
            return false;
        }
        if !Path::new(&format!("/proc/{}", self.pid)).exists() {
            return true;
        }
        // A process of that number that started after the file last changed is another one.
        match (process_start(self.pid), modified) {
            (Some(start), Some(modified)) => start > modified + Duration::from_secs(2),
            _ => false,
        }
    }
}

/// This machine's name, as the kernel has it ("" where it cannot be read).
fn this_host() -> &'static str {
    static HOST: OnceLock<String> = OnceLock::new();
    HOST.get_or_init(|| std::fs::read_to_string("/proc/sys/kernel/hostname").map(|h| h.trim().replace(['/', '@'], "_")).unwrap_or_default())
}

/// When process `pid` of this machine started, where that can be read.
fn process_start(pid: u32) -> Option<SystemTime> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The fields after the command's name (in parentheses, which may hold anything): the start
    // time is the 22nd field, in clock ticks (USER_HZ, 100 a second on Linux) since boot.
    let after_name = &stat[stat.rfind(')')? + 1..];
    let ticks: u64 = after_name.split_whitespace().nth(19)?.parse().ok()?;
    let boot: u64 = std::fs::read_to_string("/proc/stat")
        .ok()?
        .lines()
        .find_map(|l| l.strip_prefix("btime "))?
        .trim()
        .parse()
        .ok()?;
    Some(SystemTime::UNIX_EPOCH + Duration::from_secs(boot) + Duration::from_millis(ticks * 10))
}
