//! Models written with moc's Modelica library (tools/moc/library/Modelica.mo) under the
//! Modelica Standard Library's names, against analytic solutions: two masses on springs, an
//! inertia driven through a gear, a PI speed controller on an inertia, and a chain of ten
//! masses and spring-dampers built with arrays and for-loops.

use fmi_import::{Fmu, Instance};
use fmu_runtime::nalgebra::{DMatrix, DVector};
use moc::syntax::SourceFile;

mod common;

fn build(name: &str, text: &str) -> Fmu {
    common::compile(&SourceFile::new(format!("{name}.mo"), text.to_owned()), None, "moc-library")
}

fn start(fmu: &Fmu) -> Instance {
    common::start(fmu, 1e-10)
}

#[test]
fn two_masses_from_the_translational_library() {
    let fmu = build(
        "TwoMassOscillator",
        "model TwoMassOscillator
  Modelica.Mechanics.Translational.Components.Fixed fixed;
  Modelica.Mechanics.Translational.Components.Spring spring1(c = 100);
  Modelica.Mechanics.Translational.Components.Mass mass1(m = 1, s(start = 0.1, fixed = true), v(start = 0, fixed = true));
  Modelica.Mechanics.Translational.Components.SpringDamper spring2(c = 50, d = 0.5);
  Modelica.Mechanics.Translational.Components.Mass mass2(m = 2, s(start = 0, fixed = true), v(start = 0, fixed = true));
equation
  connect(fixed.flange, spring1.flange_a);
  connect(spring1.flange_b, mass1.flange_a);
  connect(mass1.flange_b, spring2.flange_a);
  connect(spring2.flange_b, mass2.flange_a);
end TwoMassOscillator;
",
    );
    // The units of the library's types reach modelDescription.xml.
    let s = fmu.variable("mass1.s").unwrap();
    assert!(format!("{s:?}").contains("\"m\""), "{s:?}");
    let (m1, m2, c1, c2, d) = (1.0, 2.0, 100.0, 50.0, 0.5);
    let a = DMatrix::from_row_slice(4, 4, &[
        0.0, 1.0, 0.0, 0.0,
        -(c1 + c2) / m1, -d / m1, c2 / m1, d / m1,
        0.0, 0.0, 0.0, 1.0,
        c2 / m2, d / m2, -c2 / m2, -d / m2,
    ]);
    let x0 = DVector::from_vec(vec![0.1, 0.0, 0.0, 0.0]);
    let mut instance = start(&fmu);
    let h = 1e-2;
    let mut worst = 0.0f64;
    for k in 0..200 {
        instance.do_step(k as f64 * h, h).unwrap();
        let exact = common::linear(&a, &x0, (k + 1) as f64 * h);
        for (name, i) in [("mass1.s", 0), ("mass2.s", 2), ("mass2.v", 3)] {
            worst = worst.max((instance.get_real_by_name(name).unwrap() - exact[i]).abs());
        }
    }
    assert!(worst <= 1e-6, "off the linear solution by {worst}");
}

#[test]
fn an_inertia_driven_through_a_gear() {
    // A torque of 2 N·m on a 0.01 kg·m² motor inertia, through a 4:1 gear to a 0.5 kg·m² load:
    // the load's inertia seen at the motor is J_load/ratio², so the motor accelerates at
    // 2/(0.01 + 0.5/16) rad/s² and the load at a quarter of that.
    let fmu = build(
        "GearDrive",
        "model GearDrive
  Modelica.Blocks.Sources.Constant torque(k = 2);
  Modelica.Mechanics.Rotational.Sources.Torque source;
  Modelica.Mechanics.Rotational.Components.Inertia motor(J = 0.01, phi(start = 0, fixed = true), w(start = 0, fixed = true));
  Modelica.Mechanics.Rotational.Components.IdealGear gear(ratio = 4);
  Modelica.Mechanics.Rotational.Components.Inertia load(J = 0.5);
  Modelica.Mechanics.Rotational.Sensors.SpeedSensor speed;
equation
  connect(torque.y, source.tau);
  connect(source.flange, motor.flange_a);
  connect(motor.flange_b, gear.flange_a);
  connect(gear.flange_b, load.flange_a);
  connect(load.flange_b, speed.flange);
end GearDrive;
",
    );
    let a_motor = 2.0 / (0.01 + 0.5 / 16.0);
    let mut instance = start(&fmu);
    for k in 0..20 {
        instance.do_step(k as f64 * 0.05, 0.05).unwrap();
        let t = (k + 1) as f64 * 0.05;
        let w_motor = instance.get_real_by_name("motor.w").unwrap();
        let w_load = instance.get_real_by_name("speed.w").unwrap();
        assert!((w_motor - a_motor * t).abs() <= 1e-6 * (1.0 + a_motor * t), "t = {t}: {w_motor}");
        assert!((w_load - a_motor * t / 4.0).abs() <= 1e-6 * (1.0 + a_motor * t), "t = {t}: {w_load}");
    }
}

#[test]
fn a_pi_controller_holds_an_inertia_at_its_set_speed() {
    // e = w_ref − w, x' = e/T, torque = k·(x + e), J·w' = torque: a linear system in (x, w)
    // compared with its matrix exponential, w_ref = 10 rad/s.
    let fmu = build(
        "SpeedControl",
        "model SpeedControl
  Modelica.Blocks.Sources.Constant setPoint(k = 10);
  Modelica.Blocks.Math.Feedback error;
  Modelica.Blocks.Continuous.PI controller(k = 2, T = 0.5);
  Modelica.Mechanics.Rotational.Sources.Torque drive;
  Modelica.Mechanics.Rotational.Components.Inertia inertia(J = 0.2, phi(start = 0, fixed = true), w(start = 0, fixed = true));
  Modelica.Mechanics.Rotational.Sensors.SpeedSensor sensor;
equation
  connect(setPoint.y, error.u1);
  connect(sensor.w, error.u2);
  connect(error.y, controller.u);
  connect(controller.y, drive.tau);
  connect(drive.flange, inertia.flange_a);
  connect(inertia.flange_b, sensor.flange);
end SpeedControl;
",
    );
    let (k, t_i, j, w_ref) = (2.0, 0.5, 0.2, 10.0);
    // z = (x, w, 1): x' = (w_ref − w)/T, w' = k·(x + w_ref − w)/J.
    let a = DMatrix::from_row_slice(3, 3, &[0.0, -1.0 / t_i, w_ref / t_i, k / j, -k / j, k * w_ref / j, 0.0, 0.0, 0.0]);
    let z0 = DVector::from_vec(vec![0.0, 0.0, 1.0]);
    let mut instance = start(&fmu);
    let mut worst = 0.0f64;
    for n in 0..100 {
        instance.do_step(n as f64 * 0.02, 0.02).unwrap();
        let exact = common::linear(&a, &z0, (n + 1) as f64 * 0.02);
        worst = worst.max((instance.get_real_by_name("inertia.w").unwrap() - exact[1]).abs());
    }
    assert!(worst <= 1e-6, "off the closed loop by {worst}");
    assert!((instance.get_real_by_name("inertia.w").unwrap() - w_ref).abs() < 0.05, "settles at the set speed");
}

#[test]
fn signal_sources_read_the_library_constants() {
    // Sine uses Modelica.Constants.pi; a package constant and one of an enclosing class are
    // read the same way.
    let fmu = build(
        "Signals",
        "package Settings
  constant Real gain = 3;
  model Scaled
    Modelica.Blocks.Sources.Sine sine(amplitude = 2, f = 0.5, phase = 0.1);
    Modelica.Blocks.Math.Gain gain(k = Settings.gain);
    output Real y = gain.y;
    output Real two_pi = 2 * Modelica.Constants.pi;
  equation
    connect(sine.y, gain.u);
  end Scaled;
end Settings;
",
    );
    let mut instance = start(&fmu);
    for k in 0..20 {
        instance.do_step(k as f64 * 0.1, 0.1).unwrap();
        let t = (k + 1) as f64 * 0.1;
        let expected = 3.0 * 2.0 * (2.0 * std::f64::consts::PI * 0.5 * t + 0.1).sin();
        assert!((instance.get_real_by_name("y").unwrap() - expected).abs() < 1e-12, "t = {t}");
    }
    assert_eq!(instance.get_real_by_name("two_pi").unwrap(), 2.0 * std::f64::consts::PI);
}

#[test]
fn imports_name_library_classes_and_constants() {
    let fmu = build(
        "Imported",
        "model Imported
  import SI = Modelica.Units.SI;
  import Modelica.Mechanics.Translational.Components;
  import Modelica.Constants.pi;
  parameter SI.Mass m = 2;
  Components.Fixed fixed;
  Components.Spring spring(c = 8 * pi ^ 2);
  Components.Mass mass(m = m, s(start = 0.1, fixed = true), v(start = 0, fixed = true));
equation
  connect(fixed.flange, spring.flange_a);
  connect(spring.flange_b, mass.flange_a);
end Imported;
",
    );
    // ω = √(c/m) = 2π: s = 0.1·cos(2π·t).
    let mut instance = start(&fmu);
    for k in 0..20 {
        instance.do_step(k as f64 * 0.05, 0.05).unwrap();
        let t = (k + 1) as f64 * 0.05;
        let s = instance.get_real_by_name("mass.s").unwrap();
        assert!((s - 0.1 * (2.0 * std::f64::consts::PI * t).cos()).abs() < 1e-7, "t = {t}: {s}");
    }
    let m = fmu.variable("m").unwrap();
    assert!(format!("{m:?}").contains("\"kg\""), "the unit of SI.Mass: {m:?}");
}

#[test]
fn a_chain_of_ten_masses_built_in_a_for_loop() {
    // Ground — link[1] — mass[1] — link[2] — … — link[10] — mass[10] ← force. With s_i the
    // position of mass i (s_0 = 0 at the ground), link i pulls with f_i = c·(s_i − s_(i−1)) +
    // d·(v_i − v_(i−1)), and m·v_i' = f_(i+1) − f_i, where f_11 is the force on the last mass.
    let fmu = build(
        "Chain",
        "model Chain
  parameter Integer n = 10;
  Modelica.Mechanics.Translational.Components.Fixed ground;
  Modelica.Mechanics.Translational.Components.Mass mass[n](each m = 1.5,
    s(start = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0.05}, each fixed = true),
    v(start = {0.2, 0, 0, 0, 0, 0, 0, 0, 0, 0}, each fixed = true));
  Modelica.Mechanics.Translational.Components.SpringDamper link[n](each c = 2000, each d = 3, each s_rel0 = 0);
  Modelica.Blocks.Sources.Sine wave(amplitude = 20, f = 2, phase = 0.3);
  Modelica.Mechanics.Translational.Sources.Force push;
equation
  connect(ground.flange, link[1].flange_a);
  for i in 1:n loop
    connect(link[i].flange_b, mass[i].flange_a);
  end for;
  for i in 1:n - 1 loop
    connect(mass[i].flange_b, link[i + 1].flange_a);
  end for;
  connect(wave.y, push.f);
  connect(push.flange, mass[n].flange_b);
end Chain;
",
    );
    let vars = &fmu.description().model_variables;
    let mut states: Vec<&str> = vars
        .iter()
        .filter_map(|v| v.as_real().and_then(|r| r.derivative).map(|d| vars[d - 1].name.as_str()))
        .collect();
    states.sort();
    let mut expected: Vec<String> = (1..=10).flat_map(|i| [format!("mass[{i}].s"), format!("mass[{i}].v")]).collect();
    expected.sort();
    assert_eq!(states, expected, "the masses' positions and velocities are the 20 states");

    // z = (s_1..s_10, v_1..v_10, p, q) with p = sin(2π·f·t + phase), q = cos(…): p' = ω·q,
    // q' = −ω·p, so the sine force is part of the linear system z' = A·z.
    let (n, m, c, d) = (10, 1.5, 2000.0, 3.0);
    let (amplitude, omega, phase) = (20.0, 2.0 * std::f64::consts::PI * 2.0, 0.3f64);
    // Stiffness and damping: K_ii = 2c (c for the last mass, with one link), K_i,i±1 = −c.
    let mut k = DMatrix::zeros(n, n);
    for i in 0..n {
        k[(i, i)] = if i + 1 < n { 2.0 * c } else { c };
        if i + 1 < n {
            k[(i, i + 1)] = -c;
            k[(i + 1, i)] = -c;
        }
    }
    let damping = &k * (d / c);
    let mut a = DMatrix::zeros(2 * n + 2, 2 * n + 2);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -k[(i, j)] / m;
            a[(n + i, n + j)] = -damping[(i, j)] / m;
        }
    }
    a[(2 * n - 1, 2 * n)] = amplitude / m;
    a[(2 * n, 2 * n + 1)] = omega;
    a[(2 * n + 1, 2 * n)] = -omega;
    let mut z0 = DVector::zeros(2 * n + 2);
    z0[n - 1] = 0.05;
    z0[n] = 0.2;
    z0[2 * n] = phase.sin();
    z0[2 * n + 1] = phase.cos();

    let mut instance = start(&fmu);
    let h = 1e-2;
    let (mut worst_s, mut worst_v) = (0.0f64, 0.0f64);
    for step in 0..300 {
        instance.do_step(step as f64 * h, h).unwrap();
        let exact = common::linear(&a, &z0, (step + 1) as f64 * h);
        for i in 0..n {
            let s = instance.get_real_by_name(&format!("mass[{}].s", i + 1)).unwrap();
            let v = instance.get_real_by_name(&format!("mass[{}].v", i + 1)).unwrap();
            worst_s = worst_s.max((s - exact[i]).abs());
            worst_v = worst_v.max((v - exact[n + i]).abs());
        }
    }
    eprintln!("chain: largest error in position {worst_s:e} m, in velocity {worst_v:e} m/s");
    assert!(worst_s <= 1e-6 && worst_v <= 1e-6, "off the linear solution by {worst_s} m, {worst_v} m/s");
}
