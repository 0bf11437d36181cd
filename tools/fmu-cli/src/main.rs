//! `fmu`: the command line for FMI 2.0 FMUs.
//!
//! This file owns the command line itself: the list of subcommands, the
//! stderr logger that shows what FMUs log, and how a failure is reported
//! (one plain sentence naming the file and the variable, exit status 1).
//! The subcommands are modules of the `fmu_cli` library.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use fmu_cli::{cosim, info, simulate, Failure};

#[derive(Parser)]
#[command(name = "fmu", version, about = "Describe and simulate FMI 2.0 Co-Simulation FMUs")]
struct Cli {
    /// Show the FMUs' informational messages too, not only warnings and errors.
    #[arg(short, long, global = true)]
    verbose: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Show the model description: model info, default experiment, variables.
    Info(info::Args),
    /// Run one FMU with a fixed communication step and write the results as CSV.
    Simulate(Box<simulate::Args>),
    /// Run an SSP system of FMUs (.ssd, .ssp or a folder) and write the results as CSV.
    Cosim(Box<cosim::Args>),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    StderrLogger::install(cli.verbose);
    let outcome = match cli.command {
        Command::Info(args) => info::run(&args),
        Command::Simulate(args) => simulate::run(&args, cli.verbose),
        Command::Cosim(args) => cosim::run(&args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(message)) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Prints log records (what FMUs log, through fmi-import) to stderr:
/// warnings always, everything with `--verbose`. Error messages of an FMU
/// come back with the failing call and are printed once, in the failure,
/// so on their own they are shown only with `--verbose`.
struct StderrLogger {
    verbose: bool,
}

impl StderrLogger {
    fn install(verbose: bool) {
        static QUIET: StderrLogger = StderrLogger { verbose: false };
        static VERBOSE: StderrLogger = StderrLogger { verbose: true };
        if log::set_logger(if verbose { &VERBOSE } else { &QUIET }).is_ok() {
            log::set_max_level(if verbose { log::LevelFilter::Info } else { log::LevelFilter::Warn });
        }
    }
}

impl log::Log for StderrLogger {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        if self.verbose {
            metadata.level() <= log::Level::Info
        } else {
            metadata.level() == log::Level::Warn
        }
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!("{}: {}", record.level().as_str().to_lowercase(), record.args());
        }
    }
    fn flush(&self) {}
}
