//! The recording file: its path's rules, its channels, and its writer thread, which takes
//! the runs' encoded messages in batches and writes them into chunks as they come (bounded
//! memory: a few batches and one chunk at a time), under a temporary name renamed into place
//! when the recording is complete ([`PendingFile`]).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, Sender};
use std::thread::JoinHandle;

use anyhow::Context;
use coxswain::log::LogSchema;
use mcap::records::{MessageHeader, Metadata};
use mcap::{WriteOptions, Writer};

use super::cdr::{FRAME_TRANSFORM, FRAME_TRANSFORM_DEFINITION, log_definition};
use super::observer::{Batch, Channels, RunRecorder};
use super::scene::{SCENE_UPDATE, SCENE_UPDATE_SCHEMA};
use crate::failure::Failure;
use crate::output::PendingFile;
use crate::scenario::CheckedScenario;

/// The extension a recording's name must have (Foxglove and Lichtblick open files by it).
pub const EXTENSION: &str = "mcap";

/// Batches that may wait for the writer thread; beyond, a run waits for it.
const BATCHES_IN_FLIGHT: usize = 4;

/// How bad-input messages name the recording's arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordNames {
    /// The recording's path (`--record`).
    pub record: &'static str,
    /// What replaces an existing file (`--force`).
    pub force: &'static str,
}

impl RecordNames {
    /// The command line's flags.
    pub const CLI: Self = Self {
        record: "--record",
        force: "--force",
    };
}

/// Checks a recording's path before anything is written: a name ending in `.mcap`, in an
/// existing folder, not a directory, and not an existing file unless `force` (which
/// replaces it, atomically, when the recording is complete).
pub fn check_target(path: &Path, force: bool, names: RecordNames) -> Result<(), Failure> {
    let flag = names.record;
    let shown = path.display();
    if path.is_dir() {
        return Err(Failure::input(format!(
            "{flag} {shown}: is a directory; name a file ending in .{EXTENSION}"
        )));
    }
    if path.extension().and_then(|e| e.to_str()) != Some(EXTENSION) {
        return Err(Failure::input(format!(
            "{flag} {shown}: must end in .{EXTENSION} (Foxglove and Lichtblick open files by it)"
        )));
    }
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !folder.is_dir() {
        return Err(Failure::input(format!(
            "{flag} {shown}: the folder {} does not exist; create it first",
            folder.display()
        )));
    }
    if path.exists() && !force {
        return Err(Failure::input(format!(
            "{flag} {shown}: exists; pass {} to replace it",
            names.force
        )));
    }
    Ok(())
}

/// One run of a recording: its topics' prefix (empty for a single run, `/<label>` for each
/// run of a comparison), its scenario and its logged columns.
pub struct RunTopics<'a> {
    /// The label of a comparison's run (`None`: a single run, topics at the root).
    pub label: Option<&'a str>,
    /// The run's scenario.
    pub scenario: &'a CheckedScenario,
    /// The run's columns, as its `timeseries.csv` has them.
    pub schema: LogSchema,
    /// Every `log_every`-th step is recorded, as it is logged.
    pub log_every: usize,
}

/// A recording being written: every run's channels are declared, and its writer thread
/// waits for their messages. [`Recording::finish`] completes and places the file; dropped
/// without it, the temporary file is removed, and the writer thread ends once the runs'
/// recorders are dropped too (it is not waited for, so dropping never blocks).
pub struct Recording {
    path: PathBuf,
    pending: Option<PendingFile>,
    worker: Option<JoinHandle<anyhow::Result<BufWriter<File>>>>,
}

impl Recording {
    /// Starts the recording at `path` (checked by [`check_target`]) of `runs`, returning one
    /// step observer per run, in order.
    pub fn create(
        path: &Path,
        runs: Vec<RunTopics<'_>>,
    ) -> anyhow::Result<(Self, Vec<RunRecorder>)> {
        let (pending, file) = PendingFile::create(path)?;
        // No CRC of each chunk nor of the data section: the format makes both optional (a zero
        // says "not computed", and readers then skip the check), and computing them hashed
        // every message's bytes twice more on the writer thread. The summary's CRC stays.
        let options = WriteOptions::new()
            .calculate_chunk_crcs(false)
            .calculate_data_section_crc(false)
            .compression(None)
            .profile("")
            .library(concat!("coxswain ", env!("CARGO_PKG_VERSION")));
        let context = || format!("cannot write {}", path.display());
        let mut writer = Writer::with_options(BufWriter::with_capacity(1 << 16, file), options)
            .with_context(context)?;
        let pose = writer
            .add_schema(
                FRAME_TRANSFORM,
                "ros2msg",
                FRAME_TRANSFORM_DEFINITION.as_bytes(),
            )
            .with_context(context)?;
        let scene = writer
            .add_schema(SCENE_UPDATE, "jsonschema", SCENE_UPDATE_SCHEMA.as_bytes())
            .with_context(context)?;
        let (sender, batches) = mpsc::sync_channel::<Batch>(BATCHES_IN_FLIGHT);
        let mut recorders = Vec::with_capacity(runs.len());
        let mut returns = Vec::with_capacity(runs.len());
        let mut labels = Vec::new();
        for (i, run) in runs.into_iter().enumerate() {
            let prefix = run.label.map_or(String::new(), |l| format!("/{l}"));
            let log_name = match run.label {
                Some(_) => format!("coxswain_msgs/msg/Log{}", i + 1),
                None => "coxswain_msgs/msg/Log".to_owned(),
            };
            let log = writer
                .add_schema(&log_name, "ros2msg", log_definition(&run.schema).as_bytes())
                .with_context(context)?;
            let none = BTreeMap::new();
            let mut channel = |schema: u16, topic: &str, encoding: &str| {
                writer
                    .add_channel(schema, &format!("{prefix}/{topic}"), encoding, &none)
                    .with_context(context)
            };
            let channels = Channels {
                log: channel(log, "log", "cdr")?,
                pose: channel(pose, "pose", "cdr")?,
                hull: channel(scene, "hull", "json")?,
                reference: channel(scene, "reference", "json")?,
                track: channel(scene, "track", "json")?,
            };
            labels.push(run.label.unwrap_or(&run.scenario.name).to_owned());
            let (back, empty) = mpsc::channel::<Batch>();
            returns.push(back);
            recorders.push(RunRecorder::new(
                (sender.clone(), empty),
                channels,
                run.label,
                i,
                run.scenario,
                run.schema,
                run.log_every,
            ));
        }
        drop(sender);
        let metadata = Metadata {
            name: "coxswain".into(),
            metadata: BTreeMap::from([
                ("runs".to_owned(), labels.join(",")),
                (
                    "world_frame".to_owned(),
                    "world: x east, y north, z up".to_owned(),
                ),
            ]),
        };
        writer.write_metadata(&metadata).with_context(context)?;
        let shown = path.display().to_string();
        let worker = std::thread::Builder::new()
            .name("mcap writer".into())
            .spawn(move || write_batches(writer, &batches, &returns, &shown))
            .context("cannot start the recording's writer thread")?;
        Ok((
            Self {
                path: path.to_path_buf(),
                pending: Some(pending),
                worker: Some(worker),
            },
            recorders,
        ))
    }

    /// Waits for the writer thread (every run's recorder must have finished or been dropped),
    /// completes the file (its summary and index) and moves it into place.
    pub fn finish(mut self) -> anyhow::Result<()> {
        let worker = self.worker.take().expect("finish runs once");
        let out = worker
            .join()
            .map_err(|_| anyhow::anyhow!("the recording's writer thread panicked"))??;
        let file = out
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("cannot write {}", self.path.display()))?;
        drop(file);
        self.pending.take().expect("finish runs once").commit()
    }
}

/// The writer thread: every batch's messages in order, each batch sent back to its run's
/// recorder once written, then the file's summary.
fn write_batches(
    mut writer: Writer<BufWriter<File>>,
    batches: &Receiver<Batch>,
    returns: &[Sender<Batch>],
    path: &str,
) -> anyhow::Result<BufWriter<File>> {
    let context = || format!("cannot write {path}");
    for batch in batches {
        let mut start = 0;
        for m in &batch.index {
            let header = MessageHeader {
                channel_id: m.channel,
                sequence: m.sequence,
                log_time: m.time,
                publish_time: m.time,
            };
            writer
                .write_to_known_channel(&header, &batch.bytes[start..m.end])
                .with_context(context)?;
            start = m.end;
        }
        // A recorder that has finished takes no batch back: it is dropped.
        let _ = returns[batch.run].send(batch);
    }
    writer.finish().with_context(context)?;
    Ok(writer.into_inner())
}
