//! `studies`: studies with the tractor model.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use studies::SteadyState;

#[derive(Parser)]
#[command(version, about = "Studies with the TractorEngine model")]
struct Args {
    #[command(subcommand)]
    study: Study,
}

#[derive(Subcommand)]
enum Study {
    /// The steady-state frequency response of TractorEngine: amplitude and phase (relative to
    /// the imbalance force) of every output against the crank speed, for any parameter values
    /// (docs/support-design.md). Writes a CSV; prints y_d, F_d and delta.
    Frequency {
        /// Lowest crank speed (rad/s).
        #[arg(long, default_value_t = 50.0)]
        from: f64,
        /// Highest crank speed (rad/s).
        #[arg(long, default_value_t = 200.0)]
        to: f64,
        /// Number of speeds, evenly spaced.
        #[arg(long, default_value_t = 16)]
        speeds: usize,
        /// A parameter or input value, NAME=VALUE in SI units (repeatable), e.g. --set c_d=250e3.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Where to write the CSV (default: <target>/studies/frequency-response.csv).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The field-work cycle through cosim three ways: a passive 300 kN/m, 3000 N.s/m support,
    /// the hand-written schedule of examples/field-work, and the optimised schedule; prints
    /// and writes RMS and peaks of y_d and F_d (cycle and surges) and overlay plots.
    Compare {
        /// The optimised schedule (table-FMU CSV); default: optimise now with --weight.
        #[arg(long)]
        schedule: Option<PathBuf>,
        /// Weight of the power unit's amplitude in the objective, in [0, 1].
        #[arg(long, default_value_t = 0.5)]
        weight: f64,
        /// Output folder (default: <target>/studies/compare).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The optimal adaptive support schedule: c_d(omega) and alpha_d(omega) within the
    /// support's range minimising w*A/A_ref + (1-w)*F/F_ref at each speed (docs/support-design.md);
    /// writes the schedule as a table-FMU CSV, its plots and the amplitude/force trade-off.
    Schedule {
        /// Lowest speed of the working range (rad/s).
        #[arg(long, default_value_t = 50.0)]
        from: f64,
        /// Highest speed of the working range (rad/s).
        #[arg(long, default_value_t = 220.0)]
        to: f64,
        /// Number of speeds, evenly spaced.
        #[arg(long, default_value_t = 35)]
        speeds: usize,
        /// Support stiffness range (N/m).
        #[arg(long, default_value_t = 150e3)]
        c_d_min: f64,
        #[arg(long, default_value_t = 450e3)]
        c_d_max: f64,
        /// Support damping range (N.s/m).
        #[arg(long, default_value_t = 1000.0)]
        alpha_d_min: f64,
        #[arg(long, default_value_t = 8000.0)]
        alpha_d_max: f64,
        /// Weight of the power unit's amplitude, in [0, 1]; the transmitted force gets 1 - w.
        #[arg(long, default_value_t = 0.5)]
        weight: f64,
        /// Largest stroke amplitude of the support (m).
        #[arg(long)]
        stroke_limit: Option<f64>,
        /// Output folder (default: <target>/studies/schedule).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Build TractorEngine.fmu, then sweep the crank speed 50–200 rad/s for supports of 250,
    /// 300 and 350 kN/m and report the power unit's steady-state amplitude.
    PaperSweep {
        /// Where to write the CSV (default: <target>/studies/paper-sweep.csv).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Folder for the figures (default: <target>/studies/figures).
        #[arg(long)]
        figures: Option<PathBuf>,
    },
    /// Build the three FMUs of examples/field-work (load profile, tractor, support controller),
    /// assemble the SSP system and run it 60 s with 1 ms steps; write CSV and a PNG plot.
    FieldWork {
        /// Output folder (default: <target>/examples).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Gauss-Seidel order instead of Jacobi.
        #[arg(long)]
        gauss_seidel: bool,
    },
    /// The field-work system at a coarse step with inputs held and with first-order input
    /// extrapolation, against a fine-step reference: errors of y_d and F_d.
    Extrapolation {
        /// Coarse communication step (s).
        #[arg(long, default_value_t = 0.01)]
        step: f64,
        /// Step of the reference run (s).
        #[arg(long, default_value_t = 1e-4)]
        reference_step: f64,
        /// Stop time (s).
        #[arg(long, default_value_t = 60.0)]
        stop: f64,
    },
    /// Run a study (design of experiments, Monte Carlo) on TractorEngine.fmu through the
    /// importer, the points in parallel: each CSV row sets the named variables, runs from rest
    /// at constant inputs with t_k = k*h and reads the steady-state amplitude and phase of y_d
    /// and F_d (docs/studies.md).
    Doe {
        /// Points CSV: header = FMU variable names, one row per point, `#` comment lines.
        #[arg(long)]
        points: PathBuf,
        /// Where to write the results CSV (input columns + amplitude/phase columns).
        #[arg(long)]
        out: PathBuf,
        /// Time simulated before the response is read (s).
        #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
        settle: f64,
        /// Communication step h (s).
        #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
        step: f64,
        /// The FMU (default: build target/fmu/TractorEngine.fmu).
        #[arg(long)]
        fmu: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    match Args::parse().study {
        Study::PaperSweep { csv, figures } => paper_sweep(csv, figures),
        Study::Frequency { from, to, speeds, set, out } => frequency(from, to, speeds, &set, out),
        Study::Compare { schedule, weight, out } => compare(schedule, weight, out),
        Study::Schedule { from, to, speeds, c_d_min, c_d_max, alpha_d_min, alpha_d_max, weight, stroke_limit, out } => {
            let bounds = studies::schedule::Bounds { c_d: (c_d_min, c_d_max), alpha_d: (alpha_d_min, alpha_d_max) };
            let objective = studies::schedule::Objective { weight, stroke_limit, ..Default::default() };
            schedule(from, to, speeds, bounds, objective, out)
        }
        Study::FieldWork { out, gauss_seidel } => field_work(out, gauss_seidel),
        Study::Extrapolation { step, reference_step, stop } => extrapolation(step, reference_step, stop),
        Study::Doe { points, out, settle, step, fmu } => doe(&points, &out, settle, step, fmu),
    }
}

fn field_work(out: Option<PathBuf>, gauss_seidel: bool) -> ExitCode {
    let out = out.unwrap_or_else(|| fmu_build::target_dir().join("examples"));
    let assembled = match studies::field_work::assemble(&out) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("studies: building the field-work system: {e}");
            return ExitCode::FAILURE;
        }
    };
    println!("system: {} (also {})", assembled.folder.display(), assembled.archive.display());
    let outcome = (|| -> Result<(PathBuf, PathBuf), fmu_cli::Failure> {
        let system = cosim::System::load(&assembled.archive)?;
        let options = cosim::Options {
            start: None,
            stop: None,
            step: 1e-3,
            algorithm: if gauss_seidel { cosim::Algorithm::GaussSeidel } else { cosim::Algorithm::Jacobi },
            // The recorded outputs, and the speed and stiffness as the tractor sees them (in its
            // display units rpm and kN/m in the plot).
            record: studies::field_work::RECORDED.iter().chain(&["TractorEngine.omega", "TractorEngine.c_d"]).map(|s| s.to_string()).collect(),
            progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
            extrapolate_inputs: false,
        };
        let results = cosim::run(&system, &options)?;
        let csv = out.join("field-work.csv");
        results.write_csv(&csv).map_err(|e| fmu_cli::Failure(format!("{}: {e}", csv.display())))?;
        let png = out.join("field-work.png");
        let plotted: Vec<String> = ["TractorEngine.omega", "LoadProfile.M_res", "TractorEngine.c_d", "TractorEngine.y_d", "TractorEngine.F_d"]
            .map(String::from)
            .to_vec();
        fmu_cli::cosim::plot_results(&system, &results, &plotted, &png)?;
        Ok((csv, png))
    })();
    match outcome {
        Ok((csv, png)) => {
            println!("CSV: {}
PNG: {}", csv.display(), png.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("studies: {}", e.0);
            ExitCode::FAILURE
        }
    }
}

fn extrapolation(step: f64, reference_step: f64, stop: f64) -> ExitCode {
    let out = fmu_build::target_dir().join("examples");
    let outcome = (|| -> Result<String, fmu_cli::Failure> {
        let assembled = studies::field_work::assemble(&out).map_err(|e| fmu_cli::Failure(e.to_string()))?;
        let system = cosim::System::load(&assembled.archive)?;
        let comparison = studies::extrapolation::compare(&system, step, reference_step, stop)?;
        Ok(studies::extrapolation::to_table(&comparison))
    })();
    match outcome {
        Ok(table) => {
            println!("field-work, {stop} s, against a {} ms reference:\n\n{table}", reference_step * 1e3);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("studies: {}", e.0);
            ExitCode::FAILURE
        }
    }
}

fn paper_sweep(csv: Option<PathBuf>, figures: Option<PathBuf>) -> ExitCode {
    let fmu = match fmu_build::build_tractor_engine(&fmu_build::target_dir().join("fmu"), &fmu_build::Options::release()) {
        Ok(path) => path,
        Err(e) => {
            eprintln!("studies: building the FMU: {e}");
            return ExitCode::FAILURE;
        }
    };
    println!("FMU: {}", fmu.display());
    let responses = match studies::paper_sweep() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("studies: {e}");
            return ExitCode::FAILURE;
        }
    };
    println!("\nSteady-state amplitude of the power unit (y_d), alpha_d = 3000 N.s/m:\n");
    print!("{}", studies::to_table(&responses));
    let path = csv.unwrap_or_else(|| fmu_build::target_dir().join("studies/paper-sweep.csv"));
    if let Some(dir) = path.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    if let Err(e) = std::fs::write(&path, studies::to_csv(&responses)) {
        eprintln!("studies: writing {}: {e}", path.display());
        return ExitCode::FAILURE;
    }
    println!("\nCSV: {}", path.display());
    let dir = figures.unwrap_or_else(|| fmu_build::target_dir().join("studies/figures"));
    match studies::figures::write_figures(&dir) {
        Ok(written) => {
            println!("Figures (PNG, SVG, CSV) in {}:", dir.display());
            for file in written.files.iter().filter(|f| f.extension().is_some_and(|e| e == "png")) {
                println!("  {}", file.file_name().unwrap_or_default().to_string_lossy());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("studies: the figures: {e}");
            ExitCode::FAILURE
        }
    }
}

fn doe(points: &std::path::Path, out: &std::path::Path, settle: f64, step: f64, fmu: Option<PathBuf>) -> ExitCode {
    let fmu = match fmu {
        Some(path) => path,
        None => match fmu_build::build_tractor_engine(&fmu_build::target_dir().join("fmu"), &fmu_build::Options::release()) {
            Ok(path) => path,
            Err(e) => {
                eprintln!("studies: building the FMU: {e}");
                return ExitCode::FAILURE;
            }
        },
    };
    let settings = SteadyState { settle_time: settle, step };
    match studies::doe::run_file(points, out, &fmu, settings, std::io::IsTerminal::is_terminal(&std::io::stderr())) {
        Ok(summary) => {
            println!("{} points, {} steps each, in {:.2} s: {}", summary.points, summary.steps_per_point, summary.seconds, out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("studies: {e}");
            ExitCode::FAILURE
        }
    }
}

fn schedule(from: f64, to: f64, count: usize, bounds: studies::schedule::Bounds, objective: studies::schedule::Objective, out: Option<PathBuf>) -> ExitCode {
    let request = match studies::schedule::Request::over(from, to, count, bounds, objective) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("studies schedule: {e}");
            return ExitCode::FAILURE;
        }
    };
    let dir = out.unwrap_or_else(|| fmu_build::target_dir().join("studies/schedule"));
    let started = std::time::Instant::now();
    let written = match studies::design::write_schedule(&request, &dir) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("studies schedule: {e}");
            return ExitCode::FAILURE;
        }
    };
    println!("{:>14}{:>14}{:>18}{:>10}{:>14}{:>14}{:>14}", "omega [rad/s]", "c_d [kN/m]", "alpha_d [N.s/m]", "cost", "y_d [mm]", "F_d [N]", "stroke [mm]");
    for s in &written.settings {
        println!(
            "{:>14}{:>14.1}{:>18.0}{:>10.4}{:>14.4}{:>14.1}{:>14.4}",
            s.omega, s.c_d / 1e3, s.alpha_d, s.cost, s.optimum.amplitude * 1e3, s.optimum.force, s.optimum.stroke * 1e3
        );
        if let Some(limit) = objective.stroke_limit {
            if s.optimum.stroke > limit * 1.001 {
                println!("{:>14}  warning: no support in the range keeps the stroke within {} mm here", "", limit * 1e3);
            }
        }
    }
    let n = written.settings.len() as f64;
    println!(
        "\nmean cost {:.4} (the reference support {} N/m, {} N.s/m: 1), {:.2} s",
        written.settings.iter().map(|s| s.cost).sum::<f64>() / n,
        objective.reference.0,
        objective.reference.1,
        started.elapsed().as_secs_f64()
    );
    println!("schedule: {}", written.schedule_csv.display());
    println!("figures and CSVs in {}", dir.display());
    ExitCode::SUCCESS
}

fn compare(schedule: Option<PathBuf>, weight: f64, out: Option<PathBuf>) -> ExitCode {
    let out = out.unwrap_or_else(|| fmu_build::target_dir().join("studies/compare"));
    let outcome = (|| -> Result<studies::comparison::Comparison, String> {
        if !(0.0..=1.0).contains(&weight) {
            return Err(format!("--weight: the weight {weight} is outside [0, 1]"));
        }
        if let Some(path) = &schedule {
            if !path.is_file() {
                return Err(format!("--schedule: {} is not a file", path.display()));
            }
        }
        std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
        let passive = out.join("passive-schedule.csv");
        std::fs::write(&passive, studies::comparison::passive_schedule(300e3, 3000.0)).map_err(|e| format!("{}: {e}", passive.display()))?;
        let optimised = match schedule {
            Some(path) => path,
            None => {
                let objective = studies::schedule::Objective { weight, ..Default::default() };
                let request = studies::schedule::Request::over(50.0, 220.0, 35, Default::default(), objective).map_err(|e| e.to_string())?;
                let settings = studies::schedule::optimise(&request).map_err(|e| e.to_string())?;
                let path = out.join("support-schedule-optimal.csv");
                std::fs::write(&path, studies::schedule::to_table_csv(&settings, &request)).map_err(|e| format!("{}: {e}", path.display()))?;
                path
            }
        };
        let variant = |name: &str, schedule: PathBuf| studies::comparison::Variant { name: name.into(), schedule };
        let variants = [
            variant("passive", passive),
            variant("hand-written", studies::field_work::sources().join("support-schedule.csv")),
            variant("optimised", optimised),
        ];
        studies::comparison::compare(&variants, weight, &out)
    })();
    match outcome {
        Ok(c) => {
            println!("Field-work cycle, 60 s, 1 ms Jacobi; objective w*V(y_d)/V_passive + (1-w)*V(F_d)/V_passive with w = {weight}:\n");
            print!("{}", studies::comparison::to_table(&c.outcomes));
            if let (Some(first), Some(last)) = (c.outcomes.first(), c.outcomes.last()) {
                println!("\n{} against {}: objective {:.4} vs {:.4} ({:+.1} %)", last.name, first.name, last.objective, first.objective, 100.0 * (last.objective / first.objective - 1.0));
            }
            println!("files in {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("studies compare: {e}");
            ExitCode::FAILURE
        }
    }
}

fn frequency(from: f64, to: f64, count: usize, set: &[String], out: Option<PathBuf>) -> ExitCode {
    let outcome = (|| -> Result<(studies::frequency::Response, PathBuf), String> {
        studies::schedule::check_speed_range(from, to, count).map_err(|e| e.to_string())?;
        let mut parameters = Vec::new();
        for item in set {
            let (name, value) = item.split_once('=').ok_or_else(|| format!("--set {item}: expected NAME=VALUE"))?;
            let value: f64 = value.trim().parse().map_err(|_| format!("--set {item}: {:?} is not a number", value.trim()))?;
            parameters.push((name.trim(), value));
        }
        let omegas = studies::frequency::speeds(from, to, count);
        let response = studies::frequency::frequency_response(&tractor_engine::TractorEngine::default(), &parameters, "omega", &omegas).map_err(|e| format!("--set: {e}"))?;
        let path = out.unwrap_or_else(|| fmu_build::target_dir().join("studies/frequency-response.csv"));
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(&path, studies::frequency::to_csv(&response)).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok((response, path))
    })();
    match outcome {
        Ok((r, path)) => {
            let column = |name: &str| r.output(name).expect("a TractorEngine output");
            let (y_d, f_d, delta) = (column("y_d"), column("F_d"), column("delta"));
            println!("{:>14}{:>14}{:>14}{:>14}{:>14}{:>14}", "omega [rad/s]", "y_d [mm]", "phase [deg]", "F_d [N]", "phase [deg]", "delta [mm]");
            for p in &r.points {
                println!(
                    "{:>14}{:>14.4}{:>14.2}{:>14.1}{:>14.2}{:>14.4}",
                    p.speed, p.amplitude[y_d] * 1e3, p.phase[y_d].to_degrees(), p.amplitude[f_d], p.phase[f_d].to_degrees(), p.amplitude[delta] * 1e3
                );
            }
            println!("\nCSV (every output): {}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("studies frequency: {e}");
            ExitCode::FAILURE
        }
    }
}
