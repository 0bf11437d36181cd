//! `fmu simulate`: runs one Co-Simulation FMU from start to stop with a fixed communication
//! step, like fmpy's `simulate_fmu`. It is the co-simulation master of `cosim` run on a system
//! of one component ([`cosim::System::single`]): the same nanosecond clock, initialization and
//! termination (an FMU that asks to end the run ends it normally, with its last row). This
//! module turns the command line into that system:
//!
//! 1. `--set name=value` start values become bindings (parameters set before
//!    `fmi2SetupExperiment`, inputs in initialization mode);
//! 2. the columns of `--input` become signals fed into the inputs: continuous Real inputs
//!    interpolated linearly, discrete and Integer and Boolean ones held from the last row at or
//!    before the time (as fmpy does); a column in a display unit is converted;
//! 3. the recorded variables (outputs by default, or `--variables`) are read after
//!    initialization and after every step.
//!
//! The rows go to a CSV file in fmpy's convention, and optionally to a PNG plot; both are
//! written only when the run succeeded. Every name from the command line or the input file is
//! checked before the FMU runs; a failure says which file, column or variable caused it.

use std::path::{Path, PathBuf};

use ::cosim::ssp::Value;
use ::cosim::{Algorithm, Interpolation, Options, Results, Signal, System};
use fmi_import::modeldesc::{Causality, Variability, VariableKind};
use fmi_import::{BaseType, Fmu};

use crate::csv::Table;
use crate::output::{self, Pending};
use crate::{number, plot, units, Failure};

#[derive(clap::Args)]
pub struct Args {
    /// The .fmu file (or the folder of an unpacked FMU).
    pub fmu: PathBuf,
    /// Start time [default: the FMU's default experiment, else 0].
    #[arg(long, allow_negative_numbers = true)]
    pub start: Option<f64>,
    /// Stop time [default: the FMU's default experiment, else start + 1].
    #[arg(long, allow_negative_numbers = true)]
    pub stop: Option<f64>,
    /// Communication step [default: the FMU's default experiment, else (stop - start) / 500].
    #[arg(long)]
    pub step: Option<f64>,
    /// Relative tolerance passed to fmi2SetupExperiment [default: the FMU's default experiment].
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Input signals: a CSV file with "time" first and one column per input variable; "#" lines
    /// are comments, a header may give units ("omega [rpm]": the variable's unit or a display unit).
    #[arg(long, value_name = "CSV")]
    pub input: Option<PathBuf>,
    /// Where to write the results ("-" for standard output) [default: <model name>_out.csv].
    #[arg(long, value_name = "CSV")]
    pub output: Option<PathBuf>,
    /// Variables to record, separated by commas [default: all outputs].
    #[arg(long, value_delimiter = ',', value_name = "NAMES")]
    pub variables: Vec<String>,
    /// A start value, set before initialization; repeat for several.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Also draw the results into this PNG file.
    #[arg(long, value_name = "PNG")]
    pub plot: Option<PathBuf>,
    /// Variables to plot, separated by commas [default: the recorded ones].
    #[arg(long, value_delimiter = ',', value_name = "NAMES", requires = "plot")]
    pub plot_variables: Vec<String>,
    /// Turn on the FMU's debug logging (its messages are shown with --verbose).
    #[arg(long)]
    pub debug_logging: bool,
}

/// Start, stop and step after defaults are applied.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Experiment {
    start: f64,
    stop: f64,
    step: f64,
}

pub fn run(args: &Args, verbose: bool) -> Result<(), Failure> {
    let fmu = if args.fmu.is_dir() { Fmu::open_dir(&args.fmu)? } else { Fmu::open(&args.fmu)? };
    let file = args.fmu.display().to_string();
    let experiment = experiment(&fmu, args)?;
    let mut system = System::single(fmu.clone());
    system.components[0].logging_on = args.debug_logging;
    system.tolerance = args.tolerance.or(system.tolerance);
    for (setting, name, value) in start_values(&fmu, &file, &args.set)? {
        system.bind(0, &name, value).map_err(|e| Failure(format!("--set {setting}: {e}")))?;
    }
    if let Some(path) = &args.input {
        let table = Table::read(path)?;
        for (name, signal) in signals(&fmu, &file, &table)? {
            system.feed(0, &name, signal).map_err(|e| Failure(format!("{}: {e}", path.display())))?;
        }
    }
    let columns = recorded(&fmu, &file, args)?;
    let plotted = match &args.plot {
        Some(_) if args.plot_variables.is_empty() => columns.clone(),
        Some(_) => args.plot_variables.clone(),
        None => Vec::new(),
    };
    let mut names = columns.clone();
    for name in &plotted {
        if !names.contains(name) {
            names.push(name.clone());
        }
    }
    check_recorded(&fmu, &file, &names, &plotted)?;
    let output = args.output.clone().unwrap_or_else(|| PathBuf::from(format!("{}_out.csv", fmu.description().model_name)));
    let mut csv = Pending::new(&output, "results", ".csv")?;
    let mut png = args.plot.as_deref().map(|png| Pending::new(png, "plot", ".png")).transpose()?;

    let component = &system.components[0].name;
    let options = Options {
        start: Some(experiment.start),
        stop: Some(experiment.stop),
        step: experiment.step,
        algorithm: Algorithm::Jacobi,
        record: names.iter().map(|n| format!("{component}.{n}")).collect(),
        progress: false,
        extrapolate_inputs: false,
    };
    let results = ::cosim::run(&system, &options).map_err(|e| Failure(format!("{file}: {e}")))?;

    let mut written = Results::from_rows(columns.clone(), results.rows().map(|row| &row[..=columns.len()]));
    written.ended = results.ended.clone();
    csv.write(|out| written.write_csv_to(out, &columns))?;
    let mut files = vec![csv];
    if let Some(mut png) = png.take() {
        draw(&fmu, &mut png, &names, &plotted, &results)?;
        files.push(png);
    }
    output::commit(files)?;
    if let Some(ended) = &results.ended {
        eprintln!("{file}: the FMU ended the simulation at t = {} s (fmi2Terminated)", number(ended.time));
    }
    if verbose && output != Path::new("-") {
        eprintln!("{} rows written to {}", written.len(), output.display());
    }
    Ok(())
}

fn experiment(fmu: &Fmu, args: &Args) -> Result<Experiment, Failure> {
    let default = fmu.description().default_experiment.clone().unwrap_or_default();
    let start = args.start.or(default.start_time).unwrap_or(0.0);
    let stop = args.stop.or(default.stop_time).unwrap_or(start + 1.0);
    if !(start.is_finite() && stop.is_finite() && stop > start) {
        return Err(Failure(format!("the stop time {} must be after the start time {}", number(stop), number(start))));
    }
    let step = args.step.or(default.step_size).unwrap_or((stop - start) / 500.0);
    if !(step.is_finite() && step > 0.0) {
        return Err(Failure(format!("the step {} must be a positive number", number(step))));
    }
    let steps = ((stop - start) / step).ceil();
    if steps > 1e8 {
        return Err(Failure(format!("{steps} steps of {} are too many for one run", number(step))));
    }
    Ok(Experiment { start, stop, step })
}

/// The signals the input table feeds, by input name: each column checked against the FMU's
/// inputs, its unit against the input's, and converted to the input's unit.
fn signals(fmu: &Fmu, file: &str, table: &Table) -> Result<Vec<(String, Signal)>, Failure> {
    let csv = table.path.display();
    let md = fmu.description();
    let inputs: Vec<&str> = fmu.variables_with(Causality::Input).map(|v| v.name.as_str()).collect();
    let list = if inputs.is_empty() { "it has none".to_owned() } else { format!("inputs: {}", inputs.join(", ")) };
    table
        .names
        .iter()
        .zip(&table.units)
        .enumerate()
        .map(|(c, (name, unit))| {
            let not_an_input = |what: String| Failure(format!("{csv}: column \"{name}\" is not an input of {file}{what} ({list})"));
            let variable = fmu.variable(name).map_err(|_| not_an_input(String::new()))?;
            if variable.causality() != Causality::Input {
                let causality = variable.causality();
                let article = if matches!(causality, Causality::Input | Causality::Output | Causality::Independent) { "an" } else { "a" };
                return Err(not_an_input(format!(": it is {article} {causality}")));
            }
            let base = BaseType::of(&variable.kind);
            if base == BaseType::String {
                return Err(Failure(format!(
                    "{csv}: column \"{name}\" is a String input of {file}; a CSV file can feed only Real, Integer and Boolean inputs"
                )));
            }
            let mut values = table.columns[c].clone();
            if let Some(unit) = unit {
                if base != BaseType::Real {
                    return Err(Failure(format!("{csv}: column \"{name} [{unit}]\": \"{name}\" is an {base} input, which has no unit")));
                }
                let scale = units::reading(md, variable, unit).map_err(|why| Failure(format!("{csv}: column \"{name} [{unit}]\": {why}")))?;
                values.iter_mut().for_each(|v| *v = scale.read(*v));
            }
            let held = base != BaseType::Real || variable.variability() == Variability::Discrete;
            let interpolation = if held { Interpolation::Hold } else { Interpolation::Linear };
            let signal = Signal::new(table.time.clone(), values, interpolation).map_err(|why| Failure(format!("{csv}: column \"{name}\": {why}")))?;
            Ok((name.clone(), signal))
        })
        .collect()
}

/// The names of the variables to write: `--variables`, or all outputs.
fn recorded(fmu: &Fmu, file: &str, args: &Args) -> Result<Vec<String>, Failure> {
    if !args.variables.is_empty() {
        return Ok(args.variables.iter().map(|n| n.trim().to_owned()).collect());
    }
    let outputs: Vec<String> =
        fmu.variables_with(Causality::Output).filter(|v| !matches!(v.kind, VariableKind::String(_))).map(|v| v.name.clone()).collect();
    if outputs.is_empty() {
        return Err(Failure(format!("{file} has no outputs; name the variables to record with --variables")));
    }
    Ok(outputs)
}

/// Every recorded and plotted name is a variable of the FMU that has numbers.
fn check_recorded(fmu: &Fmu, file: &str, names: &[String], plotted: &[String]) -> Result<(), Failure> {
    for name in names {
        let option = if plotted.contains(name) { "--plot-variables" } else { "--variables" };
        let variable = fmu.variable(name).map_err(|_| Failure(format!("{option}: {file} has no variable \"{name}\"")))?;
        if BaseType::of(&variable.kind) == BaseType::String {
            let what = if plotted.contains(name) { "plotted" } else { "recorded" };
            return Err(Failure(format!("{option}: \"{name}\" is a String variable of {file}, which cannot be {what}")));
        }
    }
    Ok(())
}

/// The start values from `--set`: the setting as given, the variable's name, and the value
/// parsed for the variable's type.
fn start_values(fmu: &Fmu, file: &str, settings: &[String]) -> Result<Vec<(String, String, Value)>, Failure> {
    settings
        .iter()
        .map(|setting| {
            let fail = |why: String| Failure(format!("--set {setting}: {why}"));
            let (name, text) = setting.split_once('=').ok_or_else(|| fail("expected NAME=VALUE".into()))?;
            let (name, text) = (name.trim(), text.trim());
            let variable = fmu.variable(name).map_err(|_| fail(format!("{file} has no variable \"{name}\"")))?;
            let not = |what: &str| fail(format!("\"{text}\" is not {what}, which \"{name}\" is"));
            let start = match &variable.kind {
                VariableKind::Real(_) => Value::Real(text.parse().map_err(|_| not("a Real number"))?),
                VariableKind::Integer(_) => Value::Integer(text.parse().map_err(|_| not("an Integer"))?),
                VariableKind::Enumeration(e) => {
                    let items = e.declared_type.as_deref().and_then(|t| fmu.description().simple_type(t));
                    let item = items.and_then(|t| match &t.kind {
                        fmi_import::modeldesc::SimpleTypeKind::Enumeration(e) => {
                            e.items.iter().find(|i| i.name == text).map(|i| i.value)
                        }
                        _ => None,
                    });
                    let value = match item {
                        Some(value) => value,
                        None => text.parse().map_err(|_| not("an item or Integer of the enumeration"))?,
                    };
                    Value::Integer(value)
                }
                VariableKind::Boolean(_) => Value::Boolean(match text {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    _ => return Err(not("a Boolean (true, false, 1 or 0)")),
                }),
                VariableKind::String(_) => Value::String(text.to_owned()),
            };
            Ok((setting.clone(), name.to_owned(), start))
        })
        .collect()
}

/// Draws the plotted variables, each in its display unit, into `png`.
fn draw(fmu: &Fmu, png: &mut Pending, names: &[String], plotted: &[String], results: &Results) -> Result<(), Failure> {
    let time = results.times();
    let values: Vec<(String, Option<String>, Vec<f64>)> = plotted
        .iter()
        .map(|name| {
            let column = 1 + names.iter().position(|n| n == name).expect("plotted variables are recorded");
            let raw: Vec<f64> = results.rows().map(|row| row[column]).collect();
            let scale = fmu.variable(name).ok().and_then(|v| units::display(fmu.description(), v));
            match scale {
                Some(scale) => (name.clone(), Some(scale.unit.clone()), raw.iter().map(|&v| scale.show(v)).collect()),
                None => (name.clone(), None, raw),
            }
        })
        .collect();
    let series: Vec<plot::Series> =
        values.iter().map(|(name, unit, values)| plot::Series { name, unit: unit.as_deref(), values }).collect();
    let shown = png.path().display().to_string();
    let Some(path) = png.temporary_path() else {
        return Err(Failure("--plot: a plot cannot go to standard output; give a .png file".into()));
    };
    if plot::plot_as(path, &shown, &time, &series)? == plot::Text::Unlabelled {
        eprintln!("note: {shown} has no text: no font found (install fonts-dejavu-core or set FMU_PLOT_FONT to a .ttf file)");
    }
    Ok(())
}
