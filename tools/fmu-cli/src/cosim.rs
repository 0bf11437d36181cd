//! `fmu cosim`: runs an SSP system of Co-Simulation FMUs with the project's master
//! (`cosim`: fixed communication step, Jacobi or Gauss–Seidel order) and writes the recorded
//! variables as CSV in fmpy's convention (`--output -`: to standard output), optionally also as
//! a PNG plot in the variables' display units. Files are written only when the run succeeded.
//! A long run shows a progress bar on the terminal.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use ::cosim::{Algorithm, Options, Results, System};

use crate::output::{self, Pending};
use crate::{number, plot, units, Failure};

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Order {
    Jacobi,
    GaussSeidel,
}

#[derive(clap::Args)]
pub struct Args {
    /// The system: an .ssp archive, a SystemStructure.ssd, or a folder holding one.
    pub system: PathBuf,
    /// Start time [default: the system's default experiment, else 0].
    #[arg(long, allow_negative_numbers = true)]
    pub start: Option<f64>,
    /// Stop time [default: the system's default experiment].
    #[arg(long)]
    pub stop: Option<f64>,
    /// Communication step (s).
    #[arg(long, default_value_t = 1e-3)]
    pub step: f64,
    /// Order in which the components step and exchange values.
    #[arg(long, value_enum, default_value = "jacobi")]
    pub algorithm: Order,
    /// Where to write the results ("-" for standard output) [default: <system name>_out.csv].
    #[arg(long, value_name = "CSV")]
    pub output: Option<PathBuf>,
    /// Variables to record as Component.variable, separated by commas [default: all outputs].
    #[arg(long, value_delimiter = ',', value_name = "NAMES")]
    pub variables: Vec<String>,
    /// Also draw the results into this PNG file.
    #[arg(long, value_name = "PNG")]
    pub plot: Option<PathBuf>,
    /// Variables to plot, separated by commas [default: the recorded ones].
    #[arg(long, value_delimiter = ',', value_name = "NAMES", requires = "plot")]
    pub plot_variables: Vec<String>,
    /// First-order input extrapolation: pass output derivatives as input derivatives on every
    /// Real connection whose source has maxOutputDerivativeOrder >= 1 and whose receiver
    /// canInterpolateInputs.
    #[arg(long)]
    pub extrapolate_inputs: bool,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let system = System::load(&args.system)?;
    let options = Options {
        start: args.start,
        stop: args.stop,
        step: args.step,
        algorithm: match args.algorithm {
            Order::Jacobi => Algorithm::Jacobi,
            Order::GaussSeidel => Algorithm::GaussSeidel,
        },
        record: args.variables.clone(),
        progress: std::io::stderr().is_terminal(),
        extrapolate_inputs: args.extrapolate_inputs,
    };
    let output = args.output.clone().unwrap_or_else(|| PathBuf::from(format!("{}_out.csv", system.name)));
    let mut csv = Pending::new(&output, "results", ".csv")?;
    let png = args.plot.as_deref().map(|png| Pending::new(png, "plot", ".png")).transpose()?;
    if png.as_ref().is_some_and(Pending::is_stdout) {
        return Err(Failure("--plot: a plot cannot go to standard output; give a .png file".into()));
    }
    let results = ::cosim::run(&system, &options)?;
    csv.write(|out| results.write_csv_to(out, &results.names))?;
    let mut files = vec![csv];
    let mut unlabelled = false;
    if let Some(png) = png {
        let names = if args.plot_variables.is_empty() { results.names.clone() } else { args.plot_variables.clone() };
        let path = png.temporary_path().expect("not standard output");
        unlabelled = plot_results_as(&system, &results, &names, path, &png.path().display().to_string())? == plot::Text::Unlabelled;
        files.push(png);
    }
    output::commit(files)?;
    // What was written goes to stderr when the results go to stdout.
    let say = |line: String| if output == Path::new("-") { eprintln!("{line}") } else { println!("{line}") };
    if let Some(ended) = &results.ended {
        say(format!("component \"{}\" ended the simulation at t = {} s (fmi2Terminated)", ended.component, number(ended.time)));
    }
    if output != Path::new("-") {
        say(format!("{} communication points of {} variables written to {}", results.len(), results.names.len(), output.display()));
    }
    if let Some(png) = &args.plot {
        if unlabelled {
            eprintln!("note: no TrueType font found, the plot has no labels (set FMU_PLOT_FONT to a .ttf file)");
        }
        say(format!("plot written to {}", png.display()));
    }
    Ok(())
}

/// Draws recorded variables of `results` into `path`, each in the display unit its FMU
/// declares (else its unit), labelled with it.
pub fn plot_results(system: &System, results: &Results, names: &[String], path: &Path) -> Result<plot::Text, Failure> {
    plot_results_as(system, results, names, path, &path.display().to_string())
}

fn plot_results_as(system: &System, results: &Results, names: &[String], path: &Path, shown: &str) -> Result<plot::Text, Failure> {
    let mut columns = Vec::with_capacity(names.len());
    for name in names {
        let values = results.column(name).ok_or_else(|| {
            Failure(format!("cannot plot \"{name}\": it is not recorded (recorded: {})", results.names.join(", ")))
        })?;
        let scale = name.split_once('.').and_then(|(component, variable)| {
            let c = &system.components[system.component(component)?];
            let v = c.fmu.variable(variable).ok()?;
            units::display(c.fmu.description(), v)
        });
        match scale {
            Some(scale) => columns.push((name.as_str(), Some(scale.unit.clone()), values.iter().map(|&v| scale.show(v)).collect())),
            None => columns.push((name.as_str(), None, values)),
        }
    }
    let series: Vec<plot::Series> =
        columns.iter().map(|(name, unit, values)| plot::Series { name, unit: unit.as_deref(), values }).collect();
    plot::plot_as(path, shown, &results.times(), &series)
}
