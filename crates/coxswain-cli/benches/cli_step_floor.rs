//! The command line's step floor: the fastest 500-step stretch of 300-s Case-1 runs made as
//! `coxswain run`, `sweep`, `tune` and `compare` make them (`runner::execute`: the registry's
//! controller, the scenario's plant and path, the metrics and the watched channels), in ns per
//! step, beside the library's own loop over the same scenario's plant and path with the
//! controller owned as `FtOrdcl`, in rotation.
//!
//! The stretch method is `coxswain`'s `benches/step_floor.rs`'s: on a shared machine a whole
//! run drifts with the other tenants' load, while a stretch short enough to run undisturbed at
//! least once in many gives the step's own cost to about 1 %. The stretches start after the
//! recorded window has filled (step 2,000). The gap between the two lines is what the command
//! line's loop adds to the library's.
//!
//! `cargo bench -p coxswain-cli --bench cli_step_floor` (optional: the number of runs of
//! each, default 20).

#![allow(missing_docs)]

use coxswain::control::ftordcl::{FtOrdcl, FtOrdclParams, Scheme};
use coxswain_cli::reproduce;
use coxswain_studies::{assemble, runner, scenario};

#[path = "../../coxswain/benches/common/stretch.rs"]
mod stretch;
use stretch::{STRETCH, Stretches};

fn main() {
    // `cargo bench` passes `--bench`; a number among the arguments is the run count.
    let runs = std::env::args()
        .skip(1)
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(20)
        .max(1);
    let (_, file, text) = reproduce::CASE_FILES[0];
    let case1 = scenario::from_str(text, file, "case1").expect("the shipped scenario is valid");
    let (mut cli, mut library) = (f64::INFINITY, f64::INFINITY);
    for i in 0..runs {
        // In rotation, so that a slow phase of the machine meets both alike.
        for j in 0..2 {
            let mut timer = Stretches::new();
            if (i + j) % 2 == 0 {
                let outcome = runner::execute(&case1, &mut timer).expect("the run is set up");
                assert!(outcome.error.is_none(), "the run completes");
                cli = cli.min(timer.best);
            } else {
                let controller =
                    FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), case1.step)
                        .expect("valid parameters");
                let mut sim = assemble::simulation(&case1, &case1.reference, controller)
                    .expect("the run is set up");
                let end = sim.run(&mut timer).expect("the run completes");
                assert!(end.is_completed());
                library = library.min(timer.best);
            }
        }
    }
    println!("{runs} runs of each, 300-s Case-1 FT-ORDCL, fastest {STRETCH}-step stretch:");
    println!("  runner::execute (the command line's run)    {cli:.1} ns per step");
    println!("  the library's loop, FtOrdcl owned            {library:.1} ns per step");
}
