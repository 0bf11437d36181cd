//! Hybrid models compiled by moc (tests/fixtures/hybrid/*.mo), run in Co-Simulation at the
//! communication steps 1e-3, 1e-2 and 0.1 s against their analytic solutions: the impacts of a
//! bouncing ball and its coming to rest where the impacts accumulate, the contacts of a mass
//! with bump stops, a PI controller sampled at a fixed rate, a switch with hysteresis and a
//! model that terminates the simulation. The same FMUs run in fmpy's Model Exchange in the
//! interop suite (tests/interop/test_moc_hybrid.py).

use std::f64::consts::PI;
use std::path::PathBuf;

use common::start;
use fmi_import::{Fmu, Instance, Status};
use moc::syntax::SourceFile;

mod common;

const STEPS: [f64; 3] = [1e-3, 1e-2, 0.1];

fn build(name: &str) -> Fmu {
    let path = common::fixture(&format!("hybrid/{name}.mo"));
    let file = SourceFile::new(format!("{name}.mo"), std::fs::read_to_string(&path).unwrap());
    common::compile(&file, None, "moc-hybrid")
}

/// Steps of `h` to `stop`, calling `observe(t, instance)` at every communication point.
fn run(fmu: &Fmu, h: f64, stop: f64, mut observe: impl FnMut(f64, &mut Instance)) {
    let mut instance = start(fmu, 1e-12);
    observe(0.0, &mut instance);
    let n = (stop / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        instance.do_step(t, h).unwrap_or_else(|e| panic!("step {t} -> {}: {e}", t + h));
        observe((k + 1) as f64 * h, &mut instance);
    }
}

/// The first impact times of the ball dropped from `h0` (Newton's impact law: the k-th
/// rebound lasts 2·eᵏ·v₁/g) and where they accumulate.
fn impact_times(e: f64, g: f64, h0: f64, n: usize) -> (Vec<f64>, f64) {
    let v1 = (2.0 * g * h0).sqrt();
    let mut t = vec![v1 / g];
    for k in 1..n {
        t.push(t[k - 1] + 2.0 * e.powi(k as i32) * v1 / g);
    }
    (t, v1 / g + 2.0 * v1 / g * e / (1.0 - e))
}

#[test]
fn the_bouncing_ball_hits_the_floor_at_the_analytic_times_then_comes_to_rest() {
    let fmu = build("BouncingBall");
    assert_eq!(fmu.description().number_of_event_indicators, Some(2), "the relations h <= 0 (used twice) and v <= 0");
    let (e, g) = (0.8, 9.81);
    let (times, accumulation) = impact_times(e, g, 1.0, 10);
    for h in STEPS {
        let mut seen: Vec<f64> = Vec::new();
        let (mut worst, mut end) = (0.0f64, (0.0, 0.0, 0, true));
        run(&fmu, h, 6.0, |t, instance| {
            let t_impact = instance.get_real_by_name("t_impact").unwrap();
            if t < times[9] + 0.05 && t_impact > 0.0 && seen.last() != Some(&t_impact) {
                seen.push(t_impact);
            }
            // Between impacts the height is the analytic parabola.
            if t < times[9] {
                let k = times.iter().rposition(|&tk| tk <= t);
                let exact = match k {
                    None => 1.0 - 0.5 * g * t * t,
                    Some(k) => {
                        let v = e.powi(k as i32 + 1) * (2.0 * g).sqrt();
                        let s = t - times[k];
                        v * s - 0.5 * g * s * s
                    }
                };
                worst = worst.max((instance.get_real_by_name("h").unwrap() - exact).abs());
            }
            end = (instance.get_real_by_name("h").unwrap(), instance.get_real_by_name("v").unwrap(), instance.get_integer_by_name("impacts").unwrap(), instance.get_boolean_by_name("flying").unwrap());
        });
        assert!(seen.len() >= 10, "h = {h}: {} impacts seen", seen.len());
        for (k, (&got, &expected)) in seen.iter().zip(&times).enumerate() {
            assert!((got - expected).abs() <= 1e-9, "h = {h}: impact {} at {got}, analytic {expected}", k + 1);
        }
        assert!(worst <= 1e-8, "h = {h}: the height is off the analytic one by {worst} m");
        // Once a rebound is slower than v_min = 0.01 m/s (the 28th), before the impacts would
        // accumulate at 4.06 s, the ball rests on the floor.
        let (height, velocity, impacts, flying) = end;
        let resting = (0..).find(|&k| e.powi(k + 1) * (2.0 * g).sqrt() <= 0.01).unwrap() + 1;
        assert!(!flying && velocity == 0.0 && height.abs() < 1e-9, "h = {h}: at 6 s h = {height}, v = {velocity}, flying {flying}");
        assert_eq!(impacts, resting, "h = {h}");
    }
    // Without the threshold the impacts accumulate (Zeno) at 4.06 s, their intervals
    // shrinking towards what the integration can resolve. Either a rebound no longer clears
    // the floor within the event location's resolution, and the ball meets `h <= 0 and v <= 0`
    // below it and rests; or the step that reaches the accumulation point fails with
    // fmi2Discard and fmi2LastSuccessfulTime there. Both in bounded time: no endless event
    // loop, and never fmi2OK with the ball through the floor.
    for h in STEPS {
        let mut instance = fmu.instantiate("zeno", false).unwrap();
        instance.setup_experiment(Some(1e-12), 0.0, None).unwrap();
        instance.enter_initialization_mode().unwrap();
        instance.set_real_by_name("v_min", 0.0).unwrap();
        instance.exit_initialization_mode().unwrap();
        let n = (6.0 / h).round() as usize;
        let mut failed = None;
        for k in 0..n {
            if let Err(e) = instance.do_step(k as f64 * h, h) {
                failed = Some(e);
                break;
            }
            assert!(instance.get_real_by_name("h").unwrap() > -1e-9, "h = {h}: through the floor at t = {}", (k + 1) as f64 * h);
        }
        let impacts = instance.get_integer_by_name("impacts").unwrap();
        assert!((50..1000).contains(&impacts), "h = {h}: {impacts} impacts");
        match failed {
            Some(e) => {
                assert_eq!(e.status(), Some(Status::Discard), "{e}");
                let stopped = instance.last_successful_time().unwrap();
                assert!((stopped - accumulation).abs() < 1e-6, "h = {h}: stopped at {stopped}, the impacts accumulate at {accumulation}");
            }
            None => {
                let (height, velocity) = (instance.get_real_by_name("h").unwrap(), instance.get_real_by_name("v").unwrap());
                assert!(!instance.get_boolean_by_name("flying").unwrap() && velocity == 0.0 && height.abs() < 1e-9, "h = {h}: h = {height}, v = {velocity}");
                let rested = instance.get_real_by_name("t_impact").unwrap();
                assert!((rested - accumulation).abs() < 1e-6, "h = {h}: at rest from {rested}, the impacts accumulate at {accumulation}");
            }
        }
    }
}

/// The start times of the contacts of the bump-stop model: free flight across the clearance
/// at `v0`, half a period `π/ω` in contact, out again at `−v0`.
fn contact_times(m: f64, k: f64, c: f64, v0: f64, stop: f64) -> Vec<f64> {
    let in_contact = PI / (k / m).sqrt();
    let mut t = vec![c / v0];
    while *t.last().unwrap() < stop {
        let last = *t.last().unwrap();
        t.push(last + in_contact + 2.0 * c / v0);
    }
    t
}

#[test]
fn the_mass_meets_its_bump_stops_at_the_analytic_instants() {
    let fmu = build("BumpStop");
    let times = contact_times(2.0, 2e5, 1e-3, 0.1, 0.2);
    for h in STEPS {
        let mut worst = 0.0f64;
        let mut checked = 0;
        run(&fmu, h, 0.2, |t, instance| {
            let contacts = instance.get_integer_by_name("contacts").unwrap() as usize;
            let began = times.iter().filter(|&&tc| tc <= t).count();
            // A contact that began within rounding of the communication point may be on
            // either side of it.
            if times.iter().all(|&tc| (tc - t).abs() > 1e-9) {
                assert_eq!(contacts, began, "h = {h}, t = {t}");
                if contacts > 0 {
                    worst = worst.max((instance.get_real_by_name("t_contact").unwrap() - times[contacts - 1]).abs());
                    checked += 1;
                }
            }
        });
        assert!(checked > 0 && times.len() > 5);
        assert!(worst <= 1e-9, "h = {h}: a contact instant is off by {worst} s");
    }
}

#[test]
fn the_sampled_controller_acts_at_the_exact_sample_instants() {
    let fmu = build("SampledPI");
    let (big_t, ts, kp, ki, r) = (0.5, 0.1, 2.0, 1.0, 1.0);
    // The analytic solution: at sample k (t = k·Ts) the control becomes u_k, between samples
    // the plant relaxes exponentially towards it.
    let (mut y, mut integral) = (0.0f64, 0.0f64);
    let mut at_samples = Vec::new(); // (y at the sample, u after it)
    for _ in 0..=20 {
        integral += ts * (r - y);
        let u = kp * (r - y) + ki * integral;
        at_samples.push((y, u));
        y = u + (y - u) * (-ts / big_t).exp();
    }
    for h in STEPS {
        let mut worst = 0.0f64;
        run(&fmu, h, 2.0, |t, instance| {
            let k = ((t / ts) + 1e-9).floor() as usize;
            let (y_k, u_k) = at_samples[k];
            let exact = u_k + (y_k - u_k) * (-(t - k as f64 * ts) / big_t).exp();
            worst = worst.max((instance.get_real_by_name("y").unwrap() - exact).abs());
            let on_sample = ((t / ts) - (t / ts).round()).abs() < 1e-9;
            if !on_sample {
                assert_eq!(instance.get_integer_by_name("samples").unwrap() as usize, k + 1, "h = {h}, t = {t}");
                assert!((instance.get_real_by_name("u").unwrap() - u_k).abs() < 1e-9, "h = {h}, t = {t}");
                // The sample instants are start + k·interval, exactly.
                assert_eq!(instance.get_real_by_name("t_sample").unwrap(), 0.0 + k as f64 * ts, "h = {h}, t = {t}");
            }
        });
        assert!(worst <= 1e-9, "h = {h}: the plant output is off by {worst}");
    }
}

#[test]
fn the_hysteresis_switch_switches_at_the_analytic_times() {
    let fmu = build("Hysteresis");
    let (low, high, w): (f64, f64, f64) = (-0.2, 0.5, 2.0);
    let on_times: Vec<f64> = (0..4).map(|k| (high.asin() + 2.0 * PI * k as f64) / w).collect();
    let off_times: Vec<f64> = (0..4).map(|k| (PI + (-low).asin() + 2.0 * PI * k as f64) / w).collect();
    for h in STEPS {
        let (mut worst, mut checked) = (0.0f64, 0);
        run(&fmu, h, 10.0, |t, instance| {
            let last = |times: &[f64]| times.iter().copied().rfind(|&s| s <= t);
            if on_times.iter().chain(&off_times).any(|&s| (s - t).abs() < 1e-9) {
                return;
            }
            let (t_on, t_off) = (instance.get_real_by_name("t_on").unwrap(), instance.get_real_by_name("t_off").unwrap());
            let on = instance.get_boolean_by_name("on").unwrap();
            assert_eq!(on, last(&on_times).unwrap_or(-1.0) > last(&off_times).unwrap_or(-1.0), "h = {h}, t = {t}");
            if let Some(s) = last(&on_times) {
                worst = worst.max((t_on - s).abs());
                checked += 1;
            }
            if let Some(s) = last(&off_times) {
                worst = worst.max((t_off - s).abs());
            }
            let switches = on_times.iter().chain(&off_times).filter(|&&s| s <= t).count();
            assert_eq!(instance.get_integer_by_name("switches").unwrap() as usize, switches, "h = {h}, t = {t}");
        });
        assert!(checked > 50);
        assert!(worst <= 1e-9, "h = {h}: a switching time is off by {worst} s");
    }
}

#[test]
fn terminate_ends_the_simulation_with_discard_and_fmi2terminated() {
    let fmu = build("Terminated");
    for h in STEPS {
        let mut instance = start(&fmu, 1e-10);
        let mut t = 0.0;
        let error = loop {
            match instance.do_step(t, h) {
                Ok(()) => t += h,
                Err(e) => break e,
            }
            assert!(t < 5.0, "h = {h}: no termination by t = {t}");
        };
        assert_eq!(error.status(), Some(Status::Discard), "{error}");
        assert!(error.to_string().contains("the tank is full"), "{error}");
        assert!(instance.terminate_requested().unwrap(), "h = {h}: fmi2Terminated");
        let stopped = instance.last_successful_time().unwrap();
        assert!((stopped - 4.0).abs() <= 1e-9, "h = {h}: stopped at {stopped}");
        assert!((instance.get_real_by_name("level").unwrap() - 1.0).abs() <= 1e-9);
    }
}

#[test]
fn the_initialization_is_repeatable_and_an_event_at_the_start_time_fires_once() {
    // sample(0, Ts) fires at t = 0: one sample counted after initialization, whether the host
    // reads values during initialization or not, and again after fmi2Reset.
    let fmu = build("SampledPI");
    let mut instance = fmu.instantiate("again", false).unwrap();
    for _ in 0..2 {
        instance.setup_experiment(None, 0.0, None).unwrap();
        instance.enter_initialization_mode().unwrap();
        assert_eq!(instance.get_integer_by_name("samples").unwrap(), 1);
        instance.set_real_by_name("r", 2.0).unwrap();
        assert_eq!(instance.get_integer_by_name("samples").unwrap(), 1);
        instance.exit_initialization_mode().unwrap();
        assert_eq!(instance.get_integer_by_name("samples").unwrap(), 1);
        // u = kp·r + ki·Ts·r at the first sample, with y = 0.
        assert!((instance.get_real_by_name("u").unwrap() - (2.0 * 2.0 + 0.1 * 2.0)).abs() < 1e-12);
        instance.do_step(0.0, 0.05).unwrap();
        assert_eq!(instance.get_integer_by_name("samples").unwrap(), 1);
        instance.do_step(0.05, 0.1).unwrap();
        assert_eq!(instance.get_integer_by_name("samples").unwrap(), 2);
        instance.reset().unwrap();
    }
}

#[test]
fn the_switched_mount_changes_its_setting_with_hysteresis_on_the_input_speed() {
    // examples/SwitchedMount.mo: soft above 90 rad/s, firm again below 80 rad/s. The speed, an
    // input, ramps 60 → 120 → 60 rad/s; a new input value is an event at the step's start.
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/SwitchedMount.mo");
    let file = SourceFile::new("SwitchedMount.mo", std::fs::read_to_string(&path).unwrap());
    let fmu = common::compile(&file, None, "moc-hybrid");
    let mut instance = start(&fmu, 1e-8);
    let h = 1e-3;
    let speed = |t: f64| if t < 3.0 { 60.0 + 20.0 * t } else { 120.0 - 20.0 * (t - 3.0) };
    let mut soft = false;
    for k in 0..6000 {
        let t = k as f64 * h;
        let omega = speed(t);
        instance.set_real_by_name("omega", omega).unwrap();
        instance.do_step(t, h).unwrap_or_else(|e| panic!("step at {t}: {e}"));
        soft = if soft { omega > 80.0 } else { omega > 90.0 };
        assert_eq!(instance.get_boolean_by_name("soft").unwrap(), soft, "t = {t}, omega = {omega}");
        assert!(instance.get_real_by_name("F").unwrap().is_finite());
    }
    assert_eq!(instance.get_integer_by_name("switches").unwrap(), 2);
}

#[test]
fn an_if_equation_without_else_under_a_parameter_condition_selects_its_branch() {
    // The branch is chosen when compiling; the parameter it depends on becomes a constant, so
    // that no host can change the structure the FMU was built for.
    let path = common::fixture("StructuralIf.mo");
    let file = SourceFile::new("StructuralIf.mo", std::fs::read_to_string(&path).unwrap());
    let fmu = common::compile(&file, None, "moc-hybrid");
    let mounts = fmu.variable("mounts").unwrap();
    assert_eq!(format!("{:?}", mounts.variability), "Some(Constant)", "{mounts:?}");
    let mut instance = start(&fmu, 1e-8);
    assert_eq!(instance.get_real_by_name("k").unwrap(), 600e3);
    assert!(instance.set_integer_by_name("mounts", 1).is_err(), "a constant cannot be set");
}

#[test]
fn a_loop_through_a_relation_is_torn_and_fails_where_it_has_no_solution() {
    // x depends on the relation x < 1, which depends on x: a loop through a discrete value,
    // torn and iterated. At the start the start value x = 0 makes the relation true, and
    // x = time is consistent with it until t = 1. Past t = 1 neither branch is: x = time ≥ 1
    // contradicts x < 1 and x = 2 − time < 1 contradicts its negation, so the event there
    // finds no consistent values and the step says so.
    let file = SourceFile::new(
        "Torn.mo",
        "model Torn\n  Real x;\n  Real y;\nequation\n  if x < 1.0 then\n    x = time;\n    y = x + 1.0;\n  else\n    x = 2 - time;\n    y = x + 1.0;\n  end if;\nend Torn;\n".to_owned(),
    );
    let fmu = common::compile(&file, None, "moc-hybrid");
    let mut instance = start(&fmu, 1e-10);
    for k in 0..9 {
        instance.do_step(k as f64 * 0.1, 0.1).unwrap();
        let t = (k + 1) as f64 * 0.1;
        let (x, y) = (instance.get_real_by_name("x").unwrap(), instance.get_real_by_name("y").unwrap());
        assert!((x - t).abs() < 1e-12 && (y - t - 1.0).abs() < 1e-12, "t = {t}: x = {x}, y = {y}");
    }
    let e = instance.do_step(0.9, 0.2).unwrap_err();
    assert_eq!(e.status(), Some(Status::Discard), "{e}");
    assert!(e.to_string().contains("no consistent solution"), "{e}");
}
