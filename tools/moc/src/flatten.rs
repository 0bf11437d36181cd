//! Name resolution and flattening: from the AST of a stored definition to the [`FlatModel`]
//! of one of its models.
//!
//! - Classes are found lexically: the class's own nested classes, those of the classes that
//!   enclose it, then the file's top-level classes; a dotted name descends into packages.
//! - `extends` copies the base class's elements, equations and algorithms into the class, with
//!   the extends-modification applied; the class's own declarations come after.
//! - A component of a model, block or record type is instantiated: its variables and equations
//!   are flattened under the component's name (`mount.c`). Its `input`/`output` prefixes only
//!   count at the top level; below it they are ordinary unknowns.
//! - Modifications merge outside-in: a modification written on a component overrides the one
//!   in its class, and its expressions are resolved where they were written.
//! - `type Length = Real(unit = "m")` contributes attributes; `Real`, `Integer`, `Boolean`
//!   are the built-in types.
//! - `constant`s are folded into expressions; parameters stay variables (they are tunable
//!   before initialization).
//! - `der(x)` becomes the variable `der(x)`; `noEvent(e)` and `smooth(n, e)` become `e`.
//! - Every expression is typed as it is flattened (`Ty`: Modelica's Real, Integer, Boolean
//!   with the one implicit Integer-to-Real conversion), and the rules of the instance tree are
//!   checked where they are met: base-class kinds, partial and prefixed component types,
//!   `final` and protected elements, constants with values (the class-local rules are
//!   `rules.rs`; docs/language.md lists them all with their sections).
//! - `assert(…)` equations become the model's [`crate::flat::Assertion`]s.
//! - The submodules own the rest: `arrays` (arrays to scalars, for-equations), `algorithms`
//!   (algorithm sections of models), `enumerations`, `connections` and `expandable`
//!   (connection sets, expandable connectors), `redeclare` (the checks of redeclarations; the
//!   redeclared classes themselves are [`Scoped`]'s overrides), `hybrid` (events), `evaluate`
//!   (constant function calls).

use std::collections::HashMap;

use crate::expr::{Builtin, Expr, Relation};
use crate::flat::{Causality, Equation, Experiment, FlatModel, Function, Origin, Statement, Type, Variability, Variable};
use crate::syntax::ast::{self, ClassBody, ClassDef, ClassKind, Element, ExprKind, Modification, Name};
use crate::syntax::Diagnostic;

mod algorithms;
mod arrays;
mod enumerations;
mod connections;
mod evaluate;
mod expandable;
mod hybrid;
mod redeclare;

/// `name` with its first part replaced by what an import of `class` makes it stand for
/// (`SI.Position` with `import SI = Modelica.Units.SI;`), if an import names it.
fn imported(class: &ClassDef, name: &Name) -> Option<Name> {
    let ClassBody::Long { elements, .. } = &class.body else { return None };
    elements.iter().find_map(|e| match e {
        Element::Import { alias, name: target, .. } if alias.text == name.parts[0].text => {
            let mut parts = target.parts.clone();
            parts.extend(name.parts[1..].iter().cloned());
            Some(Name { parts, span: name.span })
        }
        _ => None,
    })
}

fn has_time_or_call(e: &Expr) -> bool {
    matches!(e, Expr::Time | Expr::Function(..)) || e.children().iter().any(|c| has_time_or_call(c))
}

/// A syntax tree without its source positions (`Debug` shows a span as `start..end`), for
/// telling whether two declarations are the same.
fn without_spans(class: &dyn std::fmt::Debug) -> String {
    let text = format!("{class:?}");
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(at) = rest.find("..") {
        let (before, after) = (&rest[..at], &rest[at + 2..]);
        let digits_before = before.len() - before.trim_end_matches(|c: char| c.is_ascii_digit()).len();
        let digits_after = after.len() - after.trim_start_matches(|c: char| c.is_ascii_digit()).len();
        if digits_before > 0 && digits_after > 0 {
            out.push_str(&before[..before.len() - digits_before]);
            rest = &after[digits_after..];
        } else {
            out.push_str(&rest[..at + 2]);
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

/// The text of a message made of string literals joined by `+`; `String(x)` of a value is shown
/// as `String(x)` (the value is not formatted at run time).
fn message_text(e: &ast::Expr) -> Option<String> {
    match &e.kind {
        ExprKind::String(s) => Some(s.clone()),
        ExprKind::Binary { op: ast::BinaryOp::Add, lhs, rhs } => Some(message_text(lhs)? + &message_text(rhs)?),
        ExprKind::Call { function, .. } if function.is("String") => Some(e.to_string()),
        _ => None,
    }
}

/// An element modified twice in one modification is an error (section 7.2.4).
fn duplicate_argument(m: &Modification) -> Result<(), Diagnostic> {
    for (k, a) in m.arguments.iter().enumerate() {
        if m.arguments[..k].iter().any(|b| b.path.to_string() == a.path.to_string()) {
            return Err(err(format!("`{}` is modified twice in one modification (Modelica specification, section 7.2.4)", a.path), a.path.span));
        }
    }
    Ok(())
}

fn span_of(o: Origin) -> ast::Span {
    ast::Span::new(o.start, o.end)
}

fn origin(span: ast::Span) -> Origin {
    Origin { start: span.start, end: span.end }
}

fn err(message: impl Into<String>, span: ast::Span) -> Diagnostic {
    Diagnostic::error(message, span)
}

/// A class found by lookup, with the chain of classes enclosing it (for its own lookups) and
/// the redeclarations in force where it is used.
#[derive(Clone)]
struct Scoped<'a> {
    class: &'a ClassDef,
    parents: Vec<&'a ClassDef>,
    overrides: std::rc::Rc<Vec<Override<'a>>>,
}

impl<'a> Scoped<'a> {
    fn new(class: &'a ClassDef, parents: Vec<&'a ClassDef>) -> Scoped<'a> {
        Scoped { class, parents, overrides: Default::default() }
    }
}

/// `redeclare model name = …` in force: lookups of `name` in the class `owner` (by address)
/// find `class` instead of the class declared there (section 7.3).
#[derive(Clone)]
struct Override<'a> {
    owner: *const ClassDef,
    name: String,
    class: Scoped<'a>,
}

impl<'a> Override<'a> {
    /// The redeclared class `name` of `c`, if one is in force.
    fn find(overrides: &[Override<'a>], c: &ClassDef, name: &str) -> Option<Scoped<'a>> {
        overrides.iter().rev().find(|o| std::ptr::eq(o.owner, c) && o.name == name).map(|o| o.class.clone())
    }
}

struct Lookup<'a> {
    top: &'a [ClassDef],
    /// Set while looking up a base class, which is not found among inherited classes
    /// (section 5.6.1).
    no_inheritance: std::cell::Cell<bool>,
    /// The file's `within` path: a full name through it names the file's own classes.
    within: Vec<String>,
}

fn nested(class: &ClassDef) -> impl Iterator<Item = &ClassDef> {
    let elements: &[Element] = match &class.body {
        ClassBody::Long { elements, .. } => elements,
        ClassBody::Short { .. } | ClassBody::Enumeration { .. } => &[],
    };
    elements.iter().filter_map(|e| match e {
        Element::Class(c) => Some(c),
        _ => None,
    })
}

impl<'a> Lookup<'a> {
    /// Resolves `name` as seen from inside `from` (or from the top when `None`); dot notation
    /// reaches no protected class (section 4.1).
    fn class(&self, name: &Name, from: Option<&Scoped<'a>>) -> Option<Scoped<'a>> {
        self.find(name, from, false)
    }

    /// The message for a `name` that [`Lookup::class`] did not find: the protected class it
    /// names through dot notation, or that it names no class.
    fn missing(&self, name: &Name, from: Option<&Scoped<'a>>, unknown: String) -> Diagnostic {
        match self.find(name, from, true) {
            // Through a class that is not a package only encapsulated classes are reached
            // (section 5.3.2).
            Some(found)
                if name.parts.len() > 1
                    && found.class.visibility != ast::Visibility::Protected
                    && found.parents.last().is_some_and(|p| p.kind != ClassKind::Package)
                    && !found.class.encapsulated =>
            {
                err(
                format!(
                    "`{name}` names the class `{}` inside `{}`, which is not a package: a composite name reaches only encapsulated classes through a class that is not a package (Modelica specification, section 5.3.2)",
                    found.class.name.text,
                    found.parents.last().map_or("", |p| p.name.text.as_str())
                ),
                name.span,
                )
            }
            Some(found) => err(
                format!("`{}` is a protected class of `{}` and cannot be reached as `{name}` (Modelica specification, section 4.1)", found.class.name.text, found.parents.last().map_or("", |p| p.name.text.as_str())),
                name.span,
            ),
            None => err(unknown, name.span),
        }
    }

    fn find(&self, name: &Name, from: Option<&Scoped<'a>>, protected_ok: bool) -> Option<Scoped<'a>> {
        // A global name `.A.B` is looked up from the top (section 5.3.3).
        if name.parts.len() > 1 && name.parts[0].text.is_empty() {
            let rest = Name { parts: name.parts[1..].to_vec(), span: name.span };
            return self.find(&rest, None, protected_ok);
        }
        // `A.B.C` under `within A.B;` is the file's own `C`.
        if !self.within.is_empty() && name.parts.len() > self.within.len() && name.parts.iter().zip(&self.within).all(|(p, w)| &p.text == w) {
            let inner = Name { parts: name.parts[self.within.len()..].to_vec(), span: name.span };
            if let Some(found) = self.find(&inner, None, protected_ok) {
                return Some(found);
            }
        }
        let first = &name.parts[0].text;
        // Candidate scopes, innermost first: the class itself, its parents, the top level.
        let mut chains: Vec<(Vec<&'a ClassDef>, Option<&'a ClassDef>)> = Vec::new();
        if let Some(s) = from {
            let mut chain = s.parents.clone();
            chain.push(s.class);
            while let Some(&last) = chain.last() {
                let rest = chain[..chain.len() - 1].to_vec();
                chains.push((rest, Some(last)));
                chain.pop();
            }
        }
        chains.push((Vec::new(), None));
        let overrides = from.map(|s| s.overrides.clone()).unwrap_or_default();
        for (parents, scope) in chains {
            // A redeclared class first (section 7.3).
            if let Some(redeclared) = scope.and_then(|c| Override::find(&overrides, c, first)) {
                if name.parts.len() == 1 {
                    return Some(redeclared);
                }
                let rest = Name { parts: name.parts[1..].to_vec(), span: name.span };
                return self.find(&rest, Some(&redeclared), protected_ok).filter(|f| f.parents.last().is_some_and(|p| std::ptr::eq(*p, redeclared.class)));
            }
            let found = match scope {
                Some(c) => nested(c).find(|k| &k.name.text == first).map(|k| {
                    let mut p = parents.clone();
                    p.push(c);
                    (k, p)
                }),
                None => self.top.iter().find(|k| &k.name.text == first).map(|k| (k, Vec::new())),
            };
            // After the class's own elements, its imports (section 13.2.1).
            if found.is_none() {
                if let Some(target) = scope.and_then(|c| imported(c, name)) {
                    return self.find(&target, None, protected_ok);
                }
            }
            // Then the classes it inherits (section 5.6.1).
            let found = match (found, scope) {
                (None, Some(c)) if !self.no_inheritance.get() => match self.inherited(&Scoped { class: c, parents: parents.clone(), overrides: overrides.clone() }, first, 0) {
                    Some(inherited) if name.parts.len() == 1 => return Some(inherited),
                    Some(inherited) => Some((inherited.class, inherited.parents)),
                    None => None,
                },
                (found, _) => found,
            };
            if let Some((mut class, mut parents)) = found {
                for part in &name.parts[1..] {
                    if let Some(redeclared) = Override::find(&overrides, class, &part.text) {
                        parents = redeclared.parents;
                        class = redeclared.class;
                        continue;
                    }
                    let next = nested(class).find(|k| k.name.text == part.text)?;
                    if !protected_ok && (next.visibility == ast::Visibility::Protected || (class.kind != ClassKind::Package && !next.encapsulated)) {
                        return None;
                    }
                    parents.push(class);
                    class = next;
                }
                return Some(Scoped { class, parents, overrides });
            }
        }
        None
    }
}

impl<'a> Lookup<'a> {
    /// The class `name` that `class` inherits from a base class (or its bases), redeclared or
    /// declared there.
    fn inherited(&self, class: &Scoped<'a>, name: &str, depth: usize) -> Option<Scoped<'a>> {
        let ClassBody::Long { elements, .. } = &class.class.body else { return None };
        if depth > 16 {
            return None;
        }
        for e in elements {
            let Element::Extends { base, .. } = e else { continue };
            if base.parts.last().is_some_and(|p| p.text == name) {
                continue; // the base itself, not a class inside it
            }
            // The base is looked up without the class's inherited classes (section 5.6.1):
            // among its own nested classes, else from the class around it.
            let own = nested(class.class).find(|k| k.name.text == base.parts[0].text).is_some();
            let around = class.parents.split_last().map(|(c, rest)| Scoped { class: c, parents: rest.to_vec(), overrides: class.overrides.clone() });
            let b = if own { self.find(base, Some(class), false) } else { self.find(base, around.as_ref(), false) };
            let Some(b) = b else { continue };
            if let Some(redeclared) = Override::find(&class.overrides, b.class, name) {
                return Some(redeclared);
            }
            if let Some(k) = nested(b.class).find(|k| k.name.text == name) {
                let mut parents = b.parents.clone();
                parents.push(b.class);
                return Some(Scoped { class: k, parents, overrides: class.overrides.clone() });
            }
            if let Some(found) = self.inherited(&b, name, depth + 1) {
                return Some(found);
            }
        }
        None
    }
}

/// A modification with the instance prefix of the scope its expressions were written in.
#[derive(Clone)]
struct Modifier<'a> {
    modification: &'a Modification,
    scope: String,
    /// The class it is written in, where its expressions look up classes, functions and
    /// constants (`None`: the class of the element it modifies).
    written: Option<Scoped<'a>>,
    /// For a modification that reaches an element of an array component through the array
    /// (without `each`): the element's index and the array's size in each dimension, outermost
    /// first. Its values are arrays of which the element takes its part.
    select: Vec<(usize, usize)>,
    /// Written `final` (as the argument that modifies the element): not modified again from
    /// outside (section 7.2.6).
    is_final: bool,
}

impl<'a> Modifier<'a> {
    /// A modification written in the class of `written` (or that of the element modified).
    fn new(modification: &'a Modification, scope: String, written: Option<Scoped<'a>>) -> Modifier<'a> {
        Modifier { modification, scope, written, select: Vec::new(), is_final: false }
    }

    /// The modification of element `name` inside this one, if it has one: `each` gives it
    /// the whole value, without this modification's part of an array.
    fn inner(&self, name: &str) -> Option<Modifier<'a>> {
        let argument = self.modification.argument(name)?;
        let select = if argument.each { Vec::new() } else { self.select.clone() };
        Some(Modifier { modification: argument.modification.as_ref()?, scope: self.scope.clone(), written: self.written.clone(), select, is_final: argument.is_final })
    }

    /// The part of an array value for the argument `argument` of this modification.
    fn select_for(&self, argument: &ast::Argument) -> Vec<(usize, usize)> {
        if argument.each {
            Vec::new()
        } else {
            self.select.clone()
        }
    }
}

/// What a component declaration resolves to.
enum Resolved<'a> {
    Builtin(Type, Vec<Modifier<'a>>),
    Class(Scoped<'a>, Vec<Modifier<'a>>),
}

/// (variable, attribute, expression, scope prefix, class scope, written in the declaration
/// itself: its names are then those of the class scope, the element of the expression's value
/// the variable takes: its index and the size in each dimension, for an element of an array)
type PendingAttribute<'a> = (usize, &'static str, &'a ast::Expr, String, Scoped<'a>, bool, Vec<(usize, usize)>);

/// Equations and algorithms waiting for all variables to exist.
struct Pending<'a> {
    equations: Vec<(&'a ast::Equation, String, Scoped<'a>)>,
    initial_equations: Vec<(&'a ast::Equation, String, Scoped<'a>)>,
    algorithms: Vec<(&'a ast::Algorithm, String, Scoped<'a>)>,
    /// Attribute values and bindings, resolved in order (or earlier, when a dimension or
    /// subscript needs a parameter's value: [`Flattener::settle`]).
    attributes: Vec<PendingAttribute<'a>>,
}

struct Flattener<'a> {
    lookup: Lookup<'a>,
    variables: Vec<Variable>,
    index: HashMap<String, usize>,
    /// Values of constants, by flat index.
    constants: HashMap<usize, f64>,
    functions: Vec<Function>,
    function_index: HashMap<String, usize>,
    pending: Pending<'a>,
    /// `Real x = e;` of non-parameters: equations.
    pending_binding_equations: Vec<Equation>,
    /// Default values of each function's inputs.
    function_defaults: HashMap<usize, Vec<Option<Expr>>>,
    /// Full names of the components declared protected inside an instance (`a.b` for a
    /// protected `b` of the class of `a`): not to be reached by dot notation from outside.
    protected: std::collections::HashSet<String>,
    /// The `assert` equations met so far.
    assertions: Vec<crate::flat::Assertion>,
    /// `stateSelect = StateSelect.never` / `.always` modifiers: (variable, always, where).
    state_selects: Vec<(usize, bool, ast::Span)>,
    /// Relations here generate events (equations, outside `noEvent`; see [`hybrid`]).
    event_relations: bool,
    /// The relations that generate events: (relation, a, b, its variable).
    relations: Vec<(Relation, Expr, Expr, usize)>,
    /// The assignments of the relation and condition variables.
    event_equations: Vec<Equation>,
    /// `pre(v)` of each variable `v` that has one.
    pre_variables: HashMap<usize, usize>,
    initial_variable: Option<usize>,
    /// The variables assigned in when-equations.
    when_assigned: std::collections::HashSet<usize>,
    indicators: Vec<crate::flat::Indicator>,
    samples: Vec<crate::flat::Sample>,
    reinits: Vec<crate::flat::Reinit>,
    terminations: Vec<crate::flat::Termination>,
    /// Flattening the equations of a when-clause.
    in_when_body: bool,
    /// The functions whose bodies are being flattened, innermost last.
    function_stack: Vec<usize>,
    /// The class the equation being flattened is written in: its names must be declared there.
    written_in: Option<Scoped<'a>>,
    /// Depth of if-equation branches being flattened (an assertion there is guarded).
    if_branches: usize,
    /// `pre(v)` outside when-clauses, checked once the variabilities are known.
    continuous_pre: Vec<(usize, ast::Span)>,
    /// The `flow` variables of connectors.
    flow_variables: std::collections::HashSet<usize>,
    /// The paths of the connector instances.
    connectors: std::collections::HashSet<String>,
    /// `flow` components of a record type: the prefixes of their variables (`c.f.`).
    flow_prefixes: Vec<String>,
    /// `input` or `output` as declared, at any level of the instance tree.
    declared_causality: HashMap<usize, ast::Causality>,
    /// The `connect` equations: the two elements and where.
    connections: Vec<(connections::Element, connections::Element, ast::Span)>,
    /// The dimensions of each array, scalar or of components, by its full name (`m.x`, `c[2].v`).
    arrays: HashMap<String, Vec<usize>>,
    /// The type of the subscripts of each array's dimensions: Integer, or Boolean or an
    /// enumeration for a dimension `[Boolean]`, `[E]`.
    array_index_types: HashMap<String, Vec<Ty>>,
    /// The indices of the for-equations and comprehensions being flattened, with their values.
    for_scope: Vec<(String, f64, Ty)>,
    /// The sizes of the dimensions whose subscripts are being flattened, innermost last: the
    /// values of `end`.
    end_sizes: Vec<usize>,
    /// A subscript computed at run time met by the last selection: where, its value (with the
    /// offset of a Boolean), and the size of its dimension.
    dynamic_subscript: Option<(ast::Span, Expr, usize)>,
    /// Subscripts computed at run time taken, for the moment, as the given index.
    forced_subscripts: Vec<(ast::Span, usize)>,
    /// Conditional components whose condition is false, by full name.
    removed: std::collections::HashSet<String>,
    /// Conditional components that are there: only modified and connected (section 4.4.5).
    conditional: std::collections::HashSet<String>,
    /// The enumeration types met: each one's class and literals, in the order met.
    enumerations: Vec<(&'a ClassDef, Vec<String>)>,
    /// The variables of enumeration types, with their type's index in `enumerations`.
    enumeration_variables: HashMap<usize, usize>,
    /// The instances of expandable connectors, by full name.
    expandables: std::collections::HashSet<String>,
    /// The variables of the elements connections added to expandable connectors.
    augmented: std::collections::HashSet<usize>,
    /// Elements added to expandable connectors from inputs, which something else must give a
    /// value: their full names and where.
    needs_source: Vec<(String, ast::Span)>,
    /// `connect` of two expandable connectors, joined once every element is known: their full
    /// names and where.
    expandable_links: Vec<(String, String, ast::Span)>,
    /// The pairs of expandable connectors joined already.
    joined: std::collections::HashSet<(String, String)>,
}

/// Deepest instance hierarchy (and short-type chain) accepted; deeper is taken for a cycle.
const MAX_INSTANCE_DEPTH: usize = 64;

const ATTRIBUTES: &[&str] = &["start", "fixed", "unit", "displayUnit", "min", "max", "nominal", "quantity"];

/// Flattens model `name` (a dotted name; the last class of the file when `None`).
pub fn flatten(definition: &ast::StoredDefinition, name: Option<&str>) -> Result<FlatModel, Diagnostic> {
    let within = definition.within.as_ref().map(|w| w.parts.iter().map(|p| p.text.clone()).collect()).unwrap_or_default();
    let lookup = Lookup { top: &definition.classes, no_inheritance: Default::default(), within };
    let root = match name {
        Some(n) => {
            let parts: Vec<ast::Ident> = n.split('.').map(|p| ast::Ident { text: p.to_owned(), span: ast::Span::default() }).collect();
            let wanted = Name { parts, span: ast::Span::default() };
            lookup.class(&wanted, None).ok_or_else(|| {
                err(format!("no class named `{n}` in this file"), definition.classes.first().map_or(ast::Span::default(), |c| c.name.span))
            })?
        }
        None => {
            let last = definition.classes.last().ok_or_else(|| err("the file defines no class", ast::Span::default()))?;
            let mut scoped = Scoped::new(last, Vec::new());
            // A package: its last model or block.
            while scoped.class.kind == ClassKind::Package {
                let inner = nested(scoped.class)
                    .filter(|c| matches!(c.kind, ClassKind::Model | ClassKind::Block | ClassKind::Package))
                    .last()
                    .ok_or_else(|| err(format!("package `{}` has no model to compile", scoped.class.name.text), scoped.class.name.span))?;
                let mut parents = scoped.parents.clone();
                parents.push(scoped.class);
                scoped = Scoped::new(inner, parents);
            }
            scoped
        }
    };
    if !matches!(root.class.kind, ClassKind::Model | ClassKind::Block) {
        return Err(err(
            format!("`{}` is a {}: only a model or block can be compiled to an FMU", root.class.name.text, root.class.kind.keyword()),
            root.class.name.span,
        ));
    }
    if root.class.partial {
        return Err(err(format!("`{}` is partial and cannot be instantiated", root.class.name.text), root.class.name.span));
    }
    let mut f = Flattener {
        lookup,
        variables: Vec::new(),
        index: HashMap::new(),
        constants: HashMap::new(),
        functions: Vec::new(),
        function_index: HashMap::new(),
        pending: Pending { equations: Vec::new(), initial_equations: Vec::new(), algorithms: Vec::new(), attributes: Vec::new() },
        pending_binding_equations: Vec::new(),
        function_defaults: HashMap::new(),
        protected: std::collections::HashSet::new(),
        assertions: Vec::new(),
        state_selects: Vec::new(),
        event_relations: false,
        relations: Vec::new(),
        event_equations: Vec::new(),
        pre_variables: HashMap::new(),
        initial_variable: None,
        when_assigned: std::collections::HashSet::new(),
        indicators: Vec::new(),
        samples: Vec::new(),
        reinits: Vec::new(),
        terminations: Vec::new(),
        in_when_body: false,
        function_stack: Vec::new(),
        written_in: None,
        if_branches: 0,
        continuous_pre: Vec::new(),
        flow_variables: std::collections::HashSet::new(),
        connectors: std::collections::HashSet::new(),
        flow_prefixes: Vec::new(),
        declared_causality: HashMap::new(),
        connections: Vec::new(),
        arrays: HashMap::new(),
        array_index_types: HashMap::new(),
        for_scope: Vec::new(),
        end_sizes: Vec::new(),
        dynamic_subscript: None,
        forced_subscripts: Vec::new(),
        removed: std::collections::HashSet::new(),
        conditional: std::collections::HashSet::new(),
        enumerations: Vec::new(),
        enumeration_variables: HashMap::new(),
        expandables: std::collections::HashSet::new(),
        augmented: std::collections::HashSet::new(),
        needs_source: Vec::new(),
        expandable_links: Vec::new(),
        joined: std::collections::HashSet::new(),
    };
    f.instantiate(&root, "", &[], true)?;
    // The elements connections add to expandable connectors exist before the bindings that
    // may use them are read.
    let pending = f.pending.equations.clone();
    for (eq, prefix, scope) in &pending {
        if let ast::Equation::Connect { a, b, span } = eq {
            let (fa, fb) = (format!("{prefix}{}", a.name), format!("{prefix}{}", b.name));
            if f.expandables.contains(&fa) && f.expandables.contains(&fb) {
                f.expandable_links.push((fa, fb, *span));
            } else {
                f.augment_from(a, b, *span, prefix, scope)?;
            }
        }
    }
    f.join_expandables()?;
    f.resolve_attributes()?;
    f.evaluate_discrete_parameters()?;
    let mut equations = std::mem::take(&mut f.pending_binding_equations);
    let mut initial_equations = Vec::new();
    let pending = std::mem::take(&mut f.pending.equations);
    for (eq, prefix, scope) in &pending {
        f.equation(eq, prefix, scope, &mut equations)?;
    }
    let pending = std::mem::take(&mut f.pending.algorithms);
    for (algorithm, prefix, scope) in &pending {
        f.algorithm(algorithm, prefix, scope, &mut equations)?;
    }
    let pending = std::mem::take(&mut f.pending.initial_equations);
    for (eq, prefix, scope) in &pending {
        if let ast::Equation::Connect { span, .. } = eq {
            return Err(err("connect() belongs in an equation section, not an initial one (Modelica specification, section 9.1)", *span));
        }
        if let ast::Equation::Assert { span, .. } | ast::Equation::When { span, .. } | ast::Equation::Reinit { span, .. } | ast::Equation::Terminate { span, .. } = eq {
            return Err(Diagnostic::unsupported("assert, when, reinit and terminate in an initial equation section", *span));
        }
        f.equation(eq, prefix, scope, &mut initial_equations)?;
    }
    // moc selects no states: a state is a variable under der(), so `never` and `always` must
    // agree with that (section 4.8.7.1).
    let states: std::collections::HashSet<usize> = f.variables.iter().filter_map(|v| v.derivative_of).collect();
    for &(i, always, span) in &f.state_selects {
        let name = &f.variables[i].name;
        match (always, states.contains(&i)) {
            (false, true) => return Err(err(format!("`{name}` has stateSelect = StateSelect.never but is a state (its derivative is used) (Modelica specification, section 4.8.7.1)"), span)),
            (true, false) => return Err(err(format!("`{name}` has stateSelect = StateSelect.always but is not a state (its derivative is not used) (Modelica specification, section 4.8.7.1)"), span)),
            _ => {}
        }
    }
    // modelDescription.xml needs one variable at least: a model without any shows the time.
    if !f.variables.iter().any(|v| !v.is_hidden()) {
        let origin = origin(root.class.name.span);
        f.variables.push(Variable { description: "the simulation time (the model has no variables)".into(), ..Variable::new("time", Type::Real, Variability::Continuous, Causality::Local, origin) });
        equations.push(Equation::residual(Expr::sub(Expr::Var(f.variables.len() - 1), Expr::Time), origin));
    }
    f.join_expandables()?;
    f.check_sources()?;
    equations.extend(f.connection_equations()?);
    equations.append(&mut f.event_equations);
    hybrid::check_pre(&f.variables, &f.continuous_pre)?;
    // A discrete Real is assigned in when-equations only (section 4.4.4).
    for (i, v) in f.variables.iter().enumerate() {
        if v.ty == Type::Real && v.variability == Variability::Discrete && !v.is_hidden() && !f.when_assigned.contains(&i) && v.causality != Causality::Input {
            return Err(err(format!("the discrete Real `{}` is not assigned in a when-equation, the only place it can be (Modelica specification, section 4.4.4)", v.name), span_of(v.origin)));
        }
    }
    let experiment = experiment(root.class)?;
    let description = root.class.description.clone().unwrap_or_default();
    Ok(FlatModel {
        name: root.class.name.text.clone(),
        description,
        variables: f.variables,
        equations,
        initial_equations,
        assertions: f.assertions,
        indicators: f.indicators,
        samples: f.samples,
        reinits: f.reinits,
        terminations: f.terminations,
        functions: f.functions,
        experiment,
    })
}

fn experiment(class: &ClassDef) -> Result<Experiment, Diagnostic> {
    let mut e = Experiment::default();
    let Some(annotation) = class.annotation() else { return Ok(e) };
    let Some(experiment) = annotation.argument("experiment").and_then(|a| a.modification.as_ref()) else { return Ok(e) };
    for argument in &experiment.arguments {
        let value = match argument.binding().map(|b| &b.kind) {
            Some(ExprKind::Real(x)) => *x,
            Some(ExprKind::Integer(x)) => *x as f64,
            Some(ExprKind::Unary { op: ast::UnaryOp::Neg, operand }) => match operand.kind {
                ExprKind::Real(x) => -x,
                ExprKind::Integer(x) => -(x as f64),
                _ => return Err(err("experiment values must be numbers", argument.span)),
            },
            _ => return Err(err("experiment values must be numbers", argument.span)),
        };
        let name = argument.path.to_string();
        match name.as_str() {
            "StartTime" => e.start_time = Some(value),
            "StopTime" => e.stop_time = Some(value),
            "Tolerance" => e.tolerance = Some(value),
            "Interval" => e.interval = Some(value),
            _ => {}
        }
    }
    Ok(e)
}

/// The elements, equations of a class after applying its `extends` (base classes first).
struct Contents<'a> {
    /// Each component with its class scope, the extends-modifiers that reach it, and whether
    /// it is protected here (declared so, or inherited through a protected `extends`).
    components: Vec<(&'a ast::ComponentDecl, Scoped<'a>, Vec<Modifier<'a>>, bool)>,
    equations: Vec<(&'a ast::Equation, Scoped<'a>)>,
    initial_equations: Vec<(&'a ast::Equation, Scoped<'a>)>,
    /// The algorithm sections of a model or block (a function's are its body).
    algorithms: Vec<(&'a ast::Algorithm, Scoped<'a>)>,
}

impl<'a> Flattener<'a> {
    fn contents(&self, class: &Scoped<'a>, extends_mods: Vec<Modifier<'a>>, depth: usize) -> Result<Contents<'a>, Diagnostic> {
        if depth > 32 {
            return Err(err("extends nests more than 32 levels deep (a cycle?)", class.class.name.span));
        }
        let mut out = Contents { components: Vec::new(), equations: Vec::new(), initial_equations: Vec::new(), algorithms: Vec::new() };
        let ClassBody::Long { elements, equations, initial_equations, algorithms, initial_algorithms, .. } = &class.class.body else {
            return Ok(out);
        };
        if let Some(a) = initial_algorithms.first() {
            if class.class.kind != ClassKind::Function {
                return Err(Diagnostic::unsupported("initial algorithm sections", a.span));
            }
        }
        for element in elements {
            match element {
                Element::Extends { base, modification, span, visibility, .. } => {
                    self.lookup.no_inheritance.set(true);
                    let b = self.lookup.class(base, Some(class));
                    let b = b.ok_or_else(|| {
                        let inherited = { self.lookup.no_inheritance.set(false); self.lookup.class(base, Some(class)).is_some() };
                        self.lookup.no_inheritance.set(true);
                        if inherited {
                            err(format!("`{base}` is a class inherited from another base class: the name of a base class is not looked up among inherited classes (Modelica specification, section 5.6.1)"), base.span)
                        } else {
                            self.lookup.missing(base, Some(class), format!("unknown class `{base}` in extends"))
                        }
                    });
                    self.lookup.no_inheritance.set(false);
                    let b = b?;
                    if !may_extend(class.class.kind, b.class.kind) {
                        return Err(err(
                            format!(
                                "a {} cannot extend the {} `{base}` (Modelica specification, section 7.1.3: a model extends models, blocks and records, a block blocks and records, any other class its own kind)",
                                class.class.kind.keyword(),
                                b.class.kind.keyword()
                            ),
                            base.span,
                        ));
                    }
                    if b.class.kind == ClassKind::Type {
                        return Err(Diagnostic::unsupported("extends of a type", *span));
                    }
                    if b.class.replaceable {
                        return Err(err(format!("`{base}` is replaceable and cannot be a base class (Modelica specification, section 7.1.4)"), base.span));
                    }
                    if matches!(&b.class.body, ClassBody::Short { dimensions, .. } if !dimensions.is_empty()) {
                        return Err(err(format!("`{base}` is an array class, which cannot be extended (Modelica specification, section 7.1)"), base.span));
                    }
                    // A class inherited under the name of one declared here must be the same
                    // class (section 7.1.4).
                    for inherited in nested(b.class) {
                        if let Some(local) = nested(class.class).find(|k| k.name.text == inherited.name.text) {
                            if without_spans(local) != without_spans(inherited) {
                                return Err(err(
                                    format!("the class `{}` inherited from `{base}` differs from the class `{}` declared here: inherited elements of one name must be identical (Modelica specification, section 7.1.4)", inherited.name.text, local.name.text),
                                    local.name.span,
                                ));
                            }
                        }
                    }
                    // A base class with a prefix (`model CA = input A`) is the class's only
                    // element (section 7.1).
                    if matches!(&self.lookup.class(base, Some(class)).map(|c| &c.class.body), Some(ClassBody::Short { causality: Some(_), .. })) && elements.len() > 1 {
                        return Err(err(format!("`{base}` has a prefix (input or output): a class extending it can have no other element (Modelica specification, section 7.1)"), base.span));
                    }
                    let mut mods = extends_mods.clone();
                    if let Some(m) = modification {
                        // Modifications on the extends clause apply inside the base, written in this class.
                        mods.insert(0, Modifier::new(m, String::new(), Some(class.clone())));
                    }
                    // `extends A(redeclare model M = N)`: lookups in `A` find `N` for `M`.
                    let written = modification.iter().map(|m| Modifier::new(m, String::new(), Some(class.clone()))).collect::<Vec<_>>();
                    let b = self.with_redeclarations(&b, &written, true)?;
                    let inner = self.contents(&b, mods, depth + 1)?;
                    // Every name the extends-modification modifies is a component of the base.
                    for a in modification.iter().flat_map(|m| &m.arguments).filter(|a| a.redeclared.is_none()) {
                        let first = &a.path.parts[0].text;
                        if !inner.components.iter().any(|(d, _, _, _)| &d.name.text == first) {
                            let what = if nested(b.class).any(|c| &c.name.text == first) { "is a class of" } else { "is not an element of" };
                            return Err(err(format!("`{}` {what} `{base}`: an extends-modification modifies the base's components (Modelica specification, section 7.2)", a.path), a.path.span));
                        }
                    }
                    // Elements inherited through a protected extends are protected (section 7.1.2).
                    let hidden = *visibility == ast::Visibility::Protected;
                    out.components.extend(inner.components.into_iter().map(|(d, c, m, p)| (d, c, m, p || hidden)));
                    out.equations.extend(inner.equations);
                    out.algorithms.extend(inner.algorithms);
                    out.initial_equations.extend(inner.initial_equations);
                }
                Element::Component(decl) => {
                    self.check_replaceable_component(decl, class)?;
                    // `extends A(redeclare Type c)`: the new declaration, read where the
                    // extends clause is written (section 7.3).
                    // The redeclarations that reach it, innermost first: each replaces the one
                    // before, which must be replaceable.
                    let redeclarations: Vec<(&'a ast::ComponentDecl, &Modifier<'a>)> = extends_mods
                        .iter()
                        .filter_map(|m| match m.modification.argument(&decl.name.text).and_then(|a| a.redeclared.as_deref()) {
                            Some(Element::Component(new)) => Some((new, m)),
                            _ => None,
                        })
                        .collect();
                    let protected = decl.prefixes.visibility == ast::Visibility::Protected;
                    let mut current = (decl, class.clone());
                    for &(new, m) in &redeclarations {
                        let (old, old_scope) = &current;
                        if !old.prefixes.replaceable {
                            return Err(err(format!("`{}` is not replaceable in `{}` and cannot be redeclared (Modelica specification, section 7.3)", decl.name.text, class.class.name.text), new.name.span));
                        }
                        if old.prefixes.is_final {
                            return Err(err(format!("`{}` is final in `{}` and cannot be redeclared (Modelica specification, section 7.2.6)", decl.name.text, class.class.name.text), new.name.span));
                        }
                        let written = m.written.clone().unwrap_or_else(|| class.clone());
                        self.check_redeclared_component(new, &written, old, old_scope)?;
                        current = (new, written);
                    }
                    if !redeclarations.is_empty() {
                        let (new, written) = current;
                        // Its own modification applies as the declaration's (instantiate).
                        out.components.push((new, written, Vec::new(), protected));
                        continue;
                    }
                    let mods: Vec<Modifier<'a>> = extends_mods.iter().filter_map(|m| m.inner(&decl.name.text)).collect();
                    out.components.push((decl, class.clone(), mods, protected));
                }
                Element::Class(c) => self.check_replaceable_class(c, class)?,
                Element::Import { alias, name, .. } => {
                    // One name per import, through packages (section 13.2.1).
                    let twice = elements.iter().filter(|e| matches!(e, Element::Import { alias: a, .. } if a.text == alias.text)).count() > 1;
                    if twice {
                        return Err(err(format!("two imports of `{}` define the name `{}` (Modelica specification, section 13.2.1)", class.class.name.text, alias.text), alias.span));
                    }
                    if name.parts.len() > 1 {
                        let prefix = Name { parts: name.parts[..name.parts.len() - 1].to_vec(), span: name.span };
                        match self.lookup.find(&prefix, None, true) {
                            Some(p) if p.class.kind == ClassKind::Package => {}
                            Some(p) => {
                                return Err(err(format!("`{name}` is imported from `{}`, a {}: imports go through packages (Modelica specification, section 13.2.1)", p.class.name.text, p.class.kind.keyword()), name.span));
                            }
                            None => return Err(self.lookup.missing(name, None, format!("unknown class `{prefix}` in the import"))),
                        }
                    }
                }
            }
        }
        // Components of one name, inherited or declared here, must be identical; one is kept
        // (section 7.1.4).
        let mut kept: Vec<(&'a ast::ComponentDecl, Scoped<'a>, Vec<Modifier<'a>>, bool)> = Vec::with_capacity(out.components.len());
        for c in std::mem::take(&mut out.components) {
            match kept.iter().find(|k| k.0.name.text == c.0.name.text) {
                None => kept.push(c),
                Some(k) if std::ptr::eq(k.0, c.0) || without_spans(k.0) == without_spans(c.0) => {}
                Some(_) => {
                    return Err(err(format!("`{}` is declared twice, differently, here and in a base class: elements of one name must be identical (Modelica specification, section 7.1.4)", c.0.name.text), c.0.name.span));
                }
            }
        }
        out.components = kept;
        out.equations.extend(equations.iter().map(|e| (e, class.clone())));
        if class.class.kind != ClassKind::Function {
            out.algorithms.extend(algorithms.iter().map(|a| (a, class.clone())));
        }
        out.initial_equations.extend(initial_equations.iter().map(|e| (e, class.clone())));
        Ok(out)
    }

    /// Flattens an instance of `class` under `prefix` with the outer modifiers `outer`.
    fn instantiate(&mut self, class: &Scoped<'a>, prefix: &str, outer: &[Modifier<'a>], top: bool) -> Result<(), Diagnostic> {
        if prefix.matches('.').count() > MAX_INSTANCE_DEPTH {
            return Err(err(
                format!("the instance hierarchy is more than {MAX_INSTANCE_DEPTH} levels deep at `{prefix}`: does `{}` contain itself?", class.class.name.text),
                class.class.name.span,
            ));
        }
        let class = &self.with_redeclarations(class, outer, false)?;
        let contents = self.contents(class, Vec::new(), 0)?;
        // Every modification of this instance must name one of its components.
        for m in outer {
            duplicate_argument(m.modification)?;
            for a in &m.modification.arguments {
                if matches!(a.redeclared.as_deref(), Some(Element::Class(_))) {
                    continue; // checked by with_redeclarations
                }
                if a.path.parts.len() > 1 {
                    return Err(Diagnostic::unsupported("a dotted modification (write `c(x = ...)` instead of `c.x = ...`)", a.path.span));
                }
                let Some((d, _, _, protected)) = contents.components.iter().find(|(d, _, _, _)| a.path.is(&d.name.text)) else {
                    return Err(err(format!("`{}` is not an element of `{}`", a.path, class.class.name.text), a.path.span));
                };
                if d.prefixes.is_final {
                    return Err(err(format!("`{}` is final in `{}` and cannot be modified (Modelica specification, section 7.2.6)", a.path, class.class.name.text), a.path.span));
                }
                if a.redeclared.is_some() && !d.prefixes.replaceable {
                    return Err(err(format!("`{}` is not replaceable in `{}` and cannot be redeclared (Modelica specification, section 7.3)", a.path, class.class.name.text), a.path.span));
                }
                if *protected {
                    return Err(err(format!("`{}` is a protected element of `{}` and cannot be modified from outside it (Modelica specification, section 4.1)", a.path, class.class.name.text), a.path.span));
                }
            }
        }
        for (decl, scope, extends_mods, protected) in contents.components {
            // A component redeclared by a modification (`c(redeclare Real x = 1)`): the new
            // declaration, read where the modification was written (section 7.3).
            let redeclared = outer.iter().find_map(|m| match m.modification.argument(&decl.name.text).and_then(|a| a.redeclared.as_deref()) {
                Some(Element::Component(new)) => Some((new, m)),
                _ => None,
            });
            if let Some((new, m)) = redeclared {
                let written = m.written.clone().unwrap_or_else(|| scope.clone());
                self.check_redeclared_component(new, &written, decl, &scope)?;
                let mut mods = Vec::new();
                if let Some(own) = &new.modification {
                    mods.push(Modifier { select: m.select.clone(), ..Modifier::new(own, m.scope.clone(), Some(written.clone())) });
                }
                let name = format!("{prefix}{}", new.name.text);
                let (dimensions, _): (Vec<usize>, Vec<Ty>) = self.dimensions(new, &m.scope, &written, &mods)?.into_iter().unzip();
                if !dimensions.is_empty() {
                    return Err(Diagnostic::unsupported("a redeclared array component", new.name.span));
                }
                self.component(new, &name, mods, &written, protected, class, top)?;
                continue;
            }
            // Outer modifiers of this component, outermost first.
            // A final modification is not modified again from outside it (section 7.2.6).
            let reaching: Vec<Modifier<'a>> = outer.iter().filter_map(|m| m.inner(&decl.name.text)).chain(extends_mods.iter().cloned()).collect();
            if reaching.iter().skip(1).any(|m| m.is_final) {
                return Err(err(format!("`{}` has a final modification and cannot be modified again (Modelica specification, section 7.2.6)", decl.name.text), reaching[0].modification.span));
            }
            let mut mods: Vec<Modifier<'a>> = outer.iter().filter_map(|m| m.inner(&decl.name.text)).collect();
            mods.extend(extends_mods.into_iter().map(|m| Modifier { scope: if m.scope.is_empty() { prefix.to_owned() } else { m.scope.clone() }, ..m }));
            if let Some(m) = &decl.modification {
                mods.push(Modifier::new(m, prefix.to_owned(), Some(scope.clone())));
            }
            let name = format!("{prefix}{}", decl.name.text);
            if !prefix.is_empty() && protected {
                self.protected.insert(name.clone());
            }
            // A conditional component is there only if its condition, a parameter expression,
            // is true; connections to it go with it (section 4.4.5).
            if let Some(condition) = &decl.condition {
                let (value, ty) = self.compile_time_value(condition, &Names::Instance(prefix), &scope)?;
                ty.boolean("the condition of a conditional component", condition.span)?;
                if value == 0.0 {
                    self.removed.insert(name);
                    continue;
                }
                self.conditional.insert(name.clone());
            }
            let (dimensions, index_types): (Vec<usize>, Vec<Ty>) = self.dimensions(decl, prefix, &scope, &mods)?.into_iter().unzip();
            if dimensions.is_empty() {
                self.component(decl, &name, mods, &scope, protected, class, top)?;
                continue;
            }
            // An array: its elements `name[i,j]`, each with its part of the modifications.
            if self.arrays.contains_key(&name) || self.index.contains_key(&name) {
                return Err(err(format!("`{name}` is declared twice"), decl.name.span));
            }
            self.arrays.insert(name.clone(), dimensions.clone());
            self.array_index_types.insert(name.clone(), index_types);
            for (k, suffix) in arrays::element_suffixes(&dimensions).into_iter().enumerate() {
                let mut rest = k;
                let mut index = vec![(0, 0); dimensions.len()];
                for (d, &size) in dimensions.iter().enumerate().rev() {
                    index[d] = (rest % size, size);
                    rest /= size;
                }
                let element_mods: Vec<Modifier<'a>> = mods.iter().map(|m| Modifier { select: m.select.iter().copied().chain(index.iter().copied()).collect(), ..m.clone() }).collect();
                self.component(decl, &format!("{name}{suffix}"), element_mods, &scope, protected, class, top)?;
            }
        }
        for (algorithm, scope) in contents.algorithms {
            self.pending.algorithms.push((algorithm, prefix.to_owned(), scope));
        }
        for (eq, scope) in contents.equations {
            self.pending.equations.push((eq, prefix.to_owned(), scope));
        }
        for (eq, scope) in contents.initial_equations {
            self.pending.initial_equations.push((eq, prefix.to_owned(), scope));
        }
        Ok(())
    }

    /// `class` with the class redeclarations of the modifications `outer` in force: each
    /// `redeclare model M = N` names a replaceable class `M` of `class` or of its bases (a
    /// protected one only from a class that extends it, `inside`).
    fn with_redeclarations(&self, class: &Scoped<'a>, outer: &[Modifier<'a>], inside: bool) -> Result<Scoped<'a>, Diagnostic> {
        let mut overrides: Vec<Override<'a>> = Vec::new();
        for m in outer {
            for a in &m.modification.arguments {
                let Some(Element::Class(new)) = a.redeclared.as_deref() else { continue };
                let Some((owner, old)) = self.declared_class(class, &new.name.text, 0) else {
                    return Err(err(format!("`{}` is not a class of `{}` that could be redeclared (Modelica specification, section 7.3)", new.name.text, class.class.name.text), new.name.span));
                };
                if !old.replaceable {
                    return Err(err(format!("the class `{}` of `{}` is not replaceable and cannot be redeclared (Modelica specification, section 7.3)", new.name.text, owner.class.name.text), new.name.span));
                }
                if old.is_final {
                    return Err(err(format!("the class `{}` of `{}` is final and cannot be redeclared (Modelica specification, section 7.2.6)", new.name.text, owner.class.name.text), new.name.span));
                }
                if old.visibility == ast::Visibility::Protected && !inside {
                    return Err(err(format!("the class `{}` of `{}` is protected and cannot be redeclared from outside it (Modelica specification, section 4.1)", new.name.text, owner.class.name.text), new.name.span));
                }
                let written = m.written.clone().unwrap_or_else(|| class.clone());
                let mut parents = written.parents.clone();
                parents.push(written.class);
                let replacement = Scoped { class: new, parents, overrides: written.overrides.clone() };
                self.check_redeclared_class(&replacement, old, &owner)?;
                for o in [owner.class as *const ClassDef, class.class as *const ClassDef] {
                    overrides.push(Override { owner: o, name: new.name.text.clone(), class: replacement.clone() });
                }
            }
        }
        if overrides.is_empty() {
            return Ok(class.clone());
        }
        let mut all = (*class.overrides).clone();
        all.extend(overrides);
        Ok(Scoped { overrides: std::rc::Rc::new(all), ..class.clone() })
    }

    /// The class that declares the nested class `name` — `class` itself or one of its bases —
    /// and that declaration.
    fn declared_class(&self, class: &Scoped<'a>, name: &str, depth: usize) -> Option<(Scoped<'a>, &'a ClassDef)> {
        if let Some(c) = nested(class.class).find(|c| c.name.text == name) {
            return Some((class.clone(), c));
        }
        let ClassBody::Long { elements, .. } = &class.class.body else { return None };
        if depth > 32 {
            return None;
        }
        elements.iter().find_map(|e| match e {
            Element::Extends { base, .. } => self.lookup.class(base, Some(class)).and_then(|b| self.declared_class(&b, name, depth + 1)),
            _ => None,
        })
    }

    /// One component (or one element of an array of components) `name` of `class`, declared
    /// by `decl` in `scope`, with its modifiers `mods`, outermost first.
    #[allow(clippy::too_many_arguments)]
    fn component(&mut self, decl: &'a ast::ComponentDecl, name: &str, mut mods: Vec<Modifier<'a>>, scope: &Scoped<'a>, protected: bool, class: &Scoped<'a>, top: bool) -> Result<(), Diagnostic> {
        let name = name.to_owned();
        // `each` modifies the elements of an array component (section 7.2.5).
        if decl.dimensions.is_empty() {
            if let Some(a) = mods.iter().filter(|m| m.select.is_empty()).flat_map(|m| &m.modification.arguments).find(|a| a.each) {
                return Err(err(format!("`each` is for the modifications of an array component, and `{}` is not an array (Modelica specification, section 7.2.5)", decl.name.text), a.span));
            }
        }
        let scope = scope.clone();
        match self.resolve_type(&decl.type_name, &scope)? {
            Resolved::Builtin(ty, type_mods) => {
                mods.extend(type_mods);
                let (type_causality, connector) = self.short_class_traits(&decl.type_name, &scope);
                if connector {
                    self.connector_component(decl, &name)?;
                }
                self.scalar(decl, &name, ty, &mods, &scope, top, decl.prefixes.causality.or(type_causality))?;
                if let Some(k) = self.enumeration_type(&decl.type_name, &scope) {
                    let i = self.index[&name];
                    self.enumeration_variables.insert(i, k);
                    let n = self.enumerations[k].1.len() as f64;
                    let v = &mut self.variables[i];
                    v.min = v.min.or(Some(1.0));
                    v.max = v.max.or(Some(n));
                }
            }
            Resolved::Class(inner, type_mods) => {
                if matches!(inner.class.kind, ClassKind::Function | ClassKind::Package) {
                    return Err(err(format!("`{}` is a {} and cannot be the type of a component", decl.type_name, inner.class.kind.keyword()), decl.type_name.span));
                }
                if inner.class.partial {
                    return Err(err(format!("`{}` is partial and cannot be the type of a component (Modelica specification, section 4.4.2)", decl.type_name), decl.type_name.span));
                }
                if matches!(inner.class.kind, ClassKind::Model | ClassKind::Block) {
                    let prefix_word = match (decl.prefixes.variability, decl.prefixes.causality) {
                        (Some(ast::Variability::Constant), _) => Some("constant"),
                        (Some(ast::Variability::Parameter), _) => Some("parameter"),
                        (Some(ast::Variability::Discrete), _) => Some("discrete"),
                        (None, Some(ast::Causality::Input)) => Some("input"),
                        (None, Some(ast::Causality::Output)) => Some("output"),
                        (None, None) => None,
                    };
                    if let Some(word) = prefix_word {
                        return Err(err(
                            format!("`{}` is a {}, and a component of a {} cannot be {word} (Modelica specification, section 4.4.2.2)", decl.type_name, inner.class.kind.keyword(), inner.class.kind.keyword()),
                            decl.name.span,
                        ));
                    }
                }
                if let Some(m) = mods.iter().find_map(|m| m.modification.binding.as_ref()) {
                    return Err(Diagnostic::unsupported("a binding equation for a component of a class type", m.span));
                }
                mods.extend(type_mods);
                if inner.class.expandable {
                    // Its elements are the ones connections add (connections.rs); it declares
                    // no flow variable (section 9.1.3).
                    if let ClassBody::Long { elements, .. } = &inner.class.body {
                        if let Some(Element::Component(c)) = elements.iter().find(|e| matches!(e, Element::Component(c) if c.prefixes.flow)) {
                            return Err(err(format!("the expandable connector `{}` declares the flow variable `{}`: an expandable connector has none of its own (Modelica specification, section 9.1.3)", decl.type_name, c.name.text), c.name.span));
                        }
                    }
                    self.connector_component(decl, &name)?;
                    self.expandables.insert(name);
                    return Ok(());
                }
                if inner.class.kind == ClassKind::Connector {
                    if let ClassBody::Long { equations, .. } = &inner.class.body {
                        if let Some(eq) = equations.first() {
                            return Err(err("a connector has no equations (Modelica specification, section 4.6)", eq.span()));
                        }
                    }
                    self.connector_component(decl, &name)?;
                }
                if decl.prefixes.flow && !matches!(inner.class.kind, ClassKind::Record | ClassKind::Connector) {
                    return Err(err(format!("`{name}` is a component of the {} `{}`: flow applies to components of types, records and connectors (Modelica specification, section 4.4.2.2)", inner.class.kind.keyword(), decl.type_name), decl.name.span));
                }
                // A prefix input or output on a structured component whose elements have one
                // already is a conflict (section 4.4.2.2).
                let (short_causality, _) = self.short_class_traits(&decl.type_name, &scope);
                if decl.prefixes.causality.or(short_causality).is_some() {
                    if let ClassBody::Long { elements, .. } = &inner.class.body {
                        if let Some(Element::Component(c)) = elements.iter().find(|e| matches!(e, Element::Component(c) if c.prefixes.causality.is_some())) {
                            return Err(err(format!("`{name}` is declared input or output, and its element `{}` already is (Modelica specification, section 4.4.2.2)", c.name.text), decl.name.span));
                        }
                    }
                }
                if decl.prefixes.flow {
                    // `flow R f`: every variable of the record is a flow variable.
                    self.flow_prefixes.push(format!("{name}."));
                }
                self.instantiate(&inner, &format!("{name}."), &mods, false)?;
                // A block's public connectors have only inputs and outputs (section 4.6).
                if class.class.kind == ClassKind::Block && inner.class.kind == ClassKind::Connector && !protected {
                    if let Some((_, i)) = self.connector_variables(&name).into_iter().find(|(_, i)| !self.variables[*i].is_parameter() && !self.declared_causality.contains_key(i)) {
                        return Err(err(format!("`{}` of the block `{}` is neither input nor output: the public connectors of a block have inputs and outputs only (Modelica specification, section 4.6)", self.variables[i].name, class.class.name.text), decl.name.span));
                    }
                }
            }
        }
        Ok(())
    }

    fn resolve_type(&self, name: &Name, scope: &Scoped<'a>) -> Result<Resolved<'a>, Diagnostic> {
        self.resolve_type_at(name, scope, 0)
    }

    fn resolve_type_at(&self, name: &Name, scope: &Scoped<'a>, depth: usize) -> Result<Resolved<'a>, Diagnostic> {
        if depth > MAX_INSTANCE_DEPTH {
            return Err(err(format!("the definition of type `{name}` refers back to itself"), name.span));
        }
        match name.to_string().as_str() {
            "Real" => return Ok(Resolved::Builtin(Type::Real, Vec::new())),
            "Integer" => return Ok(Resolved::Builtin(Type::Integer, Vec::new())),
            "Boolean" => return Ok(Resolved::Builtin(Type::Boolean, Vec::new())),
            "String" => return Err(Diagnostic::unsupported("String variables", name.span)),
            "Clock" => return Err(Diagnostic::unsupported("clocked (synchronous) constructs: Clock", name.span)),
            _ => {}
        }
        let class = self.lookup.class(name, Some(scope)).ok_or_else(|| self.lookup.missing(name, Some(scope), format!("unknown type `{name}`")))?;
        if let ClassBody::Short { base, modification, .. } = &class.class.body {
            let mut resolved = self.resolve_type_at(base, &class, depth + 1)?;
            if let Some(m) = modification {
                // A short class's modification is weaker than the component's: it goes last.
                let modifier = Modifier::new(m, String::new(), Some(class.clone()));
                match &mut resolved {
                    Resolved::Builtin(_, mods) | Resolved::Class(_, mods) => mods.push(modifier),
                }
            }
            return Ok(resolved);
        }
        if let ClassBody::Enumeration { .. } = &class.class.body {
            return Ok(Resolved::Builtin(Type::Integer, Vec::new()));
        }
        if class.class.kind == ClassKind::Type {
            return Err(Diagnostic::unsupported("a long-form type definition", class.class.name.span));
        }
        Ok(Resolved::Class(class, Vec::new()))
    }

    /// The causality a chain of short classes gives its components (`connector RealInput =
    /// input Real`), and whether a class of the chain is a connector.
    fn short_class_traits(&self, name: &Name, scope: &Scoped<'a>) -> (Option<ast::Causality>, bool) {
        let (mut causality, mut connector) = (None, false);
        let mut current = self.lookup.class(name, Some(scope));
        for _ in 0..MAX_INSTANCE_DEPTH {
            let Some(class) = current else { break };
            connector |= class.class.kind == ClassKind::Connector;
            let ClassBody::Short { causality: c, base, .. } = &class.class.body else { break };
            causality = causality.or(*c);
            current = self.lookup.class(base, Some(&class));
        }
        (causality, connector)
    }

    #[allow(clippy::too_many_arguments)]
    fn scalar(&mut self, decl: &'a ast::ComponentDecl, name: &str, ty: Type, mods: &[Modifier<'a>], scope: &Scoped<'a>, top: bool, declared_causality: Option<ast::Causality>) -> Result<(), Diagnostic> {
        let variability = match decl.prefixes.variability {
            Some(ast::Variability::Constant) => Variability::Constant,
            Some(ast::Variability::Parameter) => Variability::Parameter,
            Some(ast::Variability::Discrete) => Variability::Discrete,
            None if ty == Type::Real => Variability::Continuous,
            None => Variability::Discrete,
        };
        let causality = match (top, declared_causality) {
            (true, Some(ast::Causality::Input)) => Causality::Input,
            (true, Some(ast::Causality::Output)) => Causality::Output,
            _ => Causality::Local,
        };
        if self.index.contains_key(name) {
            return Err(err(format!("`{name}` is declared twice"), decl.name.span));
        }
        let mut v = Variable::new(name, ty, variability, causality, origin(decl.span));
        v.description = decl.description.clone().unwrap_or_default();
        let i = self.variables.len();
        self.index.insert(name.to_owned(), i);
        self.variables.push(v);
        if decl.prefixes.flow || self.flow_prefixes.iter().any(|p| name.starts_with(p.as_str())) {
            self.flow_variables.insert(i);
        }
        if let Some(c) = declared_causality {
            self.declared_causality.insert(i, c);
        }
        // A final attribute is not set again by a modifier outside it (section 7.2.6).
        for attribute in ATTRIBUTES {
            let setting: Vec<&ast::Argument> = mods.iter().filter_map(|m| m.modification.argument(attribute)).collect();
            if let Some(k) = setting.iter().position(|a| a.is_final) {
                if k > 0 {
                    return Err(err(format!("the {attribute} of `{name}` is final and cannot be modified (Modelica specification, section 7.2.6)"), setting[0].path.span));
                }
            }
        }
        // Attributes and binding: the first modifier that sets each wins (outermost first).
        for attribute in ATTRIBUTES {
            if let Some((e, m, a)) = mods.iter().find_map(|m| m.modification.argument(attribute).and_then(|a| a.binding().map(|e| (e, m, a)))) {
                let own = decl.modification.as_ref().is_some_and(|d| std::ptr::eq(d, m.modification));
                self.pending.attributes.push((i, attribute, e, m.scope.clone(), m.written.clone().unwrap_or_else(|| scope.clone()), own, m.select_for(a)));
            }
        }
        for m in mods {
            duplicate_argument(m.modification)?;
            for a in &m.modification.arguments {
                let attribute = a.path.to_string();
                if attribute == "stateSelect" {
                    // Read and ignored: the runtime chooses no states (section 4.8.7.1).
                    let value = a.binding().map(|b| b.to_string());
                    let valid = matches!(a.binding().map(|b| &b.kind), Some(ExprKind::Ref(n)) if ["never", "avoid", "default", "prefer", "always"].iter().any(|k| n.to_string() == format!("StateSelect.{k}")));
                    if !valid {
                        return Err(err(format!("stateSelect is one of StateSelect.never, .avoid, .default, .prefer, .always, not {}", value.unwrap_or_default()), a.path.span));
                    }
                    match value.as_deref() {
                        Some("StateSelect.never") => self.state_selects.push((i, false, a.path.span)),
                        Some("StateSelect.always") => self.state_selects.push((i, true, a.path.span)),
                        _ => {}
                    }
                    continue;
                }
                let known = ATTRIBUTES.contains(&attribute.as_str());
                if !known {
                    return Err(err(format!("`{}` is not an attribute of {:?} (attributes: {})", a.path, ty, ATTRIBUTES.join(", ")), a.path.span));
                }
            }
        }
        if let Some((e, m)) = mods.iter().find_map(|m| m.modification.binding.as_ref().map(|e| (e, m))) {
            let own = decl.modification.as_ref().is_some_and(|d| std::ptr::eq(d, m.modification));
            self.pending.attributes.push((i, "binding", e, m.scope.clone(), m.written.clone().unwrap_or_else(|| scope.clone()), own, m.select.clone()));
        } else if variability == Variability::Constant {
            return Err(err(format!("the constant `{name}` has no value: a constant needs a declaration equation (Modelica specification, section 3.8.1)"), decl.name.span));
        }
        Ok(())
    }

    /// Integer and Boolean parameters bound to expressions of other parameters are evaluated
    /// now, and become constants with the parameters they use: the FMU's store computes only
    /// Real parameters from others (an Integer parameter often sizes or selects the structure).
    fn evaluate_discrete_parameters(&mut self) -> Result<(), Diagnostic> {
        for p in 0..self.variables.len() {
            let v = &self.variables[p];
            if v.variability != Variability::Parameter || v.ty == Type::Real {
                continue;
            }
            let Some(binding) = v.binding.clone() else { continue };
            if binding.constant().is_some() {
                continue;
            }
            if self.parameter_value(&binding).is_none() {
                return Err(Diagnostic::unsupported(&format!("the {} parameter `{}` computed from values that are not known at compile time", Ty::of(v.ty).name(), v.name), span_of(v.origin)));
            }
            for q in binding.variables() {
                self.make_structural(q);
            }
            self.make_structural(p);
        }
        Ok(())
    }

    /// Resolves the attributes and bindings, in declaration order, so that constants fold.
    fn resolve_attributes(&mut self) -> Result<(), Diagnostic> {
        self.pending.attributes.reverse();
        while let Some(entry) = self.pending.attributes.pop() {
            self.resolve_attribute(entry)?;
        }
        Ok(())
    }

    /// Resolves the binding and start value of parameter `p` now, and those of the parameters
    /// they use, so that their values are known (for a dimension or a subscript). A binding
    /// that fails is left for its turn, which reports it.
    pub(super) fn settle(&mut self, p: usize) {
        while let Some(k) = self.pending.attributes.iter().position(|a| a.0 == p && matches!(a.1, "binding" | "start")) {
            let entry = self.pending.attributes.remove(k);
            if self.resolve_attribute(entry.clone()).is_err() {
                self.pending.attributes.insert(k, entry);
                return;
            }
        }
        let used: Vec<usize> = [&self.variables[p].binding, &self.variables[p].start].into_iter().flatten().flat_map(|e| e.variables()).collect();
        for q in used {
            if q != p {
                self.settle(q);
            }
        }
    }

    fn resolve_attribute(&mut self, (i, attribute, e, prefix, scope, own, select): PendingAttribute<'a>) -> Result<(), Diagnostic> {
        let (i, attribute, prefix, scope, own) = (&i, &attribute, &prefix, &scope, &own);
        {
            let textual = matches!(*attribute, "unit" | "displayUnit" | "quantity");
            let equation = *attribute == "binding" && !self.variables[*i].is_parameter();
            // A declaration's own binding equation sees the names of its class (section 5.3).
            let written = if *own && equation { Some(scope.clone()) } else { None };
            let outer = std::mem::replace(&mut self.written_in, written);
            let typed = if textual {
                Ok((Expr::Const(0.0), Ty::Any))
            } else {
                self.with_events(equation, |this| {
                    let v = this.value(e, &Names::Instance(prefix), scope)?;
                    arrays::Value::into_scalar(Flattener::select(v, &select, e.span)?, e.span)
                })
            };
            self.written_in = outer;
            let (value, ty) = typed?;
            let declared = self.variables[*i].ty;
            let enumeration = self.enumeration_variables.get(i).map(|&k| Ty::Enumeration(k));
            if let Some(t) = enumeration.filter(|_| matches!(*attribute, "binding" | "start" | "min" | "max")) {
                if ty != t && ty != Ty::Any {
                    let what = if matches!(ty, Ty::Enumeration(_)) { "a value of another enumeration type".to_owned() } else { ty.described().to_owned() };
                    return Err(err(format!("the {attribute} of the enumeration variable `{}` is {what}, not a value of its type", self.variables[*i].name), e.span));
                }
            } else if matches!(*attribute, "binding" | "start") {
                let fits = matches!((declared, ty), (_, Ty::Any) | (Type::Real, Ty::Real | Ty::Integer) | (Type::Integer, Ty::Integer) | (Type::Boolean, Ty::Boolean));
                if !fits {
                    let what = if *attribute == "binding" { "bound to" } else { "given the start value of" };
                    let rule = if declared == Type::Integer && ty == Ty::Real { " (Modelica converts an Integer to Real, never a Real to Integer: use integer() or round the value)" } else { "" };
                    return Err(err(format!("the {} `{}` cannot be {what} a {}{rule}", Ty::of(declared).name(), self.variables[*i].name, ty.name()), e.span));
                }
            } else if !textual && *attribute != "fixed" {
                ty.numeric(&format!("the {attribute} of `{}`", self.variables[*i].name), e.span)?;
            }
            let v_name = self.variables[*i].name.clone();
            // A parameter expression of known values is evaluated now: modelDescription.xml
            // holds numbers.
            let known = match value.constant() {
                Some(c) => Some(c),
                None if matches!(*attribute, "min" | "max" | "nominal") => {
                    for p in value.variables() {
                        self.settle(p);
                    }
                    self.parameter_value(&value)
                }
                None => None,
            };
            let number = |x: &Expr| x.constant().or(known).ok_or_else(|| err(format!("the {attribute} of `{v_name}` must be a constant number, or a parameter expression of known value"), e.span));
            let text = |e: &ast::Expr| match &e.kind {
                ExprKind::String(s) => Ok(s.clone()),
                _ => Err(err(format!("the {attribute} of `{v_name}` must be a string"), e.span)),
            };
            let v = &mut self.variables[*i];
            match *attribute {
                "binding" => {
                    if v.variability == Variability::Constant {
                        // A constant's binding may call a function: it is run now.
                        let c = value.constant().or_else(|| evaluate::constant_value(&value, &self.functions));
                        let c = c.ok_or_else(|| err(format!("constant `{}` must have a constant value", self.variables[*i].name), e.span))?;
                        self.constants.insert(*i, c);
                        self.variables[*i].binding = Some(Expr::Const(c));
                    }
                    let v = &mut self.variables[*i];
                    if v.variability == Variability::Constant {
                        // bound above, to its value
                    } else if v.is_parameter() {
                        v.binding = Some(value);
                    } else if v.variability == Variability::Discrete && v.ty == Type::Real {
                        return Err(err(format!("the discrete Real `{}` has a binding equation, but a discrete Real is assigned in a when-clause only (Modelica specification, section 4.4.4)", v.name), e.span));
                    } else {
                        // `Real x = e` outside parameters is an equation.
                        let declared = self.ty_of(*i);
                        let equation = self.simple_equation((Expr::Var(*i), declared), (value, ty), e.span)?;
                        self.pending_binding_equations.push(equation);
                    }
                }
                "start" => v.start = Some(value),
                "fixed" => v.fixed = Some(number(&value)? != 0.0),
                "min" => v.min = Some(number(&value)?),
                "max" => v.max = Some(number(&value)?),
                "nominal" => v.nominal = Some(number(&value)?),
                "unit" => v.unit = Some(text(e)?),
                "displayUnit" => v.display_unit = Some(text(e)?),
                "quantity" => v.quantity = Some(text(e)?),
                _ => {}
            }
        }
        Ok(())
    }
}

/// Functions whose use is outside the subset.
/// Built-in function `b` (the call `e`) of the scalar arguments `args`, flattened to `values`:
/// Integer for the [`Builtin::integer_valued`] functions of Integers, Real otherwise; constant
/// arguments outside the function's domain are an error now, not a NaN at run time.
fn builtin_of_scalars(b: Builtin, e: &ast::Expr, args: &[ast::Expr], values: Vec<(Expr, Ty)>) -> Result<(Expr, Ty), Diagnostic> {
    let mut all_integer = true;
    for ((_, t), a) in values.iter().zip(args) {
        all_integer &= t.numeric(&format!("an argument of {}()", b.name()), a.span)? == Ty::Integer;
    }
    let ty = if all_integer && b.integer_valued() { Ty::Integer } else { Ty::Real };
    let values: Vec<Expr> = values.into_iter().map(|(x, _)| x).collect();
    let constants: Option<Vec<f64>> = values.iter().map(Expr::constant).collect();
    if let Some(v) = constants {
        let (x, y) = (v[0], v.get(1).copied().unwrap_or(0.0));
        if let Some(domain) = b.outside_domain(x, y) {
            let shown = v.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", ");
            return Err(err(format!("{}({shown}) is undefined: the function is defined for {domain} (Modelica specification, section 3.7)", b.name()), e.span));
        }
    }
    Ok((Expr::call(b, values), ty))
}

const UNSUPPORTED_CALLS: &[&str] = &[
    "reinit", "assert", "terminate", "delay", "cardinality",
    "homotopy", "semiLinear", "inStream", "actualStream", "spatialDistribution", "getInstanceName",
    // Clocked (synchronous) Modelica, section 16, and its state machines, section 17.
    "Clock", "hold", "previous", "subSample", "superSample", "shiftSample", "backSample", "noClock", "interval",
    "firstTick", "transition", "initialState", "activeState", "ticksInState", "timeInState",
];

/// The type of an expression, for the checks of [`Flattener::typed`]; `Any` where it is not
/// tracked (a function's locals and results).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ty {
    Real,
    Integer,
    Boolean,
    /// A value of enumeration type `k` (the k-th of [`Flattener::enumerations`]), stored as
    /// its literal's position, 1 for the first.
    Enumeration(usize),
    Any,
}

impl Ty {
    fn of(t: Type) -> Ty {
        match t {
            Type::Real => Ty::Real,
            Type::Integer => Ty::Integer,
            Type::Boolean => Ty::Boolean,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Ty::Real => "Real",
            Ty::Integer => "Integer",
            Ty::Boolean => "Boolean",
            Ty::Enumeration(_) => "enumeration value",
            Ty::Any => "value",
        }
    }

    /// The type's name with its article, `an Integer`, `a Real`.
    fn described(self) -> &'static str {
        match self {
            Ty::Real => "a Real",
            Ty::Integer => "an Integer",
            Ty::Boolean => "a Boolean",
            Ty::Enumeration(_) => "an enumeration value",
            Ty::Any => "a value",
        }
    }

    /// This type, when it is a number; an error naming `what` otherwise.
    fn numeric(self, what: &str, span: ast::Span) -> Result<Ty, Diagnostic> {
        match self {
            Ty::Boolean => Err(err(format!("{what} is a Boolean, where a number is needed (Modelica has no arithmetic on Booleans)"), span)),
            Ty::Enumeration(_) => Err(err(format!("{what} is an enumeration value, where a number is needed (Integer(e) is its position)"), span)),
            t => Ok(t),
        }
    }

    fn boolean(self, what: &str, span: ast::Span) -> Result<(), Diagnostic> {
        match self {
            Ty::Boolean | Ty::Any => Ok(()),
            t => Err(err(format!("{what} is {} {}, where a Boolean is needed", if t == Ty::Integer { "an" } else { "a" }, t.name()), span)),
        }
    }

    /// The type of arithmetic on two numbers: Integer only when both are.
    fn join(self, other: Ty) -> Ty {
        match (self, other) {
            (Ty::Integer, Ty::Integer) => Ty::Integer,
            (Ty::Any, t) | (t, Ty::Any) if t != Ty::Real => Ty::Any,
            _ => Ty::Real,
        }
    }

    /// The common type of two branches or the two sides of an equation: numbers together
    /// (Integer converted to Real), Booleans together; `None` for a number and a Boolean.
    fn unite(self, other: Ty) -> Option<Ty> {
        match (self, other) {
            (Ty::Any, t) | (t, Ty::Any) => Some(t),
            (Ty::Boolean, Ty::Boolean) => Some(Ty::Boolean),
            (Ty::Boolean, _) | (_, Ty::Boolean) => None,
            (Ty::Enumeration(a), Ty::Enumeration(b)) => (a == b).then_some(Ty::Enumeration(a)),
            (Ty::Enumeration(_), _) | (_, Ty::Enumeration(_)) => None,
            (a, b) => Some(a.join(b)),
        }
    }
}

/// Whether a class of kind `derived` may extend one of kind `base` (section 7.1.3).
fn may_extend(derived: ClassKind, base: ClassKind) -> bool {
    match derived {
        ClassKind::Model => matches!(base, ClassKind::Model | ClassKind::Block | ClassKind::Record),
        ClassKind::Block => matches!(base, ClassKind::Block | ClassKind::Record),
        ClassKind::Connector => matches!(base, ClassKind::Connector | ClassKind::Record | ClassKind::Type),
        other => base == other,
    }
}

/// How names resolve in an expression: the variables of an instance, or a function's locals.
enum Names<'n> {
    Instance(&'n str),
    Function(&'n HashMap<String, usize>),
}

impl<'a> Flattener<'a> {
    fn expression(&mut self, e: &'a ast::Expr, prefix: &str, scope: &Scoped<'a>, locals: Option<&HashMap<String, usize>>) -> Result<Expr, Diagnostic> {
        let names = match locals {
            Some(l) => Names::Function(l),
            None => Names::Instance(prefix),
        };
        self.expr(e, &names, scope)
    }

    /// [`Flattener::expression`] with its type.
    fn typed_expression(&mut self, e: &'a ast::Expr, prefix: &str, scope: &Scoped<'a>) -> Result<(Expr, Ty), Diagnostic> {
        self.typed(e, &Names::Instance(prefix), scope)
    }

    fn expr(&mut self, e: &'a ast::Expr, names: &Names, scope: &Scoped<'a>) -> Result<Expr, Diagnostic> {
        self.typed(e, names, scope).map(|(x, _)| x)
    }

    /// The expression and its type (Modelica 3.5, 3.4 and 10.6: arithmetic on Integer and Real
    /// with Integer converted to Real, logic on Boolean, relations of two numbers or two
    /// Booleans, an `if` with a Boolean condition and branches of one kind); an array is an
    /// error here ([`Flattener::value`] is for values that may be arrays).
    fn typed(&mut self, e: &'a ast::Expr, names: &Names, scope: &Scoped<'a>) -> Result<(Expr, Ty), Diagnostic> {
        self.value(e, names, scope)?.into_scalar(e.span)
    }

    /// [`Flattener::typed`] of the scalar expressions [`Flattener::value`] does not take apart.
    fn scalar_typed(&mut self, e: &'a ast::Expr, names: &Names, scope: &Scoped<'a>) -> Result<(Expr, Ty), Diagnostic> {
        Ok(match &e.kind {
            ExprKind::Real(x) => (Expr::Const(*x), Ty::Real),
            ExprKind::Integer(x) => (Expr::Const(*x as f64), Ty::Integer),
            ExprKind::Boolean(b) => (Expr::Const(if *b { 1.0 } else { 0.0 }), Ty::Boolean),
            ExprKind::String(_) => return Err(Diagnostic::unsupported("String expressions", e.span)),
            ExprKind::Time => match names {
                Names::Function(_) => return Err(err("`time` cannot be used in a function", e.span)),
                Names::Instance(_) if matches!(scope.class.kind, ClassKind::Record | ClassKind::Connector) => {
                    return Err(err("`time` is not available in a record or connector, only in models and blocks (Modelica specification, section 3.6.7)", e.span))
                }
                Names::Instance(_) => (Expr::Time, Ty::Real),
            },
            ExprKind::Ref(name) => {
                let x = match self.reference(name, names) {
                    Ok(x) => x,
                    Err(e) => match self.enumeration_literal(name, scope).or_else(|| self.package_constant(name, scope, 0)) {
                        Some(constant) => return Ok(constant),
                        None => return Err(e),
                    },
                };
                if let (Names::Instance(_), Some(written)) = (names, &self.written_in) {
                    let first = &name.parts[0];
                    if !self.declares(written, &first.text, 0) {
                        return Err(err(
                            format!("`{}` is not declared in `{}`, where this equation is written, nor in its base classes (Modelica specification, section 5.3: an equation sees the names of the class it is written in)", first.text, written.class.name.text),
                            first.span,
                        ));
                    }
                }
                let ty = match (names, &x) {
                    (Names::Instance(prefix), _) => self.index.get(&format!("{prefix}{name}")).map_or(Ty::Any, |&i| self.ty_of(i)),
                    _ => Ty::Any,
                };
                (x, ty)
            }
            ExprKind::Unary { .. }
            | ExprKind::Binary { .. }
            | ExprKind::If { .. }
            | ExprKind::Array(_)
            | ExprKind::Matrix(_)
            | ExprKind::Indexed(_)
            | ExprKind::Range { .. }
            | ExprKind::End
            | ExprKind::Comprehension { .. } => return self.typed(e, names, scope),
            ExprKind::Call { function, args, named } => self.call(e, function, args, named, names, scope)?,
        })
    }

    /// A unary operation on a scalar operand of type `t` (span `operand`).
    pub(super) fn unary_scalar(&mut self, op: ast::UnaryOp, (a, t): (Expr, Ty), operand: ast::Span) -> Result<(Expr, Ty), Diagnostic> {
        Ok(match op {
            ast::UnaryOp::Neg => (Expr::neg(a), t.numeric("the operand of unary minus", operand)?),
            ast::UnaryOp::Plus => (a, t.numeric("the operand of unary plus", operand)?),
            ast::UnaryOp::Not => {
                t.boolean("the operand of `not`", operand)?;
                let negated = match a.constant() {
                    Some(x) => Expr::Const(if x == 0.0 { 1.0 } else { 0.0 }),
                    None => Expr::Not(Box::new(a)),
                };
                (negated, Ty::Boolean)
            }
        })
    }

    /// A binary operation on scalar operands `a` (span `lhs`) and `b` (span `rhs`); an
    /// element-wise operator acts as its scalar one. `instance`: in a model's equations, where
    /// relations may generate events.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn binary_scalar(&mut self, op: ast::BinaryOp, (a, ta): (Expr, Ty), (b, tb): (Expr, Ty), instance: bool, span: ast::Span, lhs: ast::Span, rhs: ast::Span) -> Result<(Expr, Ty), Diagnostic> {
        use ast::BinaryOp as B;
        // Constant operands fold, so that constants of Boolean expressions are constants.
        let truth = |v: bool| Expr::Const(if v { 1.0 } else { 0.0 });
        let numbers = ta != Ty::Boolean && tb != Ty::Boolean && instance;
        let mut compare = |r: Relation| match (a.constant(), b.constant()) {
            (Some(x), Some(y)) => truth(r.apply(x, y)),
            _ if numbers => self.relation(r, a.clone(), b.clone(), span),
            _ => Expr::Compare(r, Box::new(a.clone()), Box::new(b.clone())),
        };
        let both = |f: fn(bool, bool) -> bool, make: fn(Box<Expr>, Box<Expr>) -> Expr| match (a.constant(), b.constant()) {
            (Some(x), Some(y)) => truth(f(x != 0.0, y != 0.0)),
            _ => make(Box::new(a.clone()), Box::new(b.clone())),
        };
        let arithmetic = |what: &str| -> Result<Ty, Diagnostic> {
            let l = ta.numeric(&format!("the left operand of {what}"), lhs)?;
            let r = tb.numeric(&format!("the right operand of {what}"), rhs)?;
            Ok(l.join(r))
        };
        let relation = || -> Result<Ty, Diagnostic> {
            match (ta, tb) {
                (Ty::Boolean, Ty::Boolean) | (Ty::Any, _) | (_, Ty::Any) => Ok(Ty::Boolean),
                (Ty::Enumeration(a), Ty::Enumeration(b)) if a == b => Ok(Ty::Boolean),
                (Ty::Enumeration(_), _) | (_, Ty::Enumeration(_)) => Err(err(format!("a relation compares values of one enumeration type, not {} with {}", ta.described(), tb.described()), span)),
                (Ty::Boolean, _) | (_, Ty::Boolean) => Err(err(format!("a relation compares two numbers or two Booleans, not {} with {}", ta.described(), tb.described()), span)),
                _ => Ok(Ty::Boolean),
            }
        };
        let logic = |what: &str| -> Result<Ty, Diagnostic> {
            ta.boolean(&format!("the left operand of `{what}`"), lhs)?;
            tb.boolean(&format!("the right operand of `{what}`"), rhs)?;
            Ok(Ty::Boolean)
        };
        Ok(match op {
            B::Add | B::ElemAdd => (Expr::add(a, b), arithmetic("`+`")?),
            B::Sub | B::ElemSub => (Expr::sub(a, b), arithmetic("`-`")?),
            B::Mul | B::ElemMul => (Expr::mul(a, b), arithmetic("`*`")?),
            // `/` and `^` of Integers are Real (Modelica 3.5, 3.4).
            B::Div | B::ElemDiv => (Expr::div(a, b), arithmetic("`/`")?.join(Ty::Real)),
            B::Pow | B::ElemPow => (Expr::pow(a, b), arithmetic("`^`")?.join(Ty::Real)),
            B::Lt => (compare(Relation::Less), relation()?),
            B::Le => (compare(Relation::LessEqual), relation()?),
            B::Gt => (compare(Relation::Greater), relation()?),
            B::Ge => (compare(Relation::GreaterEqual), relation()?),
            B::Eq => (compare(Relation::Equal), relation()?),
            B::Ne => (compare(Relation::NotEqual), relation()?),
            B::And => (both(|x, y| x && y, Expr::And), logic("and")?),
            B::Or => (both(|x, y| x || y, Expr::Or), logic("or")?),
        })
    }

    /// The value of a parameter expression whose parameters have known values (bindings of
    /// constants and other such parameters, or start values); `None` otherwise.
    fn parameter_value(&self, e: &Expr) -> Option<f64> {
        fn value(this: &Flattener, i: usize, depth: usize) -> Option<f64> {
            let v = &this.variables[i];
            if !v.is_parameter() || depth > 64 {
                return None;
            }
            let e = v.binding.as_ref().or(v.start.as_ref());
            match e {
                None => Some(0.0),
                Some(e) => {
                    let known: Option<Vec<f64>> = e.variables().iter().map(|&w| value(this, w, depth + 1)).collect();
                    let known = known?;
                    let vars = e.variables();
                    Some(e.eval(&|w| known[vars.iter().position(|&x| x == w).unwrap_or(0)], 0.0, &|_, _| f64::NAN)).filter(|x| x.is_finite())
                }
            }
        }
        if has_time_or_call(e) {
            return None;
        }
        let vars = e.variables();
        let known: Vec<f64> = vars.iter().map(|&w| value(self, w, 0)).collect::<Option<_>>()?;
        Some(e.eval(&|w| known[vars.iter().position(|&x| x == w).unwrap_or(0)], 0.0, &|_, _| f64::NAN)).filter(|x| x.is_finite())
    }

    /// A parameter an if-equation's structure depends on: a constant of its value from here on.
    fn make_structural(&mut self, p: usize) {
        if let Some(value) = self.parameter_value(&Expr::Var(p)) {
            let v = &mut self.variables[p];
            v.variability = Variability::Constant;
            v.binding = Some(Expr::Const(value));
            self.constants.insert(p, value);
        }
    }

    /// A constant that `name` reaches through classes rather than instances (section 5.3): a
    /// package's (`Modelica.Constants.pi`) or an enclosing class's (`x` declared `constant` in
    /// a class around the scope), with its value and type. `None` when there is none.
    fn package_constant(&mut self, name: &Name, scope: &Scoped<'a>, depth: usize) -> Option<(Expr, Ty)> {
        if depth > 16 {
            return None;
        }
        // An imported constant (`import Modelica.Constants.pi;`, then `pi`).
        let chain = scope.parents.iter().copied().chain([scope.class]).rev();
        for class in chain {
            if let Some(target) = imported(class, name) {
                let top = Scoped::new(scope.class, Vec::new());
                return self.package_constant(&target, &top, depth + 1);
            }
        }
        let last = name.parts.last()?;
        let classes: Vec<Scoped<'a>> = if name.parts.len() > 1 {
            let path = Name { parts: name.parts[..name.parts.len() - 1].to_vec(), span: name.span };
            let class = self.lookup.class(&path, Some(scope))?;
            if class.class.partial {
                return None; // no lookup inside a partial class (section 5.3.2)
            }
            vec![class]
        } else {
            // The scope's enclosing classes, innermost first, up to an encapsulated one.
            let mut chain = Vec::new();
            let mut inner = scope.class;
            for k in (0..scope.parents.len()).rev() {
                if inner.encapsulated {
                    break;
                }
                chain.push(Scoped { class: scope.parents[k], parents: scope.parents[..k].to_vec(), overrides: scope.overrides.clone() });
                inner = scope.parents[k];
            }
            chain
        };
        for mut class in classes {
            // A short class (`package M = P`, also a redeclared one) stands for its base.
            for _ in 0..MAX_INSTANCE_DEPTH {
                let ClassBody::Short { base, .. } = &class.class.body else { break };
                let Some(b) = self.lookup.class(base, Some(&class)) else { break };
                class = b;
            }
            let ClassBody::Long { elements, .. } = &class.class.body else { continue };
            // The first class that declares the name decides (a non-constant shadows).
            let Some(element) = elements.iter().find(|e| match e {
                Element::Component(c) => c.name.text == last.text,
                Element::Class(c) => c.name.text == last.text,
                _ => false,
            }) else {
                continue;
            };
            let Element::Component(decl) = element else { return None };
            if decl.prefixes.variability != Some(ast::Variability::Constant) || (name.parts.len() > 1 && decl.prefixes.visibility == ast::Visibility::Protected) {
                return None;
            }
            let binding = decl.binding()?;
            let outer = self.written_in.take();
            let typed = self.with_events(false, |this| this.typed(binding, &Names::Instance(""), &class));
            self.written_in = outer;
            let (value, ty) = typed.ok()?;
            let declared = match decl.type_name.to_string().as_str() {
                "Integer" => Ty::Integer,
                "Boolean" => Ty::Boolean,
                _ => Ty::Real,
            };
            return value.constant().map(|c| (Expr::Const(c), if ty == Ty::Any { declared } else { declared.unite(ty).unwrap_or(declared) }));
        }
        None
    }

    /// The kind of the class of component `name` declared in `class` or one of its bases,
    /// when it is of a class (not a built-in type).
    fn component_kind(&self, class: &Scoped<'a>, name: &str, depth: usize) -> Option<ClassKind> {
        let ClassBody::Long { elements, .. } = &class.class.body else { return None };
        if depth > 32 {
            return None;
        }
        elements.iter().find_map(|e| match e {
            Element::Component(c) if c.name.text == name => match self.resolve_type(&c.type_name, class) {
                Ok(Resolved::Class(k, _)) => Some(k.class.kind),
                _ => None,
            },
            Element::Extends { base, .. } => self.lookup.class(base, Some(class)).and_then(|b| self.component_kind(&b, name, depth + 1)),
            _ => None,
        })
    }

    /// A function named through a component (`a.f` with `a` of a class that holds `f`,
    /// section 5.3.2): looked up in the component's class.
    fn function_via_component(&self, name: &Name, scope: &Scoped<'a>) -> Option<Scoped<'a>> {
        if name.parts.len() < 2 {
            return None;
        }
        let ClassBody::Long { elements, .. } = &scope.class.body else { return None };
        let decl = elements.iter().find_map(|e| match e {
            // Not through an array of components (section 5.3.2), nor a conditional one (4.4.5).
            Element::Component(c) if c.name.text == name.parts[0].text && c.dimensions.is_empty() && c.condition.is_none() => Some(c),
            _ => None,
        })?;
        let Ok(Resolved::Class(class, _)) = self.resolve_type(&decl.type_name, scope) else { return None };
        let rest = Name { parts: name.parts[1..].to_vec(), span: name.span };
        let found = self.lookup.class(&rest, Some(&class))?;
        // Reached from outside the component's class: a protected function is not (section 4.1).
        (found.class.kind == ClassKind::Function && found.class.visibility != ast::Visibility::Protected).then_some(found)
    }

    /// Whether `class` or one of its base classes declares a component `name`.
    fn declares(&self, class: &Scoped<'a>, name: &str, depth: usize) -> bool {
        let ClassBody::Long { elements, .. } = &class.class.body else { return true };
        depth > 32
            || elements.iter().any(|e| match e {
                Element::Component(c) => c.name.text == name,
                Element::Extends { base, .. } => self.lookup.class(base, Some(class)).is_none_or(|b| self.declares(&b, name, depth + 1)),
                Element::Class(_) | Element::Import { .. } => false,
            })
    }

    /// An error where `name`, seen from the instance `prefix`, reaches into a conditional
    /// component, which only modifications and connections may name (section 4.4.5).
    pub(super) fn not_conditional(&self, name: &Name, prefix: &str) -> Result<(), Diagnostic> {
        for k in 1..=name.parts.len() {
            let path = format!("{prefix}{}", name.parts[..k].iter().map(|p| p.text.as_str()).collect::<Vec<_>>().join("."));
            if self.conditional.contains(&path) {
                return Err(err(format!("`{}` is a conditional component: it can be modified and connected, not used in an expression (Modelica specification, section 4.4.5)", name.parts[k - 1].text), name.span));
            }
        }
        Ok(())
    }

    fn reference(&mut self, name: &Name, names: &Names) -> Result<Expr, Diagnostic> {
        let text = name.to_string();
        match names {
            Names::Function(locals) => locals
                .get(&text)
                .map(|&i| Expr::Var(i))
                .ok_or_else(|| err(format!("unknown variable `{text}` in the function"), name.span)),
            Names::Instance(prefix) => {
                // Dot notation reaches no protected element of another instance (section 4.1).
                for k in 2..=name.parts.len() {
                    let reached = format!("{prefix}{}", name.parts[..k].iter().map(|p| p.text.as_str()).collect::<Vec<_>>().join("."));
                    if self.protected.contains(&reached) {
                        return Err(err(format!("`{}` is protected in its class and cannot be reached as `{text}` from outside it (Modelica specification, section 4.1)", name.parts[k - 1].text), name.span));
                    }
                }
                self.not_conditional(name, prefix)?;
                let full = format!("{prefix}{text}");
                let i = *self.index.get(&full).ok_or_else(|| err(format!("unknown variable `{text}`"), name.span))?;
                Ok(match self.constants.get(&i) {
                    Some(&c) => Expr::Const(c),
                    None => Expr::Var(i),
                })
            }
        }
    }

    /// The variable `der(x)` of variable `x`, made at its first use.
    fn derivative_variable(&mut self, x: usize, span: ast::Span) -> usize {
        let der_name = format!("der({})", self.variables[x].name);
        if let Some(&i) = self.index.get(&der_name) {
            return i;
        }
        let state = &self.variables[x];
        let mut v = Variable::new(der_name.clone(), Type::Real, Variability::Continuous, Causality::Local, origin(span));
        v.derivative_of = Some(x);
        v.unit = state.unit.as_ref().map(|u| if u == "1" { "1/s".into() } else { format!("{u}/s") });
        if v.unit.as_deref().is_some_and(|u| crate::units::parse(u).is_none()) {
            v.unit = None;
        }
        self.variables.push(v);
        self.index.insert(der_name, self.variables.len() - 1);
        self.variables.len() - 1
    }

    fn call(
        &mut self,
        e: &'a ast::Expr,
        function: &Name,
        args: &'a [ast::Expr],
        named: &'a [(ast::Ident, ast::Expr)],
        names: &Names,
        scope: &Scoped<'a>,
    ) -> Result<(Expr, Ty), Diagnostic> {
        let fname = function.to_string();
        match fname.as_str() {
            "Integer" => {
                // The position of an enumeration literal (section 4.9.5.2).
                let [arg] = args else { return Err(err("Integer() takes one argument", e.span)) };
                let (x, t) = self.typed(arg, names, scope)?;
                if !matches!(t, Ty::Enumeration(_) | Ty::Any) {
                    return Err(err(format!("Integer() converts an enumeration value, not {}", t.described()), arg.span));
                }
                return Ok((x, Ty::Integer));
            }
            "integer" => {
                // The largest Integer not greater than the argument (section 3.7.1).
                let [arg] = args else { return Err(err("integer() takes one argument", e.span)) };
                let (x, t) = self.typed(arg, names, scope)?;
                t.numeric("the argument of integer()", arg.span)?;
                return Ok((Expr::call(Builtin::Floor, vec![x]), Ty::Integer));
            }
            _ => {}
        }
        if let Some(result) = self.event_operator(e, &fname, args, names, scope) {
            return result;
        }
        if UNSUPPORTED_CALLS.contains(&fname.as_str()) {
            return Err(Diagnostic::unsupported(&fname, function.span));
        }
        if let Some(b) = Builtin::from_name(&fname) {
            if !named.is_empty() {
                return Err(err(format!("{fname}() takes no named arguments"), e.span));
            }
            if args.len() != b.arity() {
                return Err(err(format!("{fname}() takes {} argument(s), not {}", b.arity(), args.len()), e.span));
            }
            let mut values = Vec::with_capacity(args.len());
            for a in args {
                values.push(self.typed(a, names, scope)?);
            }
            return builtin_of_scalars(b, e, args, values);
        }
        let class = self
            .lookup
            .class(function, Some(scope))
            .or_else(|| self.function_via_component(function, scope))
            .ok_or_else(|| err(format!("unknown function `{fname}`"), function.span))?;
        if class.class.kind != ClassKind::Function {
            return Err(err(format!("`{fname}` is a {}, not a function", class.class.kind.keyword()), function.span));
        }
        let index = self.function(&class)?;
        let f = self.functions[index].clone();
        let mut values: Vec<Option<Expr>> = vec![None; f.inputs.len()];
        if args.len() > f.inputs.len() {
            return Err(err(format!("{fname}() takes {} argument(s), not {}", f.inputs.len(), args.len()), e.span));
        }
        for (k, a) in args.iter().enumerate() {
            values[k] = Some(self.function_argument(a, names, scope)?);
        }
        for (n, a) in named {
            let k = f.inputs.iter().position(|i| *i == n.text).ok_or_else(|| err(format!("{fname}() has no input `{}`", n.text), n.span))?;
            values[k] = Some(self.function_argument(a, names, scope)?);
        }
        let defaults = self.function_defaults.get(&index).cloned().unwrap_or_default();
        let mut out = Vec::with_capacity(values.len());
        for (k, v) in values.into_iter().enumerate() {
            match v.or_else(|| defaults.get(k).cloned().flatten()) {
                Some(v) => out.push(v),
                None => return Err(err(format!("{fname}(): no value for input `{}`", f.inputs[k]), e.span)),
            }
        }
        Ok((Expr::Function(index, out), Ty::Any))
    }

    /// An argument of a user function (its inputs are scalars).
    fn function_argument(&mut self, a: &'a ast::Expr, names: &Names, scope: &Scoped<'a>) -> Result<Expr, Diagnostic> {
        let v = self.value(a, names, scope)?;
        if !v.is_scalar() {
            return Err(Diagnostic::unsupported("vectorized calls of user functions (a function of scalars applied to an array)", a.span));
        }
        v.into_scalar(a.span).map(|(x, _)| x)
    }

    /// Flattens a function class once; returns its index.
    fn function(&mut self, class: &Scoped<'a>) -> Result<usize, Diagnostic> {
        let qualified = class.parents.iter().map(|c| c.name.text.as_str()).chain([class.class.name.text.as_str()]).collect::<Vec<_>>().join(".");
        if let Some(&i) = self.function_index.get(&qualified) {
            return Ok(i);
        }
        let ClassBody::Long { elements, algorithms, equations, initial_equations, initial_algorithms, .. } = &class.class.body else {
            return Err(Diagnostic::unsupported("a short-form function", class.class.name.span));
        };
        // What a function may contain (Modelica specification, section 12.2).
        if let Some(eq) = equations.first().or(initial_equations.first()) {
            return Err(err("a function has no equations (use an algorithm section) (Modelica specification, section 12.2)", eq.span()));
        }
        if let Some(a) = initial_algorithms.first() {
            return Err(err("a function has no initial algorithm (Modelica specification, section 12.2)", a.span));
        }
        if let Some(a) = algorithms.get(1) {
            return Err(err("a function has at most one algorithm section (Modelica specification, section 12.2)", a.span));
        }
        if class.class.partial {
            return Err(err(format!("the function `{}` is partial and cannot be called (Modelica specification, section 12.2)", class.class.name.text), class.class.name.span));
        }
        let (mut inputs, mut output, mut protected): (Vec<&ast::ComponentDecl>, Vec<&ast::ComponentDecl>, Vec<&ast::ComponentDecl>) = (vec![], vec![], vec![]);
        for element in elements {
            match element {
                Element::Component(c) => {
                    if !c.type_name.is("Real") && !c.type_name.is("Integer") && !c.type_name.is("Boolean") {
                        return Err(Diagnostic::unsupported("function variables of a type other than Real, Integer or Boolean", c.type_name.span));
                    }
                    if !c.dimensions.is_empty() {
                        return Err(Diagnostic::unsupported("arrays in functions", c.name.span));
                    }
                    match c.prefixes.causality {
                        Some(ast::Causality::Input) => inputs.push(c),
                        Some(ast::Causality::Output) => output.push(c),
                        None if c.prefixes.visibility == ast::Visibility::Public => {
                            return Err(err(format!("`{}` is a public component of a function that is neither input nor output (Modelica specification, section 12.2)", c.name.text), c.name.span));
                        }
                        None => protected.push(c),
                    }
                }
                Element::Extends { span, .. } => return Err(Diagnostic::unsupported("extends in a function", *span)),
                Element::Class(c) => return Err(Diagnostic::unsupported("a class inside a function", c.name.span)),
                Element::Import { span, .. } => return Err(Diagnostic::unsupported("import in a function", *span)),
            }
        }
        let [out] = output.as_slice() else {
            return Err(if output.is_empty() {
                err(format!("function `{}` has no output", class.class.name.text), class.class.name.span)
            } else {
                Diagnostic::unsupported("functions with several outputs", output[1].span)
            });
        };
        let mut locals: HashMap<String, usize> = HashMap::new();
        let all: Vec<&ast::ComponentDecl> = inputs.iter().chain([out]).chain(protected.iter()).copied().collect();
        for (k, c) in all.iter().enumerate() {
            locals.insert(c.name.text.clone(), k);
        }
        let index = self.functions.len();
        self.function_index.insert(qualified.clone(), index);
        self.functions.push(Function {
            name: qualified,
            inputs: inputs.iter().map(|c| c.name.text.clone()).collect(),
            output: out.name.text.clone(),
            locals: protected.iter().map(|c| c.name.text.clone()).collect(),
            defaults: Vec::new(),
            body: Vec::new(),
        });
        let mut input_defaults = Vec::new();
        for c in &inputs {
            input_defaults.push(match c.binding() {
                Some(b) => Some(self.expression(b, "", class, Some(&locals))?),
                None => None,
            });
        }
        let mut defaults = Vec::new();
        for (k, c) in all.iter().enumerate().skip(inputs.len()) {
            if let Some(b) = c.binding() {
                defaults.push((k, self.expression(b, "", class, Some(&locals))?));
            }
        }
        let mut body = Vec::new();
        self.function_stack.push(index);
        let flattened: Result<(), Diagnostic> = algorithms.iter().flat_map(|a| &a.statements).try_for_each(|s| {
            body.push(self.statement(s, class, &mut locals)?);
            Ok(())
        });
        self.function_stack.pop();
        flattened?;
        let f = &mut self.functions[index];
        f.defaults = defaults;
        f.body = body;
        self.function_defaults.insert(index, input_defaults);
        Ok(index)
    }

    fn statement(&mut self, s: &'a ast::Statement, scope: &Scoped<'a>, locals: &mut HashMap<String, usize>) -> Result<Statement, Diagnostic> {
        let block = |this: &mut Self, body: &'a [ast::Statement], locals: &mut HashMap<String, usize>| -> Result<Vec<Statement>, Diagnostic> {
            body.iter().map(|s| this.statement(s, scope, locals)).collect()
        };
        Ok(match s {
            ast::Statement::Assert { span, .. } => return Err(Diagnostic::unsupported("assert in a function", *span)),
            ast::Statement::Assign { target, value, .. } => {
                if target.has_subscripts() {
                    return Err(Diagnostic::unsupported("arrays in functions", target.span));
                }
                let target = &target.name;
                let i = *locals.get(&target.to_string()).ok_or_else(|| err(format!("unknown variable `{target}` in the function"), target.span))?;
                let current = *self.function_stack.last().expect("a statement of the function being flattened");
                if i < self.functions[current].inputs.len() {
                    return Err(err(format!("`{target}` is an input of the function and cannot be assigned (Modelica specification, section 12.2)"), target.span));
                }
                Statement::Assign(i, self.expression(value, "", scope, Some(locals))?)
            }
            ast::Statement::If { branches, otherwise, .. } => {
                let mut out = Vec::new();
                for (c, b) in branches {
                    let c = self.expression(c, "", scope, Some(locals))?;
                    out.push((c, block(self, b, locals)?));
                }
                Statement::If(out, block(self, otherwise, locals)?)
            }
            ast::Statement::For { indices, body, span } => {
                // In a function: one index over a range `start:stop` or `start:step:stop`.
                let [ast::ForIndex { index, range: Some(ast::Expr { kind: ExprKind::Range { start, step, stop }, .. }) }] = indices.as_slice() else {
                    return Err(Diagnostic::unsupported("a for-loop in a function over anything but one range `start:stop`", *span));
                };
                let from = self.expression(start, "", scope, Some(locals))?;
                let step = match step {
                    Some(st) => self.expression(st, "", scope, Some(locals))?,
                    None => Expr::Const(1.0),
                };
                let to = self.expression(stop, "", scope, Some(locals))?;
                // The loop index is a new local for the body.
                let slot = locals.len();
                let previous = locals.insert(index.text.clone(), slot);
                let current = *self.function_stack.last().expect("a statement of the function being flattened");
                let f = &mut self.functions[current];
                f.locals.push(index.text.clone());
                let body = block(self, body, locals)?;
                match previous {
                    Some(p) => {
                        locals.insert(index.text.clone(), p);
                    }
                    None => {
                        locals.remove(&index.text);
                    }
                }
                Statement::For { index: slot, from, step, to, body }
            }
            ast::Statement::While { condition, body, .. } => {
                let c = self.expression(condition, "", scope, Some(locals))?;
                Statement::While(c, block(self, body, locals)?)
            }
            ast::Statement::Return { .. } => Statement::Return,
            ast::Statement::Break { .. } => Statement::Break,
        })
    }

    /// `assert(condition, message, level)`: the condition a Boolean, the message a string
    /// literal, the level `AssertionLevel.error` (the default) or `AssertionLevel.warning`
    /// (Modelica specification, section 8.3.7).
    fn assertion(&mut self, call: &'a ast::Expr, prefix: &str, scope: &Scoped<'a>, span: ast::Span) -> Result<crate::flat::Assertion, Diagnostic> {
        let ExprKind::Call { args, named, .. } = &call.kind else { unreachable!("the parser makes an assert equation of a call") };
        let mut condition = args.first();
        let mut message = args.get(1);
        let mut level = args.get(2);
        if args.len() > 3 {
            return Err(err(format!("assert() takes at most 3 arguments, not {}", args.len()), span));
        }
        for (name, value) in named {
            match name.text.as_str() {
                "condition" => condition = Some(value),
                "message" => message = Some(value),
                "level" => level = Some(value),
                other => return Err(err(format!("assert() has no argument `{other}` (condition, message, level)"), name.span)),
            }
        }
        let (Some(condition), Some(message)) = (condition, message) else {
            return Err(err("assert() needs a condition and a message", span));
        };
        let (condition_expr, ty) = self.typed_expression(condition, prefix, scope)?;
        ty.boolean("the condition of assert()", condition.span)?;
        // An assertion that holds whatever the values never shows its message, which is then
        // not evaluated (section 8.3.7).
        if condition_expr.constant().is_some_and(|c| c != 0.0) {
            return Ok(crate::flat::Assertion { condition: condition_expr, message: String::new(), warning: false, origin: origin(span) });
        }
        let Some(text) = &message_text(message) else {
            return Err(Diagnostic::unsupported("an assert message that is not made of string literals and String(…) of values", message.span));
        };
        let warning = match level.map(|l| &l.kind) {
            None => false,
            Some(ExprKind::Ref(n)) if n.to_string().ends_with("AssertionLevel.warning") => true,
            Some(ExprKind::Ref(n)) if n.to_string().ends_with("AssertionLevel.error") => false,
            Some(_) => return Err(err("the level of assert() is AssertionLevel.error or AssertionLevel.warning", level.map_or(span, |l| l.span))),
        };
        if !warning && condition_expr.constant() == Some(0.0) && self.if_branches == 0 {
            return Err(err(format!("this assertion is violated whatever the values: {text:?} (Modelica specification, section 8.3.7)"), condition.span));
        }
        Ok(crate::flat::Assertion { condition: condition_expr, message: text.clone(), warning, origin: origin(span) })
    }

    /// `for i in r, j in s loop body end for`: the body once per value of the indices, the
    /// first index outermost (section 8.3.2).
    fn for_equation(&mut self, indices: &'a [ast::ForIndex], body: &'a [ast::Equation], prefix: &str, scope: &Scoped<'a>, out: &mut Vec<Equation>) -> Result<(), Diagnostic> {
        let Some((first, rest)) = indices.split_first() else {
            return body.iter().try_for_each(|e| self.equation(e, prefix, scope, out));
        };
        self.for_each(first, body, &Names::Instance(prefix), scope, |this| this.for_equation(rest, body, prefix, scope, out))
    }

    /// Residuals of one equation (an if-equation gives one per equation of its branches).
    fn equation(&mut self, eq: &'a ast::Equation, prefix: &str, scope: &Scoped<'a>, out: &mut Vec<Equation>) -> Result<(), Diagnostic> {
        let outer = self.written_in.replace(scope.clone());
        let result = self.equation_in_scope(eq, prefix, scope, out);
        self.written_in = outer;
        result
    }

    fn equation_in_scope(&mut self, eq: &'a ast::Equation, prefix: &str, scope: &Scoped<'a>, out: &mut Vec<Equation>) -> Result<(), Diagnostic> {
        match eq {
            ast::Equation::Simple { lhs, rhs, span, .. } => {
                let names = Names::Instance(prefix);
                let (l, r) = self.with_events(true, |this| -> Result<_, Diagnostic> { Ok((this.value(lhs, &names, scope)?, this.value(rhs, &names, scope)?)) })?;
                if l.shape != r.shape {
                    return Err(err(format!("the two sides of this equation have different sizes, {} and {}", arrays::shown(&l.shape), arrays::shown(&r.shape)), *span));
                }
                // An array equation is one equation per element (section 10.6.1).
                for (a, b) in l.elements.into_iter().zip(r.elements) {
                    out.push(self.simple_equation((a, l.ty), (b, r.ty), *span)?);
                }
            }
            ast::Equation::For { indices, body, .. } => self.for_equation(indices, body, prefix, scope, out)?,
            ast::Equation::When { branches, span } => self.when_equation(branches, *span, prefix, scope, out)?,
            ast::Equation::Connect { a, b, span } => self.connect_references(a, b, *span, prefix, scope)?,
            ast::Equation::Reinit { span, .. } | ast::Equation::Terminate { span, .. } => {
                return Err(err("reinit and terminate belong in a when-equation (Modelica specification, sections 8.3.6 and 8.3.8)", *span));
            }
            ast::Equation::Assert { call, span } => {
                let assertion = self.assertion(call, prefix, scope, *span)?;
                self.assertions.push(assertion);
            }
            ast::Equation::If { branches, otherwise, span, .. } => {
                if let Some(a) = branches.iter().flat_map(|(_, b)| b).chain(otherwise).find(|e| matches!(e, ast::Equation::When { .. })) {
                    return Err(Diagnostic::unsupported("when inside an if-equation", a.span()));
                }
                // connect() in an if-equation: under conditions of known parameters only, and
                // then only the selected branch is flattened (section 8.3.4).
                if let Some(a) = branches.iter().flat_map(|(_, b)| b).chain(otherwise).find(|e| matches!(e, ast::Equation::Connect { .. })) {
                    let mut selected: Option<&'a Vec<ast::Equation>> = None;
                    for (c, body) in branches {
                        let (x, _) = self.typed_expression(c, prefix, scope)?;
                        let Some(value) = self.parameter_value(&x) else {
                            return Err(err("connect() in an if-equation needs conditions of parameters with known values (Modelica specification, section 8.3.4)", a.span()));
                        };
                        for p in x.variables() {
                            self.make_structural(p);
                        }
                        if value != 0.0 {
                            selected = Some(body);
                            break;
                        }
                    }
                    for e in selected.unwrap_or(otherwise) {
                        self.equation(e, prefix, scope, out)?;
                    }
                    return Ok(());
                }
                // An assertion in a branch holds where the branch is taken: `not taken or c`.
                let guard = |this: &mut Self, taken: Expr, from: usize| {
                    for a in &mut this.assertions[from..] {
                        let condition = std::mem::replace(&mut a.condition, Expr::Const(1.0));
                        a.condition = Expr::Or(Box::new(Expr::Not(Box::new(taken.clone()))), Box::new(condition));
                    }
                };
                let mut lists = Vec::new();
                let mut earlier: Option<Expr> = None;
                for (c, body) in branches {
                    let (c, c_ty) = {
                        let span = c.span;
                        let (x, t) = self.with_events(true, |this| this.typed_expression(c, prefix, scope))?;
                        (x, (t, span))
                    };
                    c_ty.0.boolean("the condition of an if-equation", c_ty.1)?;
                    let mut residuals = Vec::new();
                    let from = self.assertions.len();
                    self.if_branches += 1;
                    let flattened: Result<(), Diagnostic> = body.iter().try_for_each(|e| self.equation(e, prefix, scope, &mut residuals));
                    self.if_branches -= 1;
                    flattened?;
                    let taken = match &earlier {
                        None => c.clone(),
                        Some(e) => Expr::And(Box::new(c.clone()), Box::new(Expr::Not(Box::new(e.clone())))),
                    };
                    guard(self, taken, from);
                    earlier = Some(match earlier {
                        None => c.clone(),
                        Some(e) => Expr::Or(Box::new(e), Box::new(c.clone())),
                    });
                    lists.push((c, residuals));
                }
                let mut otherwise_residuals = Vec::new();
                let from = self.assertions.len();
                self.if_branches += 1;
                let flattened: Result<(), Diagnostic> = otherwise.iter().try_for_each(|e| self.equation(e, prefix, scope, &mut otherwise_residuals));
                self.if_branches -= 1;
                flattened?;
                if let Some(e) = earlier {
                    guard(self, Expr::Not(Box::new(e)), from);
                }
                let n = otherwise_residuals.len();
                let without_equations = n == 0 && lists.iter().all(|(_, r)| r.is_empty());
                if without_equations {
                    return Ok(()); // assertions only
                }
                if lists.iter().any(|(_, r)| r.len() != n) || otherwise.is_empty() {
                    // Branches of different sizes need conditions of parameters the compiler
                    // evaluates: the branch they select is the if-equation, and the
                    // parameters become constants (Modelica specification, section 8.3.4).
                    let conditions: Vec<&Expr> = lists.iter().map(|(c, _)| c).collect();
                    let Some(values) = conditions.iter().map(|c| self.parameter_value(c)).collect::<Option<Vec<f64>>>() else {
                        return Err(err(
                            "every branch of an if-equation must have the same number of equations, and an else branch is required, unless its conditions are parameter expressions of known values (Modelica specification, section 8.3.4)",
                            *span,
                        ));
                    };
                    for c in &conditions {
                        for p in c.variables() {
                            self.make_structural(p);
                        }
                    }
                    let chosen = values.iter().position(|&v| v != 0.0);
                    let selected = match chosen {
                        Some(k) => lists.swap_remove(k).1,
                        None => otherwise_residuals,
                    };
                    out.extend(selected);
                    return Ok(());
                }
                for k in 0..n {
                    // Assignments (of Integers and Booleans) stay assignments to one variable.
                    if let Some((v, value)) = &otherwise_residuals[k].assigns {
                        let mut value = value.clone();
                        for (c, r) in lists.iter().rev() {
                            match &r[k].assigns {
                                Some((w, e)) if w == v => value = Expr::if_then_else(c.clone(), e.clone(), value),
                                _ => return Err(err(format!("the branches of this if-equation compute different variables in their equation {}: an equation of Integers or Booleans computes one variable in every branch", k + 1), *span)),
                            }
                        }
                        out.push(Equation::assignment(*v, value, origin(*span)));
                        continue;
                    }
                    let mut residual = otherwise_residuals[k].residual.clone();
                    for (c, r) in lists.iter().rev() {
                        if r[k].assigns.is_some() {
                            return Err(err(format!("the branches of this if-equation compute different variables in their equation {}: an equation of Integers or Booleans computes one variable in every branch", k + 1), *span));
                        }
                        residual = Expr::if_then_else(c.clone(), r[k].residual.clone(), residual);
                    }
                    out.push(Equation::residual(residual, origin(*span)));
                }
            }
        }
        Ok(())
    }
}
