//! The Modelica rules a class definition must keep on its own, checked on the syntax tree of
//! every class of the file before anything is flattened (the rules that need the instance tree —
//! partial classes instantiated, prefixes on a component of a model type, base-class kinds,
//! protected access — are checked where the flattener meets them, `flatten.rs`).
//!
//! Each violation is an error at the offending name with the rule's section of the Modelica
//! Language Specification (the numbering of the Modelica Association's compliance suite;
//! docs/language.md lists them):
//!
//! - §4.8: the predefined types' names (`Real`, `Integer`, `Boolean`, `String`) are reserved:
//!   no class or component may be named so;
//! - §4.6 (record, connector): a record or connector has no equations or algorithms and no
//!   protected section, a record no `input`/`output` components;
//! - §4.2: one name declares one element of a class (a component and a class of one name
//!   included);
//! - §4.9.5: an enumeration's literals are distinct and none is named like an attribute of
//!   its type (`quantity`, `min`, `max`, `start`, `fixed`).

use std::collections::HashSet;

use crate::syntax::ast::{ClassBody, ClassDef, ClassKind, Element, Ident, StoredDefinition, Visibility};
use crate::syntax::Diagnostic;

/// The names of the predefined types (§4.8).
/// (`StateSelect` and `ExternalObject` are not reserved since Modelica 3.4.)
pub const RESERVED: &[&str] = &["Real", "Integer", "Boolean", "String"];

/// Checks every class of `definition`.
pub fn check(definition: &StoredDefinition) -> Result<(), Diagnostic> {
    definition.classes.iter().try_for_each(class)
}

fn reserved(name: &Ident, what: &str) -> Result<(), Diagnostic> {
    if RESERVED.contains(&name.text.as_str()) {
        return Err(Diagnostic::error(
            format!("`{}` names a predefined type and cannot be the name of a {what} (Modelica specification, section 4.8)", name.text),
            name.span,
        ));
    }
    Ok(())
}

fn class(c: &ClassDef) -> Result<(), Diagnostic> {
    reserved(&c.name, "class")?;
    if let ClassBody::Enumeration { literals, .. } = &c.body {
        return enumeration(literals);
    }
    let ClassBody::Long { elements, equations, initial_equations, algorithms, initial_algorithms, .. } = &c.body else {
        return Ok(());
    };
    if matches!(c.kind, ClassKind::Record | ClassKind::Connector) {
        let kind = c.kind.keyword();
        let section = |what: &str, span| Err(Diagnostic::error(format!("a {kind} has no {what} (Modelica specification, section 4.6: a {kind}'s components are its only content)"), span));
        if let Some(e) = equations.first() {
            return section("equation section", e.span());
        }
        if let Some(e) = initial_equations.first() {
            return section("initial equation section", e.span());
        }
        if let Some(a) = algorithms.first() {
            return section("algorithm section", a.span);
        }
        if let Some(a) = initial_algorithms.first() {
            return section("initial algorithm section", a.span);
        }
    }
    let mut declared: HashSet<&str> = HashSet::new();
    for element in elements {
        let (name, visibility, kind) = match element {
            Element::Import { .. } => continue,
            Element::Component(d) => {
                reserved(&d.name, "component")?;
                if c.kind == ClassKind::Record {
                    if d.prefixes.flow {
                        return Err(Diagnostic::error(format!("the record component `{}` cannot be flow (Modelica specification, section 4.6: flow belongs to connectors)", d.name.text), d.name.span));
                    }
                    if let Some(causality) = d.prefixes.causality {
                        return Err(Diagnostic::error(
                            format!("the record component `{}` cannot be {} (Modelica specification, section 4.6: no input or output in a record)", d.name.text, format!("{causality:?}").to_lowercase()),
                            d.name.span,
                        ));
                    }
                }
                (&d.name, d.prefixes.visibility, "component")
            }
            Element::Class(inner) => {
                class(inner)?;
                (&inner.name, inner.visibility, "class")
            }
            Element::Extends { visibility, base, .. } => {
                if matches!(c.kind, ClassKind::Record | ClassKind::Connector) && *visibility == Visibility::Protected {
                    return Err(Diagnostic::error(format!("a {} has no protected section (Modelica specification, section 4.6)", c.kind.keyword()), base.span));
                }
                continue;
            }
        };
        if matches!(c.kind, ClassKind::Record | ClassKind::Connector) && visibility == Visibility::Protected {
            let class_kind = c.kind.keyword();
            return Err(Diagnostic::error(format!("the {class_kind} {kind} `{}` is protected, but a {class_kind} has no protected section (Modelica specification, section 4.6)", name.text), name.span));
        }
        if !declared.insert(name.text.as_str()) {
            return Err(Diagnostic::error(
                format!("`{}` is declared twice in `{}`: one name declares one element of a class (Modelica specification, section 4.2)", name.text, c.name.text),
                name.span,
            ));
        }
    }
    Ok(())
}

/// The literals of an enumeration type (§4.9.5).
fn enumeration(literals: &[(Ident, Option<String>)]) -> Result<(), Diagnostic> {
    let mut seen = HashSet::new();
    for (literal, _) in literals {
        if ["quantity", "min", "max", "start", "fixed"].contains(&literal.text.as_str()) {
            return Err(Diagnostic::error(format!("`{}` names an attribute of the enumeration type and cannot be one of its literals (Modelica specification, section 4.9.5)", literal.text), literal.span));
        }
        if !seen.insert(literal.text.as_str()) {
            return Err(Diagnostic::error(format!("the enumeration has two literals `{}` (Modelica specification, section 4.9.5)", literal.text), literal.span));
        }
    }
    Ok(())
}
