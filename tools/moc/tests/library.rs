//! Models written with moc's Modelica library (tools/moc/library/Modelica.mo) under the
//! Modelica Standard Library's names, against analytic solutions: two masses on springs, an
//! inertia driven through a gear, and a PI speed controller on an inertia.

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
