//! Running cargo on a generated crate: offline first (the lock file pins every crate, and
//! after one build they are all in cargo's registry cache), online when offline resolution
//! fails; and telling the user what is going on, since a first build compiles the runtime and
//! nalgebra for about a minute.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{ExitStatus, Stdio};
use std::time::{Duration, Instant};

use fmu_package::Toolchain;

use super::BuildError;

/// Whether a build reports what it does on stderr.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Nothing but errors (tests, scripts).
    Quiet,
    /// A line saying what is compiled, a spinner with cargo's current step where stderr is a
    /// terminal, and the time it took.
    Shown,
}

struct Run {
    status: ExitStatus,
    stderr: String,
}

/// Compiles the crate in `crate_dir` (release) with `toolchain` into `target`; `what` names it
/// for the user.
pub fn build(crate_dir: &Path, target: &Path, toolchain: &Toolchain, what: &str, progress: Progress) -> Result<(), BuildError> {
    let started = Instant::now();
    if progress == Progress::Shown {
        eprintln!("moc: {what}…");
    }
    let mut run = cargo(crate_dir, target, toolchain, true, progress)?;
    // Cargo's offline errors remind of the flag ("… you're using offline mode (--offline)",
    // "… but --offline was specified"); then the registry is needed once.
    if !run.status.success() && run.stderr.contains("offline") {
        if progress == Progress::Shown {
            eprintln!("moc: some crates are not in cargo's cache; fetching them from the registry");
        }
        run = cargo(crate_dir, target, toolchain, false, progress)?;
    }
    if !run.status.success() {
        return Err(BuildError::Compile { status: run.status, crate_dir: crate_dir.to_owned(), stderr: run.stderr });
    }
    if progress == Progress::Shown {
        eprintln!("moc: compiled in {:.0} s", started.elapsed().as_secs_f64());
    }
    Ok(())
}

fn cargo(crate_dir: &Path, target: &Path, toolchain: &Toolchain, offline: bool, progress: Progress) -> Result<Run, BuildError> {
    let mut command = toolchain.cargo_build(true, target);
    command.current_dir(crate_dir).args(["--color", "never"]);
    if offline {
        command.arg("--offline");
    }
    if progress == Progress::Quiet {
        command.arg("--quiet");
    }
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|source| BuildError::Io { path: toolchain.cargo.clone(), source })?;
    let spinner = (progress == Progress::Shown).then(|| {
        let spinner = indicatif::ProgressBar::new_spinner();
        spinner.enable_steady_tick(Duration::from_millis(120));
        spinner
    });
    let mut stderr = String::new();
    let pipe = child.stderr.take().expect("stderr is piped");
    for line in BufReader::new(pipe).lines().map_while(Result::ok) {
        if let Some(spinner) = &spinner {
            let step = line.trim_start();
            if ["Compiling", "Downloading", "Downloaded", "Updating", "Locking"].iter().any(|s| step.starts_with(s)) {
                spinner.set_message(step.to_owned());
            }
        }
        stderr.push_str(&line);
        stderr.push('\n');
    }
    if let Some(spinner) = spinner {
        spinner.finish_and_clear();
    }
    let status = child.wait().map_err(|source| BuildError::Io { path: "cargo".into(), source })?;
    Ok(Run { status, stderr })
}
