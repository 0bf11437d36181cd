//! Input tables read from CSV files, in fmpy's format and in the project's own:
//!
//! a header line, `time` as first column and one column per signal, then one row per time
//! point, times not decreasing (a repeated time is a jump). Names may be quoted. Lines that
//! start with `#` are comments, anywhere. A header cell may carry a unit in brackets,
//! `omega [rad/s]` (the time's must be `s`), which the caller checks against the variable.
//! [`Table::interpolate`] is linear between rows and holds the first and last value outside
//! them; [`Table::hold`] is the last row at or before a time, for discrete signals. At a
//! repeated time both take the last row (the value after the jump).
//!
//! Results are written by `cosim::Results` in fmpy's result convention.

use std::path::{Path, PathBuf};

use crate::{number, Failure};

/// An input table read from a CSV file.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub path: PathBuf,
    /// The column names after `time`.
    pub names: Vec<String>,
    /// Their units, where the header gives one (`name [unit]`).
    pub units: Vec<Option<String>>,
    pub time: Vec<f64>,
    /// `columns[c][row]`, one per name.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    pub fn read(path: &Path) -> Result<Table, Failure> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure(format!("{}: cannot read the input file: {e}", path.display())))?;
        Table::parse(path, &text)
    }

    pub fn parse(path: &Path, text: &str) -> Result<Table, Failure> {
        let file = path.display();
        let mut lines = text.lines().enumerate().filter(|(_, line)| !line.trim().is_empty() && !line.trim_start().starts_with('#'));
        let Some((_, header)) = lines.next() else {
            return Err(Failure(format!("{file}: the file is empty; it needs a header line such as \"time\",\"omega\"")));
        };
        let cells = split(header);
        let (header, units): (Vec<String>, Vec<Option<String>>) = cells.iter().map(|cell| name_and_unit(cell)).unzip();
        if header.first().map(String::as_str) != Some("time") {
            return Err(Failure(format!(
                "{file}: the first column is \"{}\", but it must be \"time\"",
                cells.first().map(String::as_str).unwrap_or_default()
            )));
        }
        if let Some(unit) = units[0].as_deref().filter(|&u| u != "s") {
            return Err(Failure(format!("{file}: the time is in {unit}, but it must be in s")));
        }
        let names = header[1..].to_vec();
        for (i, name) in names.iter().enumerate() {
            if name.is_empty() {
                return Err(Failure(format!("{file}: column {} has no name", i + 2)));
            }
            if names[..i].contains(name) {
                return Err(Failure(format!("{file}: column \"{name}\" appears twice")));
            }
        }
        let mut table = Table { path: path.to_owned(), names, units: units[1..].to_vec(), time: Vec::new(), columns: vec![Vec::new(); header.len() - 1] };
        for (index, line) in lines {
            let at = format!("{file}, line {}", index + 1);
            let fields = split(line);
            if fields.len() != header.len() {
                return Err(Failure(format!("{at}: {} values, but the header has {} columns", fields.len(), header.len())));
            }
            let mut values = Vec::with_capacity(fields.len());
            for (field, name) in fields.iter().zip(&header) {
                match field.parse::<f64>() {
                    Ok(value) if value.is_finite() => values.push(value),
                    _ => return Err(Failure(format!("{at}, column \"{name}\": \"{field}\" is not a finite number"))),
                }
            }
            if let Some(&previous) = table.time.last() {
                if values[0] < previous {
                    return Err(Failure(format!(
                        "{at}: time {} is before the previous row's time {}",
                        number(values[0]),
                        number(previous)
                    )));
                }
            }
            table.time.push(values[0]);
            for (column, value) in table.columns.iter_mut().zip(&values[1..]) {
                column.push(*value);
            }
        }
        if table.time.is_empty() {
            return Err(Failure(format!("{file} has a header but no rows")));
        }
        Ok(table)
    }

    /// Linear interpolation of column `c` at time `t`.
    pub fn interpolate(&self, c: usize, t: f64) -> f64 {
        cosim::signals::interpolate(&self.time, &self.columns[c], t)
    }

    /// The value of column `c` in the last row at or before `t` (the first row before it).
    pub fn hold(&self, c: usize, t: f64) -> f64 {
        cosim::signals::hold(&self.time, &self.columns[c], t)
    }
}

/// A header cell `name [unit]` as its name and unit; a cell without brackets has no unit.
fn name_and_unit(cell: &str) -> (String, Option<String>) {
    if let Some((name, rest)) = cell.strip_suffix(']').and_then(|c| c.rsplit_once('[')) {
        let unit = rest.trim();
        if !name.trim().is_empty() {
            return (name.trim().to_owned(), (!unit.is_empty()).then(|| unit.to_owned()));
        }
    }
    (cell.to_owned(), None)
}

/// The fields of a CSV line: separated by commas, each optionally in
/// double quotes (with `""` for a quote inside), surrounding spaces trimmed.
fn split(line: &str) -> Vec<String> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => fields.push(std::mem::take(&mut field).trim().to_owned()),
            c => field.push(c),
        }
    }
    fields.push(field.trim().to_owned());
    fields
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Result<Table, Failure> {
        Table::parse(Path::new("in.csv"), text)
    }

    #[test]
    fn reads_quoted_and_plain_headers() {
        let t = table("\"time\",\"omega\", c_d\n0,100,3e5\n1,200,3e5\n").unwrap();
        assert_eq!(t.names, ["omega", "c_d"]);
        assert_eq!(t.time, [0.0, 1.0]);
        assert_eq!(t.columns[1], [3e5, 3e5]);
        assert_eq!(split(r#""a ""b""",c"#), ["a \"b\"", "c"]);
    }

    #[test]
    fn interpolates_linearly_and_holds_outside() {
        let t = table("time,u\n1,10\n2,20\n2,50\n4,70\n").unwrap();
        assert_eq!(t.interpolate(0, 0.0), 10.0);
        assert_eq!(t.interpolate(0, 1.5), 15.0);
        assert_eq!(t.interpolate(0, 2.0), 50.0, "after the jump");
        assert_eq!(t.interpolate(0, 3.0), 60.0);
        assert_eq!(t.interpolate(0, 9.0), 70.0);
        assert_eq!(t.hold(0, 1.9), 10.0);
        assert_eq!(t.hold(0, 2.0), 50.0);
        assert_eq!(t.hold(0, 0.5), 10.0);
    }

    #[test]
    fn errors_name_the_file_line_and_column() {
        let message = |text: &str| table(text).unwrap_err().0;
        assert_eq!(message(""), "in.csv: the file is empty; it needs a header line such as \"time\",\"omega\"");
        assert_eq!(message("t,u\n0,1\n"), "in.csv: the first column is \"t\", but it must be \"time\"");
        assert_eq!(message("time,u\n0,1\n1,x\n"), "in.csv, line 3, column \"u\": \"x\" is not a finite number");
        assert_eq!(message("time,u\n0,1,2\n"), "in.csv, line 2: 3 values, but the header has 2 columns");
        assert_eq!(message("time,u\n1,1\n0,1\n"), "in.csv, line 3: time 0 is before the previous row's time 1");
        assert_eq!(message("time,u,u\n"), "in.csv: column \"u\" appears twice");
        assert_eq!(message("time,u\n"), "in.csv has a header but no rows");
    }

    #[test]
    fn reads_comments_and_units_in_the_header() {
        let t = table("# a cycle\n# of two rows\ntime [s], omega [rad/s], \"M_res [N.m]\", n\n0, 100, 0\n# halfway\n1, 200, 5, 1\n".replace(", 0\n", ", 0, 0\n").as_str()).unwrap();
        assert_eq!(t.names, ["omega", "M_res", "n"]);
        assert_eq!(t.units, [Some("rad/s".to_owned()), Some("N.m".to_owned()), None]);
        assert_eq!(t.time, [0.0, 1.0]);
        assert_eq!(t.columns[1], [0.0, 5.0]);
        assert_eq!(table("time [ms],u\n0,1\n").unwrap_err().0, "in.csv: the time is in ms, but it must be in s");
    }
}
