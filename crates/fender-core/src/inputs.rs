//! The input registry: every reader takes an [`Inputs`], which serves the files shipped inside
//! the program (under the virtual folder [`SHIPPED_ROOT`]) and records the identity of every file
//! it reads from disk, so that whoever writes the outputs can refuse to write onto an input
//! (after symbolic and hard links).

use crate::error::{Error, InputError, Result};
use std::path::{Component, Path, PathBuf};
use std::sync::{Mutex, PoisonError};

/// The largest input file fender reads: 256 MiB. The largest recording the ranges allow in
/// practice (ten channels of 10⁶ samples, 1 s at 1 MHz) is about 150 MB of text; a larger file is
/// a mistake (a device, an image, a log), which would otherwise be read whole into memory.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// The virtual folder of the shipped files (shown in messages as the files' location).
pub const SHIPPED_ROOT: &str = "<built-in>";

/// The path of a shipped file, e.g. `shipped_path("models/cases/A2.toml")`.
pub fn shipped_path(relative: &str) -> PathBuf {
    Path::new(SHIPPED_ROOT).join(relative)
}

/// A table of files compiled into a program: each file's path below [`SHIPPED_ROOT`] and its
/// text.
#[derive(Debug, Clone, Copy)]
pub struct ShippedFiles(pub &'static [(&'static str, &'static str)]);

impl ShippedFiles {
    /// The text of `path` when it names one of these files (after resolving `.` and `..`
    /// lexically, as a case's relative curve path needs), else `None`.
    pub fn text(&self, path: &Path) -> Option<&'static str> {
        let relative = path.strip_prefix(SHIPPED_ROOT).ok()?;
        let mut parts: Vec<&str> = Vec::new();
        for component in relative.components() {
            match component {
                Component::Normal(part) => parts.push(part.to_str()?),
                Component::ParentDir => {
                    parts.pop()?;
                }
                Component::CurDir => {}
                Component::RootDir | Component::Prefix(_) => return None,
            }
        }
        let wanted = parts.join("/");
        self.0
            .iter()
            .find(|(name, _)| *name == wanted)
            .map(|(_, text)| *text)
    }
}

/// An existing file as the file system knows it: its resolved path and, on Unix, its device and
/// inode, so that two hard links to one file are the same file.
#[derive(Debug, Clone)]
pub struct FileIdentity {
    resolved: PathBuf,
    inode: Option<(u64, u64)>,
}

impl FileIdentity {
    /// The identity of the existing file `path`, whose metadata (after symbolic links) is `meta`.
    pub fn of(path: &Path, meta: &std::fs::Metadata) -> FileIdentity {
        // `/dev/stdout` may lead to a pipe, which has no path: such a file keeps its own.
        let resolved = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        FileIdentity {
            resolved,
            inode: inode(meta),
        }
    }

    /// The file's path after symbolic links.
    pub fn resolved(&self) -> &Path {
        &self.resolved
    }
}

impl PartialEq for FileIdentity {
    fn eq(&self, other: &Self) -> bool {
        match (self.inode, other.inode) {
            (Some(a), Some(b)) => a == b,
            _ => self.resolved == other.resolved,
        }
    }
}

/// Reads `path` (a regular file of at most [`MAX_INPUT_BYTES`]) as UTF-8 text.
fn read_bounded(path: &Path) -> Result<String> {
    use std::io::Read;
    let meta = std::fs::metadata(path).map_err(|source| {
        if source.kind() == std::io::ErrorKind::NotFound {
            Error::Input(InputError::new(
                path,
                "file not found",
                "check the path; paths in a case file are relative to the case file",
            ))
        } else {
            Error::io(path, "reading", source)
        }
    })?;
    let too_large = |size: &str| {
        Error::Input(InputError::new(
            path,
            format!(
                "the file is larger than fender reads ({size}, the limit is {} MiB)",
                MAX_INPUT_BYTES >> 20
            ),
            "give the case, curve, recording or vehicle file itself; split or decimate a larger recording",
        ))
    };
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a directory"
        } else {
            special_kind(&meta)
        };
        return Err(Error::Input(InputError::new(
            path,
            format!("is {kind}, not a regular file"),
            "give a regular file; copy a stream or device to a file first",
        )));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_large(&format!("{} MiB", meta.len() >> 20)));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, "reading", e))?;
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, "reading", e))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_large("it grew while being read"));
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::Input(InputError::new(
            path,
            format!(
                "is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
            "give a text file (CSV, TOML, URDF, EV5)",
        ))
    })
}

/// What a non-regular, non-directory file is, in words.
#[cfg(unix)]
fn special_kind(meta: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let kind = meta.file_type();
    if kind.is_fifo() {
        "a FIFO (named pipe)"
    } else if kind.is_char_device() || kind.is_block_device() {
        "a device"
    } else if kind.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

#[cfg(not(unix))]
fn special_kind(_meta: &std::fs::Metadata) -> &'static str {
    "a special file"
}

#[cfg(unix)]
fn inode(meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    Some((meta.dev(), meta.ino()))
}

#[cfg(not(unix))]
fn inode(_meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    None
}

/// The files one piece of work reads: the shipped files it may serve, the files given to it in
/// memory, and the identity of every file read from disk so far. Shared by reference between
/// threads.
#[derive(Debug)]
pub struct Inputs {
    shipped: ShippedFiles,
    served: Vec<(PathBuf, String)>,
    read: Mutex<Vec<FileIdentity>>,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs::new()
    }
}

impl Inputs {
    /// A registry that serves no shipped files: every path is read from disk.
    pub fn new() -> Inputs {
        Inputs::with_shipped(ShippedFiles(&[]))
    }

    /// A registry that serves `shipped` under [`SHIPPED_ROOT`] and reads every other path from
    /// disk.
    pub fn with_shipped(shipped: ShippedFiles) -> Inputs {
        Inputs {
            shipped,
            served: Vec::new(),
            read: Mutex::new(Vec::new()),
        }
    }

    /// A registry that serves the same shipped and served files and has read nothing yet: for
    /// files read apart from the work's own inputs (the parts a merge combines).
    pub fn with_same_files(&self) -> Inputs {
        Inputs {
            shipped: self.shipped,
            served: self.served.clone(),
            read: Mutex::new(Vec::new()),
        }
    }

    /// Serves `text` as the file `path`, which need not exist on disk (a case that a caller
    /// holds in memory): a read of exactly this path gets the text, later servings of the same
    /// path replace earlier ones, and paths relative to it resolve as they would beside a file
    /// there.
    pub fn serve(&mut self, path: PathBuf, text: String) {
        self.served.retain(|(p, _)| *p != path);
        self.served.push((path, text));
    }

    /// Reads a whole text file, turning a missing file into a clear input error. A shipped file
    /// is served from the table and a served one from memory ([`Inputs::serve`]); any other is
    /// noted as read (see [`Inputs::note`]). Only a
    /// regular file of at most [`MAX_INPUT_BYTES`] is read: a device, FIFO or socket is refused
    /// before it is opened (so `/dev/zero` is not read and a FIFO with no writer does not
    /// block), and so is a larger file (also one that grows past the limit while it is read).
    ///
    /// # Errors
    ///
    /// An input error when the file does not exist, is not a regular file or is larger than
    /// [`MAX_INPUT_BYTES`]; an I/O error when it cannot be read.
    pub fn read_text(&self, path: &Path) -> Result<String> {
        if let Some(text) = self.shipped.text(path) {
            return Ok(text.to_string());
        }
        if let Some((_, text)) = self.served.iter().find(|(p, _)| p == path) {
            return Ok(text.clone());
        }
        self.note(path);
        read_bounded(path)
    }

    /// Notes that `path` is read (by a reader that opens it itself), so that no output is
    /// written onto it. Does nothing for `-`, a directory or a path that does not resolve.
    pub fn note(&self, path: &Path) {
        if path.as_os_str() == "-" {
            return;
        }
        let Ok(meta) = std::fs::metadata(path) else {
            return;
        };
        if meta.is_dir() {
            return;
        }
        let identity = FileIdentity::of(path, &meta);
        let mut read = self.read.lock().unwrap_or_else(PoisonError::into_inner);
        if !read.contains(&identity) {
            read.push(identity);
        }
    }

    /// The identity of every file read from disk so far.
    pub fn identities(&self) -> Vec<FileIdentity> {
        self.read
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
    }

    /// SHA-256 (lower-case hex) of the contents of every file read from disk so far, whatever
    /// the order they were read in and whatever paths led to them: each file's own digest,
    /// sorted, hashed together. Two pieces of work that read the same bytes get the same digest.
    ///
    /// # Errors
    ///
    /// An I/O error when a file read before can no longer be read.
    pub fn content_sha256(&self) -> Result<String> {
        use sha2::{Digest, Sha256};
        let mut each = self
            .identities()
            .iter()
            .map(|id| {
                std::fs::read(id.resolved())
                    .map(|bytes| <[u8; 32]>::from(Sha256::digest(bytes)))
                    .map_err(|e| Error::io(id.resolved(), "reading", e))
            })
            .collect::<Result<Vec<_>>>()?;
        each.sort_unstable();
        each.dedup();
        let mut all = Sha256::new();
        each.iter().for_each(|d| all.update(d));
        Ok(hex(&all.finalize()))
    }
}

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    hex(&Sha256::digest(bytes))
}

/// Bytes as lower-case hex.
pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}
