//! Rules on everything before `ModelVariables`: the root attributes, the
//! interface elements, unit and type definitions, log categories, the
//! default experiment and vendor annotations.

use std::collections::HashSet;

use super::{Report, Rule, Subject};
use crate::model::ModelDescription;
use crate::types::{SimpleType, SimpleTypeKind};

pub(super) fn check(md: &ModelDescription, report: &mut Report) {
    root(md, report);
    interfaces(md, report);
    units(md, report);
    types(md, report);
    categories_and_tools(md, report);
    experiment(md, report);
}

fn root(md: &ModelDescription, report: &mut Report) {
    if md.fmi_version != "2.0" {
        report.add(
            Rule::FmiVersion,
            Subject::Model,
            format!("fmiVersion is \"{}\" instead of \"2.0\"", md.fmi_version),
        );
    }
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c == '_' || c.is_ascii_alphabetic())
        && chars.all(|c| c == '_' || c.is_ascii_alphanumeric())
}

fn interfaces(md: &ModelDescription, report: &mut Report) {
    if md.model_exchange.is_none() && md.co_simulation.is_none() {
        report.add(
            Rule::NoInterface,
            Subject::Model,
            "neither ModelExchange nor CoSimulation is present, so the FMU type is unknown",
        );
    }
    let mut interfaces = Vec::new();
    if let Some(me) = &md.model_exchange {
        interfaces.push((
            Subject::ModelExchange,
            &me.model_identifier,
            me.can_get_and_set_fmu_state(),
            me.can_serialize_fmu_state(),
        ));
    }
    if let Some(cs) = &md.co_simulation {
        interfaces.push((
            Subject::CoSimulation,
            &cs.model_identifier,
            cs.can_get_and_set_fmu_state(),
            cs.can_serialize_fmu_state(),
        ));
    }
    for (subject, identifier, can_get_and_set, can_serialize) in interfaces {
        if !is_c_identifier(identifier) {
            let message = if identifier.is_empty() {
                "modelIdentifier is empty".to_owned()
            } else {
                format!("modelIdentifier \"{identifier}\" is not a C identifier")
            };
            report.add(Rule::ModelIdentifier, subject.clone(), message);
        }
        if can_serialize && !can_get_and_set {
            report.add(
                Rule::FmuStateFlags,
                subject,
                "canSerializeFMUstate is true but canGetAndSetFMUstate is not",
            );
        }
    }
}

fn non_finite(report: &mut Report, subject: &Subject, values: &[(&str, Option<f64>)]) {
    for (attribute, value) in values {
        if let Some(v) = value {
            if !v.is_finite() {
                report.add(
                    Rule::NonFiniteNumber,
                    subject.clone(),
                    format!("{attribute} is {v}, but NaN and infinite values are not allowed"),
                );
            }
        }
    }
}

fn units(md: &ModelDescription, report: &mut Report) {
    let mut seen = HashSet::new();
    for unit in &md.unit_definitions {
        let subject = Subject::Unit {
            name: unit.name.clone(),
        };
        if !seen.insert(unit.name.as_str()) {
            report.add(Rule::DuplicateUnit, subject.clone(), "is defined more than once");
        }
        if let Some(base) = &unit.base_unit {
            non_finite(
                report,
                &subject,
                &[("BaseUnit factor", base.factor), ("BaseUnit offset", base.offset)],
            );
        }
        let mut display_names = HashSet::new();
        for display in &unit.display_units {
            if !display_names.insert(display.name.as_str()) {
                report.add(
                    Rule::DuplicateDisplayUnit,
                    subject.clone(),
                    format!("has more than one DisplayUnit named \"{}\"", display.name),
                );
            }
            non_finite(
                report,
                &subject,
                &[
                    ("DisplayUnit factor", display.factor),
                    ("DisplayUnit offset", display.offset),
                ],
            );
        }
    }
}

fn types(md: &ModelDescription, report: &mut Report) {
    let variable_names: HashSet<&str> = md.model_variables.iter().map(|v| v.name.as_str()).collect();
    let mut seen = HashSet::new();
    for t in &md.type_definitions {
        let subject = Subject::SimpleType { name: t.name.clone() };
        if !seen.insert(t.name.as_str()) {
            report.add(Rule::DuplicateType, subject.clone(), "is defined more than once");
        }
        if variable_names.contains(t.name.as_str()) {
            report.add(
                Rule::TypeNameClash,
                subject.clone(),
                "has the same name as a variable",
            );
        }
        type_attributes(md, t, &subject, report);
    }
}

fn type_attributes(md: &ModelDescription, t: &SimpleType, subject: &Subject, report: &mut Report) {
    match &t.kind {
        SimpleTypeKind::Real(real) => {
            non_finite(
                report,
                subject,
                &[("min", real.min), ("max", real.max), ("nominal", real.nominal)],
            );
            if let (Some(min), Some(max)) = (real.min, real.max) {
                if min > max {
                    report.add(Rule::MinAboveMax, subject.clone(), format!("min {min} is greater than max {max}"));
                }
            }
            match (&real.unit, &real.display_unit) {
                (None, Some(display)) => report.add(
                    Rule::DisplayUnitWithoutUnit,
                    subject.clone(),
                    format!("has displayUnit \"{display}\" but no unit"),
                ),
                (Some(unit), display) => match md.unit(unit) {
                    None => report.add(
                        Rule::UndefinedUnit,
                        subject.clone(),
                        format!("has unit \"{unit}\", which UnitDefinitions does not define"),
                    ),
                    Some(defined) => {
                        if let Some(display) = display {
                            if defined.display_unit(display).is_none() {
                                report.add(
                                    Rule::UndefinedDisplayUnit,
                                    subject.clone(),
                                    format!("has displayUnit \"{display}\", which unit \"{unit}\" does not define"),
                                );
                            }
                        }
                    }
                },
                (None, None) => {}
            }
        }
        SimpleTypeKind::Integer(int) => {
            if let (Some(min), Some(max)) = (int.min, int.max) {
                if min > max {
                    report.add(Rule::MinAboveMax, subject.clone(), format!("min {min} is greater than max {max}"));
                }
            }
        }
        SimpleTypeKind::Enumeration(enumeration) => {
            if enumeration.items.is_empty() {
                report.add(Rule::EmptyEnumeration, subject.clone(), "has no Item");
            }
            let mut names = HashSet::new();
            let mut values = HashSet::new();
            for item in &enumeration.items {
                if !names.insert(item.name.as_str()) {
                    report.add(
                        Rule::DuplicateItem,
                        subject.clone(),
                        format!("has more than one Item named \"{}\"", item.name),
                    );
                }
                if !values.insert(item.value) {
                    report.add(
                        Rule::DuplicateItem,
                        subject.clone(),
                        format!("has more than one Item with value {}", item.value),
                    );
                }
            }
        }
        SimpleTypeKind::Boolean | SimpleTypeKind::String => {}
    }
}

fn categories_and_tools(md: &ModelDescription, report: &mut Report) {
    let mut seen = HashSet::new();
    for category in &md.log_categories {
        if !seen.insert(category.name.as_str()) {
            report.add(
                Rule::DuplicateCategory,
                Subject::Category {
                    name: category.name.clone(),
                },
                "is listed more than once",
            );
        }
    }
    let mut seen = HashSet::new();
    for tool in &md.vendor_annotations {
        if !seen.insert(tool.name.as_str()) {
            report.add(
                Rule::DuplicateTool,
                Subject::VendorAnnotation {
                    tool: tool.name.clone(),
                },
                "appears more than once in VendorAnnotations",
            );
        }
    }
}

fn experiment(md: &ModelDescription, report: &mut Report) {
    let Some(experiment) = &md.default_experiment else {
        return;
    };
    let subject = Subject::DefaultExperiment;
    non_finite(
        report,
        &subject,
        &[
            ("startTime", experiment.start_time),
            ("stopTime", experiment.stop_time),
            ("tolerance", experiment.tolerance),
            ("stepSize", experiment.step_size),
        ],
    );
    if let (Some(start), Some(stop)) = (experiment.start_time, experiment.stop_time) {
        if stop <= start {
            report.add(
                Rule::ExperimentInterval,
                subject.clone(),
                format!("stopTime {stop} is not after startTime {start}"),
            );
        }
    }
    if let Some(tolerance) = experiment.tolerance {
        if tolerance <= 0.0 {
            report.add(
                Rule::ExperimentTolerance,
                subject.clone(),
                format!("tolerance {tolerance} is not positive"),
            );
        }
    }
    if let Some(step) = experiment.step_size {
        if step <= 0.0 {
            report.add(
                Rule::ExperimentStepSize,
                subject,
                format!("stepSize {step} is not positive"),
            );
        }
    }
}
