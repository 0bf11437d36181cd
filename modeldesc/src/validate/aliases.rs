//! Rules on alias sets: variables of the same base type (Real,
//! Integer/Enumeration, Boolean, String) that share a value reference and so
//! always have the same value (FMI 2.0, section 2.2.7, "valueReference").
//!
//! Sharing a value reference is allowed only if the FMU behaves exactly as
//! if the variables were separate; the standard spells that out as the
//! four rules checked here.

use std::collections::BTreeMap;

use super::{Facts, Report, Rule};
use crate::model::ModelDescription;
use crate::variables::{Causality, Initial, ScalarVariable, Variability, VariableKind};
use crate::xml::attr::format_f64;

pub(super) fn check(md: &ModelDescription, facts: &Facts, report: &mut Report) {
    let mut sets: BTreeMap<(&str, u32), Vec<usize>> = BTreeMap::new();
    for (i, v) in md.model_variables.iter().enumerate() {
        sets.entry((v.kind.base_type(), v.value_reference))
            .or_default()
            .push(i + 1);
    }
    for members in sets.values().filter(|m| m.len() > 1) {
        let set: Vec<(usize, &ScalarVariable)> = members
            .iter()
            .map(|&i| (i, &md.model_variables[i - 1]))
            .collect();
        settable(&set, report);
        starts(&set, report);
        units(&set, facts, report);
    }
}

/// Whether `fmi2SetXXX` may be called on the variable at some point.
fn is_settable(v: &ScalarVariable) -> bool {
    let variability = v.variability();
    let causality = v.causality();
    (variability != Variability::Constant
        && matches!(v.initial(), Some(Initial::Exact | Initial::Approx)))
        || causality == Causality::Input
        || (causality == Causality::Parameter && variability == Variability::Tunable)
}

fn describe(index: usize, v: &ScalarVariable) -> String {
    format!("variable {index} \"{}\"", v.name)
}

fn settable(set: &[(usize, &ScalarVariable)], report: &mut Report) {
    let mut first_settable: Option<(usize, &ScalarVariable)> = None;
    for &(index, v) in set {
        if !is_settable(v) {
            continue;
        }
        match first_settable {
            None => first_settable = Some((index, v)),
            Some((i, first)) => report.variable(
                Rule::AliasSettable,
                index,
                v,
                format!(
                    "can be set and shares value reference {} with {}, which can be set too",
                    v.value_reference,
                    describe(i, first)
                ),
            ),
        }
    }
    if let Some((i, first)) = first_settable {
        for &(index, v) in set {
            if v.causality() == Causality::Independent {
                report.variable(
                    Rule::AliasSettable,
                    index,
                    v,
                    format!(
                        "is the independent variable and shares value reference {} with {}, which can be set",
                        v.value_reference,
                        describe(i, first)
                    ),
                );
            }
        }
    }
}

/// The start value as text, for comparing start values of any type.
fn start_text(kind: &VariableKind) -> Option<String> {
    match kind {
        VariableKind::Real(r) => r.start.map(format_f64),
        VariableKind::Integer(i) => i.start.map(|s| s.to_string()),
        VariableKind::Enumeration(e) => e.start.map(|s| s.to_string()),
        VariableKind::Boolean(b) => b.start.map(|s| s.to_string()),
        VariableKind::String(s) => s.start.clone(),
    }
}

fn starts(set: &[(usize, &ScalarVariable)], report: &mut Report) {
    let is_constant = |v: &ScalarVariable| v.variability() == Variability::Constant;
    let variable_member = set.iter().find(|(_, v)| !is_constant(v));
    let first_constant = set.iter().find(|(_, v)| is_constant(v));

    if let (Some(&(vi, var)), Some(_)) = (variable_member, first_constant) {
        for &(index, v) in set.iter().filter(|(_, v)| is_constant(v)) {
            report.variable(
                Rule::AliasConstant,
                index,
                v,
                format!(
                    "is constant but shares value reference {} with {}, which is not",
                    v.value_reference,
                    describe(vi, var)
                ),
            );
        }
    } else if let Some(&(ci, constant)) = first_constant {
        let expected = start_text(&constant.kind);
        for &(index, v) in set.iter().filter(|&&(i, _)| i != ci) {
            if start_text(&v.kind) != expected {
                report.variable(
                    Rule::AliasConstant,
                    index,
                    v,
                    format!(
                        "is a constant alias of {} but has a different start value",
                        describe(ci, constant)
                    ),
                );
            }
        }
    }

    let mut first_with_start: Option<(usize, &ScalarVariable)> = None;
    for &(index, v) in set.iter().filter(|(_, v)| !is_constant(v) && v.has_start()) {
        match first_with_start {
            None => first_with_start = Some((index, v)),
            Some((i, first)) => report.variable(
                Rule::AliasStart,
                index,
                v,
                format!(
                    "has a start value, and so has its alias {} (value reference {})",
                    describe(i, first),
                    v.value_reference
                ),
            ),
        }
    }
}

fn units(set: &[(usize, &ScalarVariable)], facts: &Facts, report: &mut Report) {
    let Some(&(first_index, first)) = set.first() else { return };
    if first.as_real().is_none() {
        return;
    }
    let expected = facts.unit_of(first);
    for &(index, v) in &set[1..] {
        let unit = facts.unit_of(v);
        if unit != expected {
            let show = |u: Option<&str>| u.map_or("no unit".to_owned(), |u| format!("unit \"{u}\""));
            report.variable(
                Rule::AliasUnit,
                index,
                v,
                format!(
                    "has {} but its alias {} has {}",
                    show(unit),
                    describe(first_index, first),
                    show(expected)
                ),
            );
        }
    }
}
