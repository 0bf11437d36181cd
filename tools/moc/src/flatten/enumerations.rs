//! Enumeration types (Modelica specification, section 4.9.5): `type E = enumeration(a, b, c)`.
//! A value of an enumeration type is its literal's position (1 for the first) with the type
//! [`Ty::Enumeration`], so that it compares only with values of its own type and takes part in
//! no arithmetic; `Integer(e)` is the position. A variable of an enumeration type is an Integer
//! of the flat model with `min` and `max` the first and last positions. Enumeration types (and
//! `Boolean`) serve as array dimensions and for-loop ranges.

use super::{Flattener, Scoped, Ty, MAX_INSTANCE_DEPTH};
use crate::expr::Expr;
use crate::syntax::ast::{ClassBody, ClassDef, Name};

impl<'a> Flattener<'a> {
    /// The type of variable `i` as expressions see it.
    pub(super) fn ty_of(&self, i: usize) -> Ty {
        match self.enumeration_variables.get(&i) {
            Some(&k) => Ty::Enumeration(k),
            None => Ty::of(self.variables[i].ty),
        }
    }

    /// The index of the enumeration type `class`, registered at its first use.
    fn enumeration_index(&mut self, class: &'a ClassDef) -> Option<usize> {
        let ClassBody::Enumeration { literals, .. } = &class.body else { return None };
        if let Some(k) = self.enumerations.iter().position(|(c, _)| std::ptr::eq(*c, class)) {
            return Some(k);
        }
        self.enumerations.push((class, literals.iter().map(|(l, _)| l.text.clone()).collect()));
        Some(self.enumerations.len() - 1)
    }

    /// The enumeration type that the type `name` is, through short classes, if it is one.
    pub(super) fn enumeration_type(&mut self, name: &Name, scope: &Scoped<'a>) -> Option<usize> {
        let mut current = self.lookup.class(name, Some(scope));
        for _ in 0..MAX_INSTANCE_DEPTH {
            let class = current?;
            match &class.class.body {
                ClassBody::Enumeration { .. } => return self.enumeration_index(class.class),
                ClassBody::Short { base, .. } => current = self.lookup.class(base, Some(&class)),
                ClassBody::Long { .. } => return None,
            }
        }
        None
    }

    /// `E.literal`: its position and type.
    pub(super) fn enumeration_literal(&mut self, name: &Name, scope: &Scoped<'a>) -> Option<(Expr, Ty)> {
        let (last, path) = name.parts.split_last()?;
        if path.is_empty() {
            return None;
        }
        let type_name = Name { parts: path.to_vec(), span: name.span };
        let k = self.enumeration_type(&type_name, scope)?;
        let position = self.enumerations[k].1.iter().position(|l| *l == last.text)?;
        Some((Expr::Const((position + 1) as f64), Ty::Enumeration(k)))
    }

    /// The values a type used as a range or dimension stands for: `Boolean` (false, true) or an
    /// enumeration type (its literals), with their type.
    pub(super) fn type_range(&mut self, name: &Name, scope: &Scoped<'a>) -> Option<(Vec<f64>, Ty)> {
        if name.is("Boolean") {
            return Some((vec![0.0, 1.0], Ty::Boolean));
        }
        let k = self.enumeration_type(name, scope)?;
        Some(((1..=self.enumerations[k].1.len()).map(|p| p as f64).collect(), Ty::Enumeration(k)))
    }
}
