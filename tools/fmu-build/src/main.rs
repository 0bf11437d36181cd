//! `fmu-build`: builds the project's FMUs into `target/fmu/`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(version, about = "Build FMI 2.0 Co-Simulation FMUs on the project's runtime")]
struct Args {
    #[command(subcommand)]
    fmu: Option<Fmu>,
    /// Output folder (default: <target>/fmu).
    #[arg(long, global = true)]
    out: Option<PathBuf>,
    /// Build the model library without optimisation.
    #[arg(long, global = true)]
    debug: bool,
    /// The platforms to put binaries in the FMU for, comma-separated: linux64, win64
    /// (default: this machine's). win64 on Linux needs a Windows Rust target and mingw-w64
    /// (see the README).
    #[arg(long, global = true, value_delimiter = ',')]
    platform: Vec<fmu_build::Platform>,
}

#[derive(Subcommand)]
enum Fmu {
    /// TractorEngine.fmu (the default).
    TractorEngine,
    /// BouncingMass.fmu: a mass bouncing on a floor (state events).
    BouncingMass,
    /// An FMU whose outputs are the columns of a CSV table, interpolated linearly in time
    /// (first column `time`) or in the input named by the first column.
    Table {
        /// The CSV table: header `name [unit], ...`, then rows of numbers.
        csv: PathBuf,
        /// Model name and identifier of the FMU (a C identifier).
        #[arg(long)]
        name: String,
        #[arg(long, default_value = "")]
        description: String,
    },
}

fn main() -> ExitCode {
    let args = Args::parse();
    let out = args.out.unwrap_or_else(|| fmu_build::target_dir().join("fmu"));
    let mut options = fmu_build::Options::release();
    options.release = !args.debug;
    if !args.platform.is_empty() {
        options.platforms = args.platform;
        options.platforms.sort();
        options.platforms.dedup();
    }
    let built = match args.fmu.unwrap_or(Fmu::TractorEngine) {
        Fmu::TractorEngine => fmu_build::build_tractor_engine(&out, &options),
        Fmu::BouncingMass => fmu_build::build_bouncing_mass(&out, &options),
        Fmu::Table { csv, name, description } => fmu_build::build_table_fmu(&csv, &name, &description, &out, &options),
    };
    match built {
        Ok(path) => {
            println!("{}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
