//! Output files: one mechanism for every command, so that no command loses a user's file.
//!
//! - While a command runs, [`Outputs::write`] only *stages* the bytes in memory; the command's
//!   outputs are written together after it has succeeded ([`Outputs::finish`]), and not at all
//!   when it fails or is interrupted.
//! - Every file the command reads is noted in its input registry ([`Inputs`]); an output that
//!   resolves (after symbolic and hard links) to one of them is refused, and so are two outputs
//!   that resolve to the same file.
//! - Regular files and new paths are replaced by rename from a temporary beside them (written
//!   and synced first; on Linux an unnamed `O_TMPFILE`, so that a crash leaves nothing behind
//!   but in the moment between naming and renaming it). Devices, FIFOs and `-` (stdout) are
//!   written directly and are never replaced.
//! - SIGINT and SIGTERM remove any temporary and exit with status 130; in the rename phase the
//!   renames are finished first.
//! - A command run in memory ([`Outputs::in_memory`], for a host program such as the Python
//!   package) keeps the outputs below the virtual folder [`MEMORY_ROOT`] and hands them back
//!   instead of writing them; its other outputs are written as above, and the host keeps its
//!   own signal handling.

use fender_core::{Error, InputError, Result};
use fender_core::{FileIdentity, Inputs};
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The exit status after SIGINT or SIGTERM (128 + SIGINT, as shells report it).
pub const INTERRUPTED_EXIT_STATUS: i32 = 130;

/// The virtual folder of the outputs that a command run in memory hands back, e.g.
/// `<memory>/run.json`.
pub const MEMORY_ROOT: &str = "<memory>";

/// The outputs a command run in memory handed back: each path below [`MEMORY_ROOT`] it was asked
/// to write, with the bytes it would have written there.
pub type MemoryFiles = std::collections::BTreeMap<PathBuf, Vec<u8>>;

/// One file that a command will write.
#[derive(Debug)]
struct Staged {
    path: PathBuf,
    bytes: Vec<u8>,
}

/// Named temporaries that exist on disk right now (what an interrupt must remove).
static LIVE_TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Set by the interrupt handler; the commit stops at its next step.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The outputs of one running command, checked against the files it reads (`inputs`).
#[derive(Debug)]
pub struct Outputs<'a> {
    inputs: &'a Inputs,
    staged: Vec<Staged>,
    /// Whether paths below [`MEMORY_ROOT`] are kept in memory (a command run in memory).
    keeps_memory: bool,
    /// The outputs kept in memory, by path.
    kept: MemoryFiles,
}

impl<'a> Outputs<'a> {
    /// Starts a command that reads through `inputs`: from now on outputs are staged. Installs
    /// the SIGINT and SIGTERM handler.
    pub fn begin(inputs: &'a Inputs) -> Self {
        install_interrupt_handler();
        Outputs {
            inputs,
            staged: Vec::new(),
            keeps_memory: false,
            kept: MemoryFiles::new(),
        }
    }

    /// Starts a command run in memory: outputs below [`MEMORY_ROOT`] are handed back by
    /// [`Outputs::finish`], the others staged and written as by [`Outputs::begin`]. Installs no
    /// signal handler (the host program keeps its own).
    pub fn in_memory(inputs: &'a Inputs) -> Self {
        Outputs {
            inputs,
            staged: Vec::new(),
            keeps_memory: true,
            kept: MemoryFiles::new(),
        }
    }

    /// Ends the command: on success writes every staged output together (see the module doc)
    /// and hands back those kept in memory; on failure drops them all, leaving the file system
    /// as it was.
    pub fn finish(self, outcome: Result<()>) -> Result<MemoryFiles> {
        outcome?;
        commit(&self.staged, &self.inputs.identities())?;
        Ok(self.kept)
    }

    /// Stages `bytes` for `path`, checked at once against the inputs read so far and the other
    /// outputs; they are written, whole or not at all, when the command succeeds.
    pub fn write(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        if self.kept_in_memory(path) {
            self.require_new_in_memory(path)?;
            self.kept.insert(path.to_path_buf(), bytes.to_vec());
            return Ok(());
        }
        self.staged.push(Staged {
            path: path.to_path_buf(),
            bytes: bytes.to_vec(),
        });
        if let Err(e) = plan(&self.staged, &self.inputs.identities()) {
            self.staged.pop();
            return Err(e);
        }
        Ok(())
    }

    /// Whether an output at `path` is kept in memory rather than written.
    fn kept_in_memory(&self, path: &Path) -> bool {
        self.keeps_memory && path.starts_with(MEMORY_ROOT)
    }

    /// Refuses a second output onto a path already kept in memory.
    fn require_new_in_memory(&self, path: &Path) -> Result<()> {
        if self.kept.contains_key(path) {
            return Err(refuse(
                path,
                "is already an output of this command",
                "give each output its own path",
            ));
        }
        Ok(())
    }

    /// Checks, before a command computes, that its outputs can be written: each resolves to a
    /// place a file can go, none is a file the command has read so far, and no two are the same
    /// file. Staging the bytes repeats the check against every input read by then.
    pub fn check<'p>(&self, paths: impl IntoIterator<Item = &'p Path>) -> Result<()> {
        let planned: Vec<Staged> = paths
            .into_iter()
            .filter(|path| !self.kept_in_memory(path))
            .map(|path| Staged {
                path: path.to_path_buf(),
                bytes: Vec::new(),
            })
            .collect();
        plan(&planned, &self.inputs.identities()).map(|_| ())
    }
}

/// Where an output goes, once links are resolved.
#[derive(Debug, Clone, PartialEq)]
enum Target {
    /// Standard output (`-`).
    Stdout,
    /// An existing regular file: replaced by rename.
    Regular(FileIdentity),
    /// An existing device, FIFO or socket: written directly.
    Special(FileIdentity),
    /// A path that does not exist yet (its directory does): created by rename or link.
    New(PathBuf),
}

impl Target {
    /// The path to compare with other outputs and inputs.
    fn resolved(&self) -> Option<&Path> {
        match self {
            Target::Stdout => None,
            Target::Regular(id) | Target::Special(id) => Some(id.resolved()),
            Target::New(path) => Some(path),
        }
    }
}

fn refuse(path: &Path, problem: impl Into<String>, fix: impl Into<String>) -> Error {
    Error::Input(InputError::at(path, "output", problem, fix))
}

/// Refuses an output path that names a folder by its spelling: one that ends in a path
/// separator (`new.json/`), or in `.` or `..`. (`Path` forgets a trailing separator, so
/// `new.json/` would otherwise create the file `new.json`.)
///
/// # Errors
///
/// An input error naming `path` as `what` (`output`, `--out`).
pub fn require_file_name(path: &Path, what: &str) -> Result<()> {
    let text = path.as_os_str().to_string_lossy();
    let names_folder = text.ends_with(std::path::is_separator)
        || matches!(
            path.components().next_back(),
            Some(std::path::Component::CurDir | std::path::Component::ParentDir) | None
        )
        || text.ends_with("/.");
    if names_folder {
        return Err(Error::Input(InputError::at(
            path,
            what,
            "names a folder, not a file",
            "give a file name, without a trailing `/`",
        )));
    }
    Ok(())
}

/// Resolves `path` (after symbolic links) to where the bytes would go.
fn resolve(path: &Path) -> Result<Target> {
    if path.as_os_str() == "-" {
        return Ok(Target::Stdout);
    }
    require_file_name(path, "output")?;
    match std::fs::metadata(path) {
        Ok(meta) => {
            let id = FileIdentity::of(path, &meta);
            if meta.is_dir() {
                Err(refuse(path, "is a directory", "give a file name"))
            } else if meta.is_file() {
                Ok(Target::Regular(id))
            } else {
                Ok(Target::Special(id))
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(path).is_ok() {
                return Err(refuse(
                    path,
                    "is a symbolic link to a missing file",
                    "remove the link or point it at an existing file",
                ));
            }
            let Some(name) = path.file_name() else {
                return Err(refuse(path, "has no file name", "give a file name"));
            };
            let parent = match path.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            let dir = std::fs::canonicalize(parent).map_err(|_| {
                refuse(
                    path,
                    format!("directory {} does not exist", parent.display()),
                    "create the directory first or choose another path",
                )
            })?;
            if !dir.is_dir() {
                return Err(refuse(
                    path,
                    format!("{} is not a directory", parent.display()),
                    "choose another path",
                ));
            }
            Ok(Target::New(dir.join(name)))
        }
        Err(e) => Err(Error::io(path, "resolving", e)),
    }
}

/// Resolves every output and refuses one that is an input or that another output also names.
fn plan(outputs: &[Staged], inputs: &[FileIdentity]) -> Result<Vec<Target>> {
    let mut targets: Vec<Target> = Vec::with_capacity(outputs.len());
    for out in outputs {
        let target = resolve(&out.path)?;
        let is_input = match &target {
            Target::Regular(id) | Target::Special(id) => inputs.contains(id),
            Target::New(p) => inputs.iter().any(|i| i.resolved() == p),
            Target::Stdout => false,
        };
        if is_input {
            return Err(refuse(
                &out.path,
                "is a file this command reads",
                "choose an output path that is not the case, curve, recording or another input",
            ));
        }
        if let Some(j) = targets.iter().position(|t| same_file(t, &target)) {
            return Err(refuse(
                &out.path,
                format!("is the same file as output {}", outputs[j].path.display()),
                "give each output its own path",
            ));
        }
        targets.push(target);
    }
    Ok(targets)
}

fn same_file(a: &Target, b: &Target) -> bool {
    match (a, b) {
        (Target::Stdout, Target::Stdout) => true,
        (Target::Regular(x) | Target::Special(x), Target::Regular(y) | Target::Special(y)) => {
            x == y
        }
        _ => a.resolved().is_some() && a.resolved() == b.resolved(),
    }
}

/// A temporary written beside its target, waiting for the rename.
#[derive(Debug)]
struct Pending {
    file: File,
    /// The named temporary, when the platform has no unnamed ones.
    named: Option<PathBuf>,
    target: PathBuf,
    replaces: bool,
}

/// Writes `outputs`: temporaries first (synced), then the direct writes, then the renames.
fn commit(outputs: &[Staged], inputs: &[FileIdentity]) -> Result<()> {
    let targets = plan(outputs, inputs)?;
    let mut pending: Vec<Pending> = Vec::new();
    let prepared = prepare(outputs, &targets, &mut pending).and_then(|()| {
        stop_if_interrupted(&pending);
        write_direct(outputs, &targets)
    });
    if let Err(e) = prepared {
        discard(&pending);
        return Err(e);
    }
    // The rename phase: an interrupt waits for it (the handler needs this lock).
    let mut live = lock(&LIVE_TEMPORARIES);
    let mut result = Ok(());
    for (k, p) in pending.iter().enumerate() {
        if let Err(e) = install(p) {
            drop_named(&pending[k..]);
            result = Err(e);
            break;
        }
    }
    live.clear();
    drop(live);
    sync_directories(&pending);
    result
}

/// Writes each regular or new target's bytes into a synced temporary beside it.
fn prepare(outputs: &[Staged], targets: &[Target], pending: &mut Vec<Pending>) -> Result<()> {
    for (out, target) in outputs.iter().zip(targets) {
        let (final_path, replaces, mode) = match target {
            Target::Regular(id) => (
                id.resolved().to_path_buf(),
                true,
                existing_mode(id.resolved()),
            ),
            Target::New(path) => (path.clone(), false, None),
            Target::Stdout | Target::Special(_) => continue,
        };
        let (file, named) =
            create_temporary(&final_path).map_err(|e| Error::io(&out.path, "writing", e))?;
        pending.push(Pending {
            file,
            named,
            target: final_path,
            replaces,
        });
        let file = &mut pending.last_mut().expect("just pushed").file;
        let written = file.write_all(&out.bytes).and_then(|()| {
            if let Some(mode) = mode {
                file.set_permissions(mode)?;
            }
            file.sync_all()
        });
        written.map_err(|e| Error::io(&out.path, "writing", e))?;
    }
    Ok(())
}

fn existing_mode(path: &Path) -> Option<std::fs::Permissions> {
    std::fs::metadata(path).ok().map(|m| m.permissions())
}

/// Writes devices, FIFOs and stdout directly (they are never replaced).
fn write_direct(outputs: &[Staged], targets: &[Target]) -> Result<()> {
    for (out, target) in outputs.iter().zip(targets) {
        let written = match target {
            Target::Stdout => crate::console::write_bytes(&out.bytes),
            Target::Special(id) => std::fs::OpenOptions::new()
                .write(true)
                .open(id.resolved())
                .and_then(|mut f| f.write_all(&out.bytes).and_then(|()| f.flush())),
            Target::Regular(_) | Target::New(_) => continue,
        };
        written.map_err(|e| Error::io(&out.path, "writing", e))?;
    }
    Ok(())
}

/// The directory and file name of a target.
fn split(target: &Path) -> (&Path, String) {
    let dir = target.parent().unwrap_or(Path::new("."));
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    (dir, name)
}

/// A named temporary path beside `target`, unique to this process.
fn temporary_name(target: &Path, attempt: u32) -> PathBuf {
    let (dir, name) = split(target);
    dir.join(format!(".{name}.partial-{}-{attempt}", std::process::id()))
}

/// Creates a temporary file beside `target`: unnamed where the platform allows, else named
/// (and registered for the interrupt handler).
fn create_temporary(target: &Path) -> std::io::Result<(File, Option<PathBuf>)> {
    if let Some(file) = unnamed_temporary(target) {
        return Ok((file, None));
    }
    let mut live = lock(&LIVE_TEMPORARIES);
    for attempt in 0.. {
        let path = temporary_name(target, attempt);
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(file) => {
                live.push(path.clone());
                return Ok((file, Some(path)));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => continue,
            Err(e) => return Err(e),
        }
    }
    unreachable!("the loop returns")
}

#[cfg(target_os = "linux")]
fn unnamed_temporary(target: &Path) -> Option<File> {
    use rustix::fs::{Mode, OFlags};
    let (dir, _) = split(target);
    let fd = rustix::fs::open(
        dir,
        OFlags::TMPFILE | OFlags::WRONLY | OFlags::CLOEXEC,
        Mode::from_raw_mode(0o666),
    )
    .ok()?;
    Some(File::from(fd))
}

#[cfg(not(target_os = "linux"))]
fn unnamed_temporary(_target: &Path) -> Option<File> {
    None
}

/// Gives an unnamed temporary a name in its directory (a new target gets its final name at
/// once, so nothing partial is ever visible).
#[cfg(target_os = "linux")]
fn link_unnamed(file: &File, to: &Path) -> std::io::Result<()> {
    use rustix::fs::{AtFlags, CWD};
    let by_fd = format!("/proc/self/fd/{}", std::os::fd::AsRawFd::as_raw_fd(file));
    rustix::fs::linkat(file, "", CWD, to, AtFlags::EMPTY_PATH)
        .or_else(|_| rustix::fs::linkat(CWD, by_fd.as_str(), CWD, to, AtFlags::SYMLINK_FOLLOW))
        .map_err(std::io::Error::from)
}

#[cfg(not(target_os = "linux"))]
fn link_unnamed(_file: &File, _to: &Path) -> std::io::Result<()> {
    Err(std::io::Error::other(
        "no unnamed temporaries on this platform",
    ))
}

/// Puts one temporary in place of its target.
fn install(p: &Pending) -> Result<()> {
    let io = |e| Error::io(&p.target, "writing", e);
    match &p.named {
        Some(named) => std::fs::rename(named, &p.target).map_err(io),
        None if !p.replaces => link_unnamed(&p.file, &p.target).map_err(io),
        None => {
            let named = temporary_name(&p.target, 0);
            link_unnamed(&p.file, &named).map_err(io)?;
            std::fs::rename(&named, &p.target).map_err(|e| {
                let _ = std::fs::remove_file(&named);
                io(e)
            })
        }
    }
}

/// Removes the named temporaries of `pending` (the unnamed ones vanish with their handles).
fn drop_named(pending: &[Pending]) {
    for p in pending {
        if let Some(named) = &p.named {
            let _ = std::fs::remove_file(named);
        }
    }
}

fn discard(pending: &[Pending]) {
    let mut live = lock(&LIVE_TEMPORARIES);
    drop_named(pending);
    live.clear();
}

/// Syncs the directories of the renamed files, so that the renames survive a power cut.
fn sync_directories(pending: &[Pending]) {
    for p in pending {
        if let Ok(dir) = File::open(split(&p.target).0) {
            let _ = dir.sync_all();
        }
    }
}

/// After an interrupt, before anything was renamed: remove the temporaries and exit.
fn stop_if_interrupted(pending: &[Pending]) {
    if INTERRUPTED.load(Ordering::SeqCst) {
        discard(pending);
        std::process::exit(INTERRUPTED_EXIT_STATUS);
    }
}

/// Installs (once) a SIGINT/SIGTERM handler thread that removes live temporaries and exits
/// with [`INTERRUPTED_EXIT_STATUS`]; it waits for a rename phase in progress to finish.
fn install_interrupt_handler() {
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        std::thread::spawn(move || {
            if signals.forever().next().is_some() {
                INTERRUPTED.store(true, Ordering::SeqCst);
                let live = lock(&LIVE_TEMPORARIES);
                for path in live.iter() {
                    let _ = std::fs::remove_file(path);
                }
                std::process::exit(INTERRUPTED_EXIT_STATUS);
            }
        });
    });
}
