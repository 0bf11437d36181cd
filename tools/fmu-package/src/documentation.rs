//! `documentation/index.html`: the model's own introduction, then its variables and units as
//! tables, all generated from the same interface table as the model description.

use fmu_runtime::{Causality, Start};

use crate::interface::{Interface, Type, Variable};

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn start(v: &Variable) -> String {
    match v.start {
        Start::Real(x) => format!("{x}"),
        Start::Integer(x) => format!("{x}"),
        Start::Boolean(x) => format!("{x}"),
        Start::None => String::new(),
    }
}

fn unit(v: &Variable) -> String {
    match &v.ty {
        Type::Real { unit: Some(u), display_unit: Some(d), .. } => format!("{u} (shown in {d})"),
        Type::Real { unit: Some(u), .. } => u.clone(),
        _ => String::new(),
    }
}

fn variable_table(out: &mut String, title: &str, variables: &[&Variable]) {
    if variables.is_empty() {
        return;
    }
    out.push_str(&format!("<h2>{}</h2>\n<table>\n<tr><th>Name</th><th>Value reference</th><th>Variability</th><th>Unit</th><th>Start</th><th>Description</th></tr>\n", escape(title)));
    for v in variables {
        let type_name = match v.ty {
            Type::Real { .. } => "Real",
            Type::Integer { .. } => "Integer",
            Type::Boolean => "Boolean",
        };
        out.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{} {}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name), type_name, v.value_reference, v.variability, escape(&unit(v)), start(v), escape(&v.description)
        ));
    }
    out.push_str("</table>\n");
}

/// The whole page. `introduction` is an HTML fragment written by the model's authors.
pub fn index_html(info: &Interface, introduction: &str) -> String {
    let mut out = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{name}</title>\n<style>\
         body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}}\
         table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top}}\
         </style>\n</head>\n<body>\n<h1>{name}</h1>\n<p>{description}</p>\n{introduction}\n",
        name = escape(&info.model_name),
        description = escape(&info.description),
    );
    type Group = (&'static str, fn(&Variable) -> bool);
    let groups: [Group; 5] = [
        ("Inputs", |v| v.causality == Causality::Input),
        ("Outputs", |v| v.causality == Causality::Output),
        ("Parameters", |v| v.causality == Causality::Parameter),
        ("Calculated parameters", |v| v.causality == Causality::CalculatedParameter),
        ("Internal variables (states and derivatives)", |v| v.causality == Causality::Local),
    ];
    for (title, belongs) in groups {
        let variables: Vec<&Variable> = info.variables.iter().filter(|v| belongs(v)).collect();
        variable_table(&mut out, title, &variables);
    }
    out.push_str("<h2>Units</h2>\n<table>\n<tr><th>Unit</th><th>SI base units (kg m s A K mol cd rad)</th><th>Display units</th></tr>\n");
    for u in &info.units {
        let displays: Vec<String> = u.display_units.iter().map(|d| format!("{} = {} × {}", d.name, d.factor, u.name)).collect();
        out.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{:?}</td><td>{}</td></tr>\n",
            escape(&u.name), u.exponents, escape(&displays.join(", "))
        ));
    }
    out.push_str("</table>\n</body>\n</html>\n");
    out
}
