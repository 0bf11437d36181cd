//! Index reduction (tools/moc/src/index.rs): models whose equations constrain their states
//! compile to ODEs and keep the constraints — a pendulum in Cartesian coordinates (index 3)
//! against the angle's ODE integrated here, two masses joined rigidly (index 2) against the
//! closed form.

use common::start;
use fmi_import::Fmu;
use moc::syntax::SourceFile;

mod common;

fn build(name: &str) -> Fmu {
    let file = SourceFile::new(format!("{name}.mo"), std::fs::read_to_string(common::fixture(&format!("{name}.mo"))).unwrap());
    common::compile(&file, None, "moc-index")
}

/// The states moc chose: the variables modelDescription.xml names as derivatives' bases.
fn states(fmu: &Fmu) -> Vec<String> {
    let vars = &fmu.description().model_variables;
    let mut out: Vec<String> = vars
        .iter()
        .filter_map(|v| v.as_real().and_then(|r| r.derivative).map(|d| vars[d - 1].name.clone()))
        .collect();
    out.sort();
    out
}

#[test]
fn the_cartesian_pendulum_keeps_its_length_and_follows_the_angle_equation() {
    let fmu = build("Pendulum");
    // x and vx have fixed start values: they stay the states, y and vy follow from the
    // constraint and its derivative.
    assert_eq!(states(&fmu), vec!["vx".to_owned(), "x".to_owned()]);
    let (l, g) = (1.0f64, 9.81f64);
    // The reference: θ'' = −(g/L)·sin θ from θ₀ = asin(0.6) at rest, classical Runge–Kutta
    // at 1e-5 s, sampled every 0.01 s; x = L·sin θ.
    let reference: Vec<f64> = {
        let f = |s: [f64; 2]| [s[1], -g / l * s[0].sin()];
        let (mut s, dt) = ([0.6f64.asin(), 0.0], 1e-5);
        let mut out = Vec::new();
        for k in 1..=1_000_000 {
            let k1 = f(s);
            let k2 = f([s[0] + dt / 2.0 * k1[0], s[1] + dt / 2.0 * k1[1]]);
            let k3 = f([s[0] + dt / 2.0 * k2[0], s[1] + dt / 2.0 * k2[1]]);
            let k4 = f([s[0] + dt * k3[0], s[1] + dt * k3[1]]);
            for i in 0..2 {
                s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if k % 1000 == 0 {
                out.push(l * s[0].sin());
            }
        }
        out
    };
    let mut instance = start(&fmu, 1e-12);
    let h = 0.01;
    let (mut constraint, mut worst, mut energy) = (0.0f64, 0.0f64, 0.0f64);
    let e0 = g * -0.8;
    for (k, &x_reference) in reference.iter().enumerate() {
        instance.do_step(k as f64 * h, h).unwrap();
        let [x, y, vx, vy] = ["x", "y", "vx", "vy"].map(|n| instance.get_real_by_name(n).unwrap());
        constraint = constraint.max((x * x + y * y - l * l).abs());
        worst = worst.max((x - x_reference).abs());
        energy = energy.max((0.5 * (vx * vx + vy * vy) + g * y - e0).abs());
    }
    assert!(constraint <= 1e-8, "the length drifts by {constraint}");
    assert!(worst <= 1e-6, "x is off the angle equation by {worst}");
    assert!(energy <= 1e-6, "the energy drifts by {energy}");
}

#[test]
fn two_rigidly_joined_masses_move_as_one() {
    let fmu = build("RigidMasses");
    assert_eq!(states(&fmu), vec!["s1".to_owned(), "v1".to_owned()]);
    // A force of 2 N on 1 kg + 3 kg: a = 0.5 m/s², s = t²/4, and 1.5 N between them.
    let mut instance = start(&fmu, 1e-10);
    let h = 0.05;
    for k in 0..40 {
        instance.do_step(k as f64 * h, h).unwrap();
        let t = (k + 1) as f64 * h;
        let [s1, s2, f] = ["s1", "s2", "f"].map(|n| instance.get_real_by_name(n).unwrap());
        assert!((s1 - t * t / 4.0).abs() <= 1e-9 && (s2 - s1).abs() <= 1e-12, "t = {t}: s1 = {s1}, s2 = {s2}");
        assert!((f - 1.5).abs() <= 1e-9, "t = {t}: f = {f}");
    }
}

#[test]
fn a_state_given_by_an_equation_of_time_is_differentiated() {
    // der(x) = y with x = sin(time): the reduction differentiates the constraint, x is no
    // longer a state, and y = cos(time).
    let file = SourceFile::new("Prescribed.mo", "model Prescribed\n  Real x(start = 0);\n  Real y;\nequation\n  der(x) = y;\n  x = sin(time);\nend Prescribed;\n".to_owned());
    let fmu = common::compile(&file, None, "moc-index");
    assert!(states(&fmu).is_empty());
    let mut instance = start(&fmu, 1e-10);
    for k in 0..20 {
        instance.do_step(k as f64 * 0.1, 0.1).unwrap();
        let t = (k + 1) as f64 * 0.1;
        assert!((instance.get_real_by_name("y").unwrap() - t.cos()).abs() < 1e-12, "t = {t}");
    }
}
