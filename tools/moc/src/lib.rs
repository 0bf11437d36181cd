//! moc: a compiler for a subset of Modelica (docs/language.md), from a `.mo` file to an FMI 2.0
//! Co-Simulation FMU on the project's runtime. Each stage is a plain data type and a function
//! to the next:
//!
//! - [`syntax`]: lexer and parser to an AST with source spans, and diagnostics;
//! - [`flatten`]: name resolution, extends, modifiers and instances → the flat model;
//! - [`flat`]: the flat model — variables and residual equations;
//! - [`expr`]: flat expressions, the tree the later stages work on;
//! - [`index`]: index reduction (Pantelides, dummy derivatives) where equations constrain states;
//! - [`blt`]: matching and Tarjan's sorting into blocks;
//! - [`analysis`]: the flat model sorted and solved block by block;
//! - [`symbolic`]: differentiation and solving for an unknown;
//! - [`interface`]: the FMU's variables as an owned `fmu_package::Interface` (the runtime's
//!   `ModelInfo` as data);
//! - [`codegen`]: Rust source implementing the runtime's `Model` trait;
//! - [`build`]: compiling that source in moc's cache and packaging the FMU;
//! - [`units`]: unit strings as SI base-unit exponents.
pub mod analysis;
pub mod blt;
pub mod build;
pub mod codegen;
pub mod expr;
pub mod flat;
pub mod flatten;
pub mod index;
pub mod interface;
pub mod rules;
pub mod symbolic;
pub mod syntax;
pub mod units;

use std::path::Path;

use syntax::{Diagnostic, SourceFile, Span};

/// A compiled model: the sorted equations, the FMU interface and the generated Rust source.
pub struct Compiled {
    pub sorted: analysis::SortedModel,
    pub info: fmu_package::Interface,
    pub source: String,
}

fn span(origin: flat::Origin) -> Span {
    Span::new(origin.start, origin.end)
}

/// moc's Modelica library (`tools/moc/library/Modelica.mo`, docs/library.md), part of moc:
/// MSL classes under their names, read when a model names `Modelica` and defines no such class.
pub const LIBRARY: &str = include_str!("../library/Modelica.mo");

/// The text moc compiles for `file`: its own, and the library after it when the file names
/// `Modelica` without defining it. Spans in the file keep their places; the library's come
/// after the file's end (see [`library_note`]).
fn with_library(file: &SourceFile, definition: &syntax::ast::StoredDefinition) -> Option<SourceFile> {
    let defines = definition.classes.iter().any(|c| c.name.text == "Modelica");
    let names = file.text.contains("Modelica.");
    (names && !defines).then(|| SourceFile::new(file.path.clone(), format!("{}\n{LIBRARY}", file.text)))
}

/// A diagnostic that points into the library, rewritten to say so: it is rendered against the
/// user's file, which does not hold the library's text.
fn library_note(d: Diagnostic, file: &SourceFile, combined: &SourceFile) -> Diagnostic {
    if (d.span.start as usize) <= file.text.len() {
        return d;
    }
    let offset = file.text.len() as u32 + 1;
    let library = SourceFile::new("moc library Modelica.mo", LIBRARY);
    let at = library.location(d.span.start.saturating_sub(offset));
    let line = library.line_text(at.line).trim().to_owned();
    debug_assert!(combined.text.len() > file.text.len());
    let mut moved = d;
    moved.span = Span::default();
    moved.with_note(format!("in moc's Modelica library, line {}: {line}", at.line))
}

/// The dotted name of the class `flatten` compiles when none is named: the file's last class,
/// inside a package its last model, block or package, and so on.
fn default_model(definition: &syntax::ast::StoredDefinition) -> Option<String> {
    use syntax::ast::{ClassBody, ClassKind, Element};
    let mut class = definition.classes.last()?;
    let mut name = class.name.text.clone();
    while class.kind == ClassKind::Package {
        let ClassBody::Long { elements, .. } = &class.body else { break };
        let Some(inner) = elements.iter().rev().find_map(|e| match e {
            Element::Class(c) if matches!(c.kind, ClassKind::Model | ClassKind::Block | ClassKind::Package) => Some(c),
            _ => None,
        }) else {
            break;
        };
        name = format!("{name}.{}", inner.name.text);
        class = inner;
    }
    Some(name)
}

/// Parses and flattens model `model` of `file` (the file's last model when `None`).
pub fn flat(file: &SourceFile, model: Option<&str>) -> Result<flat::FlatModel, Diagnostic> {
    Ok(flat_with_library(file, model)?.0)
}

/// [`flat`], and the source it read: `file` with the library after it, where it is used.
fn flat_with_library(file: &SourceFile, model: Option<&str>) -> Result<(flat::FlatModel, SourceFile), Diagnostic> {
    let definition = syntax::parse(file)?;
    let Some(combined) = with_library(file, &definition) else {
        rules::check(&definition)?;
        return Ok((flatten::flatten(&definition, model)?, file.clone()));
    };
    // The compiled class is the file's, never the library's: its last class, or inside a
    // package the package's last model or block (as flatten chooses without the library).
    let model = model.map(str::to_owned).or_else(|| default_model(&definition));
    let all = syntax::parse(&combined).map_err(|d| library_note(d, file, &combined))?;
    rules::check(&all).map_err(|d| library_note(d, file, &combined))?;
    let flat = flatten::flatten(&all, model.as_deref()).map_err(|d| library_note(d, file, &combined))?;
    Ok((flat, combined))
}

/// Parses, flattens, analyses and generates code; everything but compiling the Rust.
pub fn compile(file: &SourceFile, model: Option<&str>) -> Result<Compiled, Diagnostic> {
    let user = file;
    let (flat, combined) = flat_with_library(file, model)?;
    let file = &combined;
    let mut sorted = analysis::analyse(flat).map_err(|e| {
        let mut d = Diagnostic::error(e.message, e.origins.first().copied().map(span).unwrap_or_default());
        for other in e.origins.iter().skip(1).take(5) {
            let l = file.location(span(*other).start);
            d = d.with_note(format!("also the equation at {}:{}", file.path.display(), l));
        }
        library_note(d, user, file)
    })?;
    sorted.sites = sorted
        .equation_origins
        .iter()
        .map(|origins| match origins.as_slice() {
            [] => None,
            [one] => Some(format!("the equation at {}", site(file, *one))),
            many => {
                let shown: Vec<String> = many.iter().take(4).map(|&o| site(file, o)).collect();
                let more = if many.len() > 4 { format!("; and {} more", many.len() - 4) } else { String::new() };
                Some(format!("the {} equations of one algebraic loop, at {}{more}", many.len(), shown.join("; ")))
            }
        })
        .collect();
    sorted.assertion_sites = sorted.model.assertions.iter().map(|a| format!("{}:{}", file.path.display(), file.location(a.origin.start))).collect();
    let interface_error = |e: interface::InterfaceError, sorted: &analysis::SortedModel| {
        library_note(Diagnostic::error(e.message, span(sorted.model.variables[e.variable].origin)), user, file)
    };
    // The GUID is a hash of the generated code, which contains the GUID: generate once with a
    // placeholder, hash, generate again.
    let mut info = interface::interface(&sorted, "{00000000-0000-0000-0000-000000000000}").map_err(|e| interface_error(e, &sorted))?;
    info.guid = build::guid_of(&codegen::generate(&sorted, &info));
    let source = codegen::generate(&sorted, &info);
    Ok(Compiled { sorted, info, source })
}

/// `file:line:column: equation` of an equation, its text on one line (at most 120 characters).
fn site(file: &SourceFile, origin: flat::Origin) -> String {
    let at = file.location(origin.start);
    let text = file.text.get(origin.start as usize..origin.end as usize).unwrap_or("");
    let mut text = text.split_whitespace().collect::<Vec<_>>().join(" ");
    if text.chars().count() > 120 {
        text = text.chars().take(117).collect::<String>() + "...";
    }
    format!("{}:{at}: {text}", file.path.display())
}

/// Compiles `file` to `<out_dir>/<modelIdentifier>.fmu` for this machine's platform, quietly,
/// in the cache the environment names ([`build::Cache::locate`]).
pub fn build_fmu(file: &SourceFile, model: Option<&str>, out_dir: &Path) -> Result<std::path::PathBuf, String> {
    build_fmu_for(file, model, out_dir, &build::default_platforms())
}

/// [`build_fmu`] with binaries for each of `platforms`.
pub fn build_fmu_for(file: &SourceFile, model: Option<&str>, out_dir: &Path, platforms: &[fmu_package::Platform]) -> Result<std::path::PathBuf, String> {
    let compiled = compile(file, model).map_err(|d| d.render(file))?;
    let cache = build::Cache::locate().map_err(|e| e.to_string())?;
    build::build(&compiled.info, &compiled.source, out_dir, &cache, platforms, build::Progress::Quiet).map_err(|e| e.to_string())
}

/// The flat model as text: variables with their attributes, then the equations.
pub fn flat_text(model: &flat::FlatModel) -> String {
    use std::fmt::Write;
    let mut out = format!("model {}\n", model.name);
    for v in &model.variables {
        let mut attributes = Vec::new();
        if let Some(s) = &v.start {
            attributes.push(format!("start = {}", model.show(s)));
        }
        if let Some(f) = v.fixed {
            attributes.push(format!("fixed = {f}"));
        }
        if let Some(u) = &v.unit {
            attributes.push(format!("unit = \"{u}\""));
        }
        for (name, value) in [("min", v.min), ("max", v.max), ("nominal", v.nominal)] {
            if let Some(x) = value {
                attributes.push(format!("{name} = {x}"));
            }
        }
        let binding = v.binding.as_ref().map(|b| format!(" = {}", model.show(b))).unwrap_or_default();
        let attributes = if attributes.is_empty() { String::new() } else { format!("({})", attributes.join(", ")) };
        writeln!(out, "  {:?} {:?} {:?} {}{attributes}{binding};", v.variability, v.causality, v.ty, v.name).unwrap();
    }
    if !model.initial_equations.is_empty() {
        out.push_str("initial equation\n");
        for e in &model.initial_equations {
            writeln!(out, "  0 = {};", model.show(&e.residual)).unwrap();
        }
    }
    out.push_str("equation\n");
    for e in &model.equations {
        writeln!(out, "  0 = {};", model.show(&e.residual)).unwrap();
    }
    writeln!(out, "end {};", model.name).unwrap();
    out
}
