//! Output files: the `timeseries.csv` writer, `summary.json`, and atomic placement
//! (write to a temporary file in the target directory, rename into place when complete).

use std::fs::File;
use std::io::{self, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, SyncSender, TrySendError};
use std::thread::JoinHandle;

use anyhow::Context;
use coxswain::log::LogSchema;
use coxswain::sim::{StepObserver, StepRecord};
use serde_json::{Value, json};

use crate::rows::RowObserver;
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

    /// Moves the finished file into place: removes an existing file of the target's name,
    /// then renames the temporary file to it.
    ///
    /// Removing first matters for speed: ext4 (with its default `auto_da_alloc`) writes a
    /// file's data out before a rename that replaces another file completes, which costs
    /// milliseconds for a time series; a rename onto a free name does not wait. Between the
    /// two calls no file stands under the target name, but never a half-written one.
    pub fn commit(mut self) -> anyhow::Result<()> {
        match std::fs::remove_file(&self.target) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => {
                return Err(e).with_context(|| format!("cannot replace {}", self.target.display()));
            }
        }
        std::fs::rename(&self.temporary, &self.target).with_context(|| {
            format!(
                "cannot move {} to {}",
                self.temporary.display(),
                self.target.display()
            )
        })?;
        self.committed = true;
        crate::stop::record_kept(&self.target);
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

/// Writes `bytes` to `path` atomically, its data forced to disk (`fdatasync`) before the
/// rename: for the outputs that a journal's removal relies on (a sweep's, a merge's, a tune's
/// final files) and the figures and reports that are written once.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_file(path, bytes, true)
}

/// Writes `bytes` to `path` atomically (never seen half-written, none left behind by an
/// interruption) without forcing it to disk: `coxswain run`'s `summary.json`, which sits
/// beside a `timeseries.csv` that is not forced to disk either (a rename onto a free name does
/// not wait for it, [`PendingFile::commit`]). A run is recomputed, not resumed, so nothing
/// relies on either surviving a power loss, and forcing the small file alone bought no
/// consistency: it cost some 0.6 ms of a run's process (docs/performance.md, "The command line's step and process").
pub fn write_atomic_unsynced(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_file(path, bytes, false)
}

fn write_file(path: &Path, bytes: &[u8], sync: bool) -> anyhow::Result<()> {
    let (pending, mut file) = PendingFile::create(path)?;
    file.write_all(bytes)
        .and_then(|_| if sync { file.sync_data() } else { Ok(()) })
        .with_context(|| format!("cannot write {}", path.display()))?;
    drop(file);
    pending.commit()
}

/// How many bytes [`CsvWriter`] gathers before it writes them to its sink.
const CSV_CHUNK: usize = 1 << 16;

/// Streams steps as CSV rows (the header and values of a [`LogSchema`], shortest round-trip
/// floats), on the simulation's thread. Rows are formatted into one chunk buffer that goes to
/// the sink in 64 KiB writes, so the sink needs no buffering of its own. `coxswain run` uses
/// [`ThreadedCsvWriter`], which writes the same bytes from a thread of its own.
pub struct CsvWriter<W: Write> {
    out: W,
    schema: LogSchema,
    chunk: Vec<u8>,
    row: Vec<f64>,
    buffer: zmij::Buffer,
    error: Option<io::Error>,
}

impl<W: Write> CsvWriter<W> {
    /// A writer of the columns of `schema` that has written the header.
    pub fn new(out: W, schema: LogSchema) -> io::Result<Self> {
        let mut chunk = Vec::with_capacity(CSV_CHUNK + 4096);
        chunk.extend_from_slice(schema.names().collect::<Vec<_>>().join(",").as_bytes());
        chunk.push(b'\n');
        Ok(Self {
            out,
            row: Vec::with_capacity(schema.len()),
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
        self.out.write_all(&self.chunk)?;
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

/// Appends one CSV row of `values` (as [`push_float`] writes each, comma-separated, with a
/// newline) to `text`.
#[inline]
fn push_row(text: &mut Vec<u8>, buffer: &mut zmij::Buffer, values: &[f64]) {
    for (i, &v) in values.iter().enumerate() {
        if i > 0 {
            text.push(b',');
        }
        if v.is_finite() {
            let s = buffer.format_finite(v);
            text.extend_from_slice(s.strip_suffix(".0").unwrap_or(s).as_bytes());
        }
    }
    text.push(b'\n');
}

impl<W: Write> StepObserver for CsvWriter<W> {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.row.clear();
        self.row.extend(self.schema.values(record));
        push_row(&mut self.chunk, &mut self.buffer, &self.row);
        if self.chunk.len() < CSV_CHUNK {
            return ControlFlow::Continue(());
        }
        let written = self.out.write_all(&self.chunk);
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

/// Rows per chunk of values that [`ThreadedCsvWriter`] hands to its writer thread.
const ROWS_PER_CHUNK: usize = 256;

/// Chunks that may wait for the writer thread; beyond, the simulation formats a chunk itself.
const CHUNKS_IN_FLIGHT: usize = 4;

/// A chunk on its way to the writer thread and back: raw values (whole rows, in row order), or
/// rows the simulation thread formatted itself while the writer was behind.
enum Chunk {
    Values(Vec<f64>),
    Text(Vec<u8>),
}

/// [`CsvWriter`]'s rows, formatted and written on a writer thread of their own, so that the
/// simulation spends on each kept row only the copy of its values.
///
/// The simulation thread gathers the values of 256 rows in a chunk and sends it through a
/// bounded channel; the writer thread formats each chunk's rows (exactly as [`CsvWriter`]
/// does) into a 64 KiB text buffer, writes it to the sink, and sends the chunk back for
/// reuse, so that a run allocates a handful of chunks, whatever its length. When four chunks
/// already wait, the simulation thread formats the next chunk itself and sends the text
/// instead, so the two threads share the formatting when it is the slower part. Either way
/// the sink receives the rows in order, byte for byte what [`CsvWriter`] writes.
///
/// A write error stops the writer thread; the next send then fails, the observer stops the
/// run, and [`ThreadedCsvWriter::finish`] returns the error. Dropped without `finish`, the
/// writer stops and its thread is joined.
pub struct ThreadedCsvWriter<W: Write + Send + 'static> {
    schema: LogSchema,
    values: Vec<f64>,
    chunk_len: usize,
    spare_text: Vec<u8>,
    full: Option<SyncSender<Chunk>>,
    empty: Receiver<Chunk>,
    worker: Option<JoinHandle<io::Result<W>>>,
    buffer: zmij::Buffer,
}

impl<W: Write + Send + 'static> ThreadedCsvWriter<W> {
    /// A writer of the columns of `schema` to `out`, whose thread has started with the header.
    pub fn new(out: W, schema: LogSchema) -> io::Result<Self> {
        Self::with_bounds(out, schema, ROWS_PER_CHUNK, CHUNKS_IN_FLIGHT)
    }

    /// [`ThreadedCsvWriter::new`] with `rows` rows per chunk and at most `in_flight` chunks
    /// waiting (0: the writer takes a chunk only when it is idle).
    fn with_bounds(out: W, schema: LogSchema, rows: usize, in_flight: usize) -> io::Result<Self> {
        let columns = schema.len();
        let chunk_len = rows.max(1) * columns;
        let header = schema.names().collect::<Vec<_>>().join(",");
        let (full, chunks) = mpsc::sync_channel::<Chunk>(in_flight);
        let (recycle, empty) = mpsc::channel::<Chunk>();
        let worker = std::thread::Builder::new()
            .name("csv writer".into())
            .spawn(move || write_chunks(out, &header, columns, &chunks, &recycle))?;
        Ok(Self {
            schema,
            values: Vec::with_capacity(chunk_len),
            chunk_len,
            spare_text: Vec::new(),
            full: Some(full),
            empty,
            worker: Some(worker),
            buffer: zmij::Buffer::new(),
        })
    }

    /// Sends the gathered values; `false` when the writer thread has stopped (a write error).
    fn send_chunk(&mut self) -> bool {
        let Some(full) = &self.full else {
            return false;
        };
        let mut values = match full.try_send(Chunk::Values(std::mem::take(&mut self.values))) {
            Ok(()) => {
                self.values = self.fresh_values();
                return true;
            }
            Err(TrySendError::Disconnected(_)) => return false,
            Err(TrySendError::Full(Chunk::Values(values))) => values,
            Err(TrySendError::Full(Chunk::Text(_))) => unreachable!("values were sent"),
        };
        // The writer is behind: format this chunk here, then wait for room.
        let mut text = std::mem::take(&mut self.spare_text);
        text.clear();
        for row in values.chunks_exact(self.schema.len()) {
            push_row(&mut text, &mut self.buffer, row);
        }
        values.clear();
        self.values = values;
        full.send(Chunk::Text(text)).is_ok()
    }

    /// An empty values chunk: one the writer has sent back, or a new one (a few per run, as
    /// many as can be in flight).
    fn fresh_values(&mut self) -> Vec<f64> {
        while let Ok(chunk) = self.empty.try_recv() {
            match chunk {
                Chunk::Values(mut values) => {
                    values.clear();
                    return values;
                }
                Chunk::Text(text) => self.spare_text = text,
            }
        }
        Vec::with_capacity(self.chunk_len)
    }

    /// Sends what is gathered, waits for the writer thread, and returns the flushed sink, or
    /// the first write error.
    pub fn finish(mut self) -> io::Result<W> {
        let sent = self.values.is_empty() || self.send_chunk();
        self.full = None;
        let worker = self.worker.take().expect("finish runs once");
        let result = worker
            .join()
            .unwrap_or_else(|_| Err(io::Error::other("the CSV writer thread panicked")));
        match result {
            Ok(_) if !sent => Err(io::Error::other("the CSV writer thread stopped early")),
            result => result,
        }
    }
}

impl<W: Write + Send + 'static> Drop for ThreadedCsvWriter<W> {
    fn drop(&mut self) {
        self.full = None;
        if let Some(worker) = self.worker.take() {
            let _ = worker.join();
        }
    }
}

/// The writer thread: the header, then every chunk's rows in order, in writes of about
/// [`CSV_CHUNK`] bytes, each chunk sent back once used; returns the flushed sink or the first
/// write error.
fn write_chunks<W: Write>(
    mut out: W,
    header: &str,
    columns: usize,
    chunks: &Receiver<Chunk>,
    recycle: &mpsc::Sender<Chunk>,
) -> io::Result<W> {
    let mut text = Vec::with_capacity(CSV_CHUNK + 4096);
    text.extend_from_slice(header.as_bytes());
    text.push(b'\n');
    let mut buffer = zmij::Buffer::new();
    for chunk in chunks {
        match &chunk {
            Chunk::Values(values) => {
                for row in values.chunks_exact(columns) {
                    push_row(&mut text, &mut buffer, row);
                    if text.len() >= CSV_CHUNK {
                        out.write_all(&text)?;
                        text.clear();
                    }
                }
            }
            Chunk::Text(formatted) => {
                out.write_all(&text)?;
                text.clear();
                out.write_all(formatted)?;
            }
        }
        // Once the simulation has finished nobody takes chunks back: they are dropped.
        let _ = recycle.send(chunk);
    }
    out.write_all(&text)?;
    out.flush()?;
    Ok(out)
}

impl<W: Write + Send + 'static> ThreadedCsvWriter<W> {
    /// Sends the chunk once it is full; `Break` when the writer thread has stopped.
    #[inline]
    fn row_added(&mut self) -> ControlFlow<()> {
        if self.values.len() < self.chunk_len || self.send_chunk() {
            ControlFlow::Continue(())
        } else {
            ControlFlow::Break(())
        }
    }
}

impl<W: Write + Send + 'static> StepObserver for ThreadedCsvWriter<W> {
    #[inline]
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.values.extend(self.schema.values(record));
        self.row_added()
    }
}

/// The CSV writer as its run's source of rows: each kept step's row is computed once, into
/// the CSV's chunk, and handed from there to `rows` (a recording) before the chunk may go to
/// the writer thread. Without row observers (`()`) it is the CSV writer alone, step for step.
pub struct CsvRows<W: Write + Send + 'static, R> {
    /// The CSV writer.
    pub csv: ThreadedCsvWriter<W>,
    /// The row observers.
    pub rows: R,
}

impl<W: Write + Send + 'static, R: RowObserver> StepObserver for CsvRows<W, R> {
    #[inline]
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        let csv = &mut self.csv;
        let start = csv.values.len();
        csv.values.extend(csv.schema.values(record));
        self.rows.observe_row(record, &csv.values[start..])?;
        csv.row_added()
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
    if outcome.metrics.follows_route() {
        let legs = outcome.leg_times.iter().map(|t| json_number(Some(*t)));
        m.insert(
            coxswain::metrics::LEG_TIMES_METRIC.0.to_owned(),
            Value::Array(legs.collect()),
        );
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
pub type FileCsv = ThreadedCsvWriter<File>;

/// Opens `path` for a CSV time series of the columns of `schema`, under a temporary name until
/// committed.
pub fn open_csv(path: &Path, schema: LogSchema) -> anyhow::Result<(PendingFile, FileCsv)> {
    let (pending, file) = PendingFile::create(path)?;
    let writer = ThreadedCsvWriter::new(file, schema)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok((pending, writer))
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain::control::ControlOutput;
    use coxswain::control::ftordcl::CHANNELS;
    use coxswain::guidance::TrackingError;
    use coxswain::reference::ReferenceSample;
    use coxswain::vessel::VesselState;

    /// Steps whose values take every form the formatter writes: integers (`12000`),
    /// fractions, tiny and huge magnitudes (`1e-7`, `3.5e+21`), negative zero and, in one
    /// diagnostic, a non-finite value (an empty field).
    fn feed(observer: &mut impl StepObserver, steps: usize) -> ControlFlow<()> {
        let mut diagnostics = vec![0.0; CHANNELS.len()];
        for k in 0..steps {
            let x = k as f64;
            let state = VesselState {
                x: 0.01 * x,
                y: -(x * 1e-7),
                phi: (0.37 * x).sin(),
                u: 12000.0,
                v: -0.0,
                r: 3.5e21 * x,
            };
            for (i, d) in diagnostics.iter_mut().enumerate() {
                *d = (x + i as f64).sqrt() * 1e-3;
            }
            diagnostics[2] = if k % 97 == 5 { f64::NAN } else { x };
            let record = StepRecord {
                k,
                t: 0.01 * x,
                state,
                reference: ReferenceSample {
                    x_d: x.cos(),
                    ..ReferenceSample::default()
                },
                tracking: TrackingError {
                    z_e: 1.0 / (x + 3.0),
                    ..TrackingError::default()
                },
                output: ControlOutput {
                    tau_u: -2.5e5 * x,
                    tau_r: 1e9 / (x + 1.0),
                    estimate: Some([x, -x]),
                },
                lumped: [0.1 * x, 7.0],
                diagnostics: &diagnostics,
                actuator: None,
                measured: None,
                navigation: None,
                sea: None,
                path: None,
                thrusters: None,
            };
            observer.observe(&record)?;
        }
        ControlFlow::Continue(())
    }

    fn schema() -> LogSchema {
        LogSchema::new(CHANNELS, true)
    }

    /// Every row, back to back, as bits (a non-finite value compares by its bits): handed to
    /// it as a row observer, or computed from the schema as a step observer.
    #[derive(Default)]
    struct Rows(Vec<u64>);

    impl RowObserver for Rows {
        fn observe_row(&mut self, _: &StepRecord<'_>, row: &[f64]) -> ControlFlow<()> {
            self.0.extend(row.iter().map(|v| v.to_bits()));
            ControlFlow::Continue(())
        }
    }

    impl StepObserver for Rows {
        fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
            self.0.extend(schema().values(record).map(f64::to_bits));
            ControlFlow::Continue(())
        }
    }

    fn written_in_thread(steps: usize, rows: usize, in_flight: usize) -> Vec<u8> {
        let mut csv = ThreadedCsvWriter::with_bounds(Vec::new(), schema(), rows, in_flight)
            .expect("a writer thread");
        assert!(feed(&mut csv, steps).is_continue());
        csv.finish().expect("written to memory")
    }

    /// The threaded writer writes the bytes of the in-line writer: with the default chunks,
    /// with chunks of a few rows (a partial last chunk), and with no room in the channel, so
    /// that the simulation thread formats whichever chunks the writer is not ready for.
    #[test]
    fn threaded_writer_writes_the_bytes_of_the_inline_writer() {
        let steps = 3_001;
        let mut inline = CsvWriter::new(Vec::new(), schema()).expect("a writer");
        assert!(feed(&mut inline, steps).is_continue());
        let want = inline.finish().expect("written to memory");
        let text = String::from_utf8(want.clone()).expect("UTF-8");
        assert_eq!(text.lines().count(), 1 + steps);
        assert!(text.contains(",12000,") && text.contains(",-0,") && text.contains(",3.5e+21,"));
        assert!(
            text.contains(",,"),
            "the non-finite value leaves its field empty"
        );
        for (rows, in_flight) in [(ROWS_PER_CHUNK, CHUNKS_IN_FLIGHT), (7, 2), (3, 0), (1, 0)] {
            let got = written_in_thread(steps, rows, in_flight);
            assert!(got == want, "{rows} rows per chunk, {in_flight} in flight");
        }
        // As its run's source of rows (the form `run` uses with a recording), the writer
        // writes the same bytes, and hands on every row as the schema computes it.
        let mut both = CsvRows {
            csv: ThreadedCsvWriter::new(Vec::new(), schema()).expect("a writer thread"),
            rows: Rows::default(),
        };
        assert!(feed(&mut both, steps).is_continue());
        assert!(both.csv.finish().expect("written to memory") == want);
        let mut computed = Rows::default();
        assert!(feed(&mut computed, steps).is_continue());
        assert_eq!(both.rows.0.len(), steps * schema().len());
        assert!(
            both.rows.0 == computed.0,
            "the rows as computed, bit for bit"
        );
        let header = text.lines().next().expect("a header");
        assert_eq!(
            written_in_thread(0, 5, 1),
            format!("{header}\n").into_bytes()
        );
    }

    /// A sink that fails once it has taken `limit` bytes.
    #[derive(Debug)]
    struct FailingSink {
        taken: usize,
        limit: usize,
    }

    impl Write for FailingSink {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.taken + buf.len() > self.limit {
                return Err(io::Error::new(io::ErrorKind::StorageFull, "disk full"));
            }
            self.taken += buf.len();
            Ok(buf.len())
        }

        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    /// A write error stops the run (the observer breaks) and `finish` returns that error; a
    /// writer dropped without `finish` joins its thread.
    #[test]
    fn threaded_writer_stops_the_run_on_a_write_error() {
        let sink = FailingSink {
            taken: 0,
            limit: 200_000,
        };
        let mut csv = ThreadedCsvWriter::with_bounds(sink, schema(), 16, 1).expect("a thread");
        // 200 kB is about 400 rows: the run stops long before 100,000 steps.
        assert!(feed(&mut csv, 100_000).is_break());
        let err = csv.finish().expect_err("the disk is full");
        assert_eq!(err.kind(), io::ErrorKind::StorageFull, "{err}");
        let mut dropped = ThreadedCsvWriter::new(Vec::new(), schema()).expect("a thread");
        assert!(feed(&mut dropped, 1_000).is_continue());
        drop(dropped);
    }

    /// Committing replaces an existing file (removed first, then the rename) and leaves no
    /// temporary file; a pending file dropped uncommitted leaves the old file as it was.
    #[test]
    fn commit_replaces_an_existing_file() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join("timeseries.csv");
        write_atomic(&path, b"old\n").expect("written");
        let (pending, mut file) = PendingFile::create(&path).expect("created");
        file.write_all(b"new\n").expect("written");
        drop(file);
        pending.commit().expect("committed");
        assert_eq!(std::fs::read(&path).expect("read"), b"new\n");
        let (pending, mut file) = PendingFile::create(&path).expect("created");
        file.write_all(b"half").expect("written");
        drop((pending, file));
        assert_eq!(std::fs::read(&path).expect("read"), b"new\n");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("listed")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, ["timeseries.csv"]);
    }
}
