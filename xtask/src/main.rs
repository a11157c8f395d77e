//! `cargo xtask <command>`: the project's automation.
//!
//! - `package [name]`: build and write `target/fmu/<Name>.fmu` for every FMU crate;
//! - `test`: everything CI runs (cargo tests, packaging, Python importers);
//! - `run <scenario>`: run a scenario through the co-simulation master;
//! - `bench`: criterion benchmarks, use-case real-time factors, peak memory of the mission;
//! - `plot <scenario>`: figures of `out/<scenario>.csv` (also `run <scenario> --plot`);
//! - `sweep <scenario> <doe.csv>`: one run per DOE row, in parallel, one summary table;
//! - `soak`: Valgrind memcheck, 1,000 runs of 10 s per FMU; then 20 city-pair missions back to
//!   back in one process (bit-identical, flat memory);
//! - `docs`: regenerate `docs/variables/<Name>.md` from the variable tables.

mod bench;
mod fmus;
mod fuzz;
mod header;
mod metrics;
mod package;
mod plot;
mod run;
mod soak;
mod sweep;
mod test;

use std::process::ExitCode;

fn usage() -> ExitCode {
    eprintln!(
        "usage: cargo xtask <package [name] | test | run <scenario> [--plot] | plot <scenario> | sweep <scenario> <doe.csv> | bench | soak [--missions-only]>"
    );
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let r = match args.first().map(String::as_str) {
        Some("package") => package::package(args.get(1).map(String::as_str)).map(|_| ()),
        Some("test") => test::test(),
        Some("docs") => package::write_docs(),
        Some("run") => run::run_cli(&args[1..]),
        Some("fuzz") => fuzz::run(&args[1..]),
        Some("plot") => plot::plot_cli(&args[1..]),
        Some("sweep") => sweep::sweep_cli(&args[1..]),
        Some("bench") => bench::bench_cli(&args[1..]),
        Some("soak") if args.get(1).map(String::as_str) == Some("--missions-only") => {
            package::package(None).and_then(|_| soak::missions(20))
        }
        Some("soak") => package::package(None)
            .and_then(|_| soak::memcheck(1000, 10.0))
            .and_then(|_| soak::missions(20)),
        Some("header") => {
            let out = package::target_dir()
                .join("include")
                .join("build_fmu_exports.h");
            header::write_header(&out).map(|_| println!("wrote {}", out.display()))
        }
        _ => return usage(),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
