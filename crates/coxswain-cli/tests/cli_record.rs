//! `--record FILE.mcap` of `coxswain run` and `compare` (docs/foxglove.md), read back with the
//! `mcap` crate: every channel and schema, one message per logged row at the CSV's `t`, the
//! columns decoded equal to the CSV's values, the pose and the scene; the recording changes
//! no other output; a bad recording path exits 2 and writes nothing.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};

mod common;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn coxswain(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn os(s: &Path) -> &std::ffi::OsStr {
    s.as_os_str()
}

/// The CSV's header and rows, each value parsed back from its shortest round-trip text.
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    common::csv_columns(&std::fs::read_to_string(path).unwrap())
}

/// One message as read back: topic, schema name and encoding, sequence, times, bytes.
struct Read {
    topic: String,
    schema: String,
    schema_encoding: String,
    schema_data: Vec<u8>,
    encoding: String,
    sequence: u32,
    log_time: u64,
    publish_time: u64,
    data: Vec<u8>,
}

fn read_mcap(path: &Path) -> Vec<Read> {
    let bytes = std::fs::read(path).unwrap();
    mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            let schema = m
                .channel
                .schema
                .as_ref()
                .expect("every channel has a schema");
            Read {
                topic: m.channel.topic.clone(),
                schema: schema.name.clone(),
                schema_encoding: schema.encoding.clone(),
                schema_data: schema.data.to_vec(),
                encoding: m.channel.message_encoding.clone(),
                sequence: m.sequence,
                log_time: m.log_time,
                publish_time: m.publish_time,
                data: m.data.to_vec(),
            }
        })
        .collect()
}

fn by_topic(messages: Vec<Read>) -> BTreeMap<String, Vec<Read>> {
    let mut topics: BTreeMap<String, Vec<Read>> = BTreeMap::new();
    for m in messages {
        topics.entry(m.topic.clone()).or_default().push(m);
    }
    topics
}

/// The `float64` at `offset` of a CDR message (after its 4-byte header).
fn f64_at(data: &[u8], offset: usize) -> f64 {
    f64::from_le_bytes(data[4 + offset..12 + offset].try_into().unwrap())
}

/// The field names of a `ros2msg` definition of `float64` fields (comments dropped).
fn fields(definition: &[u8]) -> Vec<String> {
    std::str::from_utf8(definition)
        .unwrap()
        .lines()
        .map(|l| l.split('#').next().unwrap().trim())
        .filter(|l| !l.is_empty())
        .map(|l| {
            let (kind, name) = l.split_once(' ').unwrap();
            assert_eq!(kind, "float64", "{l}");
            name.to_owned()
        })
        .collect()
}

/// Checks one run's topics (under `prefix`) against its `timeseries.csv`: the columns, the
/// pose, the scene's schemas and the reference path's first point.
fn check_run(topics: &BTreeMap<String, Vec<Read>>, prefix: &str, csv_path: &Path) {
    let (header, rows) = csv(csv_path);
    let log = &topics[&format!("{prefix}/log")];
    assert_eq!(log.len(), rows.len(), "one message per logged row");
    assert!(log[0].schema.starts_with("coxswain_msgs/msg/Log"));
    assert_eq!(
        (log[0].schema_encoding.as_str(), log[0].encoding.as_str()),
        ("ros2msg", "cdr")
    );
    assert_eq!(
        fields(&log[0].schema_data),
        header,
        "the fields are the CSV's columns"
    );
    let t = header.iter().position(|c| c == "t").unwrap();
    for (k, (m, row)) in log.iter().zip(&rows).enumerate() {
        let ns = (row[t] * 1e9).round() as u64;
        assert_eq!((m.log_time, m.publish_time, m.sequence), (ns, ns, k as u32));
        assert_eq!(m.data.len(), 4 + 8 * header.len());
        for (i, &v) in row.iter().enumerate() {
            // The CSV's shortest round-trip text parses back to the very value recorded.
            assert_eq!(
                f64_at(&m.data, 8 * i).to_bits(),
                v.to_bits(),
                "{} at row {k}",
                header[i]
            );
        }
    }
    let pose = &topics[&format!("{prefix}/pose")];
    assert_eq!(pose.len(), rows.len());
    assert_eq!(pose[0].schema, "foxglove_msgs/msg/FrameTransform");
    let col = |name: &str| header.iter().position(|c| c == name).unwrap();
    let (x, y, phi) = (col("x"), col("y"), col("phi"));
    for (m, row) in pose.iter().zip(&rows) {
        assert_eq!(m.log_time, (row[t] * 1e9).round() as u64);
        // Time (8 bytes), "world" (4 + 6, padded to 20), the child frame (4 + its length and
        // NUL), padded to 8: the translation and the rotation are the last 7 float64.
        let end = m.data.len() - 4;
        let f = |i: usize| f64_at(&m.data, end - 56 + 8 * i);
        // z-up world: (east, north, 0) = (y, x, 0); yaw π/2 − φ about z.
        let half = 0.5 * (std::f64::consts::FRAC_PI_2 - row[phi]);
        assert_eq!([f(0), f(1), f(2)], [row[y], row[x], 0.0]);
        assert_eq!([f(3), f(4), f(5), f(6)], [0.0, 0.0, half.sin(), half.cos()]);
    }
    for topic in ["hull", "reference", "track"] {
        let m = &topics[&format!("{prefix}/{topic}")][0];
        assert_eq!(
            (m.schema.as_str(), m.encoding.as_str()),
            ("foxglove.SceneUpdate", "json")
        );
        assert_eq!(m.schema_encoding, "jsonschema");
    }
    let reference: serde_json::Value =
        serde_json::from_slice(&topics[&format!("{prefix}/reference")][0].data).unwrap();
    let first = &reference["entities"][0]["lines"][0]["points"][0];
    let (x_d, y_d) = (col("x_d"), col("y_d"));
    assert_eq!(
        (first["x"].as_f64(), first["y"].as_f64()),
        (Some(rows[0][y_d]), Some(rows[0][x_d])),
        "the reference path starts at the reference's first point"
    );
}

/// The points of the hull's outline, from its `SceneUpdate`.
fn hull_points(topics: &BTreeMap<String, Vec<Read>>, prefix: &str) -> Vec<(f64, f64)> {
    let hull: serde_json::Value =
        serde_json::from_slice(&topics[&format!("{prefix}/hull")][0].data).unwrap();
    hull["entities"][0]["lines"][0]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap()))
        .collect()
}

#[test]
fn a_recorded_run_reads_back_with_every_column_at_the_csvs_times() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("case1.toml");
    std::fs::write(&scenario, common::shipped_scenario("case1", 20.0, "")).unwrap();
    let (out, plain, record) = (
        dir.path().join("out"),
        dir.path().join("plain"),
        dir.path().join("run.mcap"),
    );
    let o = coxswain(&[
        "run".as_ref(),
        os(&scenario),
        "--out".as_ref(),
        os(&out),
        "--record".as_ref(),
        os(&record),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let topics = by_topic(read_mcap(&record));
    assert_eq!(
        topics.keys().collect::<Vec<_>>(),
        ["/hull", "/log", "/pose", "/reference", "/track"]
    );
    check_run(&topics, "", &out.join("timeseries.csv"));
    // Without the optional CRCs of the chunks and the data section, the summary a seeking
    // reader starts from is there: its statistics count every message, and every chunk has
    // its index.
    let bytes = std::fs::read(&record).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let messages = topics.values().map(Vec::len).sum::<usize>();
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!(stats.message_count, messages as u64);
    assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
    assert!(!summary.chunk_indexes.is_empty());
    // One hull and one reference path, at t = 0.
    assert_eq!((topics["/hull"].len(), topics["/reference"].len()), (1, 1));
    assert_eq!(topics["/hull"][0].log_time, 0);
    // 2001 rows (20 s at 0.01 s); a track point every 10 rows (0.1 s) is 201 points, and a
    // segment every 10 points after the first: 20 segments, the last at t = 20 s.
    let track = &topics["/track"];
    assert_eq!(track.len(), 20);
    assert_eq!(track.last().unwrap().log_time, 20_000_000_000);
    // The supply vessel's hull: 32 m × 7 m (its named model's dimensions).
    let hull = hull_points(&topics, "");
    let span = |f: fn(&(f64, f64)) -> f64| {
        let v: Vec<f64> = hull.iter().map(f).collect();
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    assert_eq!((span(|p| p.0), span(|p| p.1)), (32.0, 7.0));

    // The same run without --record writes the same files, byte for byte.
    let o = coxswain(&["run".as_ref(), os(&scenario), "--out".as_ref(), os(&plain)]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    for file in ["timeseries.csv", "summary.json"] {
        assert_eq!(
            std::fs::read(out.join(file)).unwrap(),
            std::fs::read(plain.join(file)).unwrap(),
            "{file}"
        );
    }
    // Only the recording itself lands beside it: no temporary left.
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("mcap"))
        .collect();
    assert_eq!(names, ["run.mcap"]);
}

#[test]
fn a_recorded_comparison_puts_each_run_under_its_label() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("case1.toml");
    std::fs::write(&scenario, common::shipped_scenario("case1", 10.0, "")).unwrap();
    let (out, record) = (dir.path().join("out"), dir.path().join("both.mcap"));
    let o = coxswain(&[
        "compare".as_ref(),
        os(&scenario),
        "--controllers".as_ref(),
        "ft-ordcl,pid".as_ref(),
        "--out".as_ref(),
        os(&out),
        "--log-every".as_ref(),
        "5".as_ref(),
        "--record".as_ref(),
        os(&record),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let topics = by_topic(read_mcap(&record));
    for label in ["ft-ordcl", "pid"] {
        check_run(
            &topics,
            &format!("/{label}"),
            &out.join(label).join("timeseries.csv"),
        );
    }
    assert_eq!(topics.len(), 10, "five topics per run");
    // Each run's columns have a schema of their own (the controllers log different columns).
    assert_ne!(
        topics["/ft-ordcl/log"][0].schema,
        topics["/pid/log"][0].schema
    );
    assert_ne!(
        topics["/ft-ordcl/log"][0].schema_data,
        topics["/pid/log"][0].schema_data
    );
}

/// Runs `coxswain ARGS`, asserts exit 2 with a line containing every one of `parts`, and
/// that neither `--out` nor any other file appeared in `dir` beyond `keep`.
fn refused(dir: &Path, args: &[&std::ffi::OsStr], parts: &[&str], keep: &[&str]) {
    let o = coxswain(args);
    let err = common::stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let lines: Vec<String> = err.lines().map(str::to_owned).collect();
    common::has_line(&lines, parts);
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut expected: Vec<String> = keep.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(names, expected, "nothing written: {err}");
}

#[test]
fn a_bad_recording_path_is_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scenario = d.join("s.toml");
    std::fs::write(&scenario, common::shipped_scenario("case1", 1.0, "")).unwrap();
    let out = d.join("out");
    let missing = d.join("no-such-folder").join("r.mcap");
    let existing = d.join("old.mcap");
    std::fs::write(&existing, "kept").unwrap();
    let wrong = d.join("r.csv");
    for command in [
        &["run".as_ref()][..],
        &["compare".as_ref(), "--controllers".as_ref(), "pid".as_ref()][..],
    ] {
        fn with<'a>(
            command: &[&'a std::ffi::OsStr],
            scenario: &'a Path,
            out: &'a Path,
            record: &'a Path,
        ) -> Vec<&'a std::ffi::OsStr> {
            let mut a: Vec<&std::ffi::OsStr> = command.to_vec();
            a.extend([
                os(scenario),
                "--out".as_ref(),
                os(out),
                "--record".as_ref(),
                os(record),
            ]);
            a
        }
        let keep = ["s.toml", "old.mcap"];
        refused(
            d,
            &with(command, &scenario, &out, &missing),
            &["--record", &missing.display().to_string(), "does not exist"],
            &keep,
        );
        refused(
            d,
            &with(command, &scenario, &out, &existing),
            &[
                "--record",
                &existing.display().to_string(),
                "exists",
                "--force",
            ],
            &keep,
        );
        refused(
            d,
            &with(command, &scenario, &out, &wrong),
            &["--record", &wrong.display().to_string(), ".mcap"],
            &keep,
        );
        assert_eq!(std::fs::read_to_string(&existing).unwrap(), "kept");
    }
    // With --force the existing file is replaced by the recording.
    let o = coxswain(&[
        "run".as_ref(),
        os(&scenario),
        "--out".as_ref(),
        os(&out),
        "--record".as_ref(),
        os(&existing),
        "--force".as_ref(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    // 1 s at 0.01 s: 101 rows.
    let topics = by_topic(read_mcap(&existing));
    assert_eq!(topics["/log"].len(), 101);
}
