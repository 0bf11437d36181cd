//! `fmu info`: the model description of an FMU as readable text, after the
//! layout of `fmpy info` — model info, default experiment, and a table of
//! variables (name, causality, variability, start, unit, description).
//! Reads the archive only; the binary is not loaded.

use std::path::PathBuf;

use fmi_import::modeldesc::{Causality, ScalarVariable, VariableKind};
use fmi_import::Contents;

use crate::{number, Failure};

#[derive(clap::Args)]
pub struct Args {
    /// The .fmu file (or the folder of an unpacked FMU).
    pub fmu: PathBuf,
    /// List every variable; by default only parameters, inputs and outputs.
    #[arg(long)]
    pub all: bool,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let contents = Contents::read(&args.fmu)?;
    print!("{}", describe(&contents, args.all));
    Ok(())
}

/// The whole text `fmu info` prints.
pub fn describe(contents: &Contents, all: bool) -> String {
    let md = &contents.model_description;
    let mut types = Vec::new();
    if md.model_exchange.is_some() {
        types.push("Model Exchange");
    }
    if md.co_simulation.is_some() {
        types.push("Co-Simulation");
    }
    let mut platforms = contents.platforms.clone();
    if contents.has_sources {
        platforms.insert(0, "c-code".to_owned());
    }
    // An optional attribute the model description leaves out says so.
    let optional = |value: &Option<String>| value.clone().filter(|v| !v.trim().is_empty()).unwrap_or_else(|| "(not given)".to_owned());

    let mut out = String::from("\nModel Info\n\n");
    field(&mut out, "FMI Version", &md.fmi_version);
    field(&mut out, "FMI Type", &types.join(", "));
    field(&mut out, "Model Name", &md.model_name);
    field(&mut out, "Description", &optional(&md.description));
    field(&mut out, "GUID", &md.guid);
    field(&mut out, "Platforms", &if platforms.is_empty() { "(none)".to_owned() } else { platforms.join(", ") });
    field(&mut out, "Continuous States", &md.number_of_continuous_states().to_string());
    field(&mut out, "Event Indicators", &md.number_of_event_indicators().to_string());
    field(&mut out, "Variables", &md.model_variables.len().to_string());
    field(&mut out, "Generation Tool", &optional(&md.generation_tool));
    field(&mut out, "Generation Date", &optional(&md.generation_date_and_time));
    if let Some(ex) = &md.default_experiment {
        out.push_str("\nDefault Experiment\n\n");
        let times = [("Start Time", ex.start_time), ("Stop Time", ex.stop_time), ("Tolerance", ex.tolerance), ("Step Size", ex.step_size)];
        for (label, value) in times {
            if let Some(value) = value {
                field(&mut out, label, &number(value));
            }
        }
    }

    let shown: Vec<&ScalarVariable> = md
        .model_variables
        .iter()
        .filter(|v| all || matches!(v.causality(), Causality::Parameter | Causality::Input | Causality::Output))
        .collect();
    out.push_str(&format!(
        "\nVariables ({})\n\n",
        if all { "all" } else { "parameter, input, output" }
    ));
    let header = ["Name", "Causality", "Variability", "Start", "Unit", "Description"];
    let rows: Vec<[String; 6]> = shown
        .iter()
        .map(|v| {
            [
                v.name.clone(),
                v.causality().to_string(),
                v.variability().to_string(),
                start(v),
                unit(md, v).unwrap_or_default(),
                v.description.clone().unwrap_or_default(),
            ]
        })
        .collect();
    let mut widths = header.map(str::len);
    for row in &rows {
        for (width, cell) in widths.iter_mut().zip(row) {
            *width = (*width).max(cell.chars().count());
        }
    }
    let format_row = |cells: [&str; 6]| {
        let mut line = String::from(" ");
        for (i, cell) in cells.iter().enumerate() {
            line.push(' ');
            let pad = widths[i] - cell.chars().count();
            match i {
                3 => line.push_str(&format!("{}{cell}", " ".repeat(pad))), // numbers right-aligned
                5 => line.push_str(cell),
                _ => line.push_str(&format!("{cell}{}", " ".repeat(pad))),
            }
            if i < 5 {
                line.push(' ');
            }
        }
        line.trim_end().to_owned() + "\n"
    };
    out.push_str(&format_row(header));
    for row in &rows {
        out.push_str(&format_row([&row[0], &row[1], &row[2], &row[3], &row[4], &row[5]]));
    }
    out
}

fn field(out: &mut String, label: &str, value: &str) {
    out.push_str(format!("  {label:<19}{value}").trim_end());
    out.push('\n');
}

/// The start value as text, or empty.
fn start(v: &ScalarVariable) -> String {
    match &v.kind {
        VariableKind::Real(r) => r.start.map(number),
        VariableKind::Integer(i) => i.start.map(|s| s.to_string()),
        VariableKind::Enumeration(e) => e.start.map(|s| s.to_string()),
        VariableKind::Boolean(b) => b.start.map(|s| s.to_string()),
        VariableKind::String(s) => s.start.as_ref().map(|s| format!("\"{s}\"")),
    }
    .unwrap_or_default()
}

pub use crate::units::unit;

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_import::modeldesc::ModelDescription;

    #[test]
    fn absent_optional_attributes_say_so() {
        let mut md = ModelDescription::new("M", "{g}");
        md.generation_tool = Some("moc 0.1.0".into());
        let contents = Contents { model_description: md, platforms: vec!["linux64".into()], has_sources: false };
        let text = describe(&contents, false);
        assert!(text.contains("  Generation Tool    moc 0.1.0\n"), "{text}");
        assert!(text.contains("  Generation Date    (not given)\n"), "{text}");
        assert!(text.contains("  Description        (not given)\n"), "{text}");
        let mut contents = contents;
        contents.model_description.generation_date_and_time = Some("2026-12-15T13:00:00Z".into());
        assert!(describe(&contents, false).contains("  Generation Date    2026-12-15T13:00:00Z\n"));
    }
}
