//! `moc`: compile a Modelica model (the subset in docs/language.md) to an FMI 2.0
//! Co-Simulation FMU, check it, or show it flattened. `moc build` compiles in moc's cache
//! folder (`$MOC_CACHE_DIR`, else `$XDG_CACHE_HOME/moc` or `~/.cache/moc`) and says on stderr
//! what it compiles. Errors are printed like rustc's, with
//! file, line, column and the source line; the exit status is non-zero on error.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use moc::syntax::SourceFile;

#[derive(Parser)]
#[command(name = "moc", version, about = "Compile Modelica models to FMI 2.0 Co-Simulation FMUs")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Compile a model to an FMU.
    Build {
        file: PathBuf,
        /// The model to compile, as a dotted name (default: the file's last model).
        #[arg(long)]
        model: Option<String>,
        /// The FMU to write (default: <model>.fmu in the current folder).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Print nothing but the FMU's path and errors (no progress).
        #[arg(short, long)]
        quiet: bool,
        /// The platforms to put binaries in the FMU for, comma-separated: linux64, win64
        /// (default: this machine's). win64 on Linux needs a Windows Rust target and
        /// mingw-w64 (see the README).
        #[arg(long, value_delimiter = ',')]
        platform: Vec<fmu_package::Platform>,
    },
    /// Parse and analyse: print the numbers of states, algebraic variables and blocks, and the
    /// size of the largest algebraic loop.
    Check {
        file: PathBuf,
        #[arg(long)]
        model: Option<String>,
    },
    /// Print the flattened model.
    Flat {
        file: PathBuf,
        #[arg(long)]
        model: Option<String>,
    },
}

fn read(path: &PathBuf) -> Result<SourceFile, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("error: cannot read {}: {e}", path.display()))?;
    Ok(SourceFile::new(path.clone(), text))
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Build { file, model, output, quiet, mut platform } => {
            let source = read(&file)?;
            let compiled = moc::compile(&source, model.as_deref()).map_err(|d| d.render(&source))?;
            let target = output.unwrap_or_else(|| PathBuf::from(format!("{}.fmu", compiled.info.model_identifier)));
            let cache = moc::build::Cache::locate().map_err(|e| format!("error: {e}"))?;
            let progress = if quiet { moc::build::Progress::Quiet } else { moc::build::Progress::Shown };
            if platform.is_empty() {
                platform = moc::build::default_platforms();
            }
            platform.sort();
            platform.dedup();
            let dir = tempfile_dir(&target)?;
            let built = moc::build::build(&compiled.info, &compiled.source, &dir, &cache, &platform, progress);
            let built = built.map_err(|e| {
                let _ = std::fs::remove_dir_all(&dir);
                format!("error: {e}")
            })?;
            std::fs::rename(&built, &target)
                .or_else(|_| std::fs::copy(&built, &target).map(|_| ()))
                .map_err(|e| format!("error: writing {}: {e}", target.display()))?;
            let _ = std::fs::remove_dir_all(&dir);
            println!("{}", target.display());
            Ok(())
        }
        Command::Check { file, model } => {
            let source = read(&file)?;
            let compiled = moc::compile(&source, model.as_deref()).map_err(|d| d.render(&source))?;
            let (states, algebraic, blocks, largest) = compiled.sorted.statistics();
            println!("model {}: {states} states, {algebraic} algebraic variables, {blocks} blocks, largest algebraic loop: {}",
                compiled.sorted.model.name, if largest == 0 { "none".to_owned() } else { format!("{largest} equations") });
            Ok(())
        }
        Command::Flat { file, model } => {
            let source = read(&file)?;
            let flat = moc::flat(&source, model.as_deref()).map_err(|d| d.render(&source))?;
            print!("{}", moc::flat_text(&flat));
            Ok(())
        }
    }
}

/// A fresh folder beside the output to package into.
fn tempfile_dir(target: &std::path::Path) -> Result<PathBuf, String> {
    let parent = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    let dir = parent.join(format!(".moc-build-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("error: {}: {e}", dir.display()))?;
    Ok(dir)
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}
