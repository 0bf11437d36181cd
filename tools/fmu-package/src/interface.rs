//! The FMU interface as owned data: the runtime's interface table (`fmu_runtime::ModelInfo`)
//! with `String`s and `Vec`s where the runtime has `&'static` strings and slices.
//!
//! A hand-written model's `ModelInfo` is a static of its crate and converts with
//! [`Interface::from`]; a compiler (moc) builds an `Interface` directly and writes it into the
//! generated crate as that static, so nothing has to be leaked to get a `&'static` value at
//! compile time. The packager writes `modelDescription.xml` and the documentation from it.
//! The enums and plain values (causality, start values, the default experiment, dependency
//! kinds) are the runtime's own types.

use fmu_runtime::{self as rt, Causality, DefaultExperiment, DependencyKind, Initial, ModelInfo, Start, Variability};

/// Everything static about a model: identity, interface and defaults
/// (the fields of `fmu_runtime::ModelInfo`, which documents each).
#[derive(Debug, Clone, PartialEq)]
pub struct Interface {
    pub model_name: String,
    pub model_identifier: String,
    pub guid: String,
    pub description: String,
    pub author: String,
    pub version: String,
    pub variables: Vec<Variable>,
    pub units: Vec<Unit>,
    pub default_experiment: DefaultExperiment,
    pub states: Vec<u32>,
    pub dependencies: Vec<Dependency>,
    pub event_indicators: usize,
    pub internal_slots: (usize, usize, usize),
}

/// A scalar variable (`fmu_runtime::Variable`).
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub ty: Type,
    pub start: Start,
}

/// A variable's type and its type-specific attributes (`fmu_runtime::Type`).
#[derive(Debug, Clone, PartialEq)]
pub enum Type {
    Real {
        unit: Option<String>,
        display_unit: Option<String>,
        min: Option<f64>,
        max: Option<f64>,
        nominal: Option<f64>,
        derivative_of: Option<u32>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean,
}

/// A unit with its SI base-unit exponents (kg, m, s, A, K, mol, cd, rad), factor, offset and
/// display units (`fmu_runtime::Unit`).
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    pub name: String,
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
    pub display_units: Vec<DisplayUnit>,
}

/// `value_display = factor * value + offset` (`fmu_runtime::DisplayUnit`).
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: f64,
    pub offset: f64,
}

/// What an output, a derivative or an initial unknown depends on (`fmu_runtime::Dependency`).
#[derive(Debug, Clone, PartialEq)]
pub struct Dependency {
    pub unknown: u32,
    pub on: Vec<u32>,
    pub kinds: Vec<DependencyKind>,
    pub integers: Vec<u32>,
    pub initial: bool,
}

impl Variable {
    pub fn is_real(&self) -> bool {
        matches!(self.ty, Type::Real { .. })
    }
}

impl Interface {
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The Real variable with value reference `vr`.
    pub fn real(&self, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.is_real() && v.value_reference == vr)
    }

    /// Number of value slots of each type (reals, integers, booleans): those the value
    /// references need, then the internal ones — `ModelInfo::store_sizes`.
    pub fn store_sizes(&self) -> (usize, usize, usize) {
        let mut sizes = self.internal_slots;
        let mut variable_slots = (0, 0, 0);
        for v in &self.variables {
            let n = v.value_reference as usize + 1;
            match v.ty {
                Type::Real { .. } => variable_slots.0 = variable_slots.0.max(n),
                Type::Integer { .. } => variable_slots.1 = variable_slots.1.max(n),
                Type::Boolean => variable_slots.2 = variable_slots.2.max(n),
            }
        }
        sizes.0 += variable_slots.0;
        sizes.1 += variable_slots.1;
        sizes.2 += variable_slots.2;
        sizes
    }
}

impl From<&rt::Variable> for Variable {
    fn from(v: &rt::Variable) -> Variable {
        let ty = match v.ty {
            rt::Type::Real { unit, display_unit, min, max, nominal, derivative_of } => Type::Real {
                unit: unit.map(str::to_owned),
                display_unit: display_unit.map(str::to_owned),
                min,
                max,
                nominal,
                derivative_of,
            },
            rt::Type::Integer { min, max } => Type::Integer { min, max },
            rt::Type::Boolean => Type::Boolean,
        };
        Variable {
            name: v.name.to_owned(),
            value_reference: v.value_reference,
            description: v.description.to_owned(),
            causality: v.causality,
            variability: v.variability,
            initial: v.initial,
            ty,
            start: v.start,
        }
    }
}

impl From<&rt::Unit> for Unit {
    fn from(u: &rt::Unit) -> Unit {
        Unit {
            name: u.name.to_owned(),
            exponents: u.exponents,
            factor: u.factor,
            offset: u.offset,
            display_units: u
                .display_units
                .iter()
                .map(|d| DisplayUnit { name: d.name.to_owned(), factor: d.factor, offset: d.offset })
                .collect(),
        }
    }
}

impl From<&rt::Dependency> for Dependency {
    fn from(d: &rt::Dependency) -> Dependency {
        Dependency { unknown: d.unknown, on: d.on.to_vec(), kinds: d.kinds.to_vec(), integers: d.integers.to_vec(), initial: d.initial }
    }
}

impl From<&ModelInfo> for Interface {
    fn from(info: &ModelInfo) -> Interface {
        Interface {
            model_name: info.model_name.to_owned(),
            model_identifier: info.model_identifier.to_owned(),
            guid: info.guid.to_owned(),
            description: info.description.to_owned(),
            author: info.author.to_owned(),
            version: info.version.to_owned(),
            variables: info.variables.iter().map(Variable::from).collect(),
            units: info.units.iter().map(Unit::from).collect(),
            default_experiment: info.default_experiment,
            states: info.states.to_vec(),
            dependencies: info.dependencies.iter().map(Dependency::from).collect(),
            event_indicators: info.event_indicators,
            internal_slots: info.internal_slots,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static VARIABLES: [rt::Variable; 2] = [
        rt::Variable::real("x", 0, Causality::Output, Variability::Continuous, "m", "position").with_display_unit("mm"),
        rt::Variable::integer("n", 0, Causality::Parameter, Variability::Fixed, "count"),
    ];
    static INFO: ModelInfo = ModelInfo {
        model_name: "M",
        model_identifier: "M",
        guid: "{g}",
        description: "",
        author: "",
        version: "1",
        variables: &VARIABLES,
        units: &[],
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-6, step_size: 0.01 },
        states: &[],
        dependencies: &[],
        event_indicators: 0,
        internal_slots: (2, 0, 1),
    };

    #[test]
    fn the_owned_interface_keeps_every_field_and_the_store_sizes() {
        let owned = Interface::from(&INFO);
        assert_eq!(owned.store_sizes(), INFO.store_sizes());
        assert_eq!(owned.variables[0].ty, Type::Real {
            unit: Some("m".into()),
            display_unit: Some("mm".into()),
            min: None,
            max: None,
            nominal: None,
            derivative_of: None
        });
        assert_eq!((owned.variables[1].name.as_str(), owned.variables[1].description.as_str()), ("n", "count"));
        assert_eq!(owned.internal_slots, (2, 0, 1));
    }
}
