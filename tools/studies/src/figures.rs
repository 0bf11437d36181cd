//! The paper's figures from the frequency response ([`crate::frequency`]): the power unit's
//! amplitude against the crank speed for three support stiffnesses (Fig. 2) and three damping
//! values (Fig. 3), its phase relative to the imbalance force (Fig. 4), and the force
//! transmissibility `|F_d| / |F_u|` of the support for the same cases. Each figure is written
//! as PNG, SVG and CSV (SI and display units side by side).

use std::path::{Path, PathBuf};

use tractor_engine::TractorEngine;

use crate::chart::{Chart, Curve, Style};
use crate::frequency::{frequency_response, rpm, speeds, FrequencyError, Response};

/// One case of a figure: a legend label and the parameter values it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub label: String,
    pub c_d: f64,
    pub alpha_d: f64,
}

/// The paper's cases: stiffness 250, 300, 350 kN/m at 3 000 N·s/m (Figs. 2 and 4), and damping
/// 1 500, 3 000, 6 000 N·s/m at 300 kN/m (Fig. 3).
pub fn stiffness_cases() -> Vec<Case> {
    [250e3, 300e3, 350e3].map(|c_d| Case { label: format!("c_d = {} kN/m", c_d / 1e3), c_d, alpha_d: 3000.0 }).to_vec()
}

/// See [`stiffness_cases`].
pub fn damping_cases() -> Vec<Case> {
    [1500.0, 3000.0, 6000.0].map(|alpha_d| Case { label: format!("α_d = {alpha_d} N·s/m"), c_d: 300e3, alpha_d }).to_vec()
}

/// The speeds of the figures: 50–200 rad/s, the paper's range, every 0.25 rad/s.
pub fn figure_speeds() -> Vec<f64> {
    speeds(50.0, 200.0, 601)
}

/// The frequency response of each case at `omegas`.
pub fn responses(cases: &[Case], omegas: &[f64]) -> Result<Vec<Response>, FrequencyError> {
    cases.iter().map(|c| frequency_response(&TractorEngine::default(), &[("c_d", c.c_d), ("alpha_d", c.alpha_d)], "omega", omegas)).collect()
}

/// A quantity a figure shows of each response, in the unit its axis shows.
struct Quantity {
    axis: &'static str,
    csv: &'static str,
    value: fn(&Response, usize) -> f64,
}

fn amplitude_mm(r: &Response, i: usize) -> f64 {
    r.points[i].amplitude[r.output("y_d").expect("y_d")] * 1e3
}

fn phase_deg(r: &Response, i: usize) -> f64 {
    // Unwrapped along the speed axis, so that a lag growing past 180° stays continuous.
    let k = r.output("y_d").expect("y_d");
    let mut phase = r.points[0].phase[k];
    for p in &r.points[1..=i] {
        phase += crate::wrap(p.phase[k] - phase);
    }
    phase.to_degrees()
}

fn transmissibility(r: &Response, i: usize) -> f64 {
    let p = &r.points[i];
    p.amplitude[r.output("F_d").expect("F_d")] / p.amplitude[r.output("F_u").expect("F_u")]
}

/// What [`write_figures`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    pub files: Vec<PathBuf>,
}

/// Writes Figs. 2–4 and the transmissibility figures (PNG, SVG, CSV) into `dir`.
pub fn write_figures(dir: &Path) -> Result<Written, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let omegas = figure_speeds();
    let stiffness = stiffness_cases();
    let damping = damping_cases();
    let by_stiffness = responses(&stiffness, &omegas).map_err(|e| e.to_string())?;
    let by_damping = responses(&damping, &omegas).map_err(|e| e.to_string())?;
    let amplitude = Quantity { axis: "amplitude of y_d [mm]", csv: "amplitude_y_d_mm", value: amplitude_mm };
    let phase = Quantity { axis: "phase of y_d relative to F_u [°]", csv: "phase_y_d_deg", value: phase_deg };
    let force = Quantity { axis: "force transmissibility |F_d| / |F_u| [-]", csv: "transmissibility", value: transmissibility };
    let phase_note = "y_d = A·sin(k·θ + φ) with the imbalance force F_u = U·(k·ω)²·sin(k·θ): φ < 0 is a lag of the power unit behind the force";
    let figures = [
        ("fig2-amplitude-stiffness", "Fig. 2: power-unit amplitude, support stiffness varied (α_d = 3000 N·s/m)", &amplitude, &stiffness, &by_stiffness, None),
        ("fig3-amplitude-damping", "Fig. 3: power-unit amplitude, support damping varied (c_d = 300 kN/m)", &amplitude, &damping, &by_damping, None),
        ("fig4-phase-stiffness", "Fig. 4: phase of the power unit, support stiffness varied (α_d = 3000 N·s/m)", &phase, &stiffness, &by_stiffness, Some(phase_note)),
        ("transmissibility-stiffness", "Force transmissibility of the support, stiffness varied (α_d = 3000 N·s/m)", &force, &stiffness, &by_stiffness, None),
        ("transmissibility-damping", "Force transmissibility of the support, damping varied (c_d = 300 kN/m)", &force, &damping, &by_damping, None),
    ];
    let mut files = Vec::new();
    for (name, title, quantity, cases, responses, note) in figures {
        let curves = cases
            .iter()
            .zip(responses)
            .map(|(case, r)| Curve { label: case.label.clone(), style: Style::Line, points: (0..omegas.len()).map(|i| (omegas[i], (quantity.value)(r, i))).collect() })
            .collect();
        let chart = Chart {
            title: title.to_owned(),
            x_label: "crank speed ω [rad/s]".into(),
            y_label: quantity.axis.into(),
            curves,
            top_axis: Some(("crank speed [rpm]".into(), rpm)),
            note: note.map(str::to_owned),
        };
        let (png, svg, csv) = (dir.join(format!("{name}.png")), dir.join(format!("{name}.svg")), dir.join(format!("{name}.csv")));
        chart.draw(&png, &svg)?;
        std::fs::write(&csv, figure_csv(quantity, cases, responses, &omegas)).map_err(|e| format!("{}: {e}", csv.display()))?;
        files.extend([png, svg, csv]);
    }
    Ok(Written { files })
}

/// A figure's data: the speed in rad/s and rpm, then one column per case.
fn figure_csv(quantity: &Quantity, cases: &[Case], responses: &[Response], omegas: &[f64]) -> String {
    let mut csv = String::from("omega [rad/s],omega [rpm]");
    for case in cases {
        csv.push_str(&format!(",{} (c_d={} N/m; alpha_d={} N.s/m)", quantity.csv, case.c_d, case.alpha_d));
    }
    csv.push('\n');
    for (i, &omega) in omegas.iter().enumerate() {
        csv.push_str(&format!("{omega},{}", rpm(omega)));
        for r in responses {
            csv.push_str(&format!(",{}", (quantity.value)(r, i)));
        }
        csv.push('\n');
    }
    csv
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fig. 3 at 50 rad/s, the lowest speed. The forcing (Ω = 2ω = 100 rad/s) is above the
    /// support's own resonance (√(c_d/m_d) ≈ 26 rad/s), where a damped oscillator under a force
    /// moves less with more damping (its displacement `F/√((k − mΩ²)² + (αΩ)²)` falls with `α`
    /// at every frequency) and, beyond √2 times its resonance, passes more force with more
    /// damping. The three curves must stand in both orders.
    #[test]
    fn fig3_at_50_rad_s_orders_the_damping_values() {
        let r = responses(&damping_cases(), &[50.0]).unwrap();
        let amplitude: Vec<f64> = r.iter().map(|r| amplitude_mm(r, 0)).collect();
        let force: Vec<f64> = r.iter().map(|r| transmissibility(r, 0)).collect();
        assert!(amplitude[0] > amplitude[1] && amplitude[1] > amplitude[2], "amplitudes {amplitude:?} for α_d 1500, 3000, 6000");
        assert!(force[0] < force[1] && force[1] < force[2], "transmissibility {force:?}");
    }

    /// The phase is unwrapped: neighbouring speeds (0.25 rad/s apart) differ by less than 20°.
    #[test]
    fn phase_is_unwrapped_and_continuous() {
        let omegas = figure_speeds();
        let r = responses(&stiffness_cases(), &omegas).unwrap();
        for response in &r {
            let phases: Vec<f64> = (0..omegas.len()).map(|i| phase_deg(response, i)).collect();
            for w in phases.windows(2) {
                assert!((w[1] - w[0]).abs() < 20.0, "a jump of {} °", w[1] - w[0]);
            }
        }
    }
}
