//! The `coxswain` binary: see `coxswain --help` and the README.

fn main() -> std::process::ExitCode {
    coxswain_cli::cli::main()
}
