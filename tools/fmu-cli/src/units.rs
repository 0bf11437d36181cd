//! Units of Real variables as the model description declares them: the variable's unit (its
//! own `unit`, else its declared type's), its display unit (`displayUnit`, likewise), and the
//! conversion between them from `UnitDefinitions`. FMI 2.0 defines a display unit by
//! `value_display = factor · value + offset`, with `value` in the variable's unit.

use fmi_import::modeldesc::{ModelDescription, RealVariable, ScalarVariable, SimpleTypeKind};

/// A unit to show or read values in: its name and the conversion from the variable's unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    pub unit: String,
    pub factor: f64,
    pub offset: f64,
}

impl Scale {
    fn identity(unit: &str) -> Scale {
        Scale { unit: unit.to_owned(), factor: 1.0, offset: 0.0 }
    }

    /// A value in the variable's unit, in this one.
    pub fn show(&self, value: f64) -> f64 {
        self.factor * value + self.offset
    }

    /// A value in this unit, in the variable's unit.
    pub fn read(&self, value: f64) -> f64 {
        (value - self.offset) / self.factor
    }
}

fn declared<'a>(md: &'a ModelDescription, real: &RealVariable) -> Option<&'a fmi_import::modeldesc::RealType> {
    match &md.simple_type(real.declared_type.as_deref()?)?.kind {
        SimpleTypeKind::Real(t) => Some(t),
        _ => None,
    }
}

/// The unit of a Real variable, its own or its declared type's.
pub fn unit(md: &ModelDescription, v: &ScalarVariable) -> Option<String> {
    let real = v.as_real()?;
    real.unit.clone().or_else(|| declared(md, real)?.unit.clone())
}

/// The unit to show a Real variable in: its display unit when it declares one that its unit's
/// definition lists, else its unit; `None` for a variable without a unit.
pub fn display(md: &ModelDescription, v: &ScalarVariable) -> Option<Scale> {
    let real = v.as_real()?;
    let unit_name = unit(md, v)?;
    let display_name = real.display_unit.clone().or_else(|| declared(md, real)?.display_unit.clone());
    let shown = display_name.and_then(|name| {
        let d = md.unit(&unit_name)?.display_unit(&name)?;
        (d.factor() != 0.0 && d.factor().is_finite() && d.offset().is_finite()).then(|| Scale { unit: d.name.clone(), factor: d.factor(), offset: d.offset() })
    });
    Some(shown.unwrap_or_else(|| Scale::identity(&unit_name)))
}

/// The conversion for values given in `given` (a column header's unit) into variable `v`: its
/// unit, or one of the display units its unit's definition lists. The reason when neither.
pub fn reading(md: &ModelDescription, v: &ScalarVariable, given: &str) -> Result<Scale, String> {
    let Some(unit_name) = unit(md, v) else {
        return Err(format!("\"{}\" declares no unit, so values in {given} cannot be checked", v.name));
    };
    if given == unit_name {
        return Ok(Scale::identity(&unit_name));
    }
    let definition = md.unit(&unit_name);
    if let Some(d) = definition.and_then(|u| u.display_unit(given)).filter(|d| d.factor() != 0.0) {
        return Ok(Scale { unit: d.name.clone(), factor: d.factor(), offset: d.offset() });
    }
    let display_units: Vec<&str> = definition.map(|u| u.display_units.iter().map(|d| d.name.as_str()).collect()).unwrap_or_default();
    let others = if display_units.is_empty() { String::new() } else { format!(" or its display units {}", display_units.join(", ")) };
    Err(format!("the unit {given} is not the unit {unit_name} of \"{}\"{others}", v.name))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_import::modeldesc::{DisplayUnit, Unit, VariableKind};

    fn description() -> (ModelDescription, ScalarVariable) {
        let mut md = ModelDescription::new("M", "{g}");
        let mut unit = Unit::new("rad/s");
        unit.display_units.push(DisplayUnit::new("rpm", 30.0 / std::f64::consts::PI, 0.0));
        md.unit_definitions.push(unit);
        let mut real = RealVariable::with_start(1.0);
        real.unit = Some("rad/s".into());
        real.display_unit = Some("rpm".into());
        let v = ScalarVariable::new("omega", 0, VariableKind::Real(real));
        (md, v)
    }

    #[test]
    fn display_units_convert_by_factor_and_offset() {
        let (md, v) = description();
        let rpm = display(&md, &v).unwrap();
        assert_eq!(rpm.unit, "rpm");
        assert!((rpm.show(std::f64::consts::PI) - 30.0).abs() < 1e-12);
        assert!((rpm.read(rpm.show(2.5)) - 2.5).abs() < 1e-15);
        let celsius = Scale { unit: "degC".into(), factor: 1.0, offset: -273.15 };
        assert_eq!(celsius.show(273.15), 0.0);
    }

    #[test]
    fn a_column_unit_is_the_variables_or_one_of_its_display_units() {
        let (md, v) = description();
        assert_eq!(reading(&md, &v, "rad/s").unwrap().factor, 1.0);
        assert_eq!(reading(&md, &v, "rpm").unwrap().unit, "rpm");
        assert_eq!(reading(&md, &v, "Hz").unwrap_err(), "the unit Hz is not the unit rad/s of \"omega\" or its display units rpm");
    }
}
