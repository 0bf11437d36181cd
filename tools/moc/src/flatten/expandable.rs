//! Expandable connectors (Modelica specification, section 9.1.3): a connector whose elements
//! are the ones connections add. `connect(m.y, bus.speed)` adds `speed` to `bus`, with the
//! variables (names, types, `flow`, causality) of `m.y`; `connect(bus1, bus2)` of two
//! expandable connectors gives each the elements of the other, connected element by element.
//! An element declared in an expandable connector is only potentially present: it exists
//! when a connection adds it (then with the connected side's type).

use std::collections::BTreeMap;

use super::{err, origin, Flattener};
use crate::flat::Variable;
use crate::syntax::ast::{self, Ident, Name};
use crate::syntax::Diagnostic;

impl<'a> Flattener<'a> {
    /// The expandable connector whose element `path` (a full name) is, if it is one: the
    /// connector's full name.
    pub(super) fn expandable_of(&self, path: &str) -> Option<String> {
        let (parent, _) = path.rsplit_once('.')?;
        self.expandables.contains(parent).then(|| parent.to_owned())
    }

    /// Adds the element `element` (a full name) to its expandable connector, with the
    /// variables of the connector or signal `like` (a full name), unless it is there already.
    pub(super) fn augment(&mut self, element: &str, like: &str, span: ast::Span) -> Result<(), Diagnostic> {
        if self.connectors.contains(element) {
            return Ok(());
        }
        let template = self.connector_variables(like);
        if template.is_empty() {
            return Err(err(format!("connect() adds `{element}` to an expandable connector with the variables of `{like}`, which has none"), span));
        }
        for (relative, i) in template {
            let name = if relative.is_empty() { element.to_owned() } else { format!("{element}.{relative}") };
            let model = &self.variables[i];
            let mut v = Variable::new(name.clone(), model.ty, model.variability, crate::flat::Causality::Local, origin(span));
            v.unit = model.unit.clone();
            v.quantity = model.quantity.clone();
            let k = self.variables.len();
            self.variables.push(v);
            self.index.insert(name, k);
            if self.flow_variables.contains(&i) {
                self.flow_variables.insert(k);
            }
            if let Some(&c) = self.declared_causality.get(&i) {
                self.declared_causality.insert(k, c);
            }
            self.augmented.insert(k);
        }
        if let Some(dims) = self.arrays.get(like).cloned() {
            self.arrays.insert(element.to_owned(), dims);
        }
        self.connectors.insert(element.to_owned());
        Ok(())
    }

    /// Every element added from inputs is connected to something that gives it a value.
    pub(super) fn check_sources(&self) -> Result<(), Diagnostic> {
        for (element, span) in &self.needs_source {
            let uses = self.connections.iter().filter(|(a, b, _)| a.0.starts_with(element.as_str()) || b.0.starts_with(element.as_str())).count();
            if uses < 2 {
                return Err(err(format!("`{element}` is added to its expandable connector by an input only: nothing gives it a value (Modelica specification, section 9.1.3)"), *span));
            }
        }
        Ok(())
    }

    /// The elements of the expandable connector `path`: their names and full names.
    fn elements_of(&self, path: &str) -> BTreeMap<String, String> {
        let inner = format!("{path}.");
        self.connectors
            .iter()
            .filter_map(|c| c.strip_prefix(&inner).filter(|rest| !rest.contains('.')).map(|rest| (rest.to_owned(), c.clone())))
            .collect()
    }

    /// `connect(a, b)` of expandable connectors, once every element is added: each group of
    /// connected expandable connectors gets the union of their elements, joined element by
    /// element.
    pub(super) fn join_expandables(&mut self) -> Result<(), Diagnostic> {
        let links = std::mem::take(&mut self.expandable_links);
        for (a, b, _) in &links {
            self.joined.insert((a.clone(), b.clone()));
        }
        // Union–find over the connectors' names, to a fixed point: an element added to one
        // reaches all of its group.
        let mut groups: Vec<Vec<String>> = Vec::new();
        for (a, b, _) in &links {
            let ga = groups.iter().position(|g| g.contains(a));
            let gb = groups.iter().position(|g| g.contains(b));
            match (ga, gb) {
                (Some(x), Some(y)) if x != y => {
                    let merged = groups.remove(x.max(y));
                    groups[x.min(y)].extend(merged);
                }
                (Some(_), Some(_)) => {}
                (Some(x), None) => groups[x].push(b.clone()),
                (None, Some(y)) => groups[y].push(a.clone()),
                (None, None) => groups.push(vec![a.clone(), b.clone()]),
            }
        }
        for (group, span) in groups.iter().zip(links.iter().map(|l| l.2)) {
            let mut all: BTreeMap<String, String> = BTreeMap::new();
            for member in group {
                for (name, full) in self.elements_of(member) {
                    all.entry(name).or_insert(full);
                }
            }
            for member in group {
                for (name, model) in &all {
                    let element = format!("{member}.{name}");
                    if element != *model {
                        self.augment(&element, model, span)?;
                        // An element of an array: the array's dimensions too.
                        if let (Some((base, _)), Some((model_base, _))) = (element.split_once('['), model.split_once('[')) {
                            if let Some(dims) = self.arrays.get(model_base).cloned() {
                                self.arrays.insert(base.to_owned(), dims);
                            }
                        }
                        let name_of = |path: &str| Name { parts: path.split('.').map(|p| Ident { text: p.to_owned(), span }).collect(), span };
                        self.connect(&name_of(model), &name_of(&element), span, "")?;
                    }
                }
            }
        }
        Ok(())
    }
}
