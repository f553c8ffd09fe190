//! Temporary files of dead processes. Every output file is written as
//! `.NAME.PID.START.tmp` next to its final name (`START` is the writer's start time, in clock
//! ticks since boot, from `/proc/PID/stat`), and renamed when complete. A process killed
//! outright (SIGKILL, power loss) cannot remove its temporaries; the next coxswain process
//! that writes into the directory does ([`clean_once`]): a temporary is stale when no
//! process `PID` exists, or when the process that has that PID now started at another time
//! (the PID was reused).

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// This process's start time (0 where `/proc` cannot tell it).
fn own_start() -> u64 {
    static START: OnceLock<u64> = OnceLock::new();
    *START.get_or_init(|| start_time(std::process::id()).unwrap_or(0))
}

/// The start time of process `pid` (field 22 of `/proc/PID/stat`), if it exists.
fn start_time(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) is in parentheses and may hold spaces: count after the last
    // ')', where field 3 is the first.
    let rest = &stat[stat.rfind(')')? + 1..];
    rest.split_whitespace().nth(22 - 3)?.parse().ok()
}

/// The temporary name for `name` written by this process.
pub fn temp_name(name: &str) -> String {
    format!(".{name}.{}.{}.tmp", std::process::id(), own_start())
}

/// The `(pid, start)` of a temporary's name, if it is one of ours.
fn parse_temp(file_name: &str) -> Option<(u32, u64)> {
    let inner = file_name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let mut parts = inner.rsplitn(3, '.');
    let start = parts.next()?.parse().ok()?;
    let pid = parts.next()?.parse().ok()?;
    let name = parts.next()?;
    (!name.is_empty()).then_some((pid, start))
}

/// Whether the writer of a temporary `(pid, start)` is gone.
fn writer_is_dead(pid: u32, start: u64) -> bool {
    if pid == std::process::id() {
        return start != own_start();
    }
    match start_time(pid) {
        Some(now) => start != 0 && now != start,
        None => {
            // No /proc entry: ask the kernel (ESRCH: no such process).
            let Some(p) = rustix::process::Pid::from_raw(pid as i32) else {
                return true;
            };
            matches!(
                rustix::process::test_kill_process(p),
                Err(rustix::io::Errno::SRCH)
            )
        }
    }
}

/// Removes the stale temporaries in `dir` (see the module documentation); returns those
/// removed.
pub fn clean(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut removed = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some((pid, start)) = name.to_str().and_then(parse_temp) else {
            continue;
        };
        if writer_is_dead(pid, start) && std::fs::remove_file(entry.path()).is_ok() {
            removed.push(entry.path());
        }
    }
    removed
}

/// [`clean`] once per directory per process.
pub fn clean_once(dir: &Path) {
    static DONE: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);
    let Ok(mut done) = DONE.lock() else { return };
    if done
        .get_or_insert_with(HashSet::new)
        .insert(dir.to_path_buf())
    {
        clean(dir);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let name = temp_name("timeseries.csv");
        assert_eq!(parse_temp(&name), Some((std::process::id(), own_start())));
        assert_eq!(parse_temp(".a.b.12.34.tmp"), Some((12, 34)));
        assert_eq!(parse_temp(".12.34.tmp"), None);
        assert_eq!(parse_temp("timeseries.csv"), None);
        assert_eq!(parse_temp(".x.12.tmp"), None);
    }

    #[test]
    fn own_temporaries_are_live_and_a_reused_pid_is_dead() {
        assert!(own_start() > 0, "/proc/self/stat gives the start time");
        assert!(!writer_is_dead(std::process::id(), own_start()));
        // The same PID with another start time: the PID was reused.
        assert!(writer_is_dead(std::process::id(), own_start() + 1));
    }

    #[test]
    fn cleans_only_the_dead() {
        let dir = tempfile::tempdir().unwrap();
        let live = dir.path().join(temp_name("a.csv"));
        // PID 1 (init) exists and started at boot, not at tick u64::MAX - 1: reused.
        let reused = dir.path().join(format!(".b.csv.1.{}.tmp", u64::MAX - 1));
        let keep = dir.path().join("c.csv");
        for p in [&live, &reused, &keep] {
            std::fs::write(p, "x").unwrap();
        }
        let removed = clean(dir.path());
        assert_eq!(removed, vec![reused.clone()]);
        assert!(live.exists() && keep.exists() && !reused.exists());
    }
}
