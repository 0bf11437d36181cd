//! Nominals moc writes into the interface (`ModelInfo`, hence the runtime's error scale and
//! modelDescription.xml): the model's `nominal` modifier where given, otherwise one display
//! unit in the variable's unit; and the display units declared with their units.

use fmu_package::interface::{Interface, Type};
use moc::syntax::SourceFile;

const MODEL: &str = r#"
type Deflection = Real(unit = "m", displayUnit = "mm");
model Scales "Real variables with every way of stating a magnitude"
  parameter Real k(unit = "N/m", displayUnit = "kN/m") = 3e5;
  Real given(unit = "m", displayUnit = "mm", nominal = 0.02, start = 0, fixed = true);
  Real shown_in_mm(unit = "m", displayUnit = "mm", start = 0, fixed = true);
  Deflection typed(start = 0, fixed = true);
  Real in_mm(unit = "mm", start = 0, fixed = true);
  Real in_bar(unit = "Pa", displayUnit = "bar", start = 1e5, fixed = true);
  Real same(unit = "m", displayUnit = "m", start = 0, fixed = true);
  Real celsius(unit = "K", displayUnit = "degC", start = 300, fixed = true);
  Real other_dimension(unit = "m", displayUnit = "s", start = 0, fixed = true);
  Real plain(start = 0, fixed = true);
equation
  der(given) = 1;
  der(shown_in_mm) = 1;
  der(typed) = 1;
  der(in_mm) = 1;
  der(in_bar) = 1;
  der(same) = 1;
  der(celsius) = 1;
  der(other_dimension) = 1;
  der(plain) = -k * plain;
end Scales;
"#;

fn info() -> Interface {
    let file = SourceFile::new("Scales.mo", MODEL.to_owned());
    moc::compile(&file, None).unwrap_or_else(|d| panic!("{}", d.render(&file))).info
}

/// `(nominal, displayUnit)` of the Real `name`.
fn real<'a>(info: &'a Interface, name: &str) -> (Option<f64>, Option<&'a str>) {
    let v = info.variables.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}"));
    match &v.ty {
        Type::Real { nominal, display_unit, .. } => (*nominal, display_unit.as_deref()),
        _ => panic!("{name} is not a Real"),
    }
}

#[test]
fn nominals_come_from_the_modifier_or_the_display_unit() {
    let info = &info();
    assert_eq!(real(info, "given"), (Some(0.02), Some("mm")), "the modifier wins over the display unit");
    assert_eq!(real(info, "shown_in_mm"), (Some(1e-3), Some("mm")));
    assert_eq!(real(info, "typed"), (Some(1e-3), Some("mm")), "through a short type");
    assert_eq!(real(info, "k"), (Some(1e3), Some("kN/m")));
    assert_eq!(real(info, "in_bar"), (Some(1e5), Some("bar")));
    // A prefixed unit already scales the numbers; one display unit equal to the unit is 1.
    assert_eq!(real(info, "in_mm"), (None, None));
    assert_eq!(real(info, "same"), (None, None));
    // Not a multiple, or another dimension: no nominal, and the display unit is left out (it
    // could not be declared with a factor).
    assert_eq!(real(info, "celsius"), (None, None));
    assert_eq!(real(info, "other_dimension"), (None, None));
    assert_eq!(real(info, "plain"), (None, None));
}

#[test]
fn the_state_nominals_and_the_model_description_agree() {
    let info = &info();
    // The runtime's error scale of a state: its nominal, 1 where none is declared
    // (`ModelInfo::state_nominals`).
    let nominal = |v: &fmu_package::interface::Variable| match v.ty {
        Type::Real { nominal, .. } => nominal.unwrap_or(1.0),
        _ => unreachable!("states are Real"),
    };
    let by_state: Vec<(&str, f64)> = info.states.iter().map(|&vr| info.real(vr).unwrap()).map(|v| (v.name.as_str(), nominal(v))).collect();
    assert!(by_state.contains(&("shown_in_mm", 1e-3)) && by_state.contains(&("in_bar", 1e5)) && by_state.contains(&("plain", 1.0)), "{by_state:?}");
    let md = fmu_package::description::model_description(info);
    let xml_nominal = |name: &str| md.model_variables.iter().find(|v| v.name == name).and_then(|v| v.as_real()).and_then(|r| r.nominal);
    assert_eq!(xml_nominal("shown_in_mm"), Some(1e-3));
    assert_eq!(xml_nominal("given"), Some(0.02));
    assert_eq!(xml_nominal("plain"), None);
    // The display units are declared with their units, with the factor display = factor · value.
    let metre = info.units.iter().find(|u| u.name == "m").unwrap();
    assert_eq!(metre.display_units.len(), 1);
    assert_eq!((metre.display_units[0].name.as_str(), metre.display_units[0].factor), ("mm", 1e3));
    let pascal = info.units.iter().find(|u| u.name == "Pa").unwrap();
    assert_eq!((pascal.display_units[0].name.as_str(), pascal.display_units[0].factor), ("bar", 1e-5));
}
