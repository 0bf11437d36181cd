//! The stages after flattening, on a flat model built by hand: analysis (explicit, linear-loop
//! and non-linear blocks, calculated parameters), code generation, compilation and packaging,
//! and the FMU run through fmi-import against the analytic solution.

use moc::analysis::{analyse, Solution};
use moc::expr::Expr::{self, *};
use moc::flat::{Causality, Equation, Experiment, FlatModel, Origin, Type, Variability, Variable};

fn var(name: &str, variability: Variability, causality: Causality) -> Variable {
    Variable::new(name, Type::Real, variability, causality, Origin::default())
}

fn eq(lhs: Expr, rhs: Expr) -> Equation {
    Equation::residual(Expr::sub(lhs, rhs), Origin::default())
}

/// m·ẍ + c·ẋ + k·x = F, c = 2ζ√(k·m); y1 + y2 = x, y1 − y2 = v (a linear loop);
/// z³ + z = x (a non-linear block).
fn oscillator() -> FlatModel {
    let mut vars = vec![
        var("m", Variability::Parameter, Causality::Local),
        var("k", Variability::Parameter, Causality::Local),
        var("zeta", Variability::Parameter, Causality::Local),
        var("c", Variability::Parameter, Causality::Local),
        var("F", Variability::Continuous, Causality::Input),
        var("x", Variability::Continuous, Causality::Output),
        var("v", Variability::Continuous, Causality::Local),
        var("der(x)", Variability::Continuous, Causality::Local),
        var("der(v)", Variability::Continuous, Causality::Local),
        var("y1", Variability::Continuous, Causality::Output),
        var("y2", Variability::Continuous, Causality::Local),
        var("z", Variability::Continuous, Causality::Output),
    ];
    vars[0].binding = Some(Const(2.0));
    vars[1].binding = Some(Const(50.0));
    vars[2].binding = Some(Const(0.1));
    vars[3].binding = Some(Expr::mul(Expr::mul(Const(2.0), Var(2)), Expr::call(moc::expr::Builtin::Sqrt, vec![Expr::mul(Var(1), Var(0))])));
    vars[5].start = Some(Const(1.0));
    vars[5].unit = Some("m".into());
    vars[6].start = Some(Const(0.0));
    vars[7].derivative_of = Some(5);
    vars[8].derivative_of = Some(6);
    let (m, k, c, f, x, v, dx, dv, y1, y2, z) = (Var(0), Var(1), Var(3), Var(4), Var(5), Var(6), Var(7), Var(8), Var(9), Var(10), Var(11));
    let equations = vec![
        eq(dx, v.clone()),
        eq(Expr::add(Expr::add(Expr::mul(m, dv), Expr::mul(c, v.clone())), Expr::mul(k, x.clone())), f),
        eq(Expr::add(y1.clone(), y2.clone()), x.clone()),
        eq(Expr::sub(y1, y2), v),
        eq(Expr::add(Expr::pow(z.clone(), Const(3.0)), z), x),
    ];
    FlatModel {
        name: "Oscillator".into(),
        description: "A damped oscillator with a linear loop and a non-linear block".into(),
        variables: vars,
        equations,
        initial_equations: vec![],
        assertions: vec![],
        indicators: vec![],
        samples: vec![],
        reinits: vec![],
        terminations: vec![],
        functions: vec![],
        experiment: Experiment { start_time: Some(0.0), stop_time: Some(2.0), tolerance: Some(1e-10), interval: Some(1e-3) },
    }
}

#[test]
fn blocks_are_solved_the_right_way() {
    let sorted = analyse(oscillator()).unwrap();
    assert_eq!(sorted.states, vec![5, 6]);
    assert_eq!(sorted.calculated_parameters, vec![3]);
    let kinds: Vec<&str> = sorted
        .blocks
        .iter()
        .map(|b| match b {
            Solution::Explicit { .. } => "explicit",
            Solution::Linear { .. } => "linear",
            Solution::Nonlinear { .. } => "nonlinear",
        })
        .collect();
    assert_eq!(kinds.iter().filter(|k| **k == "explicit").count(), 2, "{kinds:?}");
    assert_eq!(kinds.iter().filter(|k| **k == "linear").count(), 1, "{kinds:?}");
    assert_eq!(kinds.iter().filter(|k| **k == "nonlinear").count(), 1, "{kinds:?}");
    assert_eq!(sorted.statistics(), (2, 3, 4, 2));
}

#[test]
fn structural_errors_name_the_equations_and_unknowns() {
    let mut under = oscillator();
    under.equations.pop();
    let e = analyse(under).unwrap_err();
    assert!(e.message.contains("4 equations but 5 unknowns") && e.message.contains("under-determined"), "{}", e.message);
    let mut singular = oscillator();
    singular.equations[4] = eq(Var(9), Var(5)); // y1 = x: nothing left for z
    let e = analyse(singular).unwrap_err();
    assert!(e.message.contains("structurally singular") && e.message.contains('z'), "{}", e.message);
}

#[test]
fn the_compiled_fmu_follows_the_analytic_solution() {
    let sorted = analyse(oscillator()).unwrap();
    let provisional = moc::interface::interface(&sorted, "{00000000-0000-0000-0000-000000000000}").unwrap();
    let guid = moc::build::guid_of(&moc::codegen::generate(&sorted, &provisional));
    let info = moc::interface::interface(&sorted, &guid).unwrap();
    let source = moc::codegen::generate(&sorted, &info);
    let out = tempfile::tempdir().unwrap();
    let cache = moc::build::Cache::locate().unwrap();
    let fmu_path = moc::build::build(&info, &source, out.path(), &cache, &moc::build::default_platforms(), moc::build::Progress::Quiet).unwrap();

    let fmu = fmi_import::Fmu::open(&fmu_path).unwrap();
    let mut instance = fmu.instantiate("oscillator", false).unwrap();
    instance.setup_experiment(Some(1e-10), 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    let (m, k, zeta) = (2.0f64, 50.0f64, 0.1f64);
    let w0 = (k / m).sqrt();
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let h = 0.01;
    for n in 0..200 {
        instance.do_step(n as f64 * h, h).unwrap();
        let t = (n + 1) as f64 * h;
        let exact = (-zeta * w0 * t).exp() * ((wd * t).cos() + zeta * w0 / wd * (wd * t).sin());
        let x = instance.get_real_by_name("x").unwrap();
        assert!((x - exact).abs() < 1e-7, "t = {t}: {x} vs {exact}");
        let (y1, z) = (instance.get_real_by_name("y1").unwrap(), instance.get_real_by_name("z").unwrap());
        let v = instance.get_real_by_name("v").unwrap();
        assert!((y1 - (x + v) / 2.0).abs() < 1e-12, "linear loop");
        assert!((z * z * z + z - x).abs() < 1e-12, "non-linear block");
    }
    assert!((instance.get_real_by_name("c").unwrap() - 2.0 * zeta * (k * m).sqrt()).abs() < 1e-12);
}

#[test]
fn a_model_without_variables_builds_an_fmu_with_one() {
    // FMI 2.0's schema wants one ScalarVariable at least: the FMU shows the time.
    let file = moc::syntax::SourceFile::new("Empty.mo", "model Empty\nend Empty;\n");
    let out = tempfile::tempdir().unwrap();
    let fmu = fmi_import::Fmu::open(moc::build_fmu(&file, None, out.path()).unwrap()).unwrap();
    assert_eq!(fmu.description().model_variables.len(), 1);
    let mut instance = fmu.instantiate("empty", false).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance.do_step(0.0, 0.5).unwrap();
    assert_eq!(instance.get_real_by_name("time").unwrap(), 0.5);
}

#[test]
fn constants_from_functions_components_functions_and_equal_inherited_components() {
    // A constant bound to a function call is evaluated when compiling (the function's loop
    // and branches run); a function is found through a component; an inherited component
    // identical to one declared here is one component.
    let text = "model Checks
  function triangle
    input Integer n;
    output Integer s = 0;
  algorithm
    for i in 1:n loop
      if i > 0 then
        s := s + i;
      end if;
    end for;
  end triangle;
  class Tools
    function twice
      input Real x;
      output Real y;
    algorithm
      y := 2 * x;
    end twice;
  end Tools;
  model Base
    Real x = 2;
  end Base;
  constant Integer t = triangle(10);
  Tools tools;
  Real y = tools.twice(time);
  Real x = 2;
  extends Base;
end Checks;
";
    let file = moc::syntax::SourceFile::new("Checks.mo", text);
    let flat = moc::flat(&file, None).unwrap_or_else(|d| panic!("{}", d.render(&file)));
    let t = &flat.variables[flat.index_of("t").unwrap()];
    assert_eq!(t.binding.as_ref().and_then(|b| b.constant()), Some(55.0));
    assert_eq!(flat.variables.iter().filter(|v| v.name == "x").count(), 1);
    assert!(flat.index_of("y").is_some());
}

#[test]
fn builds_of_different_models_with_one_model_identifier_at_once_each_package_their_own() {
    // Builds share the cache's crate folder of a modelIdentifier: each must write, compile and
    // package its own source while no other build of that identifier touches the folder.
    let builds: Vec<_> = (1..=4)
        .map(|k| {
            std::thread::spawn(move || {
                let text = format!("model SharedIdentifier\n  output Real y = {k}.0 * time;\nend SharedIdentifier;\n");
                let file = moc::syntax::SourceFile::new("SharedIdentifier.mo", text);
                let out = tempfile::tempdir().unwrap();
                let fmu_file = moc::build_fmu(&file, None, out.path()).unwrap_or_else(|e| panic!("build {k}: {e}"));
                let fmu = fmi_import::Fmu::open(&fmu_file).unwrap();
                let mut instance = fmu.instantiate("shared", false).unwrap_or_else(|e| panic!("build {k}: {e}"));
                instance.setup_experiment(None, 0.0, None).unwrap();
                instance.enter_initialization_mode().unwrap();
                instance.exit_initialization_mode().unwrap();
                instance.do_step(0.0, 0.5).unwrap();
                (k, instance.get_real_by_name("y").unwrap())
            })
        })
        .collect();
    for build in builds {
        let (k, y) = build.join().unwrap();
        assert_eq!(y, k as f64 * 0.5, "build {k} packaged another build's binary");
    }
}
