//! A run's recorder: the step observer that encodes each logged row as the run's messages
//! (its columns, its pose, the growing track; the hull and the reference path at the first
//! row) and hands them to the recording's writer thread in batches.

use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::sync::mpsc::{Receiver, SyncSender};

use coxswain::log::LogSchema;
use coxswain::reference::Reference;
use coxswain::sim::{StepObserver, StepRecord};

use super::cdr::{FrameTransforms, push_row};
use super::scene::{DEFAULT_HULL, Line, Style, WORLD, enu, hull_outline, push_line_entity, yaw};
use crate::rows::RowObserver;
use crate::scenario::CheckedScenario;

/// Bytes a batch gathers before it goes to the writer thread (a wake-up of the writer per
/// 256 KiB; the writer sends each batch back, so that a run allocates a few, however long).
const BATCH_BYTES: usize = 1 << 18;

/// Room past [`BATCH_BYTES`] for the messages of the row that fills a batch.
const BATCH_SLACK: usize = 1 << 14;

/// Simulated seconds between two points of the track (or every logged row, when the log is
/// sparser), and points per track segment: a segment, one entity of the `track` topic, is
/// published each second of simulated time.
const TRACK_PERIOD: f64 = 0.1;
const TRACK_POINTS_PER_SEGMENT: usize = 10;

/// The most points of the reference path's polyline (one per 0.1 s of the run below it).
const REFERENCE_POINTS: usize = 5000;

/// The colours of the runs' tracks (RGBA), in the runs' order, repeated past the last.
const TRACK_COLOURS: [[f64; 4]; 4] = [
    [0.90, 0.45, 0.05, 1.0],
    [0.10, 0.45, 0.85, 1.0],
    [0.15, 0.65, 0.25, 1.0],
    [0.75, 0.20, 0.55, 1.0],
];

/// One message in a batch: its channel, sequence number, time (ns) and where its bytes end.
#[derive(Debug, Clone, Copy)]
pub struct Indexed {
    /// The channel's id.
    pub channel: u16,
    /// Its sequence number on the channel (0, 1, …).
    pub sequence: u32,
    /// Its log and publish time: simulated time in ns.
    pub time: u64,
    /// The end of its bytes in [`Batch::bytes`] (each message starts where the last ended).
    pub end: usize,
}

/// Encoded messages on their way to the writer thread, and back to their run's recorder.
#[derive(Debug, Default)]
pub struct Batch {
    /// The run whose recorder filled it (its index in the recording).
    pub run: usize,
    /// The messages' bytes, back to back.
    pub bytes: Vec<u8>,
    /// The messages.
    pub index: Vec<Indexed>,
}

/// A run's channel ids.
#[derive(Debug, Clone, Copy)]
pub struct Channels {
    /// The logged columns (`…/log`).
    pub log: u16,
    /// The vessel's pose (`…/pose`).
    pub pose: u16,
    /// The hull (`…/hull`).
    pub hull: u16,
    /// The reference path or route (`…/reference`).
    pub reference: u16,
    /// The track (`…/track`).
    pub track: u16,
}

/// Records a run's logged rows into a [`Recording`](super::file::Recording): a row observer
/// beside the CSV writer (`rundir::run_to_dir_rows`), so that it sees the rows the CSV keeps
/// and copies their values, or a step observer behind the same
/// [`Decimate`](coxswain::sim::Decimate) as the CSV; call [`RunRecorder::finish`] after the run.
pub struct RunRecorder {
    sender: Option<SyncSender<Batch>>,
    empty: Receiver<Batch>,
    channels: Channels,
    sequences: [u32; 5],
    schema: LogSchema,
    batch: Batch,
    child: String,
    transforms: FrameTransforms,
    track_id: String,
    hull: Vec<[f64; 3]>,
    reference: Vec<[f64; 3]>,
    colour: [f64; 4],
    rows: usize,
    track_every: usize,
    track: Vec<[f64; 3]>,
    segments: usize,
    last_time: u64,
}

/// Simulated time `t` (s) in nanoseconds since `t = 0`, rounded to the nearest.
#[inline]
pub fn nanoseconds(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

impl RunRecorder {
    /// A recorder of the run `index` (labelled `label` in a comparison) of `scenario`.
    pub(super) fn new(
        (sender, empty): (SyncSender<Batch>, Receiver<Batch>),
        channels: Channels,
        label: Option<&str>,
        index: usize,
        scenario: &CheckedScenario,
        schema: LogSchema,
        log_every: usize,
    ) -> Self {
        let (length, beam) = scenario.hull().map_or(DEFAULT_HULL, |h| (h.length, h.beam));
        let row_seconds = scenario.step * log_every.max(1) as f64;
        let child = label.map_or("vessel".to_owned(), |l| format!("{l}/vessel"));
        Self {
            sender: Some(sender),
            empty,
            channels,
            sequences: [0; 5],
            schema,
            batch: Batch {
                run: index,
                bytes: Vec::with_capacity(BATCH_BYTES + BATCH_SLACK),
                index: Vec::new(),
            },
            transforms: FrameTransforms::new(WORLD, &child),
            child,
            track_id: String::new(),
            hull: hull_outline(length, beam),
            reference: reference_points(scenario),
            colour: TRACK_COLOURS[index % TRACK_COLOURS.len()],
            rows: 0,
            track_every: ((TRACK_PERIOD / row_seconds).round() as usize).max(1),
            track: Vec::with_capacity(TRACK_POINTS_PER_SEGMENT + 1),
            segments: 0,
            last_time: 0,
        }
    }

    /// Closes the message just written to the batch on `channel` (0–4 in [`Channels`]'
    /// order) at `time`.
    #[inline]
    fn close(&mut self, which: usize, channel: u16, time: u64) {
        self.batch.index.push(Indexed {
            channel,
            sequence: self.sequences[which],
            time,
            end: self.batch.bytes.len(),
        });
        self.sequences[which] += 1;
    }

    /// Sends the batch; `false` when the writer thread has stopped (a write error).
    fn send(&mut self) -> bool {
        let Some(sender) = &self.sender else {
            return false;
        };
        let next = match self.empty.try_recv() {
            Ok(mut used) => {
                used.bytes.clear();
                used.index.clear();
                used
            }
            Err(_) => Batch {
                run: self.batch.run,
                bytes: Vec::with_capacity(BATCH_BYTES + BATCH_SLACK),
                index: Vec::with_capacity(self.batch.index.len()),
            },
        };
        let batch = std::mem::replace(&mut self.batch, next);
        if sender.send(batch).is_err() {
            self.sender = None;
            return false;
        }
        true
    }

    fn push_track_segment(&mut self, time: u64) {
        self.segments += 1;
        self.track_id.clear();
        write!(self.track_id, "track-{}", self.segments).expect("a String takes any text");
        let style = Style {
            line: Line::Strip,
            color: self.colour,
            thickness: 2.0,
        };
        push_line_entity(
            &mut self.batch.bytes,
            time,
            WORLD,
            &self.track_id,
            &self.track,
            style,
        );
        self.close(4, self.channels.track, time);
        let last = *self.track.last().expect("a segment has points");
        self.track.clear();
        self.track.push(last);
    }

    /// Sends what is left (the last track segment among it) and closes this run's part of
    /// the recording; `false` when the writer thread stopped early (the recording's
    /// [`finish`](super::file::Recording::finish) says why).
    pub fn finish(mut self) -> bool {
        if self.track.len() > 1 {
            self.push_track_segment(self.last_time);
        }
        let sent = self.batch.index.is_empty() || self.send();
        self.sender = None;
        sent
    }
}

/// The reference path's polyline in the world frame: the route's waypoints when the run
/// follows a route, else the reference trajectory sampled evenly in time over the run.
fn reference_points(scenario: &CheckedScenario) -> Vec<[f64; 3]> {
    if let Some(route) = &scenario.path {
        return route.waypoints.iter().map(|w| enu(w[0], w[1])).collect();
    }
    let points = ((scenario.duration / TRACK_PERIOD).ceil() as usize).clamp(2, REFERENCE_POINTS);
    (0..=points)
        .map(|j| {
            let s = scenario
                .reference
                .sample(scenario.duration * j as f64 / points as f64);
            enu(s.x_d, s.y_d)
        })
        .collect()
}

impl RunRecorder {
    /// Records the step `record`, whose row is `row` (`None`: computed here).
    #[inline]
    fn record(&mut self, record: &StepRecord<'_>, row: Option<&[f64]>) -> ControlFlow<()> {
        let time = nanoseconds(record.t);
        if self.rows == 0 {
            let hull = Style {
                line: Line::Loop,
                color: [0.2, 0.3, 0.4, 1.0],
                thickness: 3.0,
            };
            push_line_entity(
                &mut self.batch.bytes,
                time,
                &self.child,
                "hull",
                &self.hull,
                hull,
            );
            self.close(2, self.channels.hull, time);
            let path = Style {
                line: Line::Strip,
                color: [0.5, 0.5, 0.5, 1.0],
                thickness: 1.5,
            };
            push_line_entity(
                &mut self.batch.bytes,
                time,
                WORLD,
                "reference",
                &self.reference,
                path,
            );
            self.close(3, self.channels.reference, time);
        }
        match row {
            Some(row) => push_row(&mut self.batch.bytes, row.iter().copied()),
            None => push_row(&mut self.batch.bytes, self.schema.values(record)),
        }
        self.close(0, self.channels.log, time);
        let s = &record.state;
        self.transforms
            .push(&mut self.batch.bytes, time, enu(s.x, s.y), yaw(s.phi));
        self.close(1, self.channels.pose, time);
        if self.rows.is_multiple_of(self.track_every) {
            self.track.push(enu(s.x, s.y));
            if self.track.len() > TRACK_POINTS_PER_SEGMENT {
                self.push_track_segment(time);
            }
        }
        self.rows += 1;
        self.last_time = time;
        if self.batch.bytes.len() >= BATCH_BYTES && !self.send() {
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }
}

/// A recorder on its own computes each row's values.
impl StepObserver for RunRecorder {
    #[inline]
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.record(record, None)
    }
}

/// Beside the CSV writer (`output::CsvRows`), a recorder copies the row the CSV writes (the same
/// columns: its schema's).
impl RowObserver for RunRecorder {
    #[inline]
    fn observe_row(&mut self, record: &StepRecord<'_>, row: &[f64]) -> ControlFlow<()> {
        self.record(record, Some(row))
    }
}
