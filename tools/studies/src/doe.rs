//! Design-of-experiments and Monte-Carlo studies over the packaged TractorEngine.fmu.
//!
//! A study is a list of points read from a CSV file: the header names FMU variables (any Real
//! parameter or input of the FMU, e.g. `omega`, `c_d`, `alpha_d`, `m_d`, `U`), each further row
//! is one point. Lines whose first non-blank character is `#` are comments, blank lines are
//! skipped, cells are trimmed, a header cell may be written in double quotes.
//!
//! Each point runs the FMU **through [`fmi_import`]** — the product as a host loads it from the
//! `.fmu`, not the in-process model — in one instance of its own:
//!
//! 1. `fmi2Instantiate` (Co-Simulation, logging off), `fmi2SetupExperiment` with no tolerance,
//!    start time 0 and no stop time, `fmi2EnterInitializationMode`;
//! 2. one `fmi2SetReal` with the point's values (in initialization mode, so parameters with
//!    `initial="exact"` and inputs can be set), `fmi2ExitInitializationMode`: the FMU starts at
//!    rest in the static equilibrium of those values;
//! 3. `n = round(settle_time / h)` steps (`f64::round`: halves away from zero) of
//!    `fmi2DoStep(t_k, h)` with the communication points **`t_k = (k as f64)·h` exactly**,
//!    `k = 0, …, n − 1` (not a running sum `t += h`); the inputs stay constant;
//! 4. at `t_n` the steady-state response is read from the state, as
//!    [`crate::steady_state_response`] does: with `Ω = k·omega` (`k` the FMU's Integer `k`,
//!    `omega` read back from the FMU) and `θ` the crank angle,
//!    `amplitude_y_d = √(x² + (ẏ_d/Ω)²)`, `phase_y_d = wrap(atan2(x, ẏ_d/Ω) − k·θ)` with
//!    `x = −ÿ_d/Ω²` (`ÿ_d` the FMU's `der(y_d_dot)`): the oscillating part of `y_d` alone, without
//!    the static deflection a reaction moment `M_res` adds to `y_d`; and the
//!    same for the support force from `F_d` and its time derivative `Ḟ_d`
//!    (`fmi2GetRealOutputDerivatives`, order 1): `amplitude_F_d = √(F_d² + (Ḟ_d/Ω)²)`,
//!    `phase_F_d = wrap(atan2(F_d, Ḟ_d/Ω) − k·θ)`. Phases are relative to the imbalance force
//!    `U·Ω²·sin(k·θ)`, wrapped into (−π, π].
//!
//! The reading assumes a steady vibration at the single frequency `Ω` about the static
//! equilibrium: a linear support (`c_d3 = 0`), no road input (`z1 = z2 = 0`) and a settle time
//! long enough for the free vibration to die out (the slowest mode decays as e^(−1.1 t): 30 s
//! leave 1e-14 of it). Another host that makes the same calls in the same order with the same
//! numbers gets the same bits: `examples/dask-study/study.py` does so through fmpy.
//!
//! Points run in parallel on rayon's pool (all cores unless `RAYON_NUM_THREADS` says
//! otherwise), one FMU instance per point; the opened [`fmi_import::Fmu`] (one unpacked copy, one
//! loaded library) is shared by all threads — it is `Send + Sync`, checked below at compile
//! time. Results come back in input order.
//!
//! The output CSV has the input columns and then [`RESULT_COLUMNS`]; every number is written with
//! Rust's `{}` (the shortest digits that read back to the same bits, never an exponent), so
//! nothing is lost. A bad input file, bad settings or a failed point are an error and nothing is
//! written.

use std::path::{Path, PathBuf};

use fmi_import::modeldesc::{Causality, Initial, Variability, VariableKind};
use fmi_import::Fmu;
use rayon::prelude::*;

use crate::SteadyState;

/// Result columns appended to the input columns, in this order: the amplitude (m) and phase
/// (rad) of the power unit's displacement `y_d`, the amplitude (N) and phase (rad) of the
/// support force `F_d`.
pub const RESULT_COLUMNS: [&str; 4] = ["amplitude_y_d", "phase_y_d", "amplitude_F_d", "phase_F_d"];

// The FMU handle is shared by the worker threads.
const _: fn() = || {
    fn shared<T: Send + Sync>() {}
    shared::<Fmu>();
};

/// What can go wrong with a study. Nothing is written when any of these happens.
#[derive(Debug, thiserror::Error)]
pub enum DoeError {
    /// The points file is malformed, or names a variable the FMU cannot take.
    #[error("{}:{line}: {message}", file.display())]
    Input { file: PathBuf, line: usize, message: String },
    /// A settle time or step that is not a positive number.
    #[error("{0}")]
    Settings(String),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    /// The FMU could not be opened.
    #[error("opening {}: {source}", path.display())]
    Open { path: PathBuf, source: fmi_import::Error },
    /// A point failed in the FMU.
    #[error("{}:{line}: the point failed: {source}", file.display())]
    Point { file: PathBuf, line: usize, source: fmi_import::Error },
}

/// The points of a study as read from their file.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// The file the points came from (for messages).
    pub file: PathBuf,
    /// 1-based line of the header.
    pub header_line: usize,
    /// The variable names of the header, in order.
    pub variables: Vec<String>,
    pub points: Vec<Point>,
}

/// One row of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// 1-based line in the file.
    pub line: usize,
    /// One value per variable of the header.
    pub values: Vec<f64>,
}

/// The steady-state response at one point (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    pub amplitude_y_d: f64,
    pub phase_y_d: f64,
    pub amplitude_f_d: f64,
    pub phase_f_d: f64,
}

impl Outcome {
    /// The values in the order of [`RESULT_COLUMNS`].
    pub fn values(&self) -> [f64; 4] {
        [self.amplitude_y_d, self.phase_y_d, self.amplitude_f_d, self.phase_f_d]
    }
}

/// Reads the points file at `path` (syntax only; [`check_variables`] checks the names against
/// an FMU).
pub fn read_points(path: &Path) -> Result<Study, DoeError> {
    let text = std::fs::read_to_string(path).map_err(|source| DoeError::Io { path: path.to_owned(), source })?;
    parse_points(&text, path)
}

/// Parses a points CSV; `file` names it in errors.
pub fn parse_points(text: &str, file: &Path) -> Result<Study, DoeError> {
    let error = |line: usize, message: String| DoeError::Input { file: file.to_owned(), line, message };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(error(1, "no header: the file is empty or holds only comments".into()));
    };
    let mut variables: Vec<String> = Vec::new();
    for (i, cell) in header.split(',').enumerate() {
        let cell = cell.trim();
        let name = cell.strip_prefix('"').and_then(|c| c.strip_suffix('"')).unwrap_or(cell).trim();
        if name.is_empty() {
            return Err(error(header_line, format!("column {} of the header has no name", i + 1)));
        }
        if variables.iter().any(|v| v == name) {
            return Err(error(header_line, format!("column {}: variable {name} appears twice in the header", i + 1)));
        }
        variables.push(name.to_owned());
    }
    let mut points = Vec::new();
    for (line, row) in lines {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if cells.len() != variables.len() {
            return Err(error(
                line,
                format!("expected {} values ({}), found {}", variables.len(), variables.join(", "), cells.len()),
            ));
        }
        let mut values = Vec::with_capacity(cells.len());
        for (i, cell) in cells.iter().enumerate() {
            values.push(parse_number(cell).map_err(|why| error(line, format!("column {} ({}): {why}", i + 1, variables[i])))?);
        }
        points.push(Point { line, values });
    }
    if points.is_empty() {
        let last = text.lines().count().max(1);
        return Err(error(last, "the study has no points: a header and no rows".into()));
    }
    Ok(Study { file: file.to_owned(), header_line, variables, points })
}

/// A cell as a finite number, or why not.
fn parse_number(cell: &str) -> Result<f64, String> {
    if cell.is_empty() {
        return Err("empty cell".into());
    }
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("{cell:?} is not a finite number")),
        Err(_) => Err(format!("{cell:?} is not a number")),
    }
}

/// Checks that every column of `study` names a Real variable `fmu` lets a host set in
/// initialization mode (an input, or a parameter with `initial="exact"`); returns their value
/// references in column order.
pub fn check_variables(study: &Study, fmu: &Fmu) -> Result<Vec<u32>, DoeError> {
    let model = &fmu.description().model_name;
    let error = |message: String| DoeError::Input { file: study.file.clone(), line: study.header_line, message };
    let mut references = Vec::with_capacity(study.variables.len());
    for (i, name) in study.variables.iter().enumerate() {
        let column = i + 1;
        let Ok(variable) = fmu.variable(name) else {
            let settable: Vec<&str> = fmu
                .description()
                .model_variables
                .iter()
                .filter(|v| settable_real(v))
                .map(|v| v.name.as_str())
                .collect();
            return Err(error(format!(
                "column {column}: unknown variable {name}: {model} has no variable of that name (its settable Real variables: {})",
                settable.join(", ")
            )));
        };
        if !matches!(variable.kind, VariableKind::Real(_)) {
            return Err(error(format!(
                "column {column}: {name} is an {} variable; a study sets Real parameters and inputs",
                variable.kind.type_name()
            )));
        }
        if !settable_real(variable) {
            return Err(error(format!(
                "column {column}: {name} cannot be set (causality {}, variability {}); a study sets Real inputs and parameters with initial=\"exact\"",
                variable.causality(),
                variable.variability()
            )));
        }
        references.push(variable.value_reference);
    }
    Ok(references)
}

/// A Real variable that FMI 2.0 lets a host set in initialization mode.
fn settable_real(v: &fmi_import::modeldesc::ScalarVariable) -> bool {
    matches!(v.kind, VariableKind::Real(_))
        && (v.causality() == Causality::Input
            || (v.variability() != Variability::Constant && v.initial() == Some(Initial::Exact)))
}

/// Number of steps for `settings`, after checking them.
pub fn step_count(settings: SteadyState) -> Result<usize, DoeError> {
    let SteadyState { settle_time, step } = settings;
    if !(settle_time.is_finite() && settle_time > 0.0) {
        return Err(DoeError::Settings(format!("the settle time must be a positive number of seconds, not {settle_time}")));
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(DoeError::Settings(format!("the step must be a positive number of seconds, not {step}")));
    }
    let n = (settle_time / step).round();
    if n < 1.0 {
        return Err(DoeError::Settings(format!("the settle time {settle_time} s is shorter than half a step of {step} s")));
    }
    if n > 1e12 {
        return Err(DoeError::Settings(format!("{n} steps of {step} s for a settle time of {settle_time} s are too many")));
    }
    Ok(n as usize)
}

/// The value references the reading needs, resolved once.
#[derive(Debug, Clone, Copy)]
struct Readout {
    omega: u32,
    k: u32,
    /// `der(y_d_dot)`, `y_d_dot`, `theta`, `F_d`.
    state: [u32; 4],
    f_d: u32,
}

impl Readout {
    fn resolve(fmu: &Fmu) -> Result<Readout, fmi_import::Error> {
        let real = |name: &str| fmu.var::<f64>(name).map(|v| v.value_reference());
        Ok(Readout {
            omega: real("omega")?,
            k: fmu.var::<i32>("k")?.value_reference(),
            state: [real("der(y_d_dot)")?, real("y_d_dot")?, real("theta")?, real("F_d")?],
            f_d: real("F_d")?,
        })
    }
}

/// Runs every point of `study` on `fmu` (see the module documentation), in parallel, and
/// returns the outcomes in the order of the points. `progress` shows a progress bar on stderr.
pub fn run(fmu: &Fmu, study: &Study, settings: SteadyState, progress: bool) -> Result<Vec<Outcome>, DoeError> {
    let steps = step_count(settings)?;
    let references = check_variables(study, fmu)?;
    let readout = Readout::resolve(fmu).map_err(|source| DoeError::Open { path: fmu.path().to_owned(), source })?;
    let bar = if progress {
        indicatif::ProgressBar::with_draw_target(Some(study.points.len() as u64), indicatif::ProgressDrawTarget::stderr())
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points, {elapsed} elapsed, {eta} left")
            .expect("a valid template"),
    );
    let outcomes = study
        .points
        .par_iter()
        .enumerate()
        .map(|(index, point)| {
            let outcome = run_point(fmu, &references, &point.values, readout, settings.step, steps, index)
                .map_err(|source| DoeError::Point { file: study.file.clone(), line: point.line, source });
            bar.inc(1);
            outcome
        })
        .collect::<Result<Vec<_>, _>>();
    bar.finish_and_clear();
    outcomes
}

/// One point in an instance of its own: the calls of the module documentation.
fn run_point(
    fmu: &Fmu,
    references: &[u32],
    values: &[f64],
    readout: Readout,
    h: f64,
    steps: usize,
    index: usize,
) -> Result<Outcome, fmi_import::Error> {
    let mut instance = fmu.instantiate(&format!("doe-{index}"), false)?;
    instance.setup_experiment(None, 0.0, None)?;
    instance.enter_initialization_mode()?;
    instance.set_real(references, values)?;
    instance.exit_initialization_mode()?;
    for k in 0..steps {
        instance.do_step(k as f64 * h, h)?;
    }
    let mut omega = [0.0];
    instance.get_real(&[readout.omega], &mut omega)?;
    let mut k = [0];
    instance.get_integer(&[readout.k], &mut k)?;
    let mut state = [0.0; 4];
    instance.get_real(&readout.state, &mut state)?;
    let mut f_d_dot = [0.0];
    instance.get_real_output_derivatives(&[readout.f_d], &[1], &mut f_d_dot)?;
    instance.terminate()?;
    let [y_d_ddot, y_d_dot, theta, f_d] = state;
    let k = k[0] as f64;
    let frequency = k * omega[0];
    // The oscillating part of y_d from the acceleration: ÿ_d = −Ω²·(y_d − static part).
    let (amplitude_y_d, phase_y_d) = harmonic(-y_d_ddot / (frequency * frequency), y_d_dot, frequency, k * theta);
    let (amplitude_f_d, phase_f_d) = harmonic(f_d, f_d_dot[0], frequency, k * theta);
    Ok(Outcome { amplitude_y_d, phase_y_d, amplitude_f_d, phase_f_d })
}

/// Amplitude and phase of `x = A·sin(Ω·t + …)` from `x` and `ẋ` at one instant, the phase
/// relative to the excitation angle `kθ`: `√(x² + (ẋ/Ω)²)` and `wrap(atan2(x, ẋ/Ω) − kθ)`.
fn harmonic(x: f64, x_dot: f64, frequency: f64, k_theta: f64) -> (f64, f64) {
    let v = x_dot / frequency;
    ((x * x + v * v).sqrt(), crate::wrap(x.atan2(v) - k_theta))
}

/// The output CSV: the input columns, then [`RESULT_COLUMNS`]; every number with `{}`.
pub fn to_csv(study: &Study, outcomes: &[Outcome]) -> String {
    let mut csv = study.variables.join(",");
    for column in RESULT_COLUMNS {
        csv.push(',');
        csv.push_str(column);
    }
    csv.push('\n');
    for (point, outcome) in study.points.iter().zip(outcomes) {
        let cells: Vec<String> = point.values.iter().chain(&outcome.values()).map(|v| format!("{v}")).collect();
        csv.push_str(&cells.join(","));
        csv.push('\n');
    }
    csv
}

/// What [`run_file`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub points: usize,
    pub steps_per_point: usize,
    /// Wall-clock time of the runs (opening the FMU and writing excluded), s.
    pub seconds: f64,
}

/// Reads the points at `points`, runs them on the FMU at `fmu_path` and writes the results to
/// `out` — only when every point succeeded.
pub fn run_file(points: &Path, out: &Path, fmu_path: &Path, settings: SteadyState, progress: bool) -> Result<Summary, DoeError> {
    let steps_per_point = step_count(settings)?;
    let study = read_points(points)?;
    let fmu = Fmu::open(fmu_path).map_err(|source| DoeError::Open { path: fmu_path.to_owned(), source })?;
    let start = std::time::Instant::now();
    let outcomes = run(&fmu, &study, settings, progress)?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| DoeError::Io { path: dir.to_owned(), source })?;
    }
    std::fs::write(out, to_csv(&study, &outcomes)).map_err(|source| DoeError::Io { path: out.to_owned(), source })?;
    Ok(Summary { points: study.points.len(), steps_per_point, seconds })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Study, String> {
        parse_points(text, Path::new("points.csv")).map_err(|e| e.to_string())
    }

    #[test]
    fn reads_points_with_comments_blank_lines_and_quotes() {
        let study = parse("# a study\n\n\"omega\", c_d ,alpha_d\n# speed 1\n100,250e3,3000\n  120 , 3.5e5, 2500.5\n").unwrap();
        assert_eq!(study.header_line, 3);
        assert_eq!(study.variables, ["omega", "c_d", "alpha_d"]);
        assert_eq!(study.points.len(), 2);
        assert_eq!(study.points[0], Point { line: 5, values: vec![100.0, 250e3, 3000.0] });
        assert_eq!(study.points[1], Point { line: 6, values: vec![120.0, 3.5e5, 2500.5] });
    }

    #[test]
    fn error_messages_name_file_line_and_problem() {
        let cases: [(&str, &str); 9] = [
            ("", "points.csv:1: no header: the file is empty or holds only comments"),
            ("# only\n# comments\n", "points.csv:1: no header: the file is empty or holds only comments"),
            ("omega,c_d\n", "points.csv:1: the study has no points: a header and no rows"),
            ("# c\nomega,c_d\n\n# c\n", "points.csv:4: the study has no points: a header and no rows"),
            ("omega,c_d\n100,2OOe3\n", "points.csv:2: column 2 (c_d): \"2OOe3\" is not a number"),
            ("omega,c_d\n100,1e5\n100,inf\n", "points.csv:3: column 2 (c_d): \"inf\" is not a finite number"),
            ("omega,c_d\n100\n", "points.csv:2: expected 2 values (omega, c_d), found 1"),
            ("omega,,c_d\n", "points.csv:1: column 2 of the header has no name"),
            ("omega,c_d,omega\n1,2,3\n", "points.csv:1: column 3: variable omega appears twice in the header"),
        ];
        for (text, message) in cases {
            assert_eq!(parse(text).unwrap_err(), message, "for {text:?}");
        }
        assert_eq!(parse("omega,c_d\n100,\n").unwrap_err(), "points.csv:2: column 2 (c_d): empty cell");
        assert_eq!(parse("omega\nNaN\n").unwrap_err(), "points.csv:2: column 1 (omega): \"NaN\" is not a finite number");
    }

    #[test]
    fn settings_must_be_positive() {
        let count = |settle_time, step| step_count(SteadyState { settle_time, step }).map_err(|e| e.to_string());
        assert_eq!(count(3.0, 1e-3), Ok(3000));
        assert_eq!(count(0.0, 1e-3).unwrap_err(), "the settle time must be a positive number of seconds, not 0");
        assert_eq!(count(-1.0, 1e-3).unwrap_err(), "the settle time must be a positive number of seconds, not -1");
        assert_eq!(count(3.0, 0.0).unwrap_err(), "the step must be a positive number of seconds, not 0");
        assert_eq!(count(3.0, f64::NAN).unwrap_err(), "the step must be a positive number of seconds, not NaN");
        assert_eq!(count(1e-4, 1e-3).unwrap_err(), "the settle time 0.0001 s is shorter than half a step of 0.001 s");
    }

    #[test]
    fn csv_keeps_every_bit() {
        let study = parse("omega,c_d\n0.1,3e5\n").unwrap();
        let outcome = Outcome { amplitude_y_d: 5.651234567890123e-4, phase_y_d: -0.1, amplitude_f_d: 1e-20, phase_f_d: 3.0 };
        let csv = to_csv(&study, &[outcome]);
        assert_eq!(
            csv,
            "omega,c_d,amplitude_y_d,phase_y_d,amplitude_F_d,phase_F_d\n0.1,300000,0.0005651234567890123,-0.1,0.00000000000000000001,3\n"
        );
        let row: Vec<f64> = csv.lines().nth(1).unwrap().split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(row[2].to_bits(), outcome.amplitude_y_d.to_bits());
    }
}
