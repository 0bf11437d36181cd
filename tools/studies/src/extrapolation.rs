//! How much first-order input extrapolation buys in the field-work system: the system at a
//! coarse communication step with inputs held over each step and with the sources' output
//! derivatives passed as the receivers' input derivatives (`cosim::Options::extrapolate_inputs`),
//! each against a run at a fine step (inputs held) taken as the reference.
//!
//! The error of a signal is read at the coarse communication points: the largest and the
//! root-mean-square difference from the reference there, and both relative to the reference's
//! largest magnitude. The reference has a (first-order) error of its own; the fine run is
//! repeated with extrapolation, and the difference of the two fine runs bounds it.

use cosim::{Algorithm, Options, Results, System};

/// The signals compared.
pub const SIGNALS: &[&str] = &["TractorEngine.y_d", "TractorEngine.F_d"];

/// The error of one signal in one run.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalError {
    pub signal: String,
    pub max_abs: f64,
    pub rms: f64,
    /// Largest magnitude of the reference.
    pub reference_max: f64,
}

/// Errors of the held and the extrapolated coarse runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub coarse_step: f64,
    pub fine_step: f64,
    pub stop: f64,
    pub held: Vec<SignalError>,
    pub extrapolated: Vec<SignalError>,
    /// The fine run with extrapolation against the fine run with inputs held.
    pub reference_spread: Vec<SignalError>,
    /// The coarse run with extrapolation against the fine run with extrapolation.
    pub extrapolated_vs_extrapolated: Vec<SignalError>,
}

fn options(step: f64, stop: f64, extrapolate_inputs: bool) -> Options {
    Options {
        start: None,
        stop: Some(stop),
        step,
        algorithm: Algorithm::Jacobi,
        record: SIGNALS.iter().map(|s| s.to_string()).collect(),
        progress: false,
        extrapolate_inputs,
    }
}

/// The errors of `run` against `reference`, whose step divides the run's.
fn errors(run: &Results, reference: &Results, ratio: usize) -> Vec<SignalError> {
    (0..SIGNALS.len())
        .map(|j| {
            let (mut max_abs, mut sum, mut reference_max) = (0.0f64, 0.0, 0.0f64);
            for (k, row) in run.rows().enumerate() {
                let r = reference.row(k * ratio)[j + 1];
                let e = row[j + 1] - r;
                max_abs = max_abs.max(e.abs());
                sum += e * e;
                reference_max = reference_max.max(r.abs());
            }
            SignalError { signal: SIGNALS[j].to_owned(), max_abs, rms: (sum / run.len() as f64).sqrt(), reference_max }
        })
        .collect()
}

/// Runs the three simulations of `system` to `stop`.
pub fn compare(system: &System, coarse_step: f64, fine_step: f64, stop: f64) -> Result<Comparison, cosim::Error> {
    let ratio = (coarse_step / fine_step).round() as usize;
    let reference = cosim::run(system, &options(fine_step, stop, false))?;
    let held = cosim::run(system, &options(coarse_step, stop, false))?;
    let extrapolated = cosim::run(system, &options(coarse_step, stop, true))?;
    let fine_extrapolated = cosim::run(system, &options(fine_step, stop, true))?;
    Ok(Comparison {
        coarse_step,
        fine_step,
        stop,
        held: errors(&held, &reference, ratio),
        extrapolated: errors(&extrapolated, &reference, ratio),
        reference_spread: errors(&fine_extrapolated, &reference, 1),
        extrapolated_vs_extrapolated: errors(&extrapolated, &fine_extrapolated, ratio),
    })
}

/// The comparison as a Markdown table.
pub fn to_table(c: &Comparison) -> String {
    let mut out = format!(
        "| signal | inputs over a {} ms step | max error | RMS error | max error / max reference |\n|---|---|---|---|---|\n",
        c.coarse_step * 1e3
    );
    let spread = format!("{} ms run extrapolated (vs the {} ms held reference)", c.fine_step * 1e3, c.fine_step * 1e3);
    let both = format!("extrapolated, vs the {} ms extrapolated run", c.fine_step * 1e3);
    let rows = [
        ("held", &c.held),
        ("extrapolated", &c.extrapolated),
        (spread.as_str(), &c.reference_spread),
        (both.as_str(), &c.extrapolated_vs_extrapolated),
    ];
    for (label, errors) in rows {
        for e in errors {
            out += &format!(
                "| {} | {label} | {:.3e} | {:.3e} | {:.2e} |\n",
                e.signal, e.max_abs, e.rms, e.max_abs / e.reference_max
            );
        }
    }
    out
}
