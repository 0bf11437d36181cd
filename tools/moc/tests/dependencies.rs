//! The dependencies and kinds moc derives from the sorted blocks of examples/TractorEngine.mo,
//! against the equations: identities are `constant`, factors of parameters `fixed`, products
//! with inputs or states `dependent`; a known an equation does not reach is not listed; and
//! the generated source carries the same table and a directional derivative.

use fmu_runtime::DependencyKind::{self, *};

fn kinds<'a>(info: &'a fmu_package::Interface, unknown: &str) -> Vec<(&'a str, DependencyKind)> {
    let u = info.by_name(unknown).unwrap().value_reference;
    let d = info.dependencies.iter().find(|d| d.unknown == u && !d.initial).unwrap_or_else(|| panic!("{unknown} has no dependency"));
    assert_eq!(d.on.len(), d.kinds.len());
    d.on.iter().zip(&d.kinds).map(|(&vr, &k)| (info.real(vr).unwrap().name.as_str(), k)).collect()
}

#[test]
fn kinds_follow_the_equations() {
    let root = fmu_build::workspace_root();
    let text = std::fs::read_to_string(root.join("examples/TractorEngine.mo")).unwrap();
    let file = moc::syntax::SourceFile::new("TractorEngine.mo", text);
    let compiled = moc::compile(&file, None).unwrap();
    let info = &compiled.info;
    fn sorted(mut v: Vec<(&str, DependencyKind)>) -> Vec<(&str, DependencyKind)> {
        v.sort();
        v
    }
    // y1 = y_c + b·phi, b a parameter.
    assert_eq!(sorted(kinds(info, "y1")), vec![("phi", Fixed), ("y_c", Constant)]);
    assert_eq!(kinds(info, "der(theta)"), vec![("omega", Constant)]);
    assert_eq!(kinds(info, "der(y_c)"), vec![("y_c_dot", Constant)]);
    // F_d = c_d·δ + α_d·δ̇ + c3·δ³: the inputs multiply the states.
    let f_d = kinds(info, "F_d");
    assert!(f_d.contains(&("c_d", Dependent)) && f_d.contains(&("alpha_d", Dependent)) && f_d.contains(&("y_d", Dependent)), "{f_d:?}");
    assert!(!f_d.iter().any(|(n, _)| *n == "omega" || *n == "theta" || *n == "z1"), "{f_d:?}");
    // delta = lambda·(y_d − y_c − d·phi), lambda and d parameters.
    assert_eq!(sorted(kinds(info, "delta")), vec![("phi", Fixed), ("y_c", Fixed), ("y_d", Fixed)]);
    // F_u = U·(k·omega)²·sin(k·theta).
    assert_eq!(sorted(kinds(info, "F_u")), vec![("omega", Dependent), ("theta", Dependent)]);
    assert!(compiled.source.contains("kinds: &[DependencyKind::"), "the generated table carries the kinds");
    assert!(compiled.source.contains("fn directional_derivative("), "moc generates the forward-mode derivative");
}
