//! The `gale` command line.

mod cli;

use anyhow::Result;
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "gale",
    version,
    about = "Wind-turbine load ensembles on GPU and CPU"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run an ensemble spec: cases.csv, bins.csv, lifetime.csv, summary.json (resumable,
    /// shardable).
    Run(cli::run::Args),
    /// Combine the shard directories of one spec into the outputs of a single run.
    Merge(cli::run::MergeArgs),
    /// Natural frequencies of the tower (with the tower-top mass) and the blade.
    Modes(cli::modes::Args),
    /// The paper's modal-vs-FEM study on the tower: static and dynamic deflection against the
    /// number of modes, and the FEM-vs-modal stable RK4 step and CPU time.
    Convergence(cli::convergence::Args),
    /// Statistics and damage-equivalent loads of a time series (CSV, OpenFAST .out or .outb).
    Fatigue(cli::fatigue::Args),
    /// Generate an IEC Kaimal turbulence field and write it as a TurbSim .bts file.
    Wind(cli::wind::Args),
    /// Steady rotor-performance map: Cp, Ct and Cq over tip-speed ratio and pitch.
    Aeromap(cli::aeromap::Args),
    /// One case's time series, every channel (steady, turbulent or a TurbSim field).
    Simulate(cli::simulate::SimulateArgs),
    /// Operating curve in steady uniform wind: channel means per wind speed.
    Steady(cli::simulate::SteadyArgs),
    /// An OpenFAST model (`.fst`) as gale's turbine files (`turbine.toml` and tables).
    Import(cli::import::Args),
    /// An HTML page of one or more runs' results: DEL against wind speed, damage shares,
    /// operating curves, time series and spectra (SVG and PNG figures, no network needed).
    Report(cli::report::Args),
    /// Throughput of the stepper: instance-steps and simulated seconds per wall-clock second.
    Bench(cli::bench::Args),
    /// Internal: runs one controller library for `[controller] isolation = "process"`,
    /// answering gale on its standard input and output.
    #[command(hide = true)]
    ControllerWorker {
        /// The library.
        library: std::path::PathBuf,
        /// Its input file (`accINFILE`).
        input: String,
        /// Its output name (`avcOUTNAME`).
        outname: String,
    },
}

/// Where `XDG_RUNTIME_DIR` is unset, Mesa's Vulkan drivers print "error: XDG_RUNTIME_DIR is
/// invalid or not set in the environment." on every start; point it at a private directory
/// first, as `.ci/run` does.
fn quiet_mesa() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|v| !v.is_empty()) {
        return;
    }
    if let Some(dir) = gale::gpu::adapter::private_runtime_dir() {
        // SAFETY: called first thing in `main`, before any other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", dir) };
    }
}

/// Controller workers (`isolation = "process"`) are this same program: say so, whatever the
/// executable is called.
fn name_worker_exe() {
    let var = gale::ensemble::dll_worker::WORKER_EXE_VAR;
    if std::env::var_os(var).is_none()
        && let Ok(me) = std::env::current_exe()
    {
        // SAFETY: called first thing in `main`, before any other thread exists.
        unsafe { std::env::set_var(var, me) };
    }
}

fn main() -> Result<()> {
    if std::env::args().nth(1).as_deref() != Some("controller-worker") {
        quiet_mesa();
        name_worker_exe();
    }
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => cli::run::run(&args),
        Command::Merge(args) => cli::run::merge_cmd(&args),
        Command::Modes(args) => cli::modes::run(&args),
        Command::Convergence(args) => cli::convergence::run(&args),
        Command::Fatigue(args) => cli::fatigue::run(&args),
        Command::Wind(args) => cli::wind::run(&args),
        Command::Aeromap(args) => cli::aeromap::run(&args),
        Command::Simulate(args) => cli::simulate::simulate(&args),
        Command::Steady(args) => cli::simulate::steady(&args),
        Command::Report(args) => cli::report::run(&args),
        Command::Bench(args) => cli::bench::run_bench(&args),
        Command::Import(args) => cli::import::run(&args),
        Command::ControllerWorker {
            library,
            input,
            outname,
        } => std::process::exit(gale::ensemble::dll_worker::worker_main(
            &library, &input, &outname,
        )),
    }
}
