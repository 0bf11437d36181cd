//! Stiff problems with reference solutions, shared by the explicit pair and the implicit
//! method, and a stiff model run through `Slave`.
//!
//! - [`problems`]: Robertson's chemical kinetics, a very stiff forced spring–damper with its
//!   analytic solution, and van der Pol with μ = 1000 — each with its Jacobian, its typical
//!   magnitudes and its reference values;
//! - the solvers on them: tolerance met, error falling with the tolerance, the explicit pair's
//!   step count against the implicit method's;
//! - [`kinetics`]: Robertson's kinetics as a `Model`, integrated by `Slave` with `Implicit` and
//!   `Automatic` (which must switch, and log it), with and without its analytic Jacobian.

use fmu_runtime::solver::dopri5::Dopri5;
use fmu_runtime::solver::jacobian;
use fmu_runtime::solver::rodas::Rodas;
use fmu_runtime::solver::Stats;

/// Test problems `ẏ = f(t, y)` with reference solutions.
mod problems {
    use nalgebra::{Complex, DMatrix};

    pub type Rhs = fn(f64, &[f64], &mut [f64]);
    pub type Jacobian = fn(f64, &[f64], &mut DMatrix<f64>) -> bool;

    pub struct Problem {
        pub name: &'static str,
        pub f: Rhs,
        pub jacobian: Jacobian,
        pub y0: Vec<f64>,
        pub t_end: f64,
        /// The solution at `t_end`.
        pub reference: Vec<f64>,
        /// Typical magnitude of each component: `atolᵢ = rtol · nominalᵢ`.
        pub nominal: Vec<f64>,
    }

    pub fn all() -> Vec<Problem> {
        vec![robertson(), spring(), van_der_pol()]
    }

    // ----- Robertson -----------------------------------------------------------------------

    pub const K1: f64 = 0.04;
    pub const K2: f64 = 3e7;
    pub const K3: f64 = 1e4;

    pub fn robertson_rhs(k: [f64; 3], y: &[f64], dy: &mut [f64]) {
        let [k1, k2, k3] = k;
        dy[0] = -k1 * y[0] + k3 * y[1] * y[2];
        dy[1] = k1 * y[0] - k3 * y[1] * y[2] - k2 * y[1] * y[1];
        dy[2] = k2 * y[1] * y[1];
    }

    pub fn robertson_jacobian(k: [f64; 3], y: &[f64], j: &mut DMatrix<f64>) {
        let [k1, k2, k3] = k;
        j[(0, 0)] = -k1;
        j[(0, 1)] = k3 * y[2];
        j[(0, 2)] = k3 * y[1];
        j[(1, 0)] = k1;
        j[(1, 1)] = -k3 * y[2] - 2.0 * k2 * y[1];
        j[(1, 2)] = -k3 * y[1];
        j[(2, 1)] = 2.0 * k2 * y[1];
    }

    /// Robertson's chemical kinetics, `y(0) = (1, 0, 0)`, to t = 40. Reference values from
    /// E. Hairer, G. Wanner, "Solving Ordinary Differential Equations II", 2nd ed., section IV.1.
    pub fn robertson() -> Problem {
        Problem {
            name: "Robertson",
            f: |_t, y, dy| robertson_rhs([K1, K2, K3], y, dy),
            jacobian: |_t, y, j| {
                robertson_jacobian([K1, K2, K3], y, j);
                true
            },
            y0: vec![1.0, 0.0, 0.0],
            t_end: 40.0,
            reference: vec![0.7158270687, 9.185534764e-6, 0.2841637457],
            nominal: vec![1.0, 1e-5, 1.0],
        }
    }

    // ----- Spring–damper -------------------------------------------------------------------

    /// Stiffness and damping of a unit mass: eigenvalues −1 and −10⁶.
    pub const C: f64 = 1e6;
    pub const D: f64 = 1e6 + 1.0;
    /// Circular frequency of the forcing `C·sin(Ωt)`.
    pub const OMEGA: f64 = 1.0;

    fn spring_rhs(t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = C * (OMEGA * t).sin() - C * y[0] - D * y[1];
    }

    /// The analytic solution from `x(0) = 1, v(0) = 0`: the particular solution
    /// `Im(X·e^{iΩt})`, `X = C/(C − Ω² + iDΩ)`, plus `A·e^{−t} + B·e^{−10⁶t}` fitted to the
    /// initial values.
    pub fn spring_solution(t: f64) -> [f64; 2] {
        let x = Complex::new(C, 0.0) / Complex::new(C - OMEGA * OMEGA, D * OMEGA);
        let particular = |t: f64| {
            let e = Complex::new(0.0, OMEGA * t).exp();
            [(x * e).im, (x * Complex::new(0.0, OMEGA) * e).im]
        };
        let (l1, l2) = (-1.0, -1e6);
        let [xp0, vp0] = particular(0.0);
        // a + b = 1 − xp0, l1·a + l2·b = −vp0.
        let b = (-vp0 - l1 * (1.0 - xp0)) / (l2 - l1);
        let a = 1.0 - xp0 - b;
        let [xp, vp] = particular(t);
        [xp + a * (l1 * t).exp() + b * (l2 * t).exp(), vp + a * l1 * (l1 * t).exp() + b * l2 * (l2 * t).exp()]
    }

    /// A unit mass on a spring of 10⁶ N/m with a damper of 10⁶ N·s/m, forced by `C·sin t`: an
    /// overdamped oscillator whose fast mode (−10⁶ s⁻¹) decays in microseconds and then limits
    /// only explicit methods. Non-autonomous, so the time derivative matters.
    pub fn spring() -> Problem {
        Problem {
            name: "spring-damper",
            f: spring_rhs,
            jacobian: |_t, _y, j| {
                j[(0, 1)] = 1.0;
                j[(1, 0)] = -C;
                j[(1, 1)] = -D;
                true
            },
            y0: vec![1.0, 0.0],
            t_end: 10.0,
            reference: spring_solution(10.0).to_vec(),
            nominal: vec![1.0, 1.0],
        }
    }

    // ----- Van der Pol ---------------------------------------------------------------------

    pub const EPSILON: f64 = 1e-6;

    /// Van der Pol's oscillator with μ = 1000 in Hairer's scaled form `y₁' = y₂`,
    /// `y₂' = ((1 − y₁²)y₂ − y₁)/ε`, ε = 1/μ² (time measured in units of μ), `y(0) = (2, 0)`, to
    /// t = 2. Reference values at t = 2 from Hairer's test set for stiff problems (problem
    /// VDPOL; Hairer–Wanner II, section IV.10).
    pub fn van_der_pol() -> Problem {
        Problem {
            name: "van der Pol",
            f: |_t, y, dy| {
                dy[0] = y[1];
                dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / EPSILON;
            },
            jacobian: |_t, y, j| {
                j[(0, 1)] = 1.0;
                j[(1, 0)] = (-2.0 * y[0] * y[1] - 1.0) / EPSILON;
                j[(1, 1)] = (1.0 - y[0] * y[0]) / EPSILON;
                true
            },
            y0: vec![2.0, 0.0],
            t_end: 2.0,
            reference: vec![1.706167732170483, -0.8928097010247975],
            nominal: vec![1.0, 1.0],
        }
    }
}

use problems::Problem;

fn atol(p: &Problem, rtol: f64) -> Vec<f64> {
    p.nominal.iter().map(|n| rtol * n).collect()
}

/// Largest relative deviation from the reference over the components.
fn relative_error(p: &Problem, y: &[f64]) -> f64 {
    y.iter().zip(&p.reference).map(|(y, r)| ((y - r) / r).abs()).fold(0.0, f64::max)
}

/// The implicit method on `p` at `rtol`, with the problem's Jacobian or finite differences.
fn implicit(p: &Problem, rtol: f64, analytic: bool) -> (Vec<f64>, Stats) {
    let mut rodas = Rodas::new(rtol, atol(p, rtol));
    let mut y = p.y0.clone();
    let stats = if analytic {
        rodas.integrate(p.f, p.jacobian, 0.0, p.t_end, &mut y)
    } else {
        rodas.integrate(p.f, jacobian::none, 0.0, p.t_end, &mut y)
    };
    let stats = stats.unwrap_or_else(|e| panic!("{} at rtol {rtol:e}: {e}", p.name));
    (y, stats)
}

#[test]
fn the_spring_solution_solves_its_equation() {
    // Independent check of the analytic solution: initial values and the residual of the ODE.
    let p = problems::spring();
    let s0 = problems::spring_solution(0.0);
    assert!((s0[0] - 1.0).abs() < 1e-12 && s0[1].abs() < 1e-9, "{s0:?}");
    // Central differences with a step well inside the fast mode's time scale of 1 µs.
    for t in [1e-6, 1e-5, 1e-3, 0.5, 3.0, 10.0] {
        let dt = 1e-10;
        let (a, b) = (problems::spring_solution(t - dt), problems::spring_solution(t + dt));
        let mut f = [0.0; 2];
        (p.f)(t, &problems::spring_solution(t), &mut f);
        for i in 0..2 {
            let derivative = (b[i] - a[i]) / (2.0 * dt);
            assert!((derivative - f[i]).abs() < 1e-5 * f[i].abs().max(1.0), "t {t}, component {i}: {derivative} vs {}", f[i]);
        }
    }
}

#[test]
fn implicit_method_meets_the_tolerance_on_every_problem() {
    for p in problems::all() {
        for analytic in [true, false] {
            let (y, stats) = implicit(&p, 1e-6, analytic);
            let error = relative_error(&p, &y);
            eprintln!("{} (analytic Jacobian: {analytic}): relative error {error:.2e}, {stats:?}", p.name);
            assert!(error < 1e-4, "{}: {y:?} vs {:?}, relative error {error:e}", p.name, p.reference);
        }
    }
}

/// With the error estimated for the embedded third-order solution and the fourth-order one
/// propagated, the step size scales as rtol^{1/4} and the global error as h⁴ ∝ rtol: one decade
/// of tolerance, about one decade of error. The slope is fitted by least squares over five
/// decades (down to 1e-9: Robertson's reference has ten digits).
#[test]
fn error_falls_with_the_tolerance() {
    for p in problems::all() {
        let tolerances = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9];
        let errors: Vec<f64> = tolerances.iter().map(|&tol| relative_error(&p, &implicit(&p, tol, true).0)).collect();
        let (xs, ys): (Vec<f64>, Vec<f64>) = tolerances.iter().zip(&errors).map(|(t, e)| (t.log10(), e.log10())).unzip();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let (mx, my) = (mean(&xs), mean(&ys));
        let slope = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum::<f64>()
            / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
        eprintln!("{}: relative errors {:?} at rtol 1e-4 ... 1e-9; fitted slope {slope:.2}",
            p.name, errors.iter().map(|e| format!("{e:.1e}")).collect::<Vec<_>>());
        for (&tol, &error) in tolerances.iter().zip(&errors) {
            assert!(error < 100.0 * tol, "{} at rtol {tol:e}: relative error {error:e}", p.name);
        }
        assert!((0.7..1.3).contains(&slope), "{}: slope {slope}, errors {errors:?}", p.name);
    }
}

/// The explicit pair reaches the same end, but only in steps of the size its stability allows:
/// over a hundred times the implicit method's steps (accepted and rejected).
#[test]
fn explicit_pair_needs_over_100_times_the_steps() {
    for p in [problems::robertson(), problems::spring()] {
        let rtol = 1e-6;
        let (y_implicit, implicit_stats) = implicit(&p, rtol, true);
        let mut dopri5 = Dopri5::new(rtol, atol(&p, rtol));
        dopri5.max_steps = 10_000_000;
        dopri5.max_duration = std::time::Duration::from_secs(600);
        let mut y = p.y0.clone();
        let explicit_stats = dopri5.integrate(p.f, 0.0, p.t_end, &mut y).unwrap();
        let steps = |s: &Stats| (s.accepted + s.rejected) as f64;
        let ratio = steps(&explicit_stats) / steps(&implicit_stats);
        eprintln!("{}: Dormand-Prince {explicit_stats:?}, Rodas {implicit_stats:?}, ratio {ratio:.0}", p.name);
        assert!(ratio > 100.0, "{}: ratio {ratio}", p.name);
        assert!(relative_error(&p, &y) < 1e-3 && relative_error(&p, &y_implicit) < 1e-4, "{}: {y:?}, {y_implicit:?}", p.name);
    }
}

/// The reference of van der Pol, independently: tight runs of the implicit method converge to it.
#[test]
fn van_der_pol_reference_is_confirmed_by_refinement() {
    let p = problems::van_der_pol();
    let (y10, _) = implicit(&p, 1e-10, true);
    let (y11, _) = implicit(&p, 1e-11, true);
    let (e10, e11) = (relative_error(&p, &y10), relative_error(&p, &y11));
    eprintln!("van der Pol: relative error {e10:.1e} at rtol 1e-10, {e11:.1e} at 1e-11");
    assert!(e11 < 1e-8 && e10 < 1e-7, "{e10:e}, {e11:e}");
}

/// Robertson's kinetics as a model on the runtime.
mod kinetics {
    use std::path::Path;
    use std::sync::{Arc, Mutex};

    use fmu_runtime::logging::LogSink;
    use fmu_runtime::variables::{Causality::*, Initial, Variability::*};
    use fmu_runtime::{DefaultExperiment, Integrator, Model, ModelInfo, Slave, Status, Store, Variable};
    use nalgebra::DMatrix;

    use super::problems;

    pub mod vr {
        pub const Y1: u32 = 0;
        pub const Y2: u32 = 1;
        pub const Y3: u32 = 2;
        pub const DER_Y1: u32 = 3;
        pub const DER_Y2: u32 = 4;
        pub const DER_Y3: u32 = 5;
        pub const K1: u32 = 6;
        pub const K2: u32 = 7;
        pub const K3: u32 = 8;
    }

    const fn state(name: &'static str, vr: u32, start: f64, nominal: f64) -> Variable {
        Variable::real(name, vr, Output, Continuous, "1", "Concentration")
            .with_initial(Initial::Exact)
            .with_start(start)
            .with_nominal(nominal)
    }

    const fn rate(name: &'static str, vr: u32, start: f64) -> Variable {
        Variable::real(name, vr, Parameter, Fixed, "1/s", "Rate constant").with_initial(Initial::Exact).with_start(start)
    }

    const fn derivative(name: &'static str, vr: u32, of: u32) -> Variable {
        Variable::real(name, vr, Local, Continuous, "1/s", "").with_initial(Initial::Calculated).derivative_of(of)
    }

    static VARIABLES: [Variable; 9] = [
        state("y1", vr::Y1, 1.0, 1.0),
        state("y2", vr::Y2, 0.0, 1e-5),
        state("y3", vr::Y3, 0.0, 1.0),
        derivative("der(y1)", vr::DER_Y1, vr::Y1),
        derivative("der(y2)", vr::DER_Y2, vr::Y2),
        derivative("der(y3)", vr::DER_Y3, vr::Y3),
        rate("k1", vr::K1, problems::K1),
        rate("k2", vr::K2, problems::K2),
        rate("k3", vr::K3, problems::K3),
    ];

    static INFO: ModelInfo = ModelInfo {
        model_name: "Robertson",
        model_identifier: "Robertson",
        guid: "{robertson-kinetics-test-model}",
        description: "Robertson's chemical kinetics, a stiff test model",
        author: "",
        version: "1",
        variables: &VARIABLES,
        units: &[],
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 40.0, tolerance: 1e-6, step_size: 0.4 },
        states: &[vr::Y1, vr::Y2, vr::Y3],
        dependencies: &[],
        event_indicators: 0,
        internal_slots: (0, 0, 0),
    };

    /// The model, with switches for what the tests vary.
    #[derive(Debug, Clone, Copy, Default)]
    pub struct Robertson {
        /// Provide the analytic Jacobian (else the runtime differentiates numerically).
        pub analytic: bool,
        /// Declare the model stiff.
        pub says_stiff: bool,
        /// The derivatives become NaN from this time on.
        pub nan_after: Option<f64>,
    }

    fn rates(store: &Store) -> [f64; 3] {
        [store.reals[vr::K1 as usize], store.reals[vr::K2 as usize], store.reals[vr::K3 as usize]]
    }

    impl Model for Robertson {
        fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
            Ok(Robertson::default())
        }

        fn info(&self) -> &'static ModelInfo {
            &INFO
        }

        fn check(&self, store: &Store) -> Result<(), String> {
            match rates(store).iter().all(|&k| k >= 0.0) {
                true => Ok(()),
                false => Err("rate constants must not be negative".into()),
            }
        }

        fn initial_state(&self, store: &Store, x: &mut [f64]) -> Result<(), String> {
            for (x, vr) in x.iter_mut().zip([vr::Y1, vr::Y2, vr::Y3]) {
                *x = store.reals[vr as usize];
            }
            Ok(())
        }

        fn derivatives(&self, store: &Store, t: f64, x: &[f64], dx: &mut [f64]) {
            problems::robertson_rhs(rates(store), x, dx);
            if self.nan_after.is_some_and(|t_nan| t >= t_nan) {
                dx[1] = f64::NAN;
            }
        }

        fn calculate_values(&self, store: &mut Store, t: f64, x: &[f64]) {
            let mut dx = [0.0; 3];
            self.derivatives(store, t, x, &mut dx);
            for (i, (vr, der)) in [(vr::Y1, vr::DER_Y1), (vr::Y2, vr::DER_Y2), (vr::Y3, vr::DER_Y3)].into_iter().enumerate() {
                store.reals[vr as usize] = x[i];
                store.reals[der as usize] = dx[i];
            }
        }

        fn jacobian(&self, store: &Store, _t: f64, x: &[f64], jac: &mut DMatrix<f64>) -> bool {
            if self.analytic {
                problems::robertson_jacobian(rates(store), x, jac);
            }
            self.analytic
        }

        fn is_stiff(&self, _store: &Store) -> bool {
            self.says_stiff
        }
    }

    pub type Log = Arc<Mutex<Vec<(Status, String, String)>>>;

    /// An initialized slave of `model` with `rates` set, logging everything into the returned log.
    pub fn slave(model: Robertson, integrator: Integrator, rates: [f64; 3]) -> (Slave<Robertson>, Log) {
        let log: Log = Arc::default();
        let sink_log = log.clone();
        let sink: LogSink = Box::new(move |status, category, message| {
            sink_log.lock().unwrap().push((status, category.to_owned(), message.to_owned()))
        });
        let mut s = Slave::with_model(model, "robertson", Some(sink), true);
        s.set_integrator(integrator);
        s.setup_experiment(Some(1e-6), 0.0, None).unwrap();
        s.enter_initialization_mode().unwrap();
        s.set_real(&[vr::K1, vr::K2, vr::K3], &rates).unwrap();
        s.exit_initialization_mode().unwrap();
        (s, log)
    }

    /// Steps to `t_end` in steps of `h` and returns the concentrations there.
    pub fn run(s: &mut Slave<Robertson>, h: f64, t_end: f64) -> Vec<f64> {
        let n = (t_end / h).round() as usize;
        for i in 0..n {
            s.do_step(i as f64 * h, h).unwrap_or_else(|e| panic!("step {i}: {e}"));
        }
        let mut y = vec![0.0; 3];
        s.get_real(&[vr::Y1, vr::Y2, vr::Y3], &mut y).unwrap();
        y
    }

    pub fn messages(log: &Log, category: &str) -> Vec<String> {
        log.lock().unwrap().iter().filter(|(_, c, _)| c == category).map(|(_, _, m)| m.clone()).collect()
    }
}

mod through_slave {
    use fmu_runtime::{Integrator, Status};

    use super::kinetics::{messages, run, slave, vr, Robertson};
    use super::problems::{self, K1, K2, K3};
    use super::relative_error;

    const RATES: [f64; 3] = [K1, K2, K3];

    #[test]
    fn implicit_integration_matches_the_reference() {
        let reference = problems::robertson();
        for analytic in [true, false] {
            let (mut s, log) = slave(Robertson { analytic, ..Default::default() }, Integrator::Implicit, RATES);
            let y = run(&mut s, 0.4, 40.0);
            let error = relative_error(&reference, &y);
            eprintln!("Slave, Implicit, analytic Jacobian {analytic}: relative error {error:.2e}");
            assert!(error < 1e-4, "{y:?}: relative error {error:e}");
            let solver = messages(&log, "logSolver");
            assert_eq!(solver.len(), 100);
            let source = if analytic { "Jacobians (the model's)" } else { "Jacobians (finite differences)" };
            assert!(solver.iter().all(|m| m.contains(": Rodas,") && m.contains(source)), "{:?}", &solver[..2]);
            assert_eq!(s.stiffness_detected_at(), None);
        }
    }

    #[test]
    fn automatic_switches_to_the_implicit_method_and_logs_it() {
        let reference = problems::robertson();
        for analytic in [true, false] {
            let (mut s, log) = slave(Robertson { analytic, ..Default::default() }, Integrator::Automatic, RATES);
            let y = run(&mut s, 0.4, 40.0);
            let error = relative_error(&reference, &y);
            let at = s.stiffness_detected_at().expect("Automatic must find Robertson stiff");
            eprintln!("Slave, Automatic, analytic Jacobian {analytic}: switched at t = {at:e}, relative error {error:.2e}");
            assert!(error < 1e-4, "{y:?}: relative error {error:e}");
            assert!(at < 0.4, "the switch comes in the first communication step, not at {at}");
            let solver = messages(&log, "logSolver");
            let switches: Vec<_> = solver.iter().filter(|m| m.contains("stiffness detected")).collect();
            assert_eq!(switches.len(), 1, "{solver:?}");
            assert!(switches[0].contains(&format!("t = {at}")) && switches[0].contains("Rodas"), "{}", switches[0]);
            assert!(solver.iter().any(|m| m.contains("Dormand-Prince, ") && m.contains(&format!("to t = {at}, then Rodas"))), "{solver:?}");
            assert!(solver.iter().skip_while(|m| !m.contains("stiffness detected")).skip(2).all(|m| m.contains(": Rodas,")));
        }
    }

    #[test]
    fn a_model_that_says_it_is_stiff_starts_implicit() {
        let (mut s, log) = slave(Robertson { analytic: true, says_stiff: true, nan_after: None }, Integrator::Automatic, RATES);
        let y = run(&mut s, 0.4, 40.0);
        assert!(relative_error(&problems::robertson(), &y) < 1e-4);
        assert_eq!(s.stiffness_detected_at(), None);
        assert!(messages(&log, "logSolver").iter().all(|m| m.contains(": Rodas,")));
    }

    /// With slow rates the kinetics are not stiff: `Automatic` keeps Dormand–Prince throughout,
    /// and agrees with the implicit method.
    #[test]
    fn automatic_keeps_the_explicit_pair_on_a_non_stiff_model() {
        let mild = [0.4, 3.0, 1.0];
        let (mut s, log) = slave(Robertson::default(), Integrator::Automatic, mild);
        let y = run(&mut s, 0.4, 40.0);
        assert_eq!(s.stiffness_detected_at(), None);
        assert!(messages(&log, "logSolver").iter().all(|m| m.contains(": Dormand-Prince,")));
        let (mut implicit, _) = slave(Robertson::default(), Integrator::Implicit, mild);
        let y_implicit = run(&mut implicit, 0.4, 40.0);
        for (a, b) in y.iter().zip(&y_implicit) {
            assert!((a - b).abs() < 1e-5 * a.abs().max(1e-3), "{y:?} vs {y_implicit:?}");
        }
    }

    /// `RungeKutta` never switches: the existing explicit path is unchanged.
    #[test]
    fn runge_kutta_never_switches() {
        let (mut s, log) = slave(Robertson::default(), Integrator::RungeKutta, RATES);
        s.do_step(0.0, 0.4).unwrap();
        assert_eq!(s.stiffness_detected_at(), None);
        assert!(messages(&log, "logSolver").iter().all(|m| m.contains(": Dormand-Prince,") && !m.contains("Rodas")));
    }

    #[test]
    fn non_finite_derivative_gives_discard_with_the_last_successful_time() {
        for integrator in [Integrator::Implicit, Integrator::Automatic] {
            let model = Robertson { analytic: true, says_stiff: false, nan_after: Some(1.7) };
            let (mut s, log) = slave(model, integrator, RATES);
            s.do_step(0.0, 1.0).unwrap();
            let err = s.do_step(1.0, 1.0).unwrap_err();
            assert_eq!(err.status, Status::Discard, "{err}");
            assert!(err.message.contains("NaN or infinite") && err.message.contains("last successful time"), "{}", err.message);
            let t = s.last_successful_time().unwrap();
            assert!(t > 1.0 && t <= 1.7, "{integrator:?}: last successful time {t}");
            assert_eq!(s.time(), t);
            let mut y = [0.0; 3];
            s.get_real(&[vr::Y1, vr::Y2, vr::Y3], &mut y).unwrap();
            assert!(y.iter().all(|v| v.is_finite()) && (y.iter().sum::<f64>() - 1.0).abs() < 1e-6, "{y:?}");
            assert!(messages(&log, "logStatusDiscard").iter().any(|m| m.contains("fmi2DoStep")));
            assert!(s.do_step(t, 0.1).is_err(), "no step after a discarded one");
        }
    }
}
