//! The FMU interface of a sorted model, as an owned [`Interface`] (the runtime's `ModelInfo`
//! as plain data): value references, causality, variability, `initial`, start values, units,
//! display units and nominals. The code generator writes this very value into the generated
//! crate as the `ModelInfo` static, and the packager writes `modelDescription.xml` from it, so
//! the binary and its description cannot disagree.
//!
//! **Nominals.** A Real's `nominal` is the model's `nominal` modifier where it gives one;
//! otherwise moc infers it from the units ([`inferred_nominal`]): one display unit expressed in
//! the variable's unit, when the `displayUnit` is a multiple of the `unit` other than 1 — a
//! length in `m` shown in `mm` has nominal 1e-3, a pressure in `Pa` shown in `bar` 1e5. The
//! runtime measures the integration error of a state against `tolerance × nominal`
//! (`fmu_runtime::solver::scale`), and importers do the same from modelDescription.xml, so the
//! modeller's choice of display unit, the usual statement of a quantity's magnitude, becomes
//! the state's error scale. A prefixed `unit` (`unit = "mm"`) needs no nominal: the numbers are
//! already in millimetres, and one of that unit is the default nominal 1. Display units that are
//! not a pure multiple (`degC`) or not of the unit's dimension give no nominal, and neither does
//! `quantity`, which names a kind of quantity and no magnitude.

use fmu_package::interface::{self as owned, Interface};
use fmu_runtime::{self as rt, DefaultExperiment};

use crate::analysis::SortedModel;
use crate::flat::{Causality, Type, Variability};

/// The value reference of every flat variable (per type: Real, Integer, Boolean counted apart):
/// the interface's variables first, then the hidden ones moc made for the events, which take
/// the store's internal slots.
pub fn value_references(sorted: &SortedModel) -> Vec<u32> {
    let variables = &sorted.model.variables;
    let mut next = [0u32; 3];
    let mut vrs = vec![0; variables.len()];
    for hidden in [false, true] {
        for (i, v) in variables.iter().enumerate().filter(|(_, v)| v.is_hidden() == hidden) {
            let k = match v.ty {
                Type::Real => 0,
                Type::Integer => 1,
                Type::Boolean => 2,
            };
            vrs[i] = next[k];
            next[k] += 1;
        }
    }
    vrs
}

/// The number of hidden variables of each type: the store's internal slots.
fn internal_slots(sorted: &SortedModel) -> (usize, usize, usize) {
    let hidden = |ty: Type| sorted.model.variables.iter().filter(|v| v.is_hidden() && v.ty == ty).count();
    (hidden(Type::Real), hidden(Type::Integer), hidden(Type::Boolean))
}

/// Why the interface cannot be built: the variable and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct InterfaceError {
    pub variable: usize,
    pub message: String,
}

/// Builds the interface of `sorted` with the GUID `guid`.
pub fn interface(sorted: &SortedModel, guid: &str) -> Result<Interface, InterfaceError> {
    let model = &sorted.model;
    let vrs = value_references(sorted);
    let constant_value = |e: &Option<crate::expr::Expr>| e.as_ref().and_then(|e| e.constant());
    let mut units: Vec<owned::Unit> = Vec::new();
    let mut variables = Vec::with_capacity(model.variables.len());
    // Unknowns of non-linear blocks: their start values are Newton's first guesses.
    let newton_unknowns: Vec<usize> = sorted
        .blocks
        .iter()
        .flat_map(|b| match b {
            crate::analysis::Solution::Nonlinear { unknowns, .. } => unknowns.clone(),
            _ => Vec::new(),
        })
        .collect();
    for (i, v) in model.variables.iter().enumerate() {
        if v.is_hidden() {
            continue;
        }
        let is_state = sorted.states.contains(&i);
        let calculated_parameter = sorted.calculated_parameters.contains(&i);
        let (causality, variability, initial) = match (v.variability, v.causality) {
            (Variability::Constant, _) => (rt::Causality::Local, rt::Variability::Constant, Some(rt::Initial::Exact)),
            (Variability::Parameter, _) if calculated_parameter => {
                (rt::Causality::CalculatedParameter, rt::Variability::Fixed, Some(rt::Initial::Calculated))
            }
            (Variability::Parameter, _) => (rt::Causality::Parameter, rt::Variability::Fixed, Some(rt::Initial::Exact)),
            (var, Causality::Input) => (rt::Causality::Input, variability_of(var), None),
            (var, c) => {
                let causality = if c == Causality::Output { rt::Causality::Output } else { rt::Causality::Local };
                let assigned = sorted.initial_assignments.iter().any(|(x, _)| *x == i);
                // A state starts from its start value (0 when none is given) unless an initial
                // equation or a start expression of parameters computes it: the host may set it.
                let exact_state = is_state && !assigned && v.start.as_ref().is_none_or(|e| e.constant().is_some());
                let guessed = !is_state && constant_value(&v.start).is_some() && newton_unknowns.contains(&i);
                let initial = if exact_state {
                    rt::Initial::Exact
                } else if guessed {
                    rt::Initial::Approx
                } else {
                    rt::Initial::Calculated
                };
                (causality, variability_of(var), Some(initial))
            }
        };
        let value = match (v.variability, causality) {
            (Variability::Constant | Variability::Parameter, rt::Causality::Parameter | rt::Causality::Local) => {
                // Modelica: a parameter without a binding takes its start value (0 by default).
                Some(constant_value(&v.binding).or_else(|| constant_value(&v.start)).unwrap_or(0.0))
            }
            (_, rt::Causality::Input) => Some(constant_value(&v.start).unwrap_or(0.0)),
            _ if matches!(initial, Some(rt::Initial::Exact | rt::Initial::Approx)) => Some(constant_value(&v.start).unwrap_or(0.0)),
            _ => None,
        };
        let start = match (v.ty, value) {
            (_, None) => rt::Start::None,
            (Type::Real, Some(x)) => rt::Start::Real(x),
            (Type::Integer, Some(x)) => rt::Start::Integer(x as i32),
            (Type::Boolean, Some(x)) => rt::Start::Boolean(x != 0.0),
        };
        let ty = match v.ty {
            Type::Real => {
                let unit = match &v.unit {
                    Some(u) if !u.is_empty() => {
                        let si = crate::units::parse(u).ok_or_else(|| InterfaceError {
                            variable: i,
                            message: format!("unit \"{u}\" of \"{}\" is not an SI unit expression moc understands", v.name),
                        })?;
                        if !units.iter().any(|x| x.name == *u) {
                            units.push(owned::Unit { name: u.clone(), exponents: si.exponents, factor: si.factor, offset: 0.0, display_units: Vec::new() });
                        }
                        Some(u.clone())
                    }
                    _ => None,
                };
                // A display unit moc can convert to is declared with its unit; others are left out.
                let display_unit = match (&unit, display_factor(v)) {
                    (Some(u), Some(factor)) => {
                        let name = v.display_unit.clone().unwrap_or_default();
                        let unit = units.iter_mut().find(|x| x.name == *u).expect("the unit was declared above");
                        if !unit.display_units.iter().any(|d| d.name == name) {
                            unit.display_units.push(owned::DisplayUnit { name: name.clone(), factor, offset: 0.0 });
                        }
                        Some(name)
                    }
                    _ => None,
                };
                owned::Type::Real {
                    unit,
                    display_unit,
                    min: v.min,
                    max: v.max,
                    nominal: v.nominal.or_else(|| inferred_nominal(v)),
                    derivative_of: v.derivative_of.map(|x| vrs[x]),
                }
            }
            Type::Integer => owned::Type::Integer { min: v.min.map(|x| x as i32), max: v.max.map(|x| x as i32) },
            Type::Boolean => owned::Type::Boolean,
        };
        variables.push(owned::Variable {
            name: v.name.clone(),
            value_reference: vrs[i],
            description: v.description.clone(),
            causality,
            variability,
            initial,
            ty,
            start,
        });
    }
    let e = model.experiment;
    let start_time = e.start_time.unwrap_or(0.0);
    let stop_time = e.stop_time.unwrap_or(start_time + 1.0);
    Ok(Interface {
        model_name: model.name.clone(),
        model_identifier: model_identifier(&model.name),
        guid: guid.to_owned(),
        description: model.description.clone(),
        author: String::new(),
        version: env!("CARGO_PKG_VERSION").to_owned(),
        variables,
        units,
        default_experiment: DefaultExperiment {
            start_time,
            stop_time,
            tolerance: e.tolerance.unwrap_or(1e-6),
            step_size: e.interval.unwrap_or((stop_time - start_time) / 500.0),
        },
        states: sorted.states.iter().map(|&x| vrs[x]).collect(),
        dependencies: dependencies(sorted, &vrs),
        event_indicators: model.indicators.len(),
        internal_slots: internal_slots(sorted),
    })
}

/// The inputs and states each output and derivative depends on, with the kind of each
/// dependency (FMI 2.0 `dependenciesKind`), from the sorted blocks: a state or an input
/// depends on itself with kind `constant`; the unknown `u = f(w, …)` of an explicit block on
/// what each `w` with a non-zero partial `∂f/∂w` depends on, with the larger of the kind of
/// `∂f/∂w` (what variables it contains: constants, parameters → `fixed`, discrete → `discrete`,
/// anything else or time → `dependent`) and the kind of `w`'s dependency — the chain rule, the
/// kinds ordered constant < fixed < tunable < discrete < dependent. The unknowns of a linear or
/// non-linear block depend, with kind `dependent`, on everything their equations use.
fn dependencies(sorted: &SortedModel, vrs: &[u32]) -> Vec<owned::Dependency> {
    use rt::DependencyKind as K;
    use std::collections::BTreeMap;
    let model = &sorted.model;
    let kind_of_variable = |w: usize| match model.variables[w].variability {
        Variability::Constant => K::Constant,
        Variability::Parameter => K::Fixed,
        Variability::Discrete => K::Discrete,
        Variability::Continuous => K::Dependent,
    };
    let kind_of_expression = |e: &crate::expr::Expr| {
        if e.has_time() {
            K::Dependent
        } else {
            e.variables().into_iter().map(kind_of_variable).max().unwrap_or(K::Constant)
        }
    };
    let mut on: Vec<BTreeMap<usize, K>> = vec![BTreeMap::new(); model.variables.len()];
    for (i, v) in model.variables.iter().enumerate() {
        if sorted.states.contains(&i) || (v.causality == Causality::Input && v.ty == Type::Real) {
            on[i].insert(i, K::Constant);
        }
    }
    let merge = |into: &mut BTreeMap<usize, K>, known: usize, kind: K| {
        let slot = into.entry(known).or_insert(kind);
        *slot = (*slot).max(kind);
    };
    for block in &sorted.blocks {
        match block {
            crate::analysis::Solution::Explicit { variable, value } => {
                let mut map = BTreeMap::new();
                for w in value.variables() {
                    if w == *variable || on[w].is_empty() {
                        continue;
                    }
                    let factor = match crate::symbolic::differentiate(value, w) {
                        Ok(p) if p.constant() == Some(0.0) => continue,
                        Ok(p) => kind_of_expression(&p),
                        Err(_) => K::Dependent,
                    };
                    for (&known, &kind) in &on[w] {
                        merge(&mut map, known, factor.max(kind));
                    }
                }
                on[*variable] = map;
            }
            crate::analysis::Solution::Linear { unknowns, matrix, rhs } => {
                let expressions: Vec<&crate::expr::Expr> = matrix.iter().flatten().chain(rhs.iter()).collect();
                implicit_block(&mut on, unknowns, &expressions);
            }
            crate::analysis::Solution::Nonlinear { unknowns, residuals, .. } => {
                implicit_block(&mut on, unknowns, &residuals.iter().collect::<Vec<_>>());
            }
        }
    }
    let listed = model.variables.iter().enumerate().filter(|(_, v)| v.ty == Type::Real && (v.causality == Causality::Output || v.derivative_of.is_some()));
    listed
        .map(|(i, _)| owned::Dependency {
            unknown: vrs[i],
            on: on[i].keys().map(|&w| vrs[w]).collect(),
            kinds: on[i].values().copied().collect(),
            integers: Vec::new(),
            initial: false,
        })
        .collect()
}

/// The unknowns of a linear or non-linear block depend on everything its equations use, with
/// kind `dependent`.
fn implicit_block(on: &mut [std::collections::BTreeMap<usize, rt::DependencyKind>], unknowns: &[usize], expressions: &[&crate::expr::Expr]) {
    let mut set = std::collections::BTreeMap::new();
    for e in expressions {
        for w in e.variables() {
            if !unknowns.contains(&w) {
                for &known in on[w].keys() {
                    set.insert(known, rt::DependencyKind::Dependent);
                }
            }
        }
    }
    for &u in unknowns {
        on[u] = set.clone();
    }
}

fn variability_of(v: Variability) -> rt::Variability {
    match v {
        Variability::Constant => rt::Variability::Constant,
        Variability::Parameter => rt::Variability::Fixed,
        Variability::Discrete => rt::Variability::Discrete,
        Variability::Continuous => rt::Variability::Continuous,
    }
}

/// The SI factors of a Real's unit and display unit (`value_SI = factor · value`), when both are
/// units moc knows, of one dimension, and differ.
fn unit_factors(v: &crate::flat::Variable) -> Option<(f64, f64)> {
    let unit = crate::units::parse(v.unit.as_deref().filter(|u| !u.is_empty())?)?;
    let display = crate::units::parse(v.display_unit.as_deref().filter(|u| !u.is_empty())?)?;
    let usable = |f: f64| f.is_finite() && f > 0.0;
    (unit.exponents == display.exponents && unit.factor != display.factor && usable(unit.factor) && usable(display.factor))
        .then_some((unit.factor, display.factor))
}

/// The factor from a Real's unit to its display unit (`value_display = factor · value`).
fn display_factor(v: &crate::flat::Variable) -> Option<f64> {
    unit_factors(v).map(|(unit, display)| unit / display)
}

/// The nominal inferred from a Real's units where the model gives none: one display unit in
/// the variable's unit (see the module documentation).
pub fn inferred_nominal(v: &crate::flat::Variable) -> Option<f64> {
    unit_factors(v).map(|(unit, display)| display / unit)
}

/// The FMI `modelIdentifier` of the model `name` (a dotted Modelica name, its parts possibly
/// quoted identifiers such as `'Engine mount #2'`): a C identifier, since it names the shared
/// library and prefixes its symbols — letters, digits and `_`, the dots and every other
/// character `_`, quotes dropped, `_` first where a digit would start it. The `modelName` keeps
/// the Modelica spelling.
pub fn model_identifier(name: &str) -> String {
    let mut id: String = name.chars().filter(|&c| c != '\'').map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if id.is_empty() || id.starts_with(|c: char| c.is_ascii_digit()) {
        id.insert(0, '_');
    }
    id
}
