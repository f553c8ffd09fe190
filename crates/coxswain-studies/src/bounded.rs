//! Bounded reads: every file the tool reads is read through [`read_text`] (a file read whole,
//! at most a limit of bytes) or [`read_line`] (a file streamed a line at a time, each line at
//! most a limit), so that no input, not even `/dev/zero`, takes more memory than its limit.
//! A file past its limit is refused with [`std::io::ErrorKind::FileTooLarge`] and a message
//! that gives its size (or "more than N bytes" for a file whose size is not known up front,
//! such as a pipe or a device) and the limit.
//!
//! The limits (docs/scenarios.md, "Input limits"):
//!
//! | what | limit | why |
//! |---|---|---|
//! | scenario, sweep, tune and controller files, `manifest.json` | [`TOML_LIMIT`], 16 MiB | the shipped files are at most a few kB; 16 MiB is thousands of times that and reads in well under a second |
//! | vessel files | [`VESSEL_LIMIT`], 64 MiB | a vessel file may hold a force-RAO table: 500 frequencies × 72 headings × 3 loads × 2 (amplitude, phase) is 216,000 numbers, about 5.4 MB at 25 bytes a number; 64 MiB leaves room for a table ten times finer |
//! | a line of `runs.csv`, `progress.log`, `tune.journal` | [`LINE_LIMIT`], 16 MiB | these files are streamed, one line in memory at a time, so a file's length is not bounded, only its lines: a row is at most 25 bytes a column |

use std::fmt::Write as _;
use std::io::{self, BufRead, Read};
use std::path::Path;

/// The most bytes a TOML input (scenario, sweep, tune or controller file) or a
/// `manifest.json` may have: 16 MiB.
pub const TOML_LIMIT: u64 = 16 * 1024 * 1024;

/// The most bytes a vessel file (which may hold a force-RAO table) may have: 64 MiB.
pub const VESSEL_LIMIT: u64 = 64 * 1024 * 1024;

/// The most bytes one line of a streamed file (`runs.csv`, `progress.log`, `tune.journal`)
/// may have: 16 MiB.
pub const LINE_LIMIT: u64 = 16 * 1024 * 1024;

/// `bytes` as a limit is written: `16 MiB (16777216 bytes)`.
pub fn show_limit(bytes: u64) -> String {
    let mut s = String::new();
    if bytes.is_multiple_of(1024 * 1024) {
        let _ = write!(s, "{} MiB ({bytes} bytes)", bytes / (1024 * 1024));
    } else {
        let _ = write!(s, "{bytes} bytes");
    }
    s
}

fn too_large(size: Option<u64>, limit: u64, what: &str) -> io::Error {
    let size = match size {
        Some(n) => format!("{n} bytes"),
        None => format!("more than {limit} bytes"),
    };
    io::Error::new(
        io::ErrorKind::FileTooLarge,
        format!(
            "{size}, past the limit of {} a {what} may have",
            show_limit(limit)
        ),
    )
}

/// The text of the file at `path`, a `what` (e.g. "scenario file", named in the error), of at
/// most `limit` bytes: at most `limit + 1` bytes are read, whatever the file is. A file
/// larger than `limit`, or one that is not UTF-8, is an error.
pub fn read_text(path: &Path, limit: u64, what: &str) -> io::Result<String> {
    let file = std::fs::File::open(path)?;
    // A regular file's size is known before reading it.
    let known = file
        .metadata()
        .ok()
        .filter(std::fs::Metadata::is_file)
        .map(|m| m.len());
    if let Some(n) = known.filter(|&n| n > limit) {
        return Err(too_large(Some(n), limit, what));
    }
    let mut bytes = Vec::with_capacity(known.unwrap_or(0).min(limit) as usize);
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(None, limit, what));
    }
    String::from_utf8(bytes).map_err(|_| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// Reads one line of `r` into `line` (cleared first), as [`BufRead::read_line`] does, reading
/// at most [`LINE_LIMIT`] + 1 bytes: a longer line of the `what` is an error. Returns the bytes
/// read (0 at the end).
pub fn read_line(r: &mut impl BufRead, line: &mut String, what: &str) -> io::Result<usize> {
    read_line_limited(r, line, LINE_LIMIT, what)
}

/// [`read_line`] with the line limit `limit`.
pub fn read_line_limited(
    r: &mut impl BufRead,
    line: &mut String,
    limit: u64,
    what: &str,
) -> io::Result<usize> {
    line.clear();
    let n = r.by_ref().take(limit + 1).read_line(line)?;
    if n as u64 > limit {
        line.clear();
        return Err(io::Error::new(
            io::ErrorKind::FileTooLarge,
            format!(
                "a line of more than {limit} bytes, past the limit of {} a line of a {what} \
                 may have",
                show_limit(limit)
            ),
        ));
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_read_up_to_its_limit_and_refused_past_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.toml");
        std::fs::write(&path, "abcd").unwrap();
        assert_eq!(read_text(&path, 4, "test file").unwrap(), "abcd");
        let e = read_text(&path, 3, "test file").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::FileTooLarge);
        assert_eq!(
            e.to_string(),
            "4 bytes, past the limit of 3 bytes a test file may have"
        );
    }

    #[test]
    fn a_device_is_read_to_its_limit_plus_one_byte() {
        // /dev/zero has no size and no end: the read stops at limit + 1 bytes.
        let e = read_text(Path::new("/dev/zero"), TOML_LIMIT, "scenario file").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::FileTooLarge);
        assert!(
            e.to_string().starts_with(&format!(
                "more than {TOML_LIMIT} bytes, past the limit of 16 MiB"
            )),
            "{e}"
        );
    }

    #[test]
    fn a_line_past_the_limit_is_refused_and_shorter_ones_read() {
        let text = "ab\nabcdef\n";
        let mut r = io::BufReader::new(text.as_bytes());
        let mut line = String::new();
        assert_eq!(read_line_limited(&mut r, &mut line, 4, "log").unwrap(), 3);
        assert_eq!(line, "ab\n");
        let e = read_line_limited(&mut r, &mut line, 4, "log").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::FileTooLarge);
    }
}
