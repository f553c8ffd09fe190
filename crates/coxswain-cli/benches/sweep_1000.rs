//! How long 1000 runs of 300 s take on all cores: the Case-1 robustness draws (disturbance
//! scale and phase, uncertainty scale, ±10 % plant parameters) with FT-ORDCL alone.
//! One measurement, printed (a sweep of this size is too long for criterion's repetitions).
//!
//! `cargo bench -p coxswain-cli --bench sweep_1000`

use std::path::Path;
use std::time::Instant;

use coxswain_studies::sweep::Sweep;
use coxswain_studies::sweep::resume::ProgressLog;
use coxswain_studies::sweep::stream::run_positions;

const SWEEP: &str = r#"
base = "scenarios/case1.toml"
runs = 1000
seed = 1
[vary]
disturbance_scale = { uniform = [0.5, 1.5] }
disturbance_phase = { uniform = [0.0, 6.283185307179586] }
uncertainty_scale = { uniform = [0.5, 1.5] }
m11 = { relative_uniform = 0.1 }
m22 = { relative_uniform = 0.1 }
m33 = { relative_uniform = 0.1 }
d11 = { relative_uniform = 0.1 }
d22 = { relative_uniform = 0.1 }
d33 = { relative_uniform = 0.1 }
[variants]
ft-ordcl = { scheme = "ft-ordcl" }
"#;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sweep = Sweep::from_str(SWEEP, "sweep_1000", "sweep_1000", &root).expect("valid sweep");
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let dir = tempfile::tempdir().expect("a temporary directory");
    let manifest = sweep.manifest(0, 1);
    let mut log = ProgressLog::open(dir.path(), &manifest, true).expect("the progress log");
    let start = Instant::now();
    run_positions(&sweep, &manifest, (0, 1), sweep.runs, &mut log, threads)
        .expect("the sweep runs");
    let elapsed = start.elapsed().as_secs_f64();
    let mut rows = Vec::new();
    log.for_each_run(&manifest, |r| {
        rows.extend(r);
        Ok(())
    })
    .expect("the log reads back");
    let failed = rows.iter().filter(|r| !r.completed()).count();
    println!(
        "sweep_1000: {} runs of 300 s ({} failed) in {elapsed:.2} s on {threads} threads ({:.1} ms per run per thread)",
        rows.len(),
        failed,
        elapsed * 1e3 * threads as f64 / rows.len() as f64
    );
}
