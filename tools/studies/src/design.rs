//! What `studies schedule` writes: the optimal schedule ([`crate::schedule`]) as a table-FMU
//! CSV and as figures, and the trade-off between the power unit's amplitude and the force on
//! the frame — passive supports over the whole adjustable range against adaptive schedules.
//!
//! The trade-off plot's coordinates are the mean, over the working speeds, of the amplitude of
//! `y_d` and of the amplitude of `F_d`. Each passive support `(c_d, α_d)` of a 21 × 21 grid of
//! the range is one dot; the paper's three supports are marked; the adaptive schedules
//! optimised for weights 0, 0.1, …, 1 form the adaptive front, and the schedule of the chosen
//! weight is marked on it.

use std::path::{Path, PathBuf};

use crate::chart::{Chart, Curve, Style};
use crate::frequency::rpm;
use crate::schedule::{mean_performance, optimise, to_detail_csv, to_table_csv, Objective, Request, Setting};

/// The schedule and the files written.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    pub settings: Vec<Setting>,
    pub schedule_csv: PathBuf,
    pub files: Vec<PathBuf>,
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Optimises `request` and writes its files into `dir`. Nothing is written when the request
/// is refused.
pub fn write_schedule(request: &Request, dir: &Path) -> Result<Written, String> {
    request.validate().map_err(|e| e.to_string())?;
    let settings = optimise(request).map_err(|e| e.to_string())?;
    let front = adaptive_front(request)?;
    let passive = passive_grid(request)?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let schedule_csv = dir.join("support-schedule-optimal.csv");
    write(&schedule_csv, &to_table_csv(&settings, request))?;
    let detail = dir.join("support-schedule-detail.csv");
    write(&detail, &to_detail_csv(&settings))?;
    let mut files = vec![schedule_csv.clone(), detail];
    let w = request.objective.weight;
    let line = |label: &str, points: Vec<(f64, f64)>| Curve { label: label.into(), style: Style::Line, points };
    let charts = [
        (
            "schedule-stiffness",
            Chart {
                title: format!("Optimal support stiffness against crank speed (w = {w})"),
                x_label: "crank speed ω [rad/s]".into(),
                y_label: "support stiffness c_d [kN/m]".into(),
                curves: with_range(line("optimal c_d", settings.iter().map(|s| (s.omega, s.c_d / 1e3)).collect()), &request.speeds, request.bounds.c_d, 1e-3),
                top_axis: Some(("crank speed [rpm]".into(), rpm)),
                note: Some(format!("adjustable range {}–{} kN/m", request.bounds.c_d.0 / 1e3, request.bounds.c_d.1 / 1e3)),
            },
        ),
        (
            "schedule-damping",
            Chart {
                title: format!("Optimal support damping against crank speed (w = {w})"),
                x_label: "crank speed ω [rad/s]".into(),
                y_label: "support damping α_d [N·s/m]".into(),
                curves: with_range(line("optimal α_d", settings.iter().map(|s| (s.omega, s.alpha_d)).collect()), &request.speeds, request.bounds.alpha_d, 1.0),
                top_axis: Some(("crank speed [rpm]".into(), rpm)),
                note: Some(format!("adjustable range {}–{} N·s/m", request.bounds.alpha_d.0, request.bounds.alpha_d.1)),
            },
        ),
        ("tradeoff", tradeoff_chart(request, &passive, &front)?),
    ];
    for (name, chart) in charts {
        let (png, svg) = (dir.join(format!("{name}.png")), dir.join(format!("{name}.svg")));
        chart.draw(&png, &svg)?;
        files.extend([png, svg]);
    }
    let tradeoff_csv = dir.join("tradeoff.csv");
    let mut csv = String::from("kind,weight,c_d [N/m],alpha_d [N.s/m],mean amplitude y_d [m],mean force F_d [N]\n");
    for (c, a, m, f) in &passive {
        csv.push_str(&format!("passive,,{c},{a},{m},{f}\n"));
    }
    for (weight, m, f) in &front {
        csv.push_str(&format!("adaptive,{weight},,,{m},{f}\n"));
    }
    write(&tradeoff_csv, &csv)?;
    files.push(tradeoff_csv);
    Ok(Written { settings, schedule_csv, files })
}

/// `curve` with the adjustable range's two limits (scaled by `scale`) as lines, so that the
/// axis spans the range and a schedule at a limit shows as one.
fn with_range(curve: Curve, speeds: &[f64], (low, high): (f64, f64), scale: f64) -> Vec<Curve> {
    let (first, last) = (speeds[0], speeds[speeds.len() - 1]);
    let limit = |label: &str, v: f64| Curve { label: label.into(), style: Style::Line, points: vec![(first, v * scale), (last, v * scale)] };
    vec![limit("range maximum", high), limit("range minimum", low), curve]
}

/// `(c_d, α_d, mean amplitude, mean force)` of each passive support of a grid over the range.
fn passive_grid(request: &Request) -> Result<Vec<(f64, f64, f64, f64)>, String> {
    let n = 21;
    let at = |(low, high): (f64, f64), i: usize| low + (high - low) * i as f64 / (n - 1) as f64;
    let mut grid = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let (c, a) = (at(request.bounds.c_d, i), at(request.bounds.alpha_d, j));
            let (m, f) = mean_performance(c, a, &request.speeds).map_err(|e| e.to_string())?;
            grid.push((c, a, m, f));
        }
    }
    Ok(grid)
}

/// `(weight, mean amplitude, mean force)` of the adaptive schedules for weights 0, 0.1, …, 1.
fn adaptive_front(request: &Request) -> Result<Vec<(f64, f64, f64)>, String> {
    (0..=10)
        .map(|k| {
            let weight = k as f64 / 10.0;
            let r = Request { objective: Objective { weight, ..request.objective }, ..request.clone() };
            let s = optimise(&r).map_err(|e| e.to_string())?;
            let n = s.len() as f64;
            Ok((weight, s.iter().map(|s| s.optimum.amplitude).sum::<f64>() / n, s.iter().map(|s| s.optimum.force).sum::<f64>() / n))
        })
        .collect()
}

fn tradeoff_chart(request: &Request, passive: &[(f64, f64, f64, f64)], front: &[(f64, f64, f64)]) -> Result<Chart, String> {
    let mm = |m: f64| m * 1e3;
    let mut curves = vec![
        Curve { label: "passive supports over the range".into(), style: Style::Dots, points: passive.iter().map(|p| (mm(p.2), p.3)).collect() },
        Curve { label: "adaptive schedules, w = 0 … 1".into(), style: Style::Line, points: front.iter().map(|p| (mm(p.1), p.2)).collect() },
    ];
    for (c, a) in [(250e3, 3000.0), (300e3, 3000.0), (350e3, 3000.0)] {
        let (m, f) = mean_performance(c, a, &request.speeds).map_err(|e| e.to_string())?;
        curves.push(Curve { label: format!("paper: {} kN/m, {a} N·s/m", c / 1e3), style: Style::Marker, points: vec![(mm(m), f)] });
    }
    let w = request.objective.weight;
    let chosen = front.iter().min_by(|p, q| (p.0 - w).abs().total_cmp(&(q.0 - w).abs())).filter(|p| (p.0 - w).abs() < 1e-9);
    let optimum = match chosen {
        Some(p) => (mm(p.1), p.2),
        None => {
            let s = optimise(request).map_err(|e| e.to_string())?;
            let n = s.len() as f64;
            (mm(s.iter().map(|s| s.optimum.amplitude).sum::<f64>() / n), s.iter().map(|s| s.optimum.force).sum::<f64>() / n)
        }
    };
    curves.push(Curve { label: format!("adaptive optimum, w = {w}"), style: Style::Marker, points: vec![optimum] });
    let (from, to) = (request.speeds[0], request.speeds[request.speeds.len() - 1]);
    Ok(Chart {
        title: "Amplitude against transmitted force: passive and adaptive supports".into(),
        x_label: format!("mean amplitude of y_d over {from}–{to} rad/s [mm]"),
        y_label: format!("mean amplitude of F_d over {from}–{to} rad/s [N]"),
        curves,
        top_axis: None,
        note: Some(format!(
            "stiffness {}–{} kN/m, damping {}–{} N·s/m; lower left is better",
            request.bounds.c_d.0 / 1e3,
            request.bounds.c_d.1 / 1e3,
            request.bounds.alpha_d.0,
            request.bounds.alpha_d.1
        )),
    })
}
