//! The folder a command writes its outputs into (`--out DIR`), and the one
//! way every output is written there.
//!
//! One writer per folder: an advisory lock on `DIR/.duet.lock`, taken before
//! the run and held until the last file is in place; a second duet that
//! finds it taken stops at once. Shards of one sweep share their folder
//! (each writes its own file), so they take the lock shared.
//!
//! Each file whole or absent: it is written to a temporary file created
//! exclusively in DIR under a fresh name (never an existing path, so a
//! planted link is never followed), flushed, synced and renamed over its
//! name (which replaces a link there rather than writing through it).
//! SIGINT and SIGTERM remove the temporary files being written and exit
//! with 130 and 143.

use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use duet::report::html::Rendered;

use super::ExitStatus;

/// The lock file's name in an output folder.
pub const LOCK: &str = ".duet.lock";

/// How a command shares its folder with other duets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    /// No other duet writes there meanwhile.
    Alone,
    /// Other shards of a sweep may write their own files there meanwhile.
    Shared,
}

/// Why an output folder cannot be written: a command-line error (exit 2).
#[derive(Debug)]
pub enum OutError {
    /// The folder cannot be made, or a file cannot be made in it.
    Unwritable { dir: PathBuf, error: io::Error },
    /// An output's name is taken by a folder.
    Folder { path: PathBuf },
    /// Another duet holds the folder's lock.
    Busy { dir: PathBuf },
}

impl OutError {
    /// Prints the error and gives the command's status.
    pub fn report(&self) -> ExitStatus {
        match self {
            OutError::Unwritable { dir, error } => {
                eprintln!("error: cannot write into `{}`: {error}", dir.display());
            }
            OutError::Folder { path } => eprintln!(
                "error: cannot write `{}`: a folder has that name",
                path.display()
            ),
            OutError::Busy { dir } => eprintln!(
                "error: another duet is writing into `{}` (it holds `{LOCK}`); wait for it or choose another `--out`",
                dir.display()
            ),
        }
        ExitStatus::Usage
    }
}

/// An output folder found writable, with its lock held.
#[derive(Debug)]
pub struct OutDir {
    dir: PathBuf,
    /// Held while this value lives; closing it releases the lock.
    _lock: File,
}

impl OutDir {
    /// Makes `dir` if need be, takes its lock, and checks that a file can be
    /// made in it and that none of `names` is a folder: all before the run.
    pub fn open(dir: &Path, access: Access, names: &[&str]) -> Result<OutDir, OutError> {
        let unwritable = |error| OutError::Unwritable {
            dir: dir.to_path_buf(),
            error,
        };
        std::fs::create_dir_all(dir).map_err(unwritable)?;
        let lock = open_lock(&dir.join(LOCK)).map_err(unwritable)?;
        // `File::try_lock` is Rust 1.89's, which the dependencies (nalgebra
        // 0.35) already need.
        #[allow(clippy::incompatible_msrv)]
        let taken = match access {
            Access::Alone => lock.try_lock(),
            Access::Shared => lock.try_lock_shared(),
        };
        match taken {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(OutError::Busy {
                    dir: dir.to_path_buf(),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(unwritable(e)),
        }
        // The lock file may be left from an earlier run in a folder that can
        // no longer be written: try a temporary file too.
        let probe = temporary(dir).map_err(unwritable)?;
        let path = probe.path().to_path_buf();
        drop(probe);
        forget(&path);
        if let Some(name) = names.iter().find(|n| dir.join(n).is_dir()) {
            return Err(OutError::Folder {
                path: dir.join(name),
            });
        }
        Ok(OutDir {
            dir: dir.to_path_buf(),
            _lock: lock,
        })
    }

    /// The folder as given.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Writes `DIR/name` whole or not at all, from what `fill` writes (into
    /// a buffer in front of the temporary file).
    pub fn write(
        &self,
        name: &str,
        fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> io::Result<()> {
        let mut file = self.create(name)?;
        fill(&mut file)?;
        file.persist()
    }

    /// Starts `DIR/name` as a temporary file beside it, to be written
    /// (through a buffer) for as long as need be and then
    /// [`Pending::persist`]ed; dropped before, it is removed.
    pub fn create(&self, name: &str) -> io::Result<Pending> {
        let file = temporary(&self.dir)?;
        let path = file.path().to_path_buf();
        Ok(Pending {
            file: Some(io::BufWriter::new(file)),
            path,
            target: self.dir.join(name),
        })
    }

    /// Writes `DIR/name` holding `text`.
    pub fn write_text(&self, name: &str, text: &str) -> io::Result<()> {
        self.write(name, |out| out.write_all(text.as_bytes()))
    }

    /// Writes `page` as `DIR/name` and each of its figures beside it.
    pub fn write_page(&self, name: &str, page: &Rendered) -> io::Result<()> {
        for (file, svg) in &page.figures {
            self.write_text(file, svg)?;
        }
        self.write_text(name, &page.html)
    }
}

/// An output file being written: a temporary file in the output folder,
/// renamed to its name when whole.
pub struct Pending {
    /// Always `Some` until it is persisted.
    file: Option<io::BufWriter<tempfile::NamedTempFile>>,
    path: PathBuf,
    target: PathBuf,
}

impl Pending {
    /// Flushes the buffer, waits until the file is on the disk, and gives
    /// it its name.
    pub fn persist(mut self) -> io::Result<()> {
        let file = self
            .file
            .take()
            .ok_or_else(|| io::Error::other("persisted twice"))?;
        let file = file.into_inner().map_err(|e| e.into_error())?;
        file.as_file().sync_all()?;
        file.persist(&self.target).map(drop).map_err(|e| e.error)
    }
}

impl Write for Pending {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self.file.as_mut() {
            Some(f) => f.write(buf),
            None => Err(io::Error::other("written after it was persisted")),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.as_mut().map_or(Ok(()), Write::flush)
    }
}

impl Drop for Pending {
    /// A file not persisted is removed with its temporary file (dropped
    /// here); either way it is no longer the signal handler's.
    fn drop(&mut self) {
        drop(self.file.take());
        forget(&self.path);
    }
}

/// Opens (or makes) the lock file, never through a link.
fn open_lock(path: &Path) -> io::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true).write(true).create(true).truncate(false);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt as _;
        options.custom_flags(libc::O_NOFOLLOW);
    }
    options.open(path)
}

/// The temporary files being written, which a signal removes.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// A new temporary file in `dir`, known to the signal handler from the
/// moment it exists (it is made with the list locked).
fn temporary(dir: &Path) -> io::Result<tempfile::NamedTempFile> {
    let mut list = pending();
    let mut builder = tempfile::Builder::new();
    builder.prefix(".duet-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        // As `std::fs::write` makes files: what the umask allows.
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let file = builder.tempfile_in(dir)?;
    list.push(file.path().to_path_buf());
    Ok(file)
}

/// `path` is renamed or removed: no longer the signal handler's to remove.
fn forget(path: &Path) {
    pending().retain(|p| p != path);
}

/// On SIGINT or SIGTERM: removes the temporary files being written and
/// exits with 128 + the signal's number (130, 143). The list stays locked
/// until the exit, so no new temporary file is made meanwhile.
#[cfg(unix)]
pub fn remove_temporaries_on_signals() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            let list = pending();
            for p in list.iter() {
                let _ = std::fs::remove_file(p);
            }
            std::process::exit(128 + signal);
        }
    });
}

#[cfg(not(unix))]
pub fn remove_temporaries_on_signals() {}
