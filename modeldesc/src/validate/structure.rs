//! Rules on `ModelStructure`: valid indices, the exact contents of
//! `Outputs`, `Derivatives` and `InitialUnknowns` (FMI 2.0, section 2.2.8),
//! and the form and meaning of `dependencies`/`dependenciesKind`.

use std::collections::{BTreeMap, HashSet};

use super::{is_real, Facts, Report, Rule, Subject, UnknownList};
use crate::model::ModelDescription;
use crate::structure::{DependencyKind, Unknown};
use crate::variables::{Causality, Initial, Variability};

pub(super) fn check(md: &ModelDescription, facts: &Facts, report: &mut Report) {
    let structure = &md.model_structure;
    for (list, unknowns) in [
        (UnknownList::Outputs, &structure.outputs),
        (UnknownList::Derivatives, &structure.derivatives),
        (UnknownList::InitialUnknowns, &structure.initial_unknowns),
    ] {
        for (i, unknown) in unknowns.iter().enumerate() {
            entry(md, facts, list, i + 1, unknown, report);
        }
    }
    outputs(md, report);
    derivatives(md, report);
    initial_unknowns(md, report);
}

fn subject(md: &ModelDescription, list: UnknownList, position: usize, index: usize) -> Subject {
    Subject::Unknown {
        list,
        position,
        variable: md.variable(index).map(|v| (index, v.name.clone())),
    }
}

/// Checks on one `Unknown` by itself.
fn entry(
    md: &ModelDescription,
    facts: &Facts,
    list: UnknownList,
    position: usize,
    unknown: &Unknown,
    report: &mut Report,
) {
    let at = || subject(md, list, position, unknown.index);
    let Some(variable) = md.variable(unknown.index) else {
        report.add(
            Rule::UnknownIndex,
            at(),
            format!(
                "has index {}, but there are {} variables",
                unknown.index,
                md.model_variables.len()
            ),
        );
        return;
    };

    if let Some(dependencies) = &unknown.dependencies {
        for &d in dependencies {
            match md.variable(d) {
                None => report.add(
                    Rule::UnknownIndex,
                    at(),
                    format!("depends on index {d}, which is not the index of a variable"),
                ),
                Some(known) if !is_known(md, facts, list, d) => report.add(
                    Rule::DependencyNotKnown,
                    at(),
                    format!(
                        "depends on variable {d} \"{}\", which is not a known {}",
                        known.name,
                        if list == UnknownList::InitialUnknowns {
                            "during initialization (an input, a variable with initial=\"exact\" or the independent variable)"
                        } else {
                            "(an input, a continuous state or the independent variable)"
                        }
                    ),
                ),
                Some(_) => {}
            }
        }
        if dependencies.windows(2).any(|w| w[0] >= w[1]) {
            report.add(
                Rule::DependenciesOrder,
                at(),
                "lists dependencies that are not in strictly ascending order",
            );
        }
    }

    let Some(kinds) = &unknown.dependencies_kind else { return };
    match &unknown.dependencies {
        None => report.add(
            Rule::DependenciesKind,
            at(),
            "has dependenciesKind but no dependencies",
        ),
        Some(dependencies) if dependencies.len() != kinds.len() => report.add(
            Rule::DependenciesKind,
            at(),
            format!(
                "has {} dependencies but {} dependenciesKind entries",
                dependencies.len(),
                kinds.len()
            ),
        ),
        Some(_) => {}
    }
    if list == UnknownList::InitialUnknowns {
        if let Some(kind) = kinds.iter().find(|k| {
            matches!(k, DependencyKind::Fixed | DependencyKind::Tunable | DependencyKind::Discrete)
        }) {
            report.add(
                Rule::DependencyKindValue,
                at(),
                format!("uses dependency kind \"{kind}\", which InitialUnknowns does not allow"),
            );
        }
    }
    if !is_real(variable) {
        if let Some(kind) = kinds.iter().find(|k| **k != DependencyKind::Dependent) {
            report.add(
                Rule::DependencyKindValue,
                at(),
                format!(
                    "uses dependency kind \"{kind}\" for a {} unknown; only Real unknowns may use kinds other than \"dependent\"",
                    variable.kind.type_name()
                ),
            );
        }
    }
}

/// Whether the variable at `index` is a known for the unknowns of `list`.
fn is_known(md: &ModelDescription, facts: &Facts, list: UnknownList, index: usize) -> bool {
    let Some(v) = md.variable(index) else { return false };
    match v.causality() {
        Causality::Input | Causality::Independent => true,
        _ if list == UnknownList::InitialUnknowns => v.initial() == Some(Initial::Exact),
        _ => facts.is_state(index),
    }
}

fn outputs(md: &ModelDescription, report: &mut Report) {
    let list = UnknownList::Outputs;
    let mut listed = HashSet::new();
    for (i, unknown) in md.model_structure.outputs.iter().enumerate() {
        let Some(v) = md.variable(unknown.index) else { continue };
        let at = || subject(md, list, i + 1, unknown.index);
        if v.causality() != Causality::Output {
            report.add(
                Rule::Outputs,
                at(),
                format!("is listed in Outputs but has causality=\"{}\"", v.causality()),
            );
        }
        if !listed.insert(unknown.index) {
            report.add(Rule::Outputs, at(), "is listed in Outputs more than once");
        }
    }
    for (i, v) in md.model_variables.iter().enumerate() {
        if v.causality() == Causality::Output && !listed.contains(&(i + 1)) {
            report.variable(
                Rule::Outputs,
                i + 1,
                v,
                "has causality=\"output\" but is not listed in ModelStructure/Outputs",
            );
        }
    }
}

fn derivatives(md: &ModelDescription, report: &mut Report) {
    let list = UnknownList::Derivatives;
    let mut listed = HashSet::new();
    for (i, unknown) in md.model_structure.derivatives.iter().enumerate() {
        let Some(v) = md.variable(unknown.index) else { continue };
        let at = || subject(md, list, i + 1, unknown.index);
        match v.as_real() {
            None => report.add(
                Rule::Derivatives,
                at(),
                format!("is listed in Derivatives but is {}, not Real", v.kind.type_name()),
            ),
            Some(real) if real.derivative.is_none() => report.add(
                Rule::Derivatives,
                at(),
                "is listed in Derivatives but has no derivative attribute",
            ),
            Some(_) if v.variability() != Variability::Continuous => report.add(
                Rule::Derivatives,
                at(),
                format!(
                    "is listed in Derivatives but has variability=\"{}\"",
                    v.variability()
                ),
            ),
            Some(_) => {}
        }
        if !listed.insert(unknown.index) {
            report.add(Rule::Derivatives, at(), "is listed in Derivatives more than once");
        }
    }
}

/// The variables that must be initial unknowns, each with the reason.
fn expected_initial_unknowns(md: &ModelDescription) -> BTreeMap<usize, &'static str> {
    let calculated = |i: usize| {
        md.variable(i)
            .is_some_and(|v| matches!(v.initial(), Some(Initial::Approx | Initial::Calculated)))
    };
    let mut expected = BTreeMap::new();
    for (i, v) in md.model_variables.iter().enumerate() {
        let index = i + 1;
        match v.causality() {
            Causality::Output if calculated(index) => {
                expected.insert(index, "it is an output with initial approx or calculated");
            }
            Causality::CalculatedParameter => {
                expected.insert(index, "it is a calculated parameter");
            }
            _ => {}
        }
    }
    for unknown in &md.model_structure.derivatives {
        let Some(real) = md.variable(unknown.index).and_then(|v| v.as_real()) else { continue };
        if calculated(unknown.index) {
            expected
                .entry(unknown.index)
                .or_insert("it is a state derivative with initial approx or calculated");
        }
        if let Some(state) = real.derivative.filter(|&s| calculated(s)) {
            expected
                .entry(state)
                .or_insert("it is a continuous state with initial approx or calculated");
        }
    }
    expected
}

fn initial_unknowns(md: &ModelDescription, report: &mut Report) {
    let list = UnknownList::InitialUnknowns;
    let expected = expected_initial_unknowns(md);
    let unknowns = &md.model_structure.initial_unknowns;
    let mut listed = HashSet::new();
    for (i, unknown) in unknowns.iter().enumerate() {
        let at = || subject(md, list, i + 1, unknown.index);
        if i > 0 && unknown.index <= unknowns[i - 1].index {
            report.add(
                Rule::InitialUnknownsOrder,
                at(),
                format!(
                    "has index {} after index {}; the list must be in strictly ascending index order",
                    unknown.index,
                    unknowns[i - 1].index
                ),
            );
        }
        listed.insert(unknown.index);
        if md.variable(unknown.index).is_some() && !expected.contains_key(&unknown.index) {
            report.add(
                Rule::InitialUnknowns,
                at(),
                "is listed in InitialUnknowns but is not an output, calculated parameter, state or state derivative with initial approx or calculated",
            );
        }
    }
    for (&index, reason) in &expected {
        if !listed.contains(&index) {
            if let Some(v) = md.variable(index) {
                report.variable(
                    Rule::InitialUnknowns,
                    index,
                    v,
                    format!("is missing from ModelStructure/InitialUnknowns, where it belongs because {reason}"),
                );
            }
        }
    }
}
