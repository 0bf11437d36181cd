//! The field-work cycle (`examples/field-work`) run through `cosim` with different support
//! controllers — a passive support, the hand-written schedule, an optimised schedule — and
//! what each leaves of the power unit's motion and of the force on the frame.
//!
//! Each variant is the same three-FMU system with its SupportController.fmu built from the
//! variant's schedule CSV (`fmu-build table`), run 60 s in 1 ms Jacobi steps. Per variant, over
//! the whole cycle and over the load surges (the samples where the resistance moment exceeds
//! its median by more than a quarter of the way to its maximum):
//!
//! - RMS and peak of `y_d` and `F_d` as recorded (with their quasi-static parts: the support's
//!   deflection under the reaction moment);
//! - RMS of their vibration: the signal minus its centred moving mean over 0.25 s (at least
//!   eight periods of the imbalance above 100 rad/s), the time-domain counterpart of the
//!   harmonic amplitudes the schedule optimiser works on.
//!
//! The **objective** of the comparison is the optimiser's, in the time domain:
//! `J = w·V(y_d)/V_ref(y_d) + (1 − w)·V(F_d)/V_ref(F_d)`, `V` the vibration RMS over the cycle
//! and `ref` the first variant (the passive support), so `J = 1` for it.

use std::path::{Path, PathBuf};

use crate::chart::{Chart, Curve, Style};

/// A support controller to compare: its name and schedule CSV (table-FMU format).
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub name: String,
    pub schedule: PathBuf,
}

/// RMS and peak of one signal.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Figures {
    pub rms: f64,
    pub peak: f64,
    /// RMS of the vibration (the signal minus its 0.25 s moving mean).
    pub vibration_rms: f64,
}

/// What one variant did.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub name: String,
    pub y_d: Figures,
    pub f_d: Figures,
    pub surge_y_d: Figures,
    pub surge_f_d: Figures,
    /// The objective `J` (the first variant: 1).
    pub objective: f64,
}

/// The comparison: every variant's outcome and the files written.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub outcomes: Vec<Outcome>,
    pub files: Vec<PathBuf>,
}

/// A schedule CSV for a passive support.
pub fn passive_schedule(c_d: f64, alpha_d: f64) -> String {
    format!("# Passive support: {c_d} N/m and {alpha_d} N.s/m at every speed.\nomega [rad/s], c_d [N/m], alpha_d [N.s/m]\n0, {c_d}, {alpha_d}\n1000, {c_d}, {alpha_d}\n")
}

/// Moving mean of `x` over `window` samples, centred (shorter at the ends).
fn moving_mean(x: &[f64], window: usize) -> Vec<f64> {
    let mut prefix = Vec::with_capacity(x.len() + 1);
    prefix.push(0.0);
    for &v in x {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + v);
    }
    let half = window / 2;
    (0..x.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(x.len()));
            (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect()
}

fn figures(x: &[f64], vibration: &[f64], keep: impl Fn(usize) -> bool) -> Figures {
    let (mut sum, mut vib, mut peak, mut n) = (0.0, 0.0, 0.0f64, 0usize);
    for i in (0..x.len()).filter(|&i| keep(i)) {
        sum += x[i] * x[i];
        vib += vibration[i] * vibration[i];
        peak = peak.max(x[i].abs());
        n += 1;
    }
    let n = n.max(1) as f64;
    Figures { rms: (sum / n).sqrt(), peak, vibration_rms: (vib / n).sqrt() }
}

/// Samples in the 0.25 s moving mean (at the 1 ms step).
const WINDOW: usize = 250;
const STEP: f64 = 1e-3;

/// Runs every variant through `cosim` and writes, into `out`: each variant's system and
/// results CSV, `comparison.csv` and the overlay plots of the vibration's moving RMS.
pub fn compare(variants: &[Variant], weight: f64, out: &Path) -> Result<Comparison, String> {
    if !(0.0..=1.0).contains(&weight) {
        return Err(format!("--weight: the weight {weight} is outside [0, 1]"));
    }
    if variants.is_empty() {
        return Err("no variants to compare".into());
    }
    for v in variants {
        if !v.schedule.is_file() {
            return Err(format!("{}: the schedule of variant {:?} is not a file", v.schedule.display(), v.name));
        }
    }
    let mut outcomes: Vec<Outcome> = Vec::new();
    let mut traces = Vec::new();
    let mut files = Vec::new();
    let mut time = Vec::new();
    for v in variants {
        let assembled = crate::field_work::assemble_with(out, &format!("field-work-{}", v.name), &v.schedule).map_err(|e| e.to_string())?;
        let system = cosim::System::load(&assembled.archive).map_err(|e| e.to_string())?;
        let record = ["LoadProfile.M_res", "SupportController.c_d", "SupportController.alpha_d", "TractorEngine.y_d", "TractorEngine.F_d"];
        let options = cosim::Options {
            start: None,
            stop: None,
            step: STEP,
            algorithm: cosim::Algorithm::Jacobi,
            record: record.iter().map(|s| s.to_string()).collect(),
            progress: false,
            extrapolate_inputs: false,
        };
        let results = cosim::run(&system, &options).map_err(|e| e.to_string())?;
        let csv = out.join(format!("field-work-{}.csv", v.name));
        results.write_csv(&csv).map_err(|e| format!("{}: {e}", csv.display()))?;
        files.push(csv);
        let column = |name: &str| results.column(name).ok_or_else(|| format!("{name} was not recorded"));
        let (m_res, y_d, f_d) = (column("LoadProfile.M_res")?, column("TractorEngine.y_d")?, column("TractorEngine.F_d")?);
        time = results.times();
        let mut sorted = m_res.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        let threshold = median + 0.25 * (sorted[sorted.len() - 1] - median);
        let surge = |i: usize| m_res[i] > threshold;
        let vibration = |x: &[f64]| x.iter().zip(moving_mean(x, WINDOW)).map(|(v, m)| v - m).collect::<Vec<f64>>();
        let (vy, vf) = (vibration(&y_d), vibration(&f_d));
        let outcome = Outcome {
            name: v.name.clone(),
            y_d: figures(&y_d, &vy, |_| true),
            f_d: figures(&f_d, &vf, |_| true),
            surge_y_d: figures(&y_d, &vy, surge),
            surge_f_d: figures(&f_d, &vf, surge),
            objective: 1.0,
        };
        traces.push((v.name.clone(), moving_rms(&vy), moving_rms(&vf)));
        outcomes.push(outcome);
    }
    let (ry, rf) = (outcomes[0].y_d.vibration_rms, outcomes[0].f_d.vibration_rms);
    for o in &mut outcomes {
        o.objective = weight * o.y_d.vibration_rms / ry + (1.0 - weight) * o.f_d.vibration_rms / rf;
    }
    let table = out.join("comparison.csv");
    std::fs::write(&table, to_csv(&outcomes)).map_err(|e| format!("{}: {e}", table.display()))?;
    files.push(table);
    let every = 100; // a point per 0.1 s
    for (name, unit, scale, pick) in [("y_d", "mm", 1e3, 1usize), ("F_d", "N", 1.0, 2)] {
        let curves = traces
            .iter()
            .map(|t| {
                let trace = if pick == 1 { &t.1 } else { &t.2 };
                Curve { label: t.0.clone(), style: Style::Line, points: (0..trace.len()).step_by(every).map(|i| (time[i], trace[i] * scale)).collect() }
            })
            .collect();
        let chart = Chart {
            title: format!("Field-work cycle: vibration of {name} with each support controller"),
            x_label: "time [s]".into(),
            y_label: format!("moving RMS of the vibration of {name} over 0.5 s [{unit}]"),
            curves,
            top_axis: None,
            note: Some("vibration: the signal minus its 0.25 s moving mean; the surges are the load peaks of the ploughing cycle".into()),
        };
        let (png, svg) = (out.join(format!("comparison-{name}.png")), out.join(format!("comparison-{name}.svg")));
        chart.draw(&png, &svg)?;
        files.extend([png, svg]);
    }
    Ok(Comparison { outcomes, files })
}

/// RMS of `x` over a centred 0.5 s window.
fn moving_rms(x: &[f64]) -> Vec<f64> {
    let squares: Vec<f64> = x.iter().map(|v| v * v).collect();
    moving_mean(&squares, 2 * WINDOW).into_iter().map(f64::sqrt).collect()
}

/// The outcomes as CSV, SI units.
pub fn to_csv(outcomes: &[Outcome]) -> String {
    let mut csv = String::from(
        "variant,objective,y_d rms [m],y_d peak [m],y_d vibration rms [m],F_d rms [N],F_d peak [N],F_d vibration rms [N],\
         surge y_d rms [m],surge y_d peak [m],surge y_d vibration rms [m],surge F_d rms [N],surge F_d peak [N],surge F_d vibration rms [N]\n",
    );
    for o in outcomes {
        let f = |x: &Figures| format!("{},{},{}", x.rms, x.peak, x.vibration_rms);
        csv.push_str(&format!("{},{},{},{},{},{}\n", o.name, o.objective, f(&o.y_d), f(&o.f_d), f(&o.surge_y_d), f(&o.surge_f_d)));
    }
    csv
}

/// The outcomes as a text table in display units (mm, N).
pub fn to_table(outcomes: &[Outcome]) -> String {
    let mut t = format!("{:<24} | {:^27} | {:^27} | {:^27} | {:^27}\n", "", "y_d [mm]", "F_d [N]", "y_d in surges [mm]", "F_d in surges [N]");
    t.push_str(&format!(
        "{:<14}{:>10} | {:>9}{:>9}{:>9} | {:>9}{:>9}{:>9} | {:>9}{:>9}{:>9} | {:>9}{:>9}{:>9}\n",
        "variant", "objective", "rms", "peak", "vib rms", "rms", "peak", "vib rms", "rms", "peak", "vib rms", "rms", "peak", "vib rms"
    ));
    for o in outcomes {
        let mm = |x: &Figures| format!("{:>9.4}{:>9.4}{:>9.4}", x.rms * 1e3, x.peak * 1e3, x.vibration_rms * 1e3);
        let n = |x: &Figures| format!("{:>9.1}{:>9.1}{:>9.1}", x.rms, x.peak, x.vibration_rms);
        t.push_str(&format!("{:<14}{:>10.4} | {} | {} | {} | {}\n", o.name, o.objective, mm(&o.y_d), n(&o.f_d), mm(&o.surge_y_d), n(&o.surge_f_d)));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_moving_mean_removes_a_constant_and_keeps_a_fast_sine() {
        let n = 5000;
        let x: Vec<f64> = (0..n).map(|i| 2.0 + (200.0 * i as f64 * STEP).sin()).collect();
        let m = moving_mean(&x, WINDOW);
        // Away from the ends, the mean of the sine over 0.25 s (≈ 8 periods) is below 1/(Ω·T/2).
        for &v in &m[WINDOW..n - WINDOW] {
            assert!((v - 2.0).abs() < 2.0 / (200.0 * 0.25), "{v}");
        }
        let f = figures(&x, &x.iter().zip(&m).map(|(a, b)| a - b).collect::<Vec<_>>(), |i| i >= WINDOW && i < n - WINDOW);
        assert!((f.vibration_rms - 0.5f64.sqrt()).abs() < 0.05, "{f:?}");
        assert!((f.peak - 3.0).abs() < 1e-6);
    }
}
