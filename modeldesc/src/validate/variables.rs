//! Rules on single `ScalarVariable`s (and on names across all of them):
//! naming, causality/variability/initial, start values, the independent
//! variable, declared types, units, min/max, `derivative`, `reinit` and
//! `canHandleMultipleSetPerTimeInstant`.

use std::collections::HashMap;

use super::names::is_structured_name;
use super::{is_real, Facts, Report, Rule};
use crate::model::{ModelDescription, VariableNamingConvention};
use crate::types::SimpleTypeKind;
use crate::variables::{
    allowed_initials, is_allowed_combination, Causality, Initial, ScalarVariable, Variability,
    VariableKind,
};

pub(super) fn check(md: &ModelDescription, facts: &Facts, report: &mut Report) {
    names(md, report);
    let mut independent_seen = false;
    for (i, v) in md.model_variables.iter().enumerate() {
        let index = i + 1;
        kinds(v, index, report);
        start(v, index, report);
        if v.causality() == Causality::Independent {
            if independent_seen {
                report.variable(
                    Rule::MultipleIndependent,
                    index,
                    v,
                    "is a second variable with causality=\"independent\"",
                );
            }
            independent_seen = true;
            if !is_real(v) {
                report.variable(
                    Rule::IndependentNotReal,
                    index,
                    v,
                    format!("has causality=\"independent\" but is {}", v.kind.type_name()),
                );
            }
        }
        declared_type(v, index, facts, report);
        units(md, v, index, facts, report);
        ranges(v, index, facts, report);
        real_attributes(md, v, index, facts, report);
    }
}

fn names(md: &ModelDescription, report: &mut Report) {
    let convention = md.variable_naming_convention();
    let mut first_use: HashMap<&str, usize> = HashMap::new();
    for (i, v) in md.model_variables.iter().enumerate() {
        let index = i + 1;
        if v.name.is_empty() {
            report.variable(Rule::EmptyName, index, v, "has an empty name");
            continue;
        }
        if let Some(first) = first_use.get(v.name.as_str()) {
            report.variable(
                Rule::DuplicateName,
                index,
                v,
                format!("has the same name as variable {first}"),
            );
        } else {
            first_use.insert(&v.name, index);
        }
        match convention {
            VariableNamingConvention::Flat => {
                for (c, what) in [('\r', "a carriage return"), ('\n', "a line feed"), ('\t', "a tab")] {
                    if v.name.contains(c) {
                        report.variable(
                            Rule::FlatName,
                            index,
                            v,
                            format!("has a name containing {what}"),
                        );
                    }
                }
            }
            VariableNamingConvention::Structured => {
                if !is_structured_name(&v.name) {
                    report.variable(
                        Rule::StructuredName,
                        index,
                        v,
                        "has a name that is not a legal structured name",
                    );
                }
            }
        }
    }
}

/// Variability, causality and initial.
fn kinds(v: &ScalarVariable, index: usize, report: &mut Report) {
    let (causality, variability) = (v.causality(), v.variability());
    if variability == Variability::Continuous && !is_real(v) {
        let how = if v.variability.is_none() { " (the default)" } else { "" };
        report.variable(
            Rule::ContinuousNonReal,
            index,
            v,
            format!("is {} but has variability \"continuous\"{how}", v.kind.type_name()),
        );
    }
    if !is_allowed_combination(causality, variability) {
        report.variable(
            Rule::CausalityVariability,
            index,
            v,
            format!("has causality=\"{causality}\" with variability=\"{variability}\", which is not allowed"),
        );
        return;
    }
    if let Some(initial) = v.initial {
        let allowed = allowed_initials(causality, variability);
        if allowed.is_empty() {
            report.variable(
                Rule::IllegalInitial,
                index,
                v,
                format!("has initial=\"{initial}\", but a variable with causality=\"{causality}\" must not have initial"),
            );
        } else if !allowed.contains(&initial) {
            let allowed: Vec<&str> = allowed.iter().map(Initial::as_str).collect();
            report.variable(
                Rule::IllegalInitial,
                index,
                v,
                format!(
                    "has initial=\"{initial}\", but causality=\"{causality}\" with variability=\"{variability}\" allows only {}",
                    allowed.join(", ")
                ),
            );
        }
    }
}

fn start(v: &ScalarVariable, index: usize, report: &mut Report) {
    let causality = v.causality();
    let has_start = v.has_start();
    if causality == Causality::Independent {
        if has_start {
            report.variable(
                Rule::StartForbidden,
                index,
                v,
                "has a start value, but the independent variable must not have one",
            );
        }
        return;
    }
    let initial = v.initial();
    let reason = match (causality, v.variability(), initial) {
        (Causality::Input, _, _) => Some("causality=\"input\"".to_owned()),
        (Causality::Parameter, _, _) => Some("causality=\"parameter\"".to_owned()),
        (_, Variability::Constant, _) => Some("variability=\"constant\"".to_owned()),
        (_, _, Some(i @ (Initial::Exact | Initial::Approx))) => Some(format!("initial=\"{i}\"")),
        _ => None,
    };
    if let Some(reason) = reason {
        if !has_start {
            report.variable(
                Rule::StartRequired,
                index,
                v,
                format!("has no start value, which {reason} requires"),
            );
        }
    } else if initial == Some(Initial::Calculated) && has_start {
        let how = if v.initial.is_none() { " (the default here)" } else { "" };
        report.variable(
            Rule::StartForbidden,
            index,
            v,
            format!("has a start value, but initial=\"calculated\"{how} forbids one"),
        );
    }
}

fn declared_type(v: &ScalarVariable, index: usize, facts: &Facts, report: &mut Report) {
    match v.declared_type() {
        None => {
            if matches!(v.kind, VariableKind::Enumeration(_)) {
                report.variable(
                    Rule::EnumerationWithoutType,
                    index,
                    v,
                    "is an Enumeration without declaredType, so it has no items",
                );
            }
        }
        Some(name) => match facts.declared_type(v) {
            None => report.variable(
                Rule::UndefinedDeclaredType,
                index,
                v,
                format!("has declaredType=\"{name}\", which TypeDefinitions does not define"),
            ),
            Some(t) => {
                if t.kind.type_name() != v.kind.type_name() {
                    report.variable(
                        Rule::DeclaredTypeMismatch,
                        index,
                        v,
                        format!(
                            "is {} but its declaredType \"{name}\" is {}",
                            v.kind.type_name(),
                            t.kind.type_name()
                        ),
                    );
                }
            }
        },
    }
}

fn units(md: &ModelDescription, v: &ScalarVariable, index: usize, facts: &Facts, report: &mut Report) {
    let Some(real) = v.as_real() else { return };
    if let Some(unit) = &real.unit {
        if facts.unit(unit).is_none() {
            report.variable(
                Rule::UndefinedUnit,
                index,
                v,
                format!("has unit \"{unit}\", which UnitDefinitions does not define"),
            );
            return;
        }
    }
    let Some(display) = &real.display_unit else { return };
    match facts.unit_of(v) {
        None => report.variable(
            Rule::DisplayUnitWithoutUnit,
            index,
            v,
            format!("has displayUnit \"{display}\" but no unit"),
        ),
        Some(unit) => {
            if let Some(defined) = md.unit(unit) {
                if defined.display_unit(display).is_none() {
                    report.variable(
                        Rule::UndefinedDisplayUnit,
                        index,
                        v,
                        format!("has displayUnit \"{display}\", which unit \"{unit}\" does not define"),
                    );
                }
            }
        }
    }
}

/// Non-finite numbers, min <= max and min <= start <= max, with min and
/// max inherited from the declared type where the variable has none.
fn ranges(v: &ScalarVariable, index: usize, facts: &Facts, report: &mut Report) {
    let declared = facts.declared_type(v).map(|t| &t.kind);
    let (own_bounds, min, max, start) = match &v.kind {
        VariableKind::Real(r) => {
            for (attribute, value) in [("min", r.min), ("max", r.max), ("nominal", r.nominal), ("start", r.start)] {
                if let Some(x) = value.filter(|x| !x.is_finite()) {
                    report.variable(
                        Rule::NonFiniteNumber,
                        index,
                        v,
                        format!("has {attribute}={x}, but NaN and infinite values are not allowed"),
                    );
                }
            }
            let (type_min, type_max) = match declared {
                Some(SimpleTypeKind::Real(t)) => (t.min, t.max),
                _ => (None, None),
            };
            (r.min.is_some() || r.max.is_some(), r.min.or(type_min), r.max.or(type_max), r.start)
        }
        VariableKind::Integer(int) => {
            let (type_min, type_max) = match declared {
                Some(SimpleTypeKind::Integer(t)) => (t.min, t.max),
                _ => (None, None),
            };
            let widen = |x: Option<i32>| x.map(f64::from);
            (
                int.min.is_some() || int.max.is_some(),
                widen(int.min.or(type_min)),
                widen(int.max.or(type_max)),
                widen(int.start),
            )
        }
        VariableKind::Enumeration(e) => (
            e.min.is_some() || e.max.is_some(),
            e.min.map(f64::from),
            e.max.map(f64::from),
            e.start.map(f64::from),
        ),
        VariableKind::Boolean(_) | VariableKind::String(_) => return,
    };
    if let (Some(lo), Some(hi)) = (min, max) {
        if lo > hi && own_bounds {
            report.variable(
                Rule::MinAboveMax,
                index,
                v,
                format!("has min {lo} greater than max {hi}"),
            );
        }
    }
    if let Some(s) = start {
        if min.is_some_and(|lo| s < lo) || max.is_some_and(|hi| s > hi) {
            let bound = |b: Option<f64>| b.map_or("none".to_owned(), |b| b.to_string());
            report.variable(
                Rule::StartOutOfRange,
                index,
                v,
                format!("has start {s} outside min {} and max {}", bound(min), bound(max)),
            );
        }
    }
}

/// `derivative`, `reinit` and `canHandleMultipleSetPerTimeInstant`, and
/// the causality of states.
fn real_attributes(md: &ModelDescription, v: &ScalarVariable, index: usize, facts: &Facts, report: &mut Report) {
    let model_exchange = md.model_exchange.is_some();
    if v.can_handle_multiple_set_per_time_instant.is_some() {
        if v.causality() != Causality::Input {
            report.variable(
                Rule::MultipleSetFlag,
                index,
                v,
                "has canHandleMultipleSetPerTimeInstant but is not an input",
            );
        } else if !model_exchange {
            report.variable(
                Rule::MultipleSetFlag,
                index,
                v,
                "has canHandleMultipleSetPerTimeInstant in an FMU without ModelExchange",
            );
        }
    }
    if facts.is_state(index) && !matches!(v.causality(), Causality::Local | Causality::Output) {
        report.variable(
            Rule::StateCausality,
            index,
            v,
            format!("is a continuous-time state but has causality=\"{}\"", v.causality()),
        );
    }
    let Some(real) = v.as_real() else { return };
    if let Some(target) = real.derivative {
        match md.variable(target) {
            None => report.variable(
                Rule::DerivativeIndex,
                index,
                v,
                format!(
                    "has derivative=\"{target}\", but there are only {} variables",
                    md.model_variables.len()
                ),
            ),
            Some(_) if target == index => report.variable(
                Rule::DerivativeTarget,
                index,
                v,
                "has a derivative attribute that refers to itself",
            ),
            Some(t) if !is_real(t) => report.variable(
                Rule::DerivativeTarget,
                index,
                v,
                format!(
                    "is the derivative of variable {target} \"{}\", which is {} rather than Real",
                    t.name,
                    t.kind.type_name()
                ),
            ),
            Some(_) => {}
        }
    }
    if real.reinit.is_some() {
        if !facts.is_state(index) {
            report.variable(
                Rule::Reinit,
                index,
                v,
                "has reinit but is not a continuous-time state",
            );
        } else if !model_exchange {
            report.variable(
                Rule::Reinit,
                index,
                v,
                "has reinit in an FMU without ModelExchange",
            );
        }
    }
}
