//! The interface of a table FMU, derived from its table and settings.
//!
//! Both the packager (writing `modelDescription.xml`) and the FMU binary (at instantiation,
//! from the files in `resources/`) build the interface with [`interface`], so the two always
//! agree. The GUID is a hash of the two resource files: a model description that does not
//! belong to the resources in its archive is refused at `fmi2Instantiate`.

use fmu_runtime::{Causality, DefaultExperiment, Dependency, DependencyKind, Initial, ModelInfo, Unit, Variability, Variable};

use crate::table::Table;

/// Name of the table file in `resources/`.
pub const TABLE_FILE: &str = "table.csv";
/// Name of the settings file in `resources/`.
pub const SETTINGS_FILE: &str = "table.settings";

/// Units a table column may carry, with SI base-unit exponents (kg, m, s, A, K, mol, cd, rad).
const UNITS: &[(&str, [i32; 8])] = &[
    ("s", [0, 0, 1, 0, 0, 0, 0, 0]),
    ("m", [0, 1, 0, 0, 0, 0, 0, 0]),
    ("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    ("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
    ("rad", [0, 0, 0, 0, 0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 0, 0, 0, 0, 1]),
    ("N", [1, 1, -2, 0, 0, 0, 0, 0]),
    ("N/m", [1, 0, -2, 0, 0, 0, 0, 0]),
    ("N.s/m", [1, 0, -1, 0, 0, 0, 0, 0]),
    ("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
    ("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
    ("Pa", [1, -1, -2, 0, 0, 0, 0, 0]),
    ("W", [1, 2, -3, 0, 0, 0, 0, 0]),
];

/// What the table FMU is called and how it reads its table.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// `modelName` and `modelIdentifier`: a C identifier.
    pub model_name: String,
    pub description: String,
}

impl Settings {
    /// Parses `key = value` lines (`model_name`, `description`); `#` starts a comment line.
    pub fn parse(text: &str) -> Result<Settings, String> {
        let (mut model_name, mut description) = (None, String::new());
        for (i, line) in text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())) {
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let (key, value) = line.split_once('=').ok_or_else(|| format!("{SETTINGS_FILE}, line {i}: expected `key = value`"))?;
            match key.trim() {
                "model_name" => model_name = Some(value.trim().to_owned()),
                "description" => description = value.trim().to_owned(),
                other => return Err(format!("{SETTINGS_FILE}, line {i}: unknown setting \"{other}\" (known: model_name, description)")),
            }
        }
        let model_name = model_name.ok_or_else(|| format!("{SETTINGS_FILE}: no model_name"))?;
        let identifier = model_name.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && model_name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !identifier {
            return Err(format!("{SETTINGS_FILE}: model_name \"{model_name}\" must be a C identifier (it names the FMU's binary)"));
        }
        Ok(Settings { model_name, description })
    }

    pub fn to_text(&self) -> String {
        format!("model_name = {}\ndescription = {}\n", self.model_name, self.description)
    }
}

/// FNV-1a, 64 bits, from a chosen offset basis.
/// The GUID of a table FMU: a hash of its two resource files.
pub fn guid(table: &[u8], settings: &[u8]) -> String {
    fmu_runtime::content_guid(&[table, b"\0", settings].concat())
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// Whether the table is a time series (abscissa `time`) rather than a lookup in an input.
pub fn is_time_table(table: &Table) -> bool {
    table.abscissa.name == "time"
}

/// Builds the interface. Its strings and slices are leaked: an FMU binary builds it once per
/// table content it loads in a process (see `TableModel::instantiate`).
pub fn interface(table: &Table, settings: &Settings, guid: String) -> Result<&'static ModelInfo, String> {
    let mut units: Vec<Unit> = Vec::new();
    let mut unit_of = |column: &crate::table::Column| -> Result<Option<&'static str>, String> {
        let Some(name) = &column.unit else { return Ok(None) };
        let Some((unit, exponents)) = UNITS.iter().find(|(u, _)| u == name) else {
            let known: Vec<&str> = UNITS.iter().map(|(u, _)| *u).collect();
            return Err(format!("column \"{}\": unit \"{name}\" is not one of {}", column.name, known.join(", ")));
        };
        if !units.iter().any(|u| u.name == *unit) {
            units.push(Unit { name: unit, exponents: *exponents, factor: 1.0, offset: 0.0, display_units: &[] });
        }
        Ok(Some(unit))
    };
    let time_table = is_time_table(table);
    if time_table && table.abscissa.unit.as_deref().is_some_and(|u| u != "s") {
        return Err(format!("column \"time\" must be in s, not {}", table.abscissa.unit.as_deref().unwrap_or("")));
    }
    let mut variables = Vec::new();
    if !time_table {
        let unit = unit_of(&table.abscissa)?;
        let description = leak(format!("Input at which the table is read (first column of {TABLE_FILE})"));
        let mut v = Variable::real(leak(table.abscissa.name.clone()), 0, Causality::Input, Variability::Continuous, "", description)
            .with_start(table.x[0]);
        if let fmu_runtime::Type::Real { unit: u, .. } = &mut v.ty {
            *u = unit;
        }
        variables.push(v);
    }
    for column in &table.columns {
        let unit = unit_of(column)?;
        let vr = variables.len() as u32;
        let description = if time_table {
            leak(format!("Column \"{}\" of {TABLE_FILE}, linear in time", column.name))
        } else {
            leak(format!("Column \"{}\" of {TABLE_FILE}, linear in {}", column.name, table.abscissa.name))
        };
        let mut v = Variable::real(leak(column.name.clone()), vr, Causality::Output, Variability::Continuous, "", description)
            .with_initial(Initial::Calculated);
        if let fmu_runtime::Type::Real { unit: u, .. } = &mut v.ty {
            *u = unit;
        }
        variables.push(v);
    }
    let variables_len = variables.len();
    let stop_time = if time_table { *table.x.last().expect("two rows at least") } else { 10.0 };
    let start_time = if time_table { table.x[0] } else { 0.0 };
    let info = ModelInfo {
        model_name: leak(settings.model_name.clone()),
        model_identifier: leak(settings.model_name.clone()),
        guid: leak(guid),
        description: leak(settings.description.clone()),
        author: "table-fmu",
        version: env!("CARGO_PKG_VERSION"),
        variables: Box::leak(variables.into_boxed_slice()),
        units: Box::leak(units.into_boxed_slice()),
        default_experiment: DefaultExperiment { start_time, stop_time, tolerance: 1e-6, step_size: 1e-3 },
        states: &[],
        dependencies: dependencies(time_table, variables_len),
        event_indicators: 0,
        internal_slots: (0, 0, 0),
    };
    Ok(Box::leak(Box::new(info)))
}

/// Every output depends on the lookup input (value reference 0), in steps and at
/// initialization, with a slope that changes with it; a time table's outputs depend on no
/// known (time is not one).
fn dependencies(time_table: bool, n_variables: usize) -> &'static [Dependency] {
    let (first_output, on, kinds): (u32, &'static [u32], &'static [DependencyKind]) =
        if time_table { (0, &[], &[]) } else { (1, &[0], &[DependencyKind::Dependent]) };
    let entries: Vec<Dependency> = (first_output..n_variables as u32)
        .flat_map(|unknown| [false, true].map(|initial| Dependency { unknown, on, kinds, integers: &[], initial }))
        .collect();
    Box::leak(entries.into_boxed_slice())
}
