//! `coxswain envelope`: the outputs of a small study on short runs, their agreement with each
//! other, resume after SIGINT to the uninterrupted result byte for byte, every bad input (exit
//! 2, one line naming the file and key, nothing written), and docs/envelope.md's key table
//! generated from the key list.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn coxswain(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A sweep of 20-s runs of Case 1 with a drawn current and yaw limit, two variants, in `dir`.
fn sweep_file(dir: &Path) {
    let case1 = root().join("scenarios/case1.toml").canonicalize().unwrap();
    std::fs::write(
        dir.join("sweep.toml"),
        format!(
            "base = {:?}\nruns = 10\nseed = 10\n[base_overrides]\nduration = 20.0\n\
             actuator = {{ tau_u_min = -5.6e5, tau_u_max = 5.6e5, tau_r_max = 9.4e6 }}\n\
             [vary]\ncurrent_speed = {{ uniform = [0.0, 0.5] }}\n\
             current_direction = {{ normal = [0.0, 1.0] }}\n\
             actuator.tau_r_max = {{ uniform = [2.0e5, 9.4e6] }}\n\
             [variants]\nft-ordcl = {{ scheme = \"ft-ordcl\" }}\npid = {{ scheme = \"pid\" }}\n",
            case1.display().to_string()
        ),
    )
    .unwrap();
}

/// An envelope file `name.toml` over the sweep of [`sweep_file`]: `body` below its `sweep`.
fn envelope_file(dir: &Path, name: &str, body: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, format!("sweep = \"sweep.toml\"\n{body}")).unwrap();
    path
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn an_envelope_study_writes_every_output_and_they_agree() {
    let dir = tempfile::tempdir().unwrap();
    sweep_file(dir.path());
    let f = envelope_file(
        dir.path(),
        "yaw",
        "key = \"actuator.tau_r_max\"\ndraws = 8\nlevels = 4\nbootstrap = 200\n",
    );
    let out = dir.path().join("out");
    let o = coxswain(&[
        "envelope",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for name in [
        "runs.csv",
        "envelope.csv",
        "envelope.json",
        "envelope.md",
        "report.html",
        "plots/envelope.svg",
        "plots/envelope.png",
        "plots/envelope.pdf",
    ] {
        assert!(out.join(name).is_file(), "{name}");
    }
    assert!(!out.join("progress.log").exists());
    // runs.csv: 4 levels × 8 draws × 2 variants, the key's column holding each level.
    let runs = read(&out.join("runs.csv"));
    let lines: Vec<&str> = runs.lines().collect();
    assert_eq!(lines.len(), 1 + 4 * 8 * 2);
    let header: Vec<&str> = lines[0].split(',').collect();
    let key_col = header
        .iter()
        .position(|c| *c == "actuator.tau_r_max")
        .unwrap();
    let status_col = header.iter().position(|c| *c == "status").unwrap();
    let json: serde_json::Value = serde_json::from_str(&read(&out.join("envelope.json"))).unwrap();
    let levels: Vec<f64> = json["levels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    // Evenly spaced in ln of the key from the sweep's 2e5 to 9.4e6.
    assert_eq!((levels[0], levels[3]), (2.0e5, 9.4e6));
    let ratio = (9.4e6f64 / 2.0e5).powf(1.0 / 3.0);
    assert!((levels[1] / levels[0] - ratio).abs() < 1e-9);
    // Every count of envelope.csv and envelope.json is runs.csv's, level by level.
    let csv = read(&out.join("envelope.csv"));
    let table: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(table.len(), 2 * 4);
    for (v, variant) in ["ft-ordcl", "pid"].iter().enumerate() {
        let jv = &json["variants"][v];
        assert_eq!(jv["name"], *variant);
        for (l, &x) in levels.iter().enumerate() {
            let failed = lines[1..]
                .iter()
                .map(|r| r.split(',').collect::<Vec<_>>())
                .filter(|r| r[1] == *variant && r[key_col].parse::<f64>().unwrap() == x)
                .filter(|r| r[status_col] == "failed")
                .count();
            let row = &table[v * 4 + l];
            assert_eq!((row[0], row[3]), (*variant, "8"));
            assert_eq!(
                row[4].parse::<usize>().unwrap(),
                failed,
                "{variant} level {l}"
            );
            assert_eq!(
                jv["levels"][l]["failures"].as_u64().unwrap() as usize,
                failed
            );
            let (lo, hi) = (
                row[6].parse::<f64>().unwrap(),
                row[7].parse::<f64>().unwrap(),
            );
            let rate = failed as f64 / 8.0;
            assert!(lo <= rate && rate <= hi && (failed > 0 || lo == 0.0));
        }
        // A critical value lies in the range, inside its interval; no crossing has neither.
        match jv["critical"].as_f64() {
            Some(x) => {
                assert!((2.0e5..=9.4e6).contains(&x));
                if let Some(i) = jv["interval"].as_object() {
                    assert!(i["lo"].as_f64().unwrap() <= x && x <= i["hi"].as_f64().unwrap());
                }
            }
            None => assert!(jv["interval"].is_null()),
        }
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("4 levels x 8 draws x 2 variants"),
        "{stdout}"
    );
    let svg = read(&out.join("plots/envelope.svg"));
    assert!(svg.contains("Failure probability against actuator.tau_r_max"));
    // The same file gives the same bytes.
    let again = dir.path().join("again");
    let o = coxswain(&[
        "envelope",
        f.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
        "--threads",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for name in [
        "runs.csv",
        "envelope.csv",
        "envelope.json",
        "envelope.md",
        "plots/envelope.svg",
    ] {
        assert_eq!(read(&out.join(name)), read(&again.join(name)), "{name}");
    }
    let check = coxswain(&["check", f.to_str().unwrap()]);
    assert!(check.status.success(), "{}", stderr(&check));
    assert!(
        String::from_utf8_lossy(&check.stdout).contains(
            "ok (envelope file yaw, 4 levels of actuator.tau_r_max x 8 draws x 2 variants"
        )
    );
}

#[test]
fn an_interrupted_envelope_resumes_to_the_uninterrupted_bytes() {
    let dir = tempfile::tempdir().unwrap();
    sweep_file(dir.path());
    let f = envelope_file(
        dir.path(),
        "yaw",
        "key = \"actuator.tau_r_max\"\ndraws = 200\nlevels = 5\nbootstrap = 100\nvariants = [\"pid\"]\n",
    );
    let f = f.to_str().unwrap();
    let whole = dir.path().join("whole");
    let o = coxswain(&[
        "envelope",
        f,
        "--out",
        whole.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let part = dir.path().join("part");
    let child = Command::new(BIN)
        .args([
            "envelope",
            f,
            "--out",
            part.to_str().unwrap(),
            "--threads",
            "1",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let log = part.join("progress.log");
    let start = Instant::now();
    // Under way: the header and at least three positions in the log.
    while std::fs::read_to_string(&log).map_or(0, |t| t.lines().count()) < 4 {
        if start.elapsed() > Duration::from_secs(120) {
            panic!("never logged");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    let err = stderr(&output);
    if output.status.code() == Some(0) {
        // Finished before the signal (a very fast machine): nothing to resume.
        return;
    }
    assert_eq!(output.status.code(), Some(130), "{err}");
    assert!(
        err.contains("run the same command again to resume"),
        "{err}"
    );
    assert!(!part.join("envelope.json").exists());
    let o = coxswain(&[
        "envelope",
        f,
        "--out",
        part.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("positions already done"),
        "{}",
        stderr(&o)
    );
    for name in [
        "runs.csv",
        "envelope.csv",
        "envelope.json",
        "envelope.md",
        "report.html",
        "plots/envelope.svg",
    ] {
        assert_eq!(read(&whole.join(name)), read(&part.join(name)), "{name}");
    }
    assert_eq!(
        std::fs::read(whole.join("plots/envelope.png")).unwrap(),
        std::fs::read(part.join("plots/envelope.png")).unwrap()
    );
}

#[test]
fn bad_envelope_files_name_the_file_and_key_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    sweep_file(dir.path());
    let key = "key = \"actuator.tau_r_max\"\n";
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "p_star",
            format!("{key}p_star = 0.0\n"),
            "strictly between 0 and 1",
        ),
        (
            "p_star",
            format!("{key}p_star = 1.5\n"),
            "strictly between 0 and 1",
        ),
        ("draws", format!("{key}draws = 0\n"), "must be 1 to 1000000"),
        ("levels", format!("{key}levels = 1\n"), "must be 2 to 1000"),
        (
            "key",
            "key = \"actuator.nonsense\"\n".into(),
            "is not a number key",
        ),
        ("key", "key = \"m11\"\n".into(), "is not varied in"),
        (
            "key",
            "key = \"current_direction\"\n".into(),
            "varied monotonically",
        ),
        (
            "variants",
            format!("{key}variants = [\"mpc\"]\n"),
            "is not a variant of",
        ),
        (
            "range",
            format!("{key}range = [1.0e5, 2.0e6]\n"),
            "inside the sweep's range",
        ),
        (
            "range",
            format!("{key}range = [3.0e6, 2.0e6]\n"),
            "finite lo < hi",
        ),
        (
            "bootstrap",
            format!("{key}bootstrap = 10\n"),
            "must be 100 to 100000",
        ),
        ("seed", format!("{key}seed = -1\n"), "must be >= 0"),
        ("colour", format!("{key}colour = 1\n"), "unknown key"),
    ];
    for (i, (k, body, rule)) in cases.iter().enumerate() {
        let f = envelope_file(dir.path(), &format!("bad{i}"), body);
        let out = dir.path().join(format!("out{i}"));
        let o = coxswain(&[
            "envelope",
            f.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{k}: {}", stderr(&o));
        let err = stderr(&o);
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{k}: {err}");
        assert!(lines[0].contains(f.to_str().unwrap()), "{k}: {err}");
        assert!(lines[0].contains(&format!("key `{k}`")), "{k}: {err}");
        assert!(lines[0].contains(rule), "{k}: {err}");
        assert!(!out.exists(), "{k}: wrote {}", out.display());
        // `coxswain check` says the same.
        let c = coxswain(&["check", f.to_str().unwrap()]);
        assert_eq!(c.status.code(), Some(2), "{k}");
        assert!(stderr(&c).contains(rule), "{k}: {}", stderr(&c));
    }
}

#[test]
fn docs_envelope_md_has_the_generated_envelope_key_table() {
    let path = root().join("docs/envelope.md");
    let text = std::fs::read_to_string(&path).unwrap_or_default();
    let (begin, end) = (
        "<!-- envelope keys: generated from ENVELOPE_KEYS -->\n",
        "<!-- end of envelope keys -->",
    );
    let table = coxswain_studies::envelope::file::keys_markdown();
    let (Some(a), Some(b)) = (text.find(begin), text.find(end)) else {
        panic!("docs/envelope.md lacks the key table markers");
    };
    let current = &text[a + begin.len()..b];
    if current != table {
        if std::env::var_os("COXSWAIN_BLESS").is_some() {
            let new = format!("{}{table}{}", &text[..a + begin.len()], &text[b..]);
            std::fs::write(&path, new).unwrap();
            return;
        }
        panic!(
            "docs/envelope.md's key table differs from ENVELOPE_KEYS: run `COXSWAIN_BLESS=1 cargo test -p coxswain-cli --test envelope` and review the diff"
        );
    }
}

#[test]
fn the_shipped_envelope_file_checks() {
    let f = root().join("sweeps/envelope-yaw.toml");
    let o = coxswain(&["check", f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("of actuator.tau_r_max"), "{stdout}");
    assert!(stdout.contains("x 3 variants"), "{stdout}");
    // The one-variant studies (the PID's over the top of the range, the finer ones): one
    // variant, said so.
    for (file, draws) in [
        ("envelope-yaw-pid", 200),
        ("envelope-yaw-pid-fine", 3000),
        ("envelope-yaw-ftordcl-fine", 3200),
    ] {
        let f = root().join(format!("sweeps/{file}.toml"));
        let o = coxswain(&["check", f.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            stdout.contains(&format!("x {draws} draws x 1 variant of")),
            "{stdout}"
        );
    }
}
