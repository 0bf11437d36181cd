//! Connectors and `connect` (tests/fixtures/connectors/Mech.mo, a small mechanics package
//! written for these tests): the connection equations of two masses on springs, of a
//! spring–damper built from its parts (outside connectors), and of signal blocks with causal
//! connectors, each against an independent solution.

use fmi_import::{Fmu, Instance};
use fmu_runtime::nalgebra::{DMatrix, DVector};
use common::linear;
use moc::syntax::SourceFile;

mod common;

/// The package, then the model `text`, compiled and opened.
fn build(name: &str, text: &str) -> Fmu {
    let package = std::fs::read_to_string(common::fixture("connectors/Mech.mo")).unwrap();
    common::compile(&SourceFile::new(format!("{name}.mo"), format!("{package}{text}")), Some(name), "moc-connectors")
}

fn start(fmu: &Fmu) -> Instance {
    common::start(fmu, 1e-10)
}

/// Steps `instance` `steps` times by `h`; the largest `error(instance, exact)` over the
/// communication points, `exact` being the linear solution there.
fn worst_over_steps(instance: &mut Instance, a: &DMatrix<f64>, x0: &DVector<f64>, h: f64, steps: usize, mut error: impl FnMut(&mut Instance, &DVector<f64>) -> f64) -> f64 {
    let mut worst = 0.0f64;
    for k in 0..steps {
        instance.do_step(k as f64 * h, h).unwrap();
        let exact = linear(a, x0, (k + 1) as f64 * h);
        worst = worst.max(error(instance, &exact));
    }
    worst
}

#[test]
fn two_masses_on_springs_follow_the_linear_solution() {
    let fmu = build(
        "TwoMasses",
        "model TwoMasses
  Mech.Fixed wall;
  Mech.Spring spring1(c = 100);
  Mech.Mass mass1(m = 1, s(start = 0.1));
  Mech.Spring spring2(c = 50);
  Mech.Mass mass2(m = 2);
equation
  connect(wall.flange, spring1.flange_a);
  connect(spring1.flange_b, mass1.flange_a);
  connect(mass1.flange_b, spring2.flange_a);
  connect(spring2.flange_b, mass2.flange_a);
end TwoMasses;
",
    );
    // x = (s1, v1, s2, v2): m1·s1'' = −c1·s1 + c2·(s2 − s1), m2·s2'' = −c2·(s2 − s1).
    let (m1, m2, c1, c2) = (1.0, 2.0, 100.0, 50.0);
    let a = DMatrix::from_row_slice(4, 4, &[0.0, 1.0, 0.0, 0.0, -(c1 + c2) / m1, 0.0, c2 / m1, 0.0, 0.0, 0.0, 0.0, 1.0, c2 / m2, 0.0, -c2 / m2, 0.0]);
    let x0 = DVector::from_vec(vec![0.1, 0.0, 0.0, 0.0]);
    let mut instance = start(&fmu);
    let worst = worst_over_steps(&mut instance, &a, &x0, 1e-2, 200, |instance, exact| {
        // The wall holds the spring at 0 and takes its force.
        assert_eq!(instance.get_real_by_name("spring1.flange_a.s").unwrap(), 0.0);
        let wall = instance.get_real_by_name("wall.flange.f").unwrap();
        assert!((wall - c1 * instance.get_real_by_name("mass1.s").unwrap()).abs() < 1e-9, "{wall}");
        [("mass1.s", 0), ("mass2.s", 2), ("mass2.v", 3)].iter().map(|&(name, i)| (instance.get_real_by_name(name).unwrap() - exact[i]).abs()).fold(0.0, f64::max)
    });
    assert!(worst <= 1e-6, "off the linear solution by {worst}");
    // The free flange of the last mass is unconnected: its force is zero.
    assert_eq!(instance.get_real_by_name("mass2.flange_b.f").unwrap(), 0.0);
}

#[test]
fn a_component_built_from_parts_connects_through_its_own_flanges() {
    // A mass on two springs in series, made of two Springs joined inside the SeriesSprings
    // component and to its flanges (outside connectors, counted negative in the flow sums):
    // the oscillator m·s'' = −c·s with c = c1·c2/(c1 + c2), the inner node at c·s/c1.
    let fmu = build(
        "Series",
        "model Series
  Mech.Fixed wall;
  Mech.SeriesSprings mount(c1 = 600, c2 = 300);
  Mech.Mass mass(m = 2, s(start = 0.05));
equation
  connect(wall.flange, mount.flange_a);
  connect(mount.flange_b, mass.flange_a);
end Series;
",
    );
    let (m, c1, c2) = (2.0, 600.0, 300.0);
    let c = c1 * c2 / (c1 + c2);
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -c / m, 0.0]);
    let x0 = DVector::from_vec(vec![0.05, 0.0]);
    let mut instance = start(&fmu);
    let worst = worst_over_steps(&mut instance, &a, &x0, 1e-2, 300, |instance, exact| {
        let node = instance.get_real_by_name("mount.spring1.flange_b.s").unwrap();
        (instance.get_real_by_name("mass.s").unwrap() - exact[0]).abs().max((node - c * exact[0] / c1).abs())
    });
    assert!(worst <= 1e-6, "off the oscillator by {worst}");
}

#[test]
fn a_damper_written_with_der_of_its_relative_position_needs_the_index_reduction() {
    // The Damper's s_rel = flange_b.s − flange_a.s with der(s_rel) used: s_rel and the mass's
    // position are states tied by an equation (index 2) until the reduction makes der(s_rel)
    // algebraic. The damped oscillator m·s'' = −c·s − d·s'.
    let fmu = build(
        "Damped",
        "model Damped
  Mech.Fixed wall;
  Mech.SpringDamper mount(c = 400, d = 8);
  Mech.Mass mass(m = 2, s(start = 0.05));
equation
  connect(wall.flange, mount.flange_a);
  connect(mount.flange_b, mass.flange_a);
end Damped;
",
    );
    let (m, c, d) = (2.0, 400.0, 8.0);
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -c / m, -d / m]);
    let x0 = DVector::from_vec(vec![0.05, 0.0]);
    let mut instance = start(&fmu);
    let worst = worst_over_steps(&mut instance, &a, &x0, 1e-2, 300, |instance, exact| {
        let s = (instance.get_real_by_name("mass.s").unwrap() - exact[0]).abs();
        s.max((instance.get_real_by_name("mount.damper.v_rel").unwrap() - exact[1]).abs() / 10.0)
    });
    assert!(worst <= 1e-6, "off the damped oscillator by {worst}");
}

#[test]
fn signal_blocks_connect_outputs_to_inputs() {
    // A sine through a gain into an integrator and into a force on a free mass:
    // y = k·∫A·sin(w·t) dt = k·A·(1 − cos(w·t))/w.
    let fmu = build(
        "Signals",
        "model Signals
  Mech.Sine sine(amplitude = 2, w = 3);
  Mech.Gain gain(k = 0.5);
  Mech.Integrator integrator;
  Mech.Force force;
  Mech.Mass mass(m = 4);
  output Real y = integrator.y;
equation
  connect(sine.y, gain.u);
  connect(gain.y, integrator.u);
  connect(gain.y, force.f);
  connect(force.flange, mass.flange_a);
end Signals;
",
    );
    let (amplitude, w, k, m) = (2.0f64, 3.0f64, 0.5, 4.0);
    let mut instance = start(&fmu);
    let h = 1e-2;
    let mut worst = 0.0f64;
    for n in 0..200 {
        instance.do_step(n as f64 * h, h).unwrap();
        let t = (n + 1) as f64 * h;
        let y = k * amplitude * (1.0 - (w * t).cos()) / w;
        worst = worst.max((instance.get_real_by_name("y").unwrap() - y).abs());
        // The force k·A·sin(w·t) on the free mass from rest: v = k·A·(1 − cos(w·t))/(w·m).
        let v = y / m;
        worst = worst.max((instance.get_real_by_name("mass.v").unwrap() - v).abs());
    }
    assert!(worst <= 1e-6, "off the analytic signals by {worst}");
    // Only the top level's own variables are inputs or outputs of the FMU.
    let outputs: Vec<String> = fmu.variables_with(modeldesc::Causality::Output).map(|v| v.name.clone()).collect();
    assert_eq!(outputs, vec!["y".to_owned()]);
}

#[test]
fn signals_travel_over_joined_expandable_buses() {
    let text = std::fs::read_to_string(common::fixture("connectors/Bus.mo")).unwrap();
    let fmu = build("Bus", &text);
    assert!(fmu.description().model_variables.iter().all(|v| !v.name.contains("unused")), "an element never connected is not there");
    let mut instance = start(&fmu);
    for k in 0..10 {
        let t = k as f64 * 0.1;
        instance.do_step(t, 0.1).unwrap();
        let t = t + 0.1;
        assert!((instance.get_real_by_name("doubled").unwrap() - 200.0 * t).abs() < 1e-9);
        assert!((instance.get_real_by_name("rear.speed").unwrap() - 100.0 * t).abs() < 1e-9);
        assert_eq!(instance.get_real_by_name("level").unwrap(), 2.0);
    }
}
