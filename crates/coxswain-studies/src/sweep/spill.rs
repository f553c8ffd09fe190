//! Bounded-memory statistics for sweeps of any size: the metric values are spilled, one
//! column file per metric (each run's value for every variant, `f64`, `NaN` where undefined),
//! and read back one metric at a time; order statistics (medians, quantiles) are exact,
//! found by sorting in memory up to [`IN_MEMORY`] values and otherwise by radix selection
//! over repeated passes ([`order_statistics`]), whose memory does not depend on the count.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// The most values sorted in memory (8 MiB); more are selected in passes over the column.
pub const IN_MEMORY: usize = 1 << 20;

/// A column of `f64`, appended in run order and read back in passes: in memory for small
/// sweeps, or in a temporary file of the output directory (removed when dropped).
pub enum Column {
    /// Values in memory.
    Memory(Vec<f64>),
    /// A temporary file and its writer.
    File {
        /// The temporary file.
        path: PathBuf,
        /// Its writer (until the first pass).
        writer: Option<BufWriter<File>>,
    },
}

impl Column {
    /// A column in a temporary file `.NAME.PID.START.tmp` in `dir`.
    pub fn in_dir(dir: &Path, name: &str) -> std::io::Result<Self> {
        crate::stale::clean_once(dir);
        let path = dir.join(crate::stale::temp_name(name));
        let writer = BufWriter::with_capacity(1 << 16, File::create(&path)?);
        Ok(Self::File {
            path,
            writer: Some(writer),
        })
    }

    /// Appends one value.
    pub fn push(&mut self, x: f64) -> std::io::Result<()> {
        match self {
            Self::Memory(v) => {
                v.push(x);
                Ok(())
            }
            Self::File { writer, .. } => match writer {
                Some(w) => w.write_all(&x.to_le_bytes()),
                None => Err(std::io::Error::other("column already read")),
            },
        }
    }

    /// Calls `f` on every value in order (one pass).
    pub fn for_each(&mut self, mut f: impl FnMut(f64)) -> std::io::Result<()> {
        match self {
            Self::Memory(v) => {
                v.iter().for_each(|&x| f(x));
                Ok(())
            }
            Self::File { path, writer } => {
                if let Some(mut w) = writer.take() {
                    w.flush()?;
                }
                let mut r = BufReader::with_capacity(1 << 16, File::open(&*path)?);
                let mut buf = [0u8; 8];
                loop {
                    match r.read_exact(&mut buf) {
                        Ok(()) => f(f64::from_le_bytes(buf)),
                        Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return Ok(()),
                        Err(e) => return Err(e),
                    }
                }
            }
        }
    }
}

impl Drop for Column {
    fn drop(&mut self) {
        if let Self::File { path, writer } = self {
            drop(writer.take());
            let _ = std::fs::remove_file(&*path);
        }
    }
}

/// A key whose unsigned order is `f64::total_cmp`'s.
fn key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | 1 << 63 }
}

/// The inverse of [`key`].
fn from_key(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// The values at `ranks` (0-based, in ascending `total_cmp` order) of the `n` values that
/// `pass` yields (each call must yield the same values). Up to [`IN_MEMORY`] values are
/// gathered and sorted; more are found by radix selection, 16 bits of the key per pass plus
/// a last pass that sorts the at most [`IN_MEMORY`] values left in each rank's bucket, with
/// one 65 536-bucket histogram per rank: memory independent of `n`.
pub fn order_statistics(
    n: usize,
    ranks: &[usize],
    limit: usize,
    mut pass: impl FnMut(&mut dyn FnMut(f64)) -> std::io::Result<()>,
) -> std::io::Result<Vec<f64>> {
    if n <= limit {
        let mut all = Vec::with_capacity(n);
        pass(&mut |x| all.push(x))?;
        all.sort_by(f64::total_cmp);
        return Ok(ranks.iter().map(|&r| all[r]).collect());
    }
    // Per rank: the key prefix found so far, its length in bits, the rank within it, and the
    // number of values sharing the prefix.
    let mut state: Vec<(u64, u32, usize, usize)> = ranks.iter().map(|&r| (0, 0, r, n)).collect();
    let mut hist = vec![0usize; ranks.len() << 16];
    while state.iter().any(|s| s.1 < 64 && s.3 > limit) {
        hist.iter_mut().for_each(|h| *h = 0);
        pass(&mut |x| {
            let k = key(x);
            for (i, &(prefix, bits, _, count)) in state.iter().enumerate() {
                if bits < 64 && count > limit && (bits == 0 || k >> (64 - bits) == prefix) {
                    let digit = ((k << bits) >> 48) as usize;
                    hist[(i << 16) | digit] += 1;
                }
            }
        })?;
        for (i, s) in state.iter_mut().enumerate() {
            if s.1 >= 64 || s.3 <= limit {
                continue;
            }
            let h = &hist[i << 16..(i + 1) << 16];
            let mut before = 0;
            for (digit, &c) in h.iter().enumerate() {
                if s.2 < before + c {
                    s.0 = (s.0 << 16) | digit as u64;
                    s.1 += 16;
                    s.2 -= before;
                    s.3 = c;
                    break;
                }
                before += c;
            }
        }
    }
    let mut out = vec![0.0; ranks.len()];
    let mut buckets: Vec<Vec<f64>> = vec![Vec::new(); ranks.len()];
    let open: Vec<usize> = (0..ranks.len()).filter(|&i| state[i].1 < 64).collect();
    for (i, s) in state.iter().enumerate() {
        if s.1 >= 64 {
            out[i] = from_key(s.0);
        }
    }
    if !open.is_empty() {
        pass(&mut |x| {
            let k = key(x);
            for &i in &open {
                let (prefix, bits, _, _) = state[i];
                if bits == 0 || k >> (64 - bits) == prefix {
                    buckets[i].push(x);
                }
            }
        })?;
        for &i in &open {
            buckets[i].sort_by(f64::total_cmp);
            out[i] = buckets[i][state[i].2];
        }
    }
    Ok(out)
}

/// The two order statistics (0-based ranks) the `p` quantile of `n` values interpolates
/// between (type 7: linear between order statistics, as `stats::quantile`).
pub fn quantile_ranks(n: usize, p: f64) -> (usize, usize) {
    let lo = ((n - 1) as f64 * p).floor() as usize;
    (lo, (lo + 1).min(n - 1))
}

/// The `p` quantile of `n` values from its two order statistics ([`quantile_ranks`]).
pub fn quantile_of(n: usize, p: f64, lo_value: f64, hi_value: f64) -> f64 {
    let h = (n - 1) as f64 * p;
    lo_value + (h - h.floor()) * (hi_value - lo_value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_order_as_total_cmp() {
        let xs = [
            -f64::INFINITY,
            -1e300,
            -1.5,
            -0.0,
            0.0,
            1e-310,
            2.0,
            f64::MAX,
        ];
        for w in xs.windows(2) {
            assert!(key(w[0]) < key(w[1]), "{} < {}", w[0], w[1]);
        }
        for x in xs {
            assert_eq!(from_key(key(x)).to_bits(), x.to_bits());
        }
    }

    #[test]
    fn selection_equals_sorting() {
        // A deterministic spread of values with ties and both signs (an LCG).
        let mut state = 12345u64;
        let values: Vec<f64> = (0..5000)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                let m = (state >> 40) as f64 / (1u64 << 24) as f64 - 0.3;
                if state.is_multiple_of(7) {
                    0.25
                } else {
                    m * 1e3
                }
            })
            .collect();
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        let ranks = [0, 1, 249, 250, 2499, 2500, 4749, 4998, 4999];
        for limit in [1, 10, 100, 10_000] {
            let got = order_statistics(values.len(), &ranks, limit, |f| {
                values.iter().for_each(|&x| f(x));
                Ok(())
            })
            .unwrap();
            let want: Vec<f64> = ranks.iter().map(|&r| sorted[r]).collect();
            assert_eq!(got, want, "limit {limit}");
        }
    }

    #[test]
    fn a_file_column_reads_back_and_is_removed() {
        let dir = tempfile::tempdir().unwrap();
        let mut c = Column::in_dir(dir.path(), "col").unwrap();
        for x in [1.0, f64::NAN, -2.5] {
            c.push(x).unwrap();
        }
        let mut back = Vec::new();
        c.for_each(|x| back.push(x)).unwrap();
        assert_eq!(back.len(), 3);
        assert!(back[0] == 1.0 && back[1].is_nan() && back[2] == -2.5);
        drop(c);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
