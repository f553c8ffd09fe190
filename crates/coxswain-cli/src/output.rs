//! Output files: the `timeseries.csv` writer, `summary.json`, and atomic placement
//! (write to a temporary file in the target directory, rename into place when complete).

use std::fs::File;
use std::io::{self, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use anyhow::Context;
use coxswain::log::LogSchema;
use coxswain::sim::{StepObserver, StepRecord};
use serde_json::{Value, json};

use crate::runner::RunOutcome;

/// A file being written under a temporary name next to its final path. Dropped without
/// [`PendingFile::commit`], the temporary file is removed, so no half-written file ever
/// stands under the final name.
#[derive(Debug)]
pub struct PendingFile {
    temporary: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl PendingFile {
    /// Starts writing `target` (its directory must exist).
    pub fn create(target: &Path) -> anyhow::Result<(Self, File)> {
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "output".into());
        if let Some(dir) = target.parent() {
            crate::stale::clean_once(dir);
        }
        let temporary = target.with_file_name(crate::stale::temp_name(&name));
        let file = File::create(&temporary)
            .with_context(|| format!("cannot create {}", temporary.display()))?;
        Ok((
            Self {
                temporary,
                target: target.to_path_buf(),
                committed: false,
            },
            file,
        ))
    }

    /// Renames the finished file into place.
    pub fn commit(mut self) -> anyhow::Result<()> {
        std::fs::rename(&self.temporary, &self.target).with_context(|| {
            format!(
                "cannot move {} to {}",
                self.temporary.display(),
                self.target.display()
            )
        })?;
        self.committed = true;
        crate::signals::record_kept(&self.target);
        Ok(())
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let (pending, mut file) = PendingFile::create(path)?;
    file.write_all(bytes)
        .and_then(|_| file.sync_data())
        .with_context(|| format!("cannot write {}", path.display()))?;
    drop(file);
    pending.commit()
}

/// How many bytes [`CsvWriter`] gathers before it writes them to its sink.
const CSV_CHUNK: usize = 1 << 16;

/// Streams steps as CSV rows (the header and values of a [`LogSchema`], shortest round-trip
/// floats). Rows are
/// formatted straight into one chunk buffer that goes to the sink in 64 KiB writes, so the
/// sink needs no buffering of its own.
pub struct CsvWriter<W: Write> {
    out: W,
    schema: LogSchema,
    chunk: String,
    buffer: zmij::Buffer,
    error: Option<io::Error>,
}

impl<W: Write> CsvWriter<W> {
    /// A writer of the columns of `schema` that has written the header.
    pub fn new(out: W, schema: LogSchema) -> io::Result<Self> {
        let mut chunk = String::with_capacity(CSV_CHUNK + 4096);
        chunk.push_str(&schema.names().collect::<Vec<_>>().join(","));
        chunk.push('\n');
        Ok(Self {
            out,
            schema,
            chunk,
            buffer: zmij::Buffer::new(),
            error: None,
        })
    }

    /// Writes what is gathered, flushes and returns the sink, or the first write error.
    pub fn finish(mut self) -> io::Result<W> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.write_all(self.chunk.as_bytes())?;
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Appends `value` in its shortest round-trip form (`12000`, `0.01`, `1e-7`). A non-finite
/// value (never a logged one: the simulator stops first) leaves the field empty, never `NaN`.
pub fn push_float(line: &mut String, buffer: &mut zmij::Buffer, value: f64) {
    if value.is_finite() {
        let s = buffer.format_finite(value);
        line.push_str(s.strip_suffix(".0").unwrap_or(s));
    }
}

impl<W: Write> StepObserver for CsvWriter<W> {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        for (i, v) in self.schema.values(record).enumerate() {
            if i > 0 {
                self.chunk.push(',');
            }
            push_float(&mut self.chunk, &mut self.buffer, v);
        }
        self.chunk.push('\n');
        if self.chunk.len() < CSV_CHUNK {
            return ControlFlow::Continue(());
        }
        let written = self.out.write_all(self.chunk.as_bytes());
        self.chunk.clear();
        match written {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                self.error = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

/// A number for tables and terminals: four significant digits, scientific notation outside
/// [10⁻³, 10⁵), "–" when undefined.
pub fn format_significant(x: Option<f64>) -> String {
    match x {
        None => "–".into(),
        Some(0.0) => "0".into(),
        Some(x) if (1e-3..1e5).contains(&x.abs()) => {
            let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
            format!("{x:.digits$}")
        }
        Some(x) => format!("{x:.3e}"),
    }
}

/// A JSON number, or null when undefined or non-finite.
pub fn json_number(v: Option<f64>) -> Value {
    match v {
        Some(x) if x.is_finite() => json!(x),
        _ => Value::Null,
    }
}

/// The `metrics` object of `summary.json`.
pub fn metrics_json(outcome: &RunOutcome) -> Value {
    let mut m = serde_json::Map::new();
    for (key, value) in outcome.metrics.reported() {
        m.insert(key.to_string(), json_number(value));
    }
    Value::Object(m)
}

/// The keys of a run's `summary.json`, with their meaning (docs/outputs.md is generated from
/// this list; a test checks [`summary_json`] writes exactly these, plus one `max_<channel>`
/// per watched channel).
pub const SUMMARY_KEYS: [(&str, &str); 12] = [
    ("scenario", "the scenario's name"),
    ("controller", "the scheme (or the caller's controller name)"),
    ("status", "`completed` or `failed`"),
    (
        "error",
        "the fault's message (time, quantity, state), or null",
    ),
    (
        "steps",
        "steps simulated: the last good step's index k (N for a completed run)",
    ),
    ("metrics", "the metrics below, null when undefined"),
    (
        "rows",
        "data rows in timeseries.csv: k = 0, K, 2K, … <= steps with --log-every K (steps + 1 without it)",
    ),
    ("duration", "the scenario's duration (s)"),
    ("step", "the step h (s)"),
    ("last_state", "t, x, y, phi, u, v, r of the last good step"),
    ("warnings", "the run's warnings, one string each"),
    ("coxswain_version", "the version that wrote the file"),
];

/// The whole `summary.json` of a run.
pub fn summary_json(outcome: &RunOutcome, duration: f64, step: f64) -> Value {
    let last_state = outcome.last.map(
        |(t, s)| json!({"t": t, "x": s.x, "y": s.y, "phi": s.phi, "u": s.u, "v": s.v, "r": s.r}),
    );
    let mut summary = json!({
        "scenario": outcome.scenario,
        "controller": outcome.scheme,
        "status": outcome.status(),
        "error": outcome.error.as_ref().map(|e| e.to_string()),
        "steps": outcome.steps,
        "metrics": metrics_json(outcome),
        "rows": outcome.rows,
        "duration": duration,
        "step": step,
        "last_state": last_state,
        "warnings": outcome.warnings(),
        "coxswain_version": env!("CARGO_PKG_VERSION"),
    });
    // The largest value of each watched controller channel (FT-ORDCL:
    // `max_weight_update_stability`).
    if let Value::Object(map) = &mut summary {
        for m in &outcome.monitors {
            map.insert(format!("max_{}", m.name), json_number(Some(m.max)));
        }
    }
    summary
}

/// Pretty JSON with a trailing newline.
pub fn to_pretty(v: &Value) -> Vec<u8> {
    let mut s = serde_json::to_vec_pretty(v).expect("JSON values serialise");
    s.push(b'\n');
    s
}

/// A CSV writer over a pending file.
pub type FileCsv = CsvWriter<File>;

/// Opens `path` for a CSV time series of the columns of `schema`, under a temporary name until
/// committed.
pub fn open_csv(path: &Path, schema: LogSchema) -> anyhow::Result<(PendingFile, FileCsv)> {
    let (pending, file) = PendingFile::create(path)?;
    let writer =
        CsvWriter::new(file, schema).with_context(|| format!("cannot write {}", path.display()))?;
    Ok((pending, writer))
}
