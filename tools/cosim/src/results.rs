//! Recorded variables over time, written as CSV in fmpy's result-file convention: a header of
//! quoted names starting with `"time"`, then one row per communication point, numbers in the
//! shortest form that reads back exactly.

use std::io::Write;
use std::path::Path;

/// Values of the recorded variables at each communication point.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// Qualified names (`Component.variable`), without `time`.
    pub names: Vec<String>,
    /// Rows of `[time, values...]`.
    pub rows: Vec<Vec<f64>>,
    /// Set when a component ended the run before the stop time.
    pub ended: Option<Ending>,
}

/// A component asked to end the simulation: a step returned `fmi2Discard` with
/// `fmi2GetBooleanStatus(fmi2Terminated) = true`. The last row is at `time`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ending {
    pub component: String,
    /// The time the component reached (`fmi2LastSuccessfulTime`).
    pub time: f64,
}

impl Results {
    pub fn new(names: Vec<String>, capacity: usize) -> Results {
        Results { names, rows: Vec::with_capacity(capacity), ended: None }
    }

    pub fn push(&mut self, row: Vec<f64>) {
        debug_assert_eq!(row.len(), self.names.len() + 1);
        self.rows.push(row);
    }

    /// The column of `name`, if recorded.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.names.iter().position(|n| n == name)? + 1;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }

    pub fn times(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[0]).collect()
    }

    /// The CSV text; numbers as [`number`] writes them.
    pub fn to_csv(&self) -> String {
        let mut csv = Vec::new();
        self.write_csv_to(&mut csv, &self.names).expect("writing to memory");
        String::from_utf8(csv).expect("the CSV is UTF-8")
    }

    /// Writes the CSV with `names` in the header instead of the recorded names (same count).
    pub fn write_csv_to(&self, out: &mut dyn Write, names: &[String]) -> std::io::Result<()> {
        debug_assert_eq!(names.len(), self.names.len());
        let mut line = String::from("\"time\"");
        for name in names {
            line.push_str(&format!(",\"{}\"", name.replace('"', "\"\"")));
        }
        writeln!(out, "{line}")?;
        for row in &self.rows {
            line.clear();
            for (i, &v) in row.iter().enumerate() {
                if i > 0 {
                    line.push(',');
                }
                line.push_str(&number(v));
            }
            writeln!(out, "{line}")?;
        }
        out.flush()
    }

    pub fn write_csv(&self, path: &Path) -> std::io::Result<()> {
        std::fs::write(path, self.to_csv())
    }
}

/// A number in the shortest form that reads back to the same `f64`, in
/// exponent form where Python's `repr` uses it too (below 1e-4, from 1e16 on):
/// `1e-8`, not `0.00000001`.
pub fn number(x: f64) -> String {
    let magnitude = x.abs();
    if x != 0.0 && x.is_finite() && !(1e-4..1e16).contains(&magnitude) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn numbers_are_short_and_exact() {
        assert_eq!(number(300000.0), "300000");
        assert_eq!(number(0.001), "0.001");
        assert_eq!(number(1e-8), "1e-8");
        assert_eq!(number(0.0001), "0.0001");
        assert_eq!(number(1.5e-5), "1.5e-5");
        assert_eq!(number(-2.5e20), "-2.5e20");
        assert_eq!(number(0.0), "0");
        for x in [0.1 + 0.2, std::f64::consts::PI * 1e-9, 1.0 / 3.0 * 1e17] {
            assert_eq!(number(x).parse::<f64>().unwrap(), x);
        }
    }
}
