//! Arrays and algorithm sections compiled by moc (tests/fixtures/arrays/*.mo), stepped in
//! Co-Simulation against their closed forms: decays declared as arrays and written in a
//! for-equation, array built-ins and products; an algorithm section with loops, a break, a
//! while-loop and branches.

use common::start;
use moc::syntax::SourceFile;

mod common;

fn build(name: &str) -> fmi_import::Fmu {
    let path = common::fixture(&format!("arrays/{name}.mo"));
    let file = SourceFile::new(format!("{name}.mo"), std::fs::read_to_string(&path).unwrap());
    common::compile(&file, None, "moc-arrays")
}

#[test]
fn array_decays_follow_their_exponentials() {
    let fmu = build("Decay");
    let mut instance = start(&fmu, 1e-12);
    let h = 0.01;
    let mut worst: f64 = 0.0;
    for step in 0..200 {
        let t = step as f64 * h;
        instance.do_step(t, h).unwrap();
        let t = t + h;
        let exact: Vec<f64> = (1..=4).map(|i| (-0.5 * i as f64 * t).exp()).collect();
        for (i, e) in exact.iter().enumerate() {
            worst = worst.max((instance.get_real_by_name(&format!("x[{}]", i + 1)).unwrap() - e).abs());
        }
        worst = worst.max((instance.get_real_by_name("total").unwrap() - exact.iter().sum::<f64>()).abs());
        worst = worst.max((instance.get_real_by_name("largest").unwrap() - exact[0]).abs());
        worst = worst.max((instance.get_real_by_name("y[1]").unwrap() - (1.0 + 2.0 * t + 3.0 * t * t)).abs());
        worst = worst.max((instance.get_real_by_name("y[2]").unwrap() - (4.0 + 5.0 * t + 6.0 * t * t)).abs());
        worst = worst.max((instance.get_real_by_name("w[3]").unwrap() - t).abs());
        for j in 1..=3 {
            let expected = exact[j] * 0.5 * j as f64;
            worst = worst.max((instance.get_real_by_name(&format!("tail[{j}]")).unwrap() - expected).abs());
        }
    }
    assert!(worst < 1e-9, "largest error {worst:e}");
    assert_eq!(instance.get_integer_by_name("m").unwrap(), 6);
    assert_eq!(fmu.description().model_variables.iter().filter(|v| v.name.starts_with("x[")).count(), 4);
}

#[test]
fn an_algorithm_section_runs_its_statements_in_order() {
    let fmu = build("Algorithm");
    let mut instance = start(&fmu, 1e-12);
    let h = 0.1;
    for step in 0..10 {
        let t = step as f64 * h;
        instance.do_step(t, h).unwrap();
        let t = t + h;
        assert_eq!(instance.get_real_by_name("doubled").unwrap(), 32.0);
        assert!((instance.get_real_by_name("ramp").unwrap() - 15.0 * t).abs() < 1e-12);
        let sign = if t < 0.5 { -1.0 } else { 1.0 };
        assert_eq!(instance.get_real_by_name("sign").unwrap(), sign, "t = {t}");
        assert_eq!(instance.get_real_by_name("counted").unwrap(), 3.0);
        assert_eq!(instance.get_integer_by_name("steps").unwrap(), 3);
    }
}

#[test]
fn enumerations_index_arrays_and_select_elements_at_run_time() {
    let fmu = build("Enumerations");
    let mut instance = start(&fmu, 1e-12);
    let h = 0.25;
    let ratio = [3.5, 2.1, 1.4];
    for step in 0..6 {
        let t = step as f64 * h;
        instance.do_step(t, h).unwrap();
        let t = t + h;
        let gear = if t < 0.5 { 1 } else if t < 1.0 { 2 } else { 3 };
        assert_eq!(instance.get_integer_by_name("gear").unwrap(), gear, "t = {t}");
        assert_eq!(instance.get_integer_by_name("position").unwrap(), gear);
        assert_eq!(instance.get_real_by_name("chosen").unwrap(), ratio[gear as usize - 1]);
        assert_eq!(instance.get_boolean_by_name("high").unwrap(), gear > 1);
        assert_eq!(instance.get_real_by_name("r").unwrap(), 2.1);
        assert!((instance.get_real_by_name("total").unwrap() - 7.0).abs() < 1e-12);
        assert_eq!(instance.get_real_by_name("w").unwrap(), 0.75);
    }
}

#[test]
fn a_run_time_subscript_out_of_its_dimension_fails_the_step() {
    let fmu = build("RunTimeSubscript");
    let mut instance = start(&fmu, 1e-12);
    instance.do_step(0.0, 0.25).unwrap();
    assert_eq!(instance.get_real_by_name("y").unwrap(), 20.0);
    let failed = (1..8).map(|k| instance.do_step(k as f64 * 0.25, 0.25)).find(|r| r.is_err());
    let error = failed.expect("a step past 0.5 s fails").unwrap_err().to_string();
    assert!(error.contains("error") || error.contains("Error"), "{error}");
}
