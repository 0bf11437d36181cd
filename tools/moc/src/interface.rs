//! The FMU interface of a sorted model, as the runtime's [`ModelInfo`]: value references,
//! causality, variability, `initial`, start values, units. The code generator writes this very
//! value into the generated crate, and the packager writes `modelDescription.xml` from it, so
//! the binary and its description cannot disagree.

use fmu_runtime::{self as rt, DefaultExperiment, ModelInfo};

use crate::analysis::SortedModel;
use crate::flat::{Causality, Type, Variability};

fn leak(s: impl Into<String>) -> &'static str {
    Box::leak(s.into().into_boxed_str())
}

/// The value reference of every flat variable (per type: Real, Integer, Boolean counted apart).
pub fn value_references(sorted: &SortedModel) -> Vec<u32> {
    let mut next = [0u32; 3];
    sorted
        .model
        .variables
        .iter()
        .map(|v| {
            let k = match v.ty {
                Type::Real => 0,
                Type::Integer => 1,
                Type::Boolean => 2,
            };
            next[k] += 1;
            next[k] - 1
        })
        .collect()
}

/// Why the interface cannot be built: the variable and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct InterfaceError {
    pub variable: usize,
    pub message: String,
}

/// Builds the interface; strings are leaked (a compiler run builds it once).
pub fn interface(sorted: &SortedModel, guid: &str) -> Result<&'static ModelInfo, InterfaceError> {
    let model = &sorted.model;
    let vrs = value_references(sorted);
    let constant_value = |e: &Option<crate::expr::Expr>| e.as_ref().and_then(|e| e.constant());
    let mut units: Vec<rt::Unit> = Vec::new();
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
                        if !units.iter().any(|x| x.name == u) {
                            units.push(rt::Unit { name: leak(u.clone()), exponents: si.exponents, factor: si.factor, offset: 0.0, display_units: &[] });
                        }
                        Some(leak(u.clone()))
                    }
                    _ => None,
                };
                rt::Type::Real {
                    unit,
                    display_unit: None,
                    min: v.min,
                    max: v.max,
                    nominal: v.nominal,
                    derivative_of: v.derivative_of.map(|x| vrs[x]),
                }
            }
            Type::Integer => rt::Type::Integer { min: v.min.map(|x| x as i32), max: v.max.map(|x| x as i32) },
            Type::Boolean => rt::Type::Boolean,
        };
        variables.push(rt::Variable {
            name: leak(v.name.clone()),
            value_reference: vrs[i],
            description: leak(v.description.clone()),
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
    let info = ModelInfo {
        model_name: leak(model.name.clone()),
        model_identifier: leak(model.name.replace('.', "_")),
        guid: leak(guid),
        description: leak(model.description.clone()),
        author: "",
        version: env!("CARGO_PKG_VERSION"),
        variables: Box::leak(variables.into_boxed_slice()),
        units: Box::leak(units.into_boxed_slice()),
        default_experiment: DefaultExperiment {
            start_time,
            stop_time,
            tolerance: e.tolerance.unwrap_or(1e-6),
            step_size: e.interval.unwrap_or((stop_time - start_time) / 500.0),
        },
        states: Box::leak(sorted.states.iter().map(|&x| vrs[x]).collect::<Vec<_>>().into_boxed_slice()),
        dependencies: dependencies(sorted, &vrs),
        event_indicators: 0,
    };
    Ok(Box::leak(Box::new(info)))
}

/// The inputs and states each output and derivative depends on, from the incidence of the
/// sorted blocks: a state or an input depends on itself, a block's unknowns on everything its
/// equations use, transitively.
fn dependencies(sorted: &SortedModel, vrs: &[u32]) -> &'static [rt::Dependency] {
    use std::collections::BTreeSet;
    let model = &sorted.model;
    let mut on: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); model.variables.len()];
    for (i, v) in model.variables.iter().enumerate() {
        if sorted.states.contains(&i) || (v.causality == Causality::Input && v.ty == Type::Real) {
            on[i].insert(i);
        }
    }
    for block in &sorted.blocks {
        let (unknowns, expressions): (Vec<usize>, Vec<&crate::expr::Expr>) = match block {
            crate::analysis::Solution::Explicit { variable, value } => (vec![*variable], vec![value]),
            crate::analysis::Solution::Linear { unknowns, matrix, rhs } => (unknowns.clone(), matrix.iter().flatten().chain(rhs.iter()).collect()),
            crate::analysis::Solution::Nonlinear { unknowns, residuals, .. } => (unknowns.clone(), residuals.iter().collect()),
        };
        let mut set = BTreeSet::new();
        for e in expressions {
            for w in e.variables() {
                if !unknowns.contains(&w) {
                    set.extend(on[w].iter().copied());
                }
            }
        }
        for u in unknowns {
            on[u] = set.clone();
        }
    }
    let listed = model.variables.iter().enumerate().filter(|(_, v)| v.ty == Type::Real && (v.causality == Causality::Output || v.derivative_of.is_some()));
    let entries: Vec<rt::Dependency> = listed
        .map(|(i, _)| rt::Dependency {
            unknown: vrs[i],
            on: Box::leak(on[i].iter().map(|&w| vrs[w]).collect::<Vec<_>>().into_boxed_slice()),
        })
        .collect();
    Box::leak(entries.into_boxed_slice())
}

fn variability_of(v: Variability) -> rt::Variability {
    match v {
        Variability::Constant => rt::Variability::Constant,
        Variability::Parameter => rt::Variability::Fixed,
        Variability::Discrete => rt::Variability::Discrete,
        Variability::Continuous => rt::Variability::Continuous,
    }
}
