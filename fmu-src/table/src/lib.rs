//! Table FMUs: an FMU on the project's runtime whose outputs are the columns of a CSV table
//! carried in its `resources/`, interpolated linearly.
//!
//! - With first column `time`, the table is a time series: a load profile, a measured cycle.
//!   The outputs at a communication point are the table at that time.
//! - With any other first column, say `omega`, that column becomes the FMU's one input and the
//!   table a lookup: a schedule, a characteristic — for example a support controller mapping
//!   engine speed to support stiffness and damping.
//!
//! One binary (the crate in `fmu/`) serves every table FMU: the packager copies it into each
//! FMU under the FMU's model identifier, next to `resources/table.csv` and
//! `resources/table.settings`.
//!
//! - [`table`]: the CSV format and the interpolation;
//! - [`interface`]: the FMU's variables, derived from the table.

pub mod interface;
pub mod table;

use std::cell::Cell;
use std::path::Path;
use std::sync::Mutex;

use fmu_runtime::{Model, ModelInfo, Store};

use interface::{Settings, SETTINGS_FILE, TABLE_FILE};
use table::Table;

/// A table model: the table and its interface.
pub struct TableModel {
    table: &'static Table,
    info: &'static ModelInfo,
    time_table: bool,
    /// The table row of the last lookup, where the next one starts ([`Table::locate`]).
    last_row: Cell<usize>,
}

/// Reads and checks the two resource files of a table FMU.
pub fn load(resources: &Path) -> Result<(Table, Settings, String), String> {
    let (table_bytes, settings_bytes) = read(resources)?;
    let (table, settings) = parse(&table_bytes, &settings_bytes)?;
    Ok((table, settings, interface::guid(&table_bytes, &settings_bytes)))
}

/// The bytes of the two resource files.
fn read(resources: &Path) -> Result<(Vec<u8>, Vec<u8>), String> {
    let read = |name: &str| {
        let path = resources.join(name);
        std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    Ok((read(TABLE_FILE)?, read(SETTINGS_FILE)?))
}

/// The table and the settings from the bytes of their files.
fn parse(table_bytes: &[u8], settings_bytes: &[u8]) -> Result<(Table, Settings), String> {
    let table_text = std::str::from_utf8(table_bytes).map_err(|_| format!("{TABLE_FILE} is not UTF-8"))?;
    let settings_text = std::str::from_utf8(settings_bytes).map_err(|_| format!("{SETTINGS_FILE} is not UTF-8"))?;
    let table = Table::parse(table_text).map_err(|e| format!("{TABLE_FILE}: {e}"))?;
    let settings = Settings::parse(settings_text)?;
    Ok((table, settings))
}

/// A table loaded in this process: its content GUID, the table and the interface built from it.
type Loaded = (String, &'static Table, &'static ModelInfo);

/// The tables loaded so far in this process, keyed by the GUID of their resource files. Only
/// successful loads are kept: a failed instantiation (no `file:` resource location, a missing
/// or broken file) leaves nothing behind, and the next one loads afresh. A table and its
/// interface are leaked once per distinct content (the `ModelInfo` must be `'static`); one
/// library image normally serves one FMU, so that is one entry.
static LOADED: Mutex<Vec<Loaded>> = Mutex::new(Vec::new());

impl Model for TableModel {
    /// Reads the resource files at each instantiation and reuses the table and interface of
    /// an earlier instance with the same content, parsing and leaking only new content.
    fn instantiate(resources: Option<&Path>) -> Result<Self, String> {
        let resources = resources.ok_or("a table FMU needs its resources: fmuResourceLocation must be a file: URI")?;
        let (table_bytes, settings_bytes) = read(resources)?;
        let guid = interface::guid(&table_bytes, &settings_bytes);
        // A panic elsewhere while the lock was held leaves the list itself intact.
        let mut loaded = LOADED.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let (table, info) = match loaded.iter().find(|(g, _, _)| *g == guid) {
            Some(&(_, table, info)) => (table, info),
            None => {
                let (table, settings) = parse(&table_bytes, &settings_bytes)?;
                let info = interface::interface(&table, &settings, guid.clone())?;
                let table: &'static Table = Box::leak(Box::new(table));
                loaded.push((guid, table, info));
                (table, info)
            }
        };
        Ok(TableModel { table, info, time_table: interface::is_time_table(table), last_row: Cell::new(0) })
    }

    fn info(&self) -> &'static ModelInfo {
        self.info
    }

    fn check(&self, _store: &Store) -> Result<(), String> {
        Ok(())
    }

    fn initial_state(&self, _store: &Store, _x: &mut [f64]) -> Result<(), String> {
        Ok(())
    }

    fn derivatives(&self, _store: &Store, _t: f64, _x: &[f64], _dx: &mut [f64]) {}

    fn calculate_values(&self, store: &mut Store, t: f64, _x: &[f64]) {
        let (at, first_output) = if self.time_table { (t, 0) } else { (store.reals[0], 1) };
        let place = self.table.locate(at, self.last_row.get());
        if let table::Place::Within(row) = place {
            self.last_row.set(row);
        }
        let outputs = first_output..first_output + self.table.columns.len();
        self.table.values_at(at, place, &mut store.reals[outputs]);
    }

    /// The outputs' change is the table's slope times the change of the lookup input (nothing
    /// for a time table, which has no inputs).
    fn directional_derivative(&self, store: &Store, _t: f64, _x: &[f64], _dx: &[f64], d_reals: &[f64], d_out: &mut [f64]) -> bool {
        if self.time_table {
            return true;
        }
        let (at, d_at) = (store.reals[0], d_reals[0]);
        for column in 0..self.table.columns.len() {
            d_out[1 + column] = self.table.slope(column, at) * d_at;
        }
        true
    }
}
