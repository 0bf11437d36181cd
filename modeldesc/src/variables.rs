//! `ModelVariables`: the `ScalarVariable` element, its causality,
//! variability and initial enums, and the five type-specific children
//! (`Real`, `Integer`, `Boolean`, `String`, `Enumeration`).
//!
//! It also holds the standard's table of default and allowed `initial`
//! values per causality/variability combination
//! ([`default_initial`], [`allowed_initials`]), which both the accessors
//! here and the validator use.

use serde::{Deserialize, Serialize};

use crate::model::{tool_list, Tool};
use crate::xml::attr;

/// `causality`: how the variable is visible from outside the FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    /// Independent parameter, set by the environment.
    Parameter,
    /// Computed from parameters during initialization.
    CalculatedParameter,
    Input,
    Output,
    /// The default.
    #[default]
    Local,
    /// The independent variable, usually time.
    Independent,
}

/// `variability`: when the variable can change its value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    /// The default; only allowed for Real variables.
    #[default]
    Continuous,
}

/// `initial`: how the variable gets its value during initialization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    /// Initialised with `start`.
    Exact,
    /// `start` is a guess for an iteration.
    Approx,
    /// Computed from other variables; no `start` allowed.
    Calculated,
}

macro_rules! enum_names {
    ($ty:ty { $($variant:ident => $text:literal),* $(,)? }) => {
        impl $ty {
            /// The attribute value as written in the XML file.
            pub fn as_str(&self) -> &'static str {
                match self { $(Self::$variant => $text),* }
            }
        }
        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}
enum_names!(Causality {
    Parameter => "parameter", CalculatedParameter => "calculatedParameter", Input => "input",
    Output => "output", Local => "local", Independent => "independent",
});
enum_names!(Variability {
    Constant => "constant", Fixed => "fixed", Tunable => "tunable",
    Discrete => "discrete", Continuous => "continuous",
});
enum_names!(Initial { Exact => "exact", Approx => "approx", Calculated => "calculated" });

/// The `initial` value the standard implies when the attribute is absent,
/// or `None` where the combination has no `initial` (inputs, the
/// independent variable, and combinations that are not allowed at all).
pub fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    use Causality as C;
    use Variability as V;
    match (causality, variability) {
        (C::Output | C::Local, V::Constant) => Some(Initial::Exact),
        (C::Parameter, V::Fixed | V::Tunable) => Some(Initial::Exact),
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => Some(Initial::Calculated),
        (C::Output | C::Local, V::Discrete | V::Continuous) => Some(Initial::Calculated),
        _ => None,
    }
}

/// The `initial` values the standard allows for a causality/variability
/// combination. Empty where `initial` must not be given (inputs, the
/// independent variable) and for combinations that are not allowed.
pub fn allowed_initials(causality: Causality, variability: Variability) -> &'static [Initial] {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (causality, variability) {
        (C::Output | C::Local, V::Constant) | (C::Parameter, V::Fixed | V::Tunable) => &[I::Exact],
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => &[I::Approx, I::Calculated],
        (C::Output | C::Local, V::Discrete | V::Continuous) => &[I::Exact, I::Approx, I::Calculated],
        _ => &[],
    }
}

/// Whether the standard allows a causality/variability combination at all.
pub fn is_allowed_combination(causality: Causality, variability: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    matches!(
        (causality, variability),
        (C::Parameter | C::CalculatedParameter | C::Local, V::Fixed | V::Tunable)
            | (C::Input | C::Output | C::Local, V::Discrete | V::Continuous)
            | (C::Output | C::Local, V::Constant)
            | (C::Independent, V::Continuous)
    )
}

/// `ModelVariables/ScalarVariable`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ScalarVariable {
    /// Unique, non-empty.
    #[serde(rename = "@name")]
    pub name: String,
    /// Handle used by the C API; shared only by alias variables of the same base type.
    #[serde(rename = "@valueReference", with = "attr::num")]
    pub value_reference: u32,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "@causality", default, skip_serializing_if = "Option::is_none")]
    pub causality: Option<Causality>,
    #[serde(rename = "@variability", default, skip_serializing_if = "Option::is_none")]
    pub variability: Option<Variability>,
    #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
    #[serde(
        rename = "@canHandleMultipleSetPerTimeInstant",
        default,
        skip_serializing_if = "Option::is_none",
        with = "attr::opt_bool"
    )]
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// The one `Real`, `Integer`, `Boolean`, `String` or `Enumeration` child.
    #[serde(rename = "$value")]
    pub kind: VariableKind,
    /// The `Annotations/Tool` elements; empty means no `Annotations` element.
    #[serde(rename = "Annotations", default, skip_serializing_if = "Vec::is_empty", with = "tool_list")]
    pub annotations: Vec<Tool>,
}

impl ScalarVariable {
    /// A variable with the given name, value reference and type, and all
    /// optional attributes absent (so: local, continuous).
    pub fn new(name: impl Into<String>, value_reference: u32, kind: impl Into<VariableKind>) -> Self {
        ScalarVariable {
            name: name.into(),
            value_reference,
            kind: kind.into(),
            ..Default::default()
        }
    }

    pub fn with_description(mut self, description: impl Into<String>) -> Self {
        self.description = Some(description.into());
        self
    }
    pub fn with_causality(mut self, causality: Causality) -> Self {
        self.causality = Some(causality);
        self
    }
    pub fn with_variability(mut self, variability: Variability) -> Self {
        self.variability = Some(variability);
        self
    }
    pub fn with_initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }

    /// `causality`, defaulting to local.
    pub fn causality(&self) -> Causality {
        self.causality.unwrap_or_default()
    }

    /// `variability`, defaulting to continuous.
    pub fn variability(&self) -> Variability {
        self.variability.unwrap_or_default()
    }

    /// `initial` as given, or else the default the standard derives from
    /// causality and variability; `None` for inputs and the independent
    /// variable, which have no `initial`.
    pub fn initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| default_initial(self.causality(), self.variability()))
    }

    /// `canHandleMultipleSetPerTimeInstant`, defaulting to true.
    pub fn can_handle_multiple_set_per_time_instant(&self) -> bool {
        self.can_handle_multiple_set_per_time_instant.unwrap_or(true)
    }

    /// Whether the type-specific element carries a `start` attribute.
    pub fn has_start(&self) -> bool {
        self.kind.has_start()
    }

    /// The `declaredType` of the type-specific element.
    pub fn declared_type(&self) -> Option<&str> {
        self.kind.declared_type()
    }

    /// The Real attributes, if this is a Real variable.
    pub fn as_real(&self) -> Option<&RealVariable> {
        match &self.kind {
            VariableKind::Real(r) => Some(r),
            _ => None,
        }
    }
}

/// The type-specific child of a `ScalarVariable`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum VariableKind {
    Real(RealVariable),
    Integer(IntegerVariable),
    Boolean(BooleanVariable),
    String(StringVariable),
    Enumeration(EnumerationVariable),
}

impl Default for VariableKind {
    fn default() -> Self {
        VariableKind::Real(RealVariable::default())
    }
}

impl VariableKind {
    /// "Real", "Integer", "Boolean", "String" or "Enumeration".
    pub fn type_name(&self) -> &'static str {
        match self {
            VariableKind::Real(_) => "Real",
            VariableKind::Integer(_) => "Integer",
            VariableKind::Boolean(_) => "Boolean",
            VariableKind::String(_) => "String",
            VariableKind::Enumeration(_) => "Enumeration",
        }
    }

    /// The C API base type ("Real", "Integer", "Boolean" or "String");
    /// enumerations are accessed as Integer. Value references are unique
    /// per base type, except for aliases.
    pub fn base_type(&self) -> &'static str {
        match self {
            VariableKind::Enumeration(_) => "Integer",
            other => other.type_name(),
        }
    }

    pub fn declared_type(&self) -> Option<&str> {
        match self {
            VariableKind::Real(v) => v.declared_type.as_deref(),
            VariableKind::Integer(v) => v.declared_type.as_deref(),
            VariableKind::Boolean(v) => v.declared_type.as_deref(),
            VariableKind::String(v) => v.declared_type.as_deref(),
            VariableKind::Enumeration(v) => v.declared_type.as_deref(),
        }
    }

    pub fn has_start(&self) -> bool {
        match self {
            VariableKind::Real(v) => v.start.is_some(),
            VariableKind::Integer(v) => v.start.is_some(),
            VariableKind::Boolean(v) => v.start.is_some(),
            VariableKind::String(v) => v.start.is_some(),
            VariableKind::Enumeration(v) => v.start.is_some(),
        }
    }
}

impl From<RealVariable> for VariableKind {
    fn from(v: RealVariable) -> Self {
        VariableKind::Real(v)
    }
}
impl From<IntegerVariable> for VariableKind {
    fn from(v: IntegerVariable) -> Self {
        VariableKind::Integer(v)
    }
}
impl From<BooleanVariable> for VariableKind {
    fn from(v: BooleanVariable) -> Self {
        VariableKind::Boolean(v)
    }
}
impl From<StringVariable> for VariableKind {
    fn from(v: StringVariable) -> Self {
        VariableKind::String(v)
    }
}
impl From<EnumerationVariable> for VariableKind {
    fn from(v: EnumerationVariable) -> Self {
        VariableKind::Enumeration(v)
    }
}

/// `ScalarVariable/Real`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealVariable {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit", default, skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
    #[serde(rename = "@relativeQuantity", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub relative_quantity: Option<bool>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub min: Option<f64>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub max: Option<f64>,
    #[serde(rename = "@nominal", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub nominal: Option<f64>,
    #[serde(rename = "@unbounded", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub unbounded: Option<bool>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub start: Option<f64>,
    /// 1-based index of the variable this one is the time derivative of.
    #[serde(rename = "@derivative", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub derivative: Option<usize>,
    #[serde(rename = "@reinit", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub reinit: Option<bool>,
}

impl RealVariable {
    /// A Real with only a start value.
    pub fn with_start(start: f64) -> Self {
        RealVariable {
            start: Some(start),
            ..Default::default()
        }
    }
    pub fn relative_quantity(&self) -> bool {
        self.relative_quantity.unwrap_or(false)
    }
    pub fn unbounded(&self) -> bool {
        self.unbounded.unwrap_or(false)
    }
    pub fn reinit(&self) -> bool {
        self.reinit.unwrap_or(false)
    }
}

/// `ScalarVariable/Integer`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct IntegerVariable {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub min: Option<i32>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub max: Option<i32>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub start: Option<i32>,
}

/// `ScalarVariable/Boolean`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct BooleanVariable {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub start: Option<bool>,
}

/// `ScalarVariable/String`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct StringVariable {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// `ScalarVariable/Enumeration`. `declared_type` is required by the
/// standard (the items live in the type definition); it is an `Option` so
/// that files missing it can still be read and reported by the validator.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct EnumerationVariable {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub min: Option<i32>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub max: Option<i32>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub start: Option<i32>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn initial_defaults_follow_the_standard_table() {
        use Causality as C;
        use Variability as V;
        assert_eq!(default_initial(C::Parameter, V::Fixed), Some(Initial::Exact));
        assert_eq!(default_initial(C::CalculatedParameter, V::Tunable), Some(Initial::Calculated));
        assert_eq!(default_initial(C::Local, V::Constant), Some(Initial::Exact));
        assert_eq!(default_initial(C::Output, V::Continuous), Some(Initial::Calculated));
        assert_eq!(default_initial(C::Input, V::Continuous), None);
        assert_eq!(default_initial(C::Independent, V::Continuous), None);
        assert_eq!(default_initial(C::Parameter, V::Continuous), None);
        // Every default is itself an allowed value.
        for c in [C::Parameter, C::CalculatedParameter, C::Input, C::Output, C::Local, C::Independent] {
            for v in [V::Constant, V::Fixed, V::Tunable, V::Discrete, V::Continuous] {
                if let Some(i) = default_initial(c, v) {
                    assert!(allowed_initials(c, v).contains(&i));
                    assert!(is_allowed_combination(c, v));
                }
            }
        }
    }

    #[test]
    fn accessors_give_defaults_without_touching_fields() {
        let v = ScalarVariable::new("x", 1, RealVariable::default());
        assert_eq!(v.causality(), Causality::Local);
        assert_eq!(v.variability(), Variability::Continuous);
        assert_eq!(v.initial(), Some(Initial::Calculated));
        assert!(v.can_handle_multiple_set_per_time_instant());
        assert_eq!(v.causality, None);
        assert_eq!(v.initial, None);
    }
}
