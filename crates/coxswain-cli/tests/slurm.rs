//! A real Slurm cluster on 127.0.0.1 (munged, slurmctld, slurmd; one node with 2 CPUs,
//! proctrack/linuxproc, task/none; a generated slurm.conf in a temporary directory) runs
//! `examples/slurm/sweep.sbatch`: a 4-shard job array plus its dependent merge job. The
//! merged outputs are byte-identical to a one-process sweep; so are they when one shard is
//! requeued mid-run (stopped by Slurm and started again, resuming from its progress log).
//!
//! Skipped where the daemons cannot start, with a `SKIPPED: …` line that `cargo test` shows
//! (written past the harness's capture); required (a failure) when
//! `COXSWAIN_REQUIRE_SLURM=1`, which `.ci/run` sets after installing `slurm-wlm` and `munge`.
//! The daemons are stopped by their PIDs.

use anyhow::Context;
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// A free TCP port on 127.0.0.1 (bound, read and released).
fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

struct Cluster {
    dir: tempfile::TempDir,
    daemons: Vec<(&'static str, Child)>,
}

impl Cluster {
    fn conf(&self) -> PathBuf {
        self.dir.path().join("slurm.conf")
    }

    /// A Slurm client command pointed at this cluster.
    fn cmd(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", self.conf());
        c
    }

    fn start() -> anyhow::Result<Self> {
        for tool in [
            "munged",
            "slurmctld",
            "slurmd",
            "sbatch",
            "squeue",
            "scontrol",
        ] {
            let found = std::env::var_os("PATH")
                .map(|p| std::env::split_paths(&p).any(|d| d.join(tool).is_file()))
                .unwrap_or(false)
                || Path::new("/usr/sbin").join(tool).is_file();
            if !found {
                anyhow::bail!("{tool} is not installed");
            }
        }
        let dir = tempfile::tempdir().context("a temporary directory")?;
        let d = dir.path();
        for sub in ["state", "spool"] {
            std::fs::create_dir(d.join(sub)).with_context(|| format!("creating {sub}/"))?;
        }
        // A munge key: 1024 bytes from the system's generator, readable by its owner only.
        let mut random = vec![0u8; 1024];
        {
            use std::io::Read;
            std::fs::File::open("/dev/urandom")
                .and_then(|mut f| f.read_exact(&mut random))
                .context("reading /dev/urandom")?;
        }
        let key_file = d.join("munge.key");
        std::fs::write(&key_file, &random).context("writing the munge key")?;
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&key_file, std::fs::Permissions::from_mode(0o600))
                .context("restricting the munge key")?;
        }
        let socket = d.join("munge.socket");
        let (ctld_port, d_port) = (free_port(), free_port());
        let p = |name: &str| d.join(name).display().to_string();
        let conf = format!(
            "ClusterName=coxswain\n\
             SlurmctldHost=localhost(127.0.0.1)\n\
             SlurmUser=root\nSlurmdUser=root\n\
             SlurmctldPort={ctld_port}\nSlurmdPort={d_port}\n\
             AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket={socket}\n\
             StateSaveLocation={state}\nSlurmdSpoolDir={spool}\n\
             SlurmctldPidFile={ctld_pid}\nSlurmdPidFile={d_pid}\n\
             SlurmctldLogFile={ctld_log}\nSlurmdLogFile={d_log}\n\
             ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
             SchedulerType=sched/builtin\nSelectType=select/cons_tres\n\
             SelectTypeParameters=CR_CPU\nReturnToService=2\nMpiDefault=none\n\
             JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n\
             KillWait=5\n\
             NodeName=cx0 NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\n\
             PartitionName=debug Nodes=cx0 Default=YES MaxTime=INFINITE State=UP\n",
            socket = socket.display(),
            state = p("state"),
            spool = p("spool"),
            ctld_pid = p("slurmctld.pid"),
            d_pid = p("slurmd.pid"),
            ctld_log = p("slurmctld.log"),
            d_log = p("slurmd.log"),
        );
        std::fs::write(d.join("slurm.conf"), conf).context("writing slurm.conf")?;
        let mut cluster = Cluster {
            dir,
            daemons: Vec::new(),
        };
        let d = cluster.dir.path().to_path_buf();
        let spawn = |cmd: &mut Command| {
            cmd.stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .with_context(|| format!("starting {:?}", cmd.get_program()))
        };
        let munged = spawn(
            Command::new("munged")
                .args(["-F", "-f"])
                .arg(format!("--socket={}", socket.display()))
                .arg(format!("--key-file={}", key_file.display()))
                .arg(format!("--log-file={}", d.join("munged.log").display()))
                .arg(format!("--pid-file={}", d.join("munged.pid").display()))
                .arg(format!("--seed-file={}", d.join("munged.seed").display())),
        )?;
        cluster.daemons.push(("munged", munged));
        wait_for(Duration::from_secs(10), || socket.exists())
            .map_err(|_| anyhow::anyhow!("munged did not create its socket"))?;
        let conf = cluster.conf();
        let ctld = spawn(cluster.cmd("slurmctld").arg("-D").arg("-f").arg(&conf))?;
        cluster.daemons.push(("slurmctld", ctld));
        let slurmd = spawn(
            cluster
                .cmd("slurmd")
                .arg("-D")
                .arg("-f")
                .arg(&conf)
                .args(["-N", "cx0"]),
        )?;
        cluster.daemons.push(("slurmd", slurmd));
        // Up when the node is idle.
        let up = wait_for(Duration::from_secs(60), || {
            cluster
                .cmd("sinfo")
                .args(["-h", "-o", "%T"])
                .output()
                .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
                .unwrap_or(false)
        });
        if up.is_err() {
            let log = std::fs::read_to_string(d.join("slurmd.log")).unwrap_or_default();
            anyhow::bail!(
                "the node never became idle; slurmd.log ends:\n{}",
                log.lines().rev().take(10).collect::<Vec<_>>().join("\n")
            );
        }
        Ok(cluster)
    }

    /// Submits the shipped sbatch file for `sweep` into `out`; returns the array's job ID.
    fn submit(&self, sweep: &Path, out: &Path) -> String {
        let o = self
            .cmd("sbatch")
            .arg("--parsable")
            .arg(format!("--chdir={}", self.dir.path().display()))
            .arg(format!("--export=ALL,COXSWAIN={BIN}"))
            .arg(root().join("examples/slurm/sweep.sbatch"))
            .arg(sweep)
            .arg(out)
            .output()
            .unwrap();
        ok(&o, "sbatch");
        String::from_utf8_lossy(&o.stdout)
            .trim()
            .split(';')
            .next()
            .unwrap()
            .to_string()
    }

    /// Waits (at most `limit`) until no job is queued or running.
    fn wait_idle(&self, limit: Duration) {
        let r = wait_for(limit, || {
            self.cmd("squeue")
                .args(["-h", "-o", "%i"])
                .output()
                .map(|o| o.status.success() && o.stdout.iter().all(u8::is_ascii_whitespace))
                .unwrap_or(false)
        });
        if r.is_err() {
            let q = self.cmd("squeue").output().unwrap();
            panic!(
                "jobs still queued after {limit:?}:\n{}",
                String::from_utf8_lossy(&q.stdout)
            );
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        // Stop each daemon by its PID: SIGTERM, then SIGKILL if it lingers.
        for (_, child) in self.daemons.iter_mut().rev() {
            let _ = Command::new("kill")
                .args(["-TERM", &child.id().to_string()])
                .status();
            if wait_for(Duration::from_secs(10), || {
                matches!(child.try_wait(), Ok(Some(_)))
            })
            .is_err()
            {
                let _ = child.kill();
                let _ = child.wait();
            }
        }
    }
}

fn wait_for(limit: Duration, mut done: impl FnMut() -> bool) -> Result<(), ()> {
    let start = Instant::now();
    while start.elapsed() < limit {
        if done() {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    if done() { Ok(()) } else { Err(()) }
}

fn ok(o: &Output, what: &str) {
    assert!(
        o.status.success(),
        "{what}: exit {:?}\nstdout: {}\nstderr: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The files a merge and a one-process sweep both write, relative to the output directory.
fn outputs(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = [
        "runs.csv",
        "manifest.json",
        "summary.json",
        "summary.md",
        "report.html",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    // The plots: SVG, PNG and PDF.
    let mut plots: Vec<PathBuf> = std::fs::read_dir(dir.join("plots"))
        .unwrap()
        .map(|e| Path::new("plots").join(e.unwrap().file_name()))
        .collect();
    plots.sort();
    files.extend(plots);
    files
}

fn assert_same_outputs(reference: &Path, merged: &Path) {
    let files = outputs(reference);
    assert!(files.len() > 5, "the plots are written");
    let differ: Vec<String> = files
        .iter()
        .filter(|f| {
            let a = std::fs::read(reference.join(f)).unwrap();
            let b = std::fs::read(merged.join(f))
                .unwrap_or_else(|e| panic!("{}: {e}", merged.join(f).display()));
            a != b
        })
        .map(|f| f.display().to_string())
        .collect();
    if !differ.is_empty() {
        let keep = std::env::temp_dir().join("coxswain-slurm-failure");
        let _ = std::fs::remove_dir_all(&keep);
        let _ = std::fs::create_dir_all(&keep);
        let _ = Command::new("cp")
            .arg("-r")
            .arg(reference)
            .arg(keep.join("reference"))
            .status();
        let _ = Command::new("cp")
            .arg("-r")
            .arg(merged)
            .arg(keep.join("merged"))
            .status();
        panic!(
            "differ from the one-process sweep: {} (copies in {})",
            differ.join(", "),
            keep.display()
        );
    }
}

fn log_lines(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|t| t.lines().count())
        .unwrap_or(0)
}

#[test]
fn a_job_array_and_its_merge_match_one_process_even_with_a_requeued_shard() {
    let cluster = match Cluster::start() {
        Ok(c) => c,
        Err(reason) => {
            if std::env::var("COXSWAIN_REQUIRE_SLURM").as_deref() == Ok("1") {
                panic!("COXSWAIN_REQUIRE_SLURM=1 but the Slurm daemons cannot start: {reason:#}");
            }
            // To the process's stderr directly, past the harness's capture, so that `cargo
            // test` shows it without --nocapture.
            use std::io::Write as _;
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED: the Slurm test (the daemons cannot start: {reason:#}); \
                 COXSWAIN_REQUIRE_SLURM=1 makes this a failure, `bash .ci/run` installs Slurm"
            );
            return;
        }
    };
    let dir = cluster.dir.path().to_path_buf();
    // 16 runs of the paper's Case 1 lengthened to 3000 s, two variants: 4 runs per shard, each
    // about a second in the test build, so a shard can be caught mid-way.
    let sweep = dir.join("slurm-sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "base = \"{}\"\nruns = 16\nseed = 11\n[base_overrides]\nduration = 3000.0\n[vary]\n\
             disturbance_scale = {{ uniform = [0.5, 1.5] }}\n\
             uncertainty_scale = {{ uniform = [0.0, 2.0] }}\n\
             [variants]\nft-ordcl = {{ scheme = \"ft-ordcl\" }}\nft-nn = {{ scheme = \"ft-nn\" }}\n",
            root().join("scenarios/case1.toml").display()
        ),
    )
    .unwrap();
    let single = dir.join("single");
    let o = Command::new(BIN)
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&single)
        .output()
        .unwrap();
    ok(&o, "the one-process sweep");

    // 1. The array and the merge.
    let started = Instant::now();
    let out = dir.join("array");
    cluster.submit(&sweep, &out);
    cluster.wait_idle(Duration::from_secs(600));
    eprintln!(
        "notice: 4-shard array + merge: {:.1} s wall time (submission to an empty queue)",
        started.elapsed().as_secs_f64()
    );
    assert_same_outputs(&single, &out.join("merged"));
    for i in 0..4 {
        assert!(
            !out.join(format!("shard-{i}/progress.log")).exists(),
            "a finished shard removes its progress log"
        );
    }

    // 2. The same with shard 1 requeued mid-run: Slurm stops it (SIGTERM) and starts it again.
    let out = dir.join("requeued");
    let job = cluster.submit(&sweep, &out);
    let log = out.join("shard-1/progress.log");
    // The header and at least one run, but not all four.
    wait_for(Duration::from_secs(300), || {
        (2..5).contains(&log_lines(&log))
    })
    .expect("shard 1 records its first runs");
    let before = log_lines(&log) - 1;
    let o = cluster
        .cmd("scontrol")
        .args(["requeue", &format!("{job}_1")])
        .output()
        .unwrap();
    ok(&o, "scontrol requeue");
    // A requeued job waits before it is eligible again (Slurm sets its begin time some time
    // ahead); make it eligible as soon as it is pending.
    let _ = wait_for(Duration::from_secs(60), || {
        cluster
            .cmd("scontrol")
            .args(["update", &format!("JobId={job}_1"), "StartTime=now"])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false)
    });
    cluster.wait_idle(Duration::from_secs(600));
    let task_out = std::fs::read_to_string(dir.join(format!("coxswain-sweep-{job}_1.out")))
        .unwrap_or_default();
    assert!(
        task_out.contains("already done"),
        "the requeued shard resumed ({before} runs were recorded when it was stopped):\n{task_out}"
    );
    assert_same_outputs(&single, &out.join("merged"));
}
