//! The checks of replaceable elements and redeclarations (Modelica specification, sections
//! 7.3 and 6): a class or component declared `replaceable … constrainedby C` must be a subtype
//! of `C`, and what `redeclare` puts in its place a subtype of its constraint (`C`, or the
//! original declaration without one). moc's subtype test is structural and simple: the same
//! built-in type with the same dimensions, or a class with every public component of the
//! constraint.

use super::{err, Flattener, Scoped};
use crate::syntax::ast::{self, ClassBody, Name};
use crate::syntax::Diagnostic;

/// What the subtype test compares of a type.
#[derive(Debug, PartialEq)]
struct Shape {
    /// The built-in type (`Real`, …) or `None` for a class.
    builtin: Option<String>,
    /// Its dimensions as written, outermost first.
    dimensions: Vec<String>,
    /// A class's public components.
    components: Vec<String>,
}

impl<'a> Flattener<'a> {
    /// The shape of the type `name` seen from `scope`, with the `dimensions` of a declaration
    /// first; `None` where it names nothing moc can look into.
    fn shape_of_name(&self, name: &Name, scope: &Scoped<'a>, dimensions: &[ast::Subscript]) -> Option<Shape> {
        let mut shape = Shape { builtin: None, dimensions: dimensions.iter().map(|d| d.to_string()).collect(), components: Vec::new() };
        if ["Real", "Integer", "Boolean", "String"].iter().any(|b| name.is(b)) {
            shape.builtin = Some(name.to_string());
            return Some(shape);
        }
        let class = self.lookup.class(name, Some(scope))?;
        self.shape_of_class(&class, shape)
    }

    /// The shape of `class`, following short classes to their base.
    fn shape_of_class(&self, class: &Scoped<'a>, mut shape: Shape) -> Option<Shape> {
        let mut current = class.clone();
        for _ in 0..super::MAX_INSTANCE_DEPTH {
            match &current.class.body {
                ClassBody::Short { base, dimensions, .. } => {
                    shape.dimensions.extend(dimensions.iter().map(|d| d.to_string()));
                    if ["Real", "Integer", "Boolean", "String"].iter().any(|b| base.is(b)) {
                        shape.builtin = Some(base.to_string());
                        return Some(shape);
                    }
                    current = self.lookup.class(base, Some(&current))?;
                }
                ClassBody::Enumeration { .. } => {
                    shape.builtin = Some(current.class.name.text.clone());
                    return Some(shape);
                }
                ClassBody::Long { .. } => {
                    let contents = self.contents(&current, Vec::new(), 0).ok()?;
                    shape.components = contents.components.iter().filter(|(_, _, _, protected)| !protected).map(|(d, ..)| d.name.text.clone()).collect();
                    return Some(shape);
                }
            }
        }
        None
    }

    /// An error unless `new` is a subtype of `constraint` (both shapes known).
    fn subtype(new: Option<Shape>, constraint: Option<Shape>, what: &str, span: ast::Span) -> Result<(), Diagnostic> {
        let (Some(new), Some(constraint)) = (new, constraint) else { return Ok(()) };
        if new.builtin != constraint.builtin || new.dimensions != constraint.dimensions {
            return Err(err(format!("{what} is not a subtype of its constraint: a different type or different dimensions (Modelica specification, section 7.3.2)"), span));
        }
        if let Some(missing) = constraint.components.iter().find(|c| !new.components.contains(c)) {
            return Err(err(format!("{what} is not a subtype of its constraint: it has no `{missing}` (Modelica specification, section 7.3.2)"), span));
        }
        Ok(())
    }

    /// A replaceable class declared `constrainedby C` is a subtype of `C`.
    pub(super) fn check_replaceable_class(&self, class: &'a ast::ClassDef, scope: &Scoped<'a>) -> Result<(), Diagnostic> {
        let Some(constraint) = &class.constraint else { return Ok(()) };
        let mut parents = scope.parents.clone();
        parents.push(scope.class);
        let own = Scoped { class, parents, overrides: scope.overrides.clone() };
        let empty = || Shape { builtin: None, dimensions: Vec::new(), components: Vec::new() };
        // A short class's own dimensions make arrays of the constrained type (section 7.3.2):
        // `type T = Real3[2] constrainedby Real3`.
        let shape = match &class.body {
            ClassBody::Short { base, .. } => self.shape_of_name(base, &own, &[]),
            _ => self.shape_of_class(&own, empty()),
        };
        Flattener::subtype(shape, self.shape_of_name(constraint, scope, &[]), &format!("the class `{}`", class.name.text), class.name.span)
    }

    /// A replaceable component declared `constrainedby C` is of a subtype of `C`.
    pub(super) fn check_replaceable_component(&self, decl: &'a ast::ComponentDecl, scope: &Scoped<'a>) -> Result<(), Diagnostic> {
        let Some(constraint) = &decl.constraint else { return Ok(()) };
        // The constraint is of the type (without the declaration's own dimensions).
        Flattener::subtype(self.shape_of_name(&decl.type_name, scope, &[]), self.shape_of_name(constraint, scope, &[]), &format!("the type of `{}`", decl.name.text), decl.name.span)
    }

    /// `redeclare Type c` in place of `old` (declared in `old_scope`): of a subtype of the
    /// old declaration's constraint.
    pub(super) fn check_redeclared_component(&self, new: &'a ast::ComponentDecl, new_scope: &Scoped<'a>, old: &'a ast::ComponentDecl, old_scope: &Scoped<'a>) -> Result<(), Diagnostic> {
        // The prefixes of the declaration stay (section 7.3): moc asks the redeclaration to
        // repeat them.
        if old.prefixes.variability.is_some() && new.prefixes.variability != old.prefixes.variability {
            return Err(err(format!("the redeclaration of `{}` changes or drops its variability prefix (constant, parameter, discrete); write it as declared (Modelica specification, section 7.3)", new.name.text), new.name.span));
        }
        let constraint = match &old.constraint {
            Some(c) => self.shape_of_name(c, old_scope, &[]),
            None => self.shape_of_name(&old.type_name, old_scope, &old.dimensions),
        };
        Flattener::subtype(self.shape_of_name(&new.type_name, new_scope, &new.dimensions), constraint, &format!("the redeclared `{}`", new.name.text), new.name.span)
    }

    /// `redeclare model M = N` (as `new`, read in `new_scope`) in place of `old` of
    /// `old_scope`: a subtype of the old class's constraint.
    pub(super) fn check_redeclared_class(&self, new: &Scoped<'a>, old: &'a ast::ClassDef, old_scope: &Scoped<'a>) -> Result<(), Diagnostic> {
        let empty = || Shape { builtin: None, dimensions: Vec::new(), components: Vec::new() };
        let constraint = match &old.constraint {
            Some(c) => self.shape_of_name(c, old_scope, &[]),
            None => {
                let mut parents = old_scope.parents.clone();
                parents.push(old_scope.class);
                self.shape_of_class(&Scoped { class: old, parents, overrides: Default::default() }, empty())
            }
        };
        Flattener::subtype(self.shape_of_class(new, empty()), constraint, &format!("the redeclared class `{}`", new.class.name.text), new.class.name.span)
    }
}
