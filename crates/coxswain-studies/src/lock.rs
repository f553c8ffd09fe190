//! Exclusive output directories: a subcommand that writes into `--out` holds an advisory lock
//! (flock, through [`std::fs::File::try_lock`]) on `OUT/.coxswain.lock` for its whole life,
//! with its PID written in the file. A second process aiming at the same directory fails at
//! once (exit code 2), naming the holder's PID. The holder removes the file before it
//! releases the lock; a process killed outright leaves it, but not its lock (the kernel
//! releases a dead process's flocks), and the next process takes it over. A process that
//! locks a file just unlinked by its holder sees that the path no longer names what it
//! locked, and starts again.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

use crate::failure::Failure;

/// The lock file's name inside an output directory.
pub const LOCK_FILE: &str = ".coxswain.lock";

/// A held lock on an output directory (released when dropped).
#[derive(Debug)]
pub struct OutLock {
    file: File,
    path: PathBuf,
    /// The directories this process created for the output (the output directory first, its
    /// created ancestors after it), removed when the lock is released if they are empty: a
    /// refused or interrupted command leaves no empty `--out` behind.
    created: Vec<PathBuf>,
}

impl OutLock {
    /// Locks the existing directory `dir` (named `flag` in errors, e.g. `--out`), or fails
    /// with exit code 2 naming the process that holds it.
    pub fn acquire(dir: &Path, flag: &str) -> Result<Self, Failure> {
        loop {
            if let Some(lock) = Self::try_acquire(dir, flag)? {
                return Ok(lock);
            }
        }
    }

    /// One attempt: `None` when the file locked was unlinked meanwhile.
    fn try_acquire(dir: &Path, flag: &str) -> Result<Option<Self>, Failure> {
        use std::os::unix::fs::MetadataExt;
        let path = dir.join(LOCK_FILE);
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| {
                Failure::input(format!(
                    "{flag} {}: cannot open the lock file {}: {e}",
                    dir.display(),
                    path.display()
                ))
            })?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let mut holder = String::new();
                // A PID: a lock file's first 64 bytes are all it can hold.
                let _ = (&file).take(64).read_to_string(&mut holder);
                let holder = holder.trim();
                let who = if holder.is_empty() {
                    "another coxswain process".to_string()
                } else {
                    format!("coxswain process {holder}")
                };
                return Err(Failure::input(format!(
                    "{flag} {}: in use by {who} (it holds {}); wait for it to finish or choose another directory",
                    dir.display(),
                    path.display()
                )));
            }
            Err(std::fs::TryLockError::Error(e)) => {
                return Err(Failure::input(format!(
                    "{flag} {}: cannot lock {}: {e}",
                    dir.display(),
                    path.display()
                )));
            }
        }
        let same =
            |a: &std::fs::Metadata, b: &std::fs::Metadata| a.dev() == b.dev() && a.ino() == b.ino();
        match (file.metadata(), std::fs::metadata(&path)) {
            (Ok(a), Ok(b)) if same(&a, &b) => {}
            _ => return Ok(None),
        }
        let pid = std::process::id().to_string();
        let written = file
            .set_len(0)
            .and_then(|()| file.rewind())
            .and_then(|()| file.write_all(pid.as_bytes()))
            .and_then(|()| file.flush());
        if let Err(e) = written {
            return Err(Failure::input(format!(
                "{flag} {}: cannot write {}: {e}",
                dir.display(),
                path.display()
            )));
        }
        Ok(Some(Self {
            file,
            path,
            created: Vec::new(),
        }))
    }

    /// Marks `dirs` (the output directory first, then the ancestors created with it) as
    /// created by this process: each is removed when the lock is released if it is empty then.
    pub fn created(mut self, dirs: Vec<PathBuf>) -> Self {
        self.created = dirs;
        self
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for OutLock {
    fn drop(&mut self) {
        // Removed while still held: whoever opened it meanwhile sees the unlinked file.
        let _ = std::fs::remove_file(&self.path);
        let _ = self.file.unlock();
        // `remove_dir` removes only an empty directory: one with any output in it stays, and
        // so do its ancestors.
        for dir in &self.created {
            if std::fs::remove_dir(dir).is_err() {
                break;
            }
        }
    }
}
