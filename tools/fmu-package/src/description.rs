//! From a model's [`Interface`] to its `modelDescription.xml` data.
//!
//! The runtime's interface table (`fmu_runtime::ModelInfo`, owned as [`Interface`]) is the only
//! definition of an FMU's variables; this module maps it, field by field, onto the `modeldesc`
//! types. The capability flags are those of the
//! runtime: one binary serves Model Exchange and Co-Simulation (variable communication steps,
//! input derivatives of order 1, output derivatives of order 1), FMU state with serialization,
//! directional derivatives; Model Exchange needs no `fmi2CompletedIntegratorStep` (the runtime
//! has no step events).

use fmu_runtime::logging::LOG_CATEGORIES;
use fmu_runtime as rt;

use crate::interface::{self as owned, Interface};
use modeldesc::{
    BaseUnit, Category, CoSimulation, DefaultExperiment, DisplayUnit, IntegerVariable, ModelDescription,
    ModelExchange, ModelStructure, RealVariable, ScalarVariable, Unit, Unknown, VariableKind,
};

fn causality(c: rt::Causality) -> modeldesc::Causality {
    use modeldesc::Causality as C;
    match c {
        rt::Causality::Parameter => C::Parameter,
        rt::Causality::CalculatedParameter => C::CalculatedParameter,
        rt::Causality::Input => C::Input,
        rt::Causality::Output => C::Output,
        rt::Causality::Local => C::Local,
        rt::Causality::Independent => C::Independent,
    }
}

fn variability(v: rt::Variability) -> modeldesc::Variability {
    use modeldesc::Variability as V;
    match v {
        rt::Variability::Constant => V::Constant,
        rt::Variability::Fixed => V::Fixed,
        rt::Variability::Tunable => V::Tunable,
        rt::Variability::Discrete => V::Discrete,
        rt::Variability::Continuous => V::Continuous,
    }
}

fn initial(i: rt::Initial) -> modeldesc::Initial {
    match i {
        rt::Initial::Exact => modeldesc::Initial::Exact,
        rt::Initial::Approx => modeldesc::Initial::Approx,
        rt::Initial::Calculated => modeldesc::Initial::Calculated,
    }
}

fn unit(u: &owned::Unit) -> Unit {
    let e = u.exponents;
    let nonzero = |x: i32| (x != 0).then_some(x);
    Unit {
        name: u.name.clone(),
        base_unit: Some(BaseUnit {
            kg: nonzero(e[0]),
            m: nonzero(e[1]),
            s: nonzero(e[2]),
            a: nonzero(e[3]),
            k: nonzero(e[4]),
            mol: nonzero(e[5]),
            cd: nonzero(e[6]),
            rad: nonzero(e[7]),
            factor: (u.factor != 1.0).then_some(u.factor),
            offset: (u.offset != 0.0).then_some(u.offset),
        }),
        display_units: u.display_units.iter().map(|d| DisplayUnit::new(&d.name, d.factor, d.offset)).collect(),
    }
}

/// The 1-based index, in `info.variables`, of the Real variable with value reference `vr`.
fn real_index(info: &Interface, vr: u32) -> usize {
    1 + info
        .variables
        .iter()
        .position(|v| v.is_real() && v.value_reference == vr)
        .expect("derivative_of names a Real variable of the model")
}

fn scalar_variable(info: &Interface, v: &owned::Variable) -> ScalarVariable {
    let kind = match (&v.ty, v.start) {
        (owned::Type::Real { unit, display_unit, min, max, nominal, derivative_of }, start) => VariableKind::Real(RealVariable {
            unit: unit.clone(),
            display_unit: display_unit.clone(),
            min: *min,
            max: *max,
            nominal: *nominal,
            start: match start {
                rt::Start::Real(x) => Some(x),
                _ => None,
            },
            derivative: derivative_of.map(|state| real_index(info, state)),
            ..Default::default()
        }),
        (owned::Type::Integer { min, max }, start) => VariableKind::Integer(IntegerVariable {
            min: *min,
            max: *max,
            start: match start {
                rt::Start::Integer(x) => Some(x),
                _ => None,
            },
            ..Default::default()
        }),
        (owned::Type::Boolean, start) => VariableKind::Boolean(modeldesc::BooleanVariable {
            start: match start {
                rt::Start::Boolean(x) => Some(x),
                _ => None,
            },
            ..Default::default()
        }),
    };
    let mut sv = ScalarVariable::new(&v.name, v.value_reference, kind)
        .with_causality(causality(v.causality))
        .with_variability(variability(v.variability));
    if !v.description.is_empty() {
        sv = sv.with_description(&v.description);
    }
    if let Some(i) = v.initial {
        sv = sv.with_initial(initial(i));
    }
    sv
}

/// The 1-based index, in `info.variables`, of the Integer variable with value reference `vr`.
fn integer_index(info: &Interface, vr: u32) -> usize {
    1 + info
        .variables
        .iter()
        .position(|v| matches!(v.ty, owned::Type::Integer { .. }) && v.value_reference == vr)
        .expect("a dependency names an Integer variable of the model")
}

fn kind(k: rt::DependencyKind) -> modeldesc::DependencyKind {
    use modeldesc::DependencyKind as K;
    match k {
        rt::DependencyKind::Constant => K::Constant,
        rt::DependencyKind::Fixed => K::Fixed,
        rt::DependencyKind::Tunable => K::Tunable,
        rt::DependencyKind::Discrete => K::Discrete,
        rt::DependencyKind::Dependent => K::Dependent,
    }
}

/// The `Unknown` element of variable `index` (1-based) from its declared dependency: the
/// knowns as indices in ascending order, with their kinds when the model states them. An
/// unknown without a declared dependency gets none (the standard reads that as "depends on
/// all knowns").
fn unknown(info: &Interface, index: usize, declared: Option<&owned::Dependency>) -> Unknown {
    let Some(d) = declared else { return Unknown::new(index) };
    let kinds = (!d.kinds.is_empty()).then_some(&d.kinds);
    let mut entries: Vec<(usize, modeldesc::DependencyKind)> = d
        .on
        .iter()
        .enumerate()
        .map(|(i, &vr)| (real_index(info, vr), kinds.map_or(modeldesc::DependencyKind::Dependent, |k| kind(k[i]))))
        .chain(d.integers.iter().map(|&vr| (integer_index(info, vr), modeldesc::DependencyKind::Dependent)))
        .collect();
    entries.sort_unstable_by_key(|e| e.0);
    entries.dedup_by_key(|e| e.0);
    let mut u = Unknown::with_dependencies(index, entries.iter().map(|e| e.0).collect());
    if kinds.is_some() || !d.integers.is_empty() {
        u.dependencies_kind = Some(entries.iter().map(|e| e.1).collect());
    }
    u
}

/// The model structure: every output, every state derivative, and as initial unknowns the
/// outputs, calculated parameters, states and derivatives that are calculated at
/// initialization, each with the dependencies (and kinds) the model declares for it — for
/// outputs and derivatives those with `initial: false`, for initial unknowns those with
/// `initial: true`.
fn model_structure(info: &Interface) -> ModelStructure {
    let indexed = || info.variables.iter().enumerate().map(|(i, v)| (i + 1, v));
    let is_derivative = |v: &owned::Variable| matches!(v.ty, owned::Type::Real { derivative_of: Some(_), .. });
    let is_state = |v: &owned::Variable| v.is_real() && info.states.contains(&v.value_reference);
    let calculated = |v: &owned::Variable| matches!(v.initial, Some(rt::Initial::Approx) | Some(rt::Initial::Calculated));
    let declared = |v: &owned::Variable, initial: bool| {
        v.is_real().then(|| info.dependencies.iter().find(|d| d.unknown == v.value_reference && d.initial == initial)).flatten()
    };
    let step = |(i, v): (usize, &owned::Variable)| unknown(info, i, declared(v, false));
    ModelStructure {
        outputs: indexed().filter(|(_, v)| v.causality == rt::Causality::Output).map(step).collect(),
        derivatives: indexed().filter(|(_, v)| is_derivative(v)).map(step).collect(),
        initial_unknowns: indexed()
            .filter(|(_, v)| {
                (v.causality == rt::Causality::Output && calculated(v))
                    || v.causality == rt::Causality::CalculatedParameter
                    || ((is_state(v) || is_derivative(v)) && calculated(v))
            })
            .map(|(i, v)| unknown(info, i, declared(v, true)))
            .collect(),
    }
}

/// The complete model description of a model on the runtime, but for the generation tool and
/// date, which [`crate::write_fmu`] adds.
pub fn model_description(info: &Interface) -> ModelDescription {
    let mut co_simulation = CoSimulation::new(&info.model_identifier);
    co_simulation.can_handle_variable_communication_step_size = Some(true);
    co_simulation.can_interpolate_inputs = Some(true);
    co_simulation.max_output_derivative_order = Some(1);
    co_simulation.can_run_asynchronuously = Some(false);
    co_simulation.can_be_instantiated_only_once_per_process = Some(false);
    co_simulation.can_not_use_memory_management_functions = Some(true);
    co_simulation.can_get_and_set_fmu_state = Some(true);
    co_simulation.can_serialize_fmu_state = Some(true);
    co_simulation.provides_directional_derivative = Some(true);
    let mut model_exchange = ModelExchange::new(&info.model_identifier);
    model_exchange.completed_integrator_step_not_needed = Some(true);
    model_exchange.can_be_instantiated_only_once_per_process = Some(false);
    model_exchange.can_not_use_memory_management_functions = Some(true);
    model_exchange.can_get_and_set_fmu_state = Some(true);
    model_exchange.can_serialize_fmu_state = Some(true);
    model_exchange.provides_directional_derivative = Some(true);
    let e = info.default_experiment;
    ModelDescription {
        description: Some(info.description.clone()),
        author: Some(info.author.clone()),
        version: Some(info.version.clone()),
        // Structured when every name follows that grammar (FMI 2.0, 2.2.9), so hosts may read
        // the names' structure; flat otherwise (a Modelica quoted name with a `"` or a
        // non-ASCII letter), which keeps every name as the model spells it.
        variable_naming_convention: Some(if info.variables.iter().all(|v| modeldesc::is_structured_name(&v.name)) {
            modeldesc::VariableNamingConvention::Structured
        } else {
            modeldesc::VariableNamingConvention::Flat
        }),
        number_of_event_indicators: Some(info.event_indicators as u32),
        model_exchange: Some(model_exchange),
        co_simulation: Some(co_simulation),
        unit_definitions: info.units.iter().map(unit).collect(),
        log_categories: LOG_CATEGORIES
            .iter()
            .map(|c| Category { name: c.name.to_owned(), description: Some(c.description.to_owned()) })
            .collect(),
        default_experiment: Some(DefaultExperiment {
            start_time: Some(e.start_time),
            stop_time: Some(e.stop_time),
            tolerance: Some(e.tolerance),
            step_size: Some(e.step_size),
        }),
        model_variables: info.variables.iter().map(|v| scalar_variable(info, v)).collect(),
        model_structure: model_structure(info),
        ..ModelDescription::new(&info.model_name, &info.guid)
    }
}
