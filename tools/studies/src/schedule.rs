//! The optimal adaptive support schedule: at each crank speed of the working range, the
//! support stiffness `c_d` and damping `α_d` within the support's adjustable range that
//! minimise a weighted sum of the power unit's amplitude and the force the support passes to
//! the frame, from the frequency response ([`crate::frequency`]).
//!
//! **Objective**, at speed `ω`, dimensionless:
//!
//! `J(c_d, α_d) = w·A(c_d, α_d)/A_ref + (1 − w)·F(c_d, α_d)/F_ref  [+ penalty]`
//!
//! with `A` the amplitude of `y_d`, `F` the amplitude of `F_d`, and `A_ref`, `F_ref` those of
//! the reference passive support (the paper's 300 kN/m, 3 000 N·s/m) at the same speed, so that
//! `J = 1` for the reference and each term says what fraction of the reference's amplitude or
//! force is left. `w ∈ [0, 1]` weighs the power unit's motion (`w = 1`) against the frame's
//! load (`w = 0`). With a stroke limit `s_max`, a support whose stroke amplitude `S` (of the
//! output `delta`) exceeds it pays `10⁶·(S/s_max − 1)²`: an exterior penalty, zero inside.
//!
//! **Method**: Nelder–Mead (argmin's `NelderMead`) on the box mapped to `[0, 1]²`, the cost
//! evaluated at the point clamped to the box plus the squared distance outside it, so the
//! simplex may step out but the optimum is a support that can be set. Two variables, a smooth
//! cost, no gradient at hand: the simplex method needs only cost values and converges in a few
//! dozen evaluations. The objective need not be convex over the box (the amplitude term and the
//! force term pull the stiffness in opposite directions), so each speed starts from the best
//! point of a 9 × 9 scan of the box (not from the previous speed's optimum alone), and the
//! simplex refines it to a standard deviation of the simplex's costs of 1e-12.

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use tractor_engine::TractorEngine;

use crate::frequency::{frequency_response, FrequencyError};

/// The support's adjustable range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Stiffness range (N/m).
    pub c_d: (f64, f64),
    /// Damping range (N·s/m).
    pub alpha_d: (f64, f64),
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds { c_d: (150e3, 450e3), alpha_d: (1000.0, 8000.0) }
    }
}

/// What the schedule minimises (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    /// Weight `w` of the power unit's amplitude; `1 − w` goes to the transmitted force.
    pub weight: f64,
    /// Largest stroke amplitude of the support (m), if any.
    pub stroke_limit: Option<f64>,
    /// The reference passive support `(c_d, α_d)` the terms are measured against.
    pub reference: (f64, f64),
}

impl Default for Objective {
    fn default() -> Self {
        Objective { weight: 0.5, stroke_limit: None, reference: (300e3, 3000.0) }
    }
}

/// A schedule request: speeds, range, objective.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    pub speeds: Vec<f64>,
    pub bounds: Bounds,
    pub objective: Objective,
}

/// Why a request is refused, naming the command-line option.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScheduleError {
    #[error("{option}: {message}")]
    Option { option: &'static str, message: String },
    #[error(transparent)]
    Model(#[from] FrequencyError),
    #[error("the optimiser failed at {omega} rad/s: {message}")]
    Optimiser { omega: f64, message: String },
}

fn refuse(option: &'static str, message: String) -> ScheduleError {
    ScheduleError::Option { option, message }
}

/// `count` speeds over `[from, to]` make a range: at least one speed, and `from < to` (or one
/// speed at `from = to`).
pub fn check_speed_range(from: f64, to: f64, count: usize) -> Result<(), ScheduleError> {
    if count == 0 {
        return Err(refuse("--speeds", "the speed range is empty: give at least one speed".into()));
    }
    if from.is_nan() || to.is_nan() || from > to || (from == to && count > 1) {
        return Err(refuse("--from/--to", format!("the speed range {from}–{to} rad/s is empty (--from must be below --to)")));
    }
    Ok(())
}

impl Request {
    /// `count` speeds evenly spaced over `[from, to]` (rad/s), checked.
    pub fn over(from: f64, to: f64, count: usize, bounds: Bounds, objective: Objective) -> Result<Request, ScheduleError> {
        check_speed_range(from, to, count)?;
        let request = Request { speeds: crate::frequency::speeds(from, to, count), bounds, objective };
        request.validate()?;
        Ok(request)
    }

    /// Checks the request before anything is computed or written.
    pub fn validate(&self) -> Result<(), ScheduleError> {
        if self.speeds.is_empty() {
            return Err(refuse("--speeds", "the speed range is empty: give at least one speed".into()));
        }
        if let Some(&bad) = self.speeds.iter().find(|&&w| !(w > 0.0 && w.is_finite())) {
            return Err(refuse("--from/--to", format!("the speed {bad} rad/s is not a positive number")));
        }
        let ranges = [("--c-d-min/--c-d-max", "stiffness", "N/m", self.bounds.c_d), ("--alpha-d-min/--alpha-d-max", "damping", "N.s/m", self.bounds.alpha_d)];
        for (option, what, unit, (low, high)) in ranges {
            if !(low.is_finite() && high.is_finite()) {
                return Err(refuse(option, format!("the {what} range [{low}, {high}] {unit} is not finite")));
            }
            if low <= 0.0 {
                return Err(refuse(option, format!("the {what} range must be positive: its minimum is {low} {unit}")));
            }
            if low > high {
                return Err(refuse(option, format!("the {what} range's minimum {low} {unit} is above its maximum {high} {unit}")));
            }
        }
        let w = self.objective.weight;
        if !(0.0..=1.0).contains(&w) {
            return Err(refuse("--weight", format!("the weight {w} is outside [0, 1]")));
        }
        if let Some(s) = self.objective.stroke_limit {
            if !(s > 0.0 && s.is_finite()) {
                return Err(refuse("--stroke-limit", format!("the stroke limit {s} m is not a positive number")));
            }
        }
        let (c, a) = self.objective.reference;
        if !(c > 0.0 && a >= 0.0 && c.is_finite() && a.is_finite()) {
            return Err(refuse("--reference", format!("the reference support ({c} N/m, {a} N.s/m) is not a valid support")));
        }
        Ok(())
    }
}

/// The response of one passive support at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Performance {
    /// Amplitude of `y_d` (m).
    pub amplitude: f64,
    /// Amplitude of the support force `F_d` (N).
    pub force: f64,
    /// Amplitude of the support stroke `delta` (m).
    pub stroke: f64,
}

/// [`Performance`] of the support `(c_d, α_d)` at each of `speeds`.
pub fn performance(c_d: f64, alpha_d: f64, speeds: &[f64]) -> Result<Vec<Performance>, FrequencyError> {
    let r = frequency_response(&TractorEngine::default(), &[("c_d", c_d), ("alpha_d", alpha_d)], "omega", speeds)?;
    let (y_d, f_d, delta) = (r.output("y_d").expect("y_d"), r.output("F_d").expect("F_d"), r.output("delta").expect("delta"));
    Ok(r.points.iter().map(|p| Performance { amplitude: p.amplitude[y_d], force: p.amplitude[f_d], stroke: p.amplitude[delta] }).collect())
}

/// One row of the schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting {
    pub omega: f64,
    pub c_d: f64,
    pub alpha_d: f64,
    pub optimum: Performance,
    pub reference: Performance,
    /// `J` at the optimum (1 is the reference support).
    pub cost: f64,
    /// Cost evaluations the scan and the simplex took.
    pub evaluations: u64,
}

/// The cost of a support at one speed, for the simplex: coordinates in `[0, 1]²` of the box.
struct Cost {
    omega: f64,
    bounds: Bounds,
    objective: Objective,
    reference: Performance,
}

impl Cost {
    fn support(&self, u: &[f64]) -> (f64, f64) {
        let along = |(low, high): (f64, f64), t: f64| low + (high - low) * t.clamp(0.0, 1.0);
        (along(self.bounds.c_d, u[0]), along(self.bounds.alpha_d, u[1]))
    }

    fn of(&self, p: &Performance) -> f64 {
        let w = self.objective.weight;
        let mut j = w * p.amplitude / self.reference.amplitude + (1.0 - w) * p.force / self.reference.force;
        if let Some(limit) = self.objective.stroke_limit {
            j += 1e6 * (p.stroke / limit - 1.0).max(0.0).powi(2);
        }
        j
    }

    fn at(&self, u: &[f64]) -> Result<(f64, Performance), FrequencyError> {
        let (c, a) = self.support(u);
        let p = performance(c, a, &[self.omega])?[0];
        let outside: f64 = u.iter().map(|&t| (t - t.clamp(0.0, 1.0)).powi(2)).sum();
        Ok((self.of(&p) + outside, p))
    }
}

impl CostFunction for Cost {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Self::Param) -> Result<f64, argmin::core::Error> {
        Ok(self.at(u)?.0)
    }
}

/// Points per side of the scan that gives each speed's starting simplex.
const SCAN: usize = 9;

/// The optimal setting at each speed of `request` (validated first).
pub fn optimise(request: &Request) -> Result<Vec<Setting>, ScheduleError> {
    request.validate()?;
    let (c_ref, a_ref) = request.objective.reference;
    let references = performance(c_ref, a_ref, &request.speeds)?;
    let mut settings = Vec::with_capacity(request.speeds.len());
    for (&omega, &reference) in request.speeds.iter().zip(&references) {
        let cost = Cost { omega, bounds: request.bounds, objective: request.objective, reference };
        let mut best = (f64::INFINITY, [0.5, 0.5]);
        for i in 0..SCAN {
            for j in 0..SCAN {
                let u = [i as f64 / (SCAN - 1) as f64, j as f64 / (SCAN - 1) as f64];
                let (value, _) = cost.at(&u)?;
                if value < best.0 {
                    best = (value, u);
                }
            }
        }
        let [u0, u1] = best.1;
        let side = 0.5 / (SCAN - 1) as f64;
        let simplex = vec![vec![u0, u1], vec![u0 + side, u1], vec![u0, u1 + side]];
        let failed = |e: argmin::core::Error| ScheduleError::Optimiser { omega, message: e.to_string() };
        let solver = NelderMead::new(simplex).with_sd_tolerance(1e-12).map_err(failed)?;
        let result = Executor::new(cost, solver).configure(|s| s.max_iters(400)).run().map_err(failed)?;
        let state = result.state();
        let u = state.get_best_param().cloned().unwrap_or(vec![u0, u1]);
        let evaluations = (SCAN * SCAN) as u64 + state.get_func_counts().get("cost_count").copied().unwrap_or(0);
        let cost = &result.problem.problem.as_ref().expect("the executor hands the problem back");
        let (c_d, alpha_d) = cost.support(&u);
        let (value, optimum) = cost.at(&[u[0].clamp(0.0, 1.0), u[1].clamp(0.0, 1.0)])?;
        settings.push(Setting { omega, c_d, alpha_d, optimum, reference, cost: value, evaluations });
    }
    Ok(settings)
}

/// The schedule in the table-FMU format (`fmu-build table` turns it into a SupportController).
pub fn to_table_csv(settings: &[Setting], request: &Request) -> String {
    let o = &request.objective;
    let mut csv = format!(
        "# Optimal adaptive support schedule (studies schedule): minimises w*A/A_ref + (1-w)*F/F_ref per speed,\n\
         # w = {}, reference support {} N/m and {} N.s/m, stiffness {}..{} N/m, damping {}..{} N.s/m{}.\n\
         omega [rad/s], c_d [N/m], alpha_d [N.s/m]\n",
        o.weight, o.reference.0, o.reference.1, request.bounds.c_d.0, request.bounds.c_d.1, request.bounds.alpha_d.0, request.bounds.alpha_d.1,
        o.stroke_limit.map_or(String::new(), |s| format!(", stroke amplitude at most {s} m")),
    );
    for s in settings {
        csv.push_str(&format!("{}, {}, {}\n", s.omega, s.c_d, s.alpha_d));
    }
    csv
}

/// Every row of the optimisation: the setting, what it achieves and what the reference does.
pub fn to_detail_csv(settings: &[Setting]) -> String {
    let mut csv = String::from("omega [rad/s],c_d [N/m],alpha_d [N.s/m],cost,amplitude y_d [m],force F_d [N],stroke delta [m],reference amplitude y_d [m],reference force F_d [N],reference stroke delta [m],evaluations\n");
    for s in settings {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{}\n",
            s.omega, s.c_d, s.alpha_d, s.cost, s.optimum.amplitude, s.optimum.force, s.optimum.stroke, s.reference.amplitude, s.reference.force, s.reference.stroke, s.evaluations
        ));
    }
    csv
}

/// The mean over `speeds` of the amplitude and of the force of a passive support, the
/// coordinates of the trade-off plot.
pub fn mean_performance(c_d: f64, alpha_d: f64, speeds: &[f64]) -> Result<(f64, f64), FrequencyError> {
    let p = performance(c_d, alpha_d, speeds)?;
    let n = p.len() as f64;
    Ok((p.iter().map(|p| p.amplitude).sum::<f64>() / n, p.iter().map(|p| p.force).sum::<f64>() / n))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request() -> Request {
        Request { speeds: vec![60.0, 120.0, 200.0], bounds: Bounds::default(), objective: Objective::default() }
    }

    #[test]
    fn bad_requests_name_their_option() {
        let refused = |change: fn(&mut Request)| {
            let mut r = request();
            change(&mut r);
            match r.validate() {
                Err(ScheduleError::Option { option, message }) => format!("{option}: {message}"),
                other => panic!("{other:?}"),
            }
        };
        assert!(refused(|r| r.bounds.c_d = (500e3, 400e3)).starts_with("--c-d-min/--c-d-max: the stiffness range's minimum 500000 N/m is above"));
        assert!(refused(|r| r.bounds.alpha_d = (9000.0, 8000.0)).starts_with("--alpha-d-min/--alpha-d-max"));
        assert!(refused(|r| r.bounds.c_d = (0.0, 400e3)).contains("must be positive"));
        assert!(refused(|r| r.bounds.c_d = (-1.0, 400e3)).contains("must be positive"));
        assert!(refused(|r| r.objective.weight = 1.5).starts_with("--weight: the weight 1.5 is outside [0, 1]"));
        assert!(refused(|r| r.objective.weight = f64::NAN).starts_with("--weight"));
        assert!(refused(|r| r.speeds.clear()).starts_with("--speeds: the speed range is empty"));
        let over = |from, to, count| Request::over(from, to, count, Bounds::default(), Objective::default()).map(|_| ()).map_err(|e| e.to_string());
        assert!(over(220.0, 50.0, 10).unwrap_err().starts_with("--from/--to: the speed range 220–50 rad/s is empty"));
        assert!(over(50.0, 220.0, 0).unwrap_err().starts_with("--speeds"));
        assert!(over(50.0, 220.0, 3).is_ok() && over(100.0, 100.0, 1).is_ok());
        assert!(refused(|r| r.objective.stroke_limit = Some(0.0)).starts_with("--stroke-limit"));
    }

    /// The optimum is no worse than any point of a fine scan of the box (a scan 4 times finer
    /// than the one the simplex starts from), and no worse than the reference (cost 1).
    #[test]
    fn the_optimum_beats_a_fine_scan_of_the_box() {
        let r = request();
        let settings = optimise(&r).unwrap();
        for s in &settings {
            assert!(s.cost <= 1.0 + 1e-12, "{s:?}");
            let cost = Cost { omega: s.omega, bounds: r.bounds, objective: r.objective, reference: s.reference };
            let n = 33;
            for i in 0..n {
                for j in 0..n {
                    let (value, _) = cost.at(&[i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64]).unwrap();
                    assert!(s.cost <= value + 1e-9, "at {} rad/s the scan's {value} beats the optimum {}", s.omega, s.cost);
                }
            }
            assert!(s.c_d >= r.bounds.c_d.0 && s.c_d <= r.bounds.c_d.1 && s.alpha_d >= r.bounds.alpha_d.0 && s.alpha_d <= r.bounds.alpha_d.1);
        }
    }

    /// With a stroke limit below what the unconstrained optimum needs, and above the smallest
    /// stroke the box allows (a feasible limit, from a scan), the optimum keeps to it up to the
    /// penalty's slack and costs more.
    #[test]
    fn a_stroke_limit_is_kept() {
        let r = request();
        let free = optimise(&r).unwrap();
        for f in &free {
            let scan = Cost { omega: f.omega, bounds: r.bounds, objective: r.objective, reference: f.reference };
            let n = 17;
            let smallest = (0..n * n)
                .map(|k| scan.at(&[(k / n) as f64 / (n - 1) as f64, (k % n) as f64 / (n - 1) as f64]).unwrap().1.stroke)
                .fold(f64::INFINITY, f64::min);
            assert!(smallest < f.optimum.stroke, "at {} rad/s the free optimum already has the smallest stroke", f.omega);
            let limit = 0.5 * (smallest + f.optimum.stroke);
            let mut limited = Request { speeds: vec![f.omega], ..r.clone() };
            limited.objective.stroke_limit = Some(limit);
            let b = optimise(&limited).unwrap()[0];
            assert!(b.optimum.stroke <= limit * 1.01, "{} rad/s: stroke {} over the limit {limit}", b.omega, b.optimum.stroke);
            assert!(b.cost > f.cost, "{} rad/s: the limit cost nothing ({} vs {})", b.omega, b.cost, f.cost);
        }
    }
}
