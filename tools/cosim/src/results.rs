//! Recorded variables over time, written as CSV in fmpy's result-file convention: a header of
//! quoted names starting with `"time"`, then one row per communication point, numbers in the
//! shortest form that reads back exactly.

use std::io::Write;
use std::path::Path;

/// Values of the recorded variables at each communication point.
///
/// The rows `[time, values...]` lie one after the other in one vector ([`Results::width`]
/// numbers each), so recording a row writes into reserved memory and allocates nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// Qualified names (`Component.variable`), without `time`.
    pub names: Vec<String>,
    /// The rows, flat.
    values: Vec<f64>,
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
    /// No rows yet, with room for `capacity` rows.
    pub fn new(names: Vec<String>, capacity: usize) -> Results {
        let values = Vec::with_capacity(capacity * (names.len() + 1));
        Results { names, values, ended: None }
    }

    /// The given rows (each `[time, values...]`, one more number than `names`).
    pub fn from_rows<'r>(names: Vec<String>, rows: impl IntoIterator<Item = &'r [f64]>) -> Results {
        let mut results = Results::new(names, 0);
        for row in rows {
            results.push(row);
        }
        results
    }

    /// Numbers in a row: the time and one per name.
    pub fn width(&self) -> usize {
        self.names.len() + 1
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.values.len() / self.width()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Appends the row `[time, values...]`.
    pub fn push(&mut self, row: &[f64]) {
        assert_eq!(row.len(), self.width(), "a row has the time and one value per name");
        self.values.extend_from_slice(row);
    }

    /// Appends a row that `fill` writes (given [`Results::width`] zeros): no temporary.
    pub fn push_with(&mut self, fill: impl FnOnce(&mut [f64])) {
        let start = self.values.len();
        self.values.resize(start + self.width(), 0.0);
        fill(&mut self.values[start..]);
    }

    /// Row `k`, `[time, values...]`.
    pub fn row(&self, k: usize) -> &[f64] {
        let width = self.width();
        &self.values[k * width..(k + 1) * width]
    }

    /// The rows in order.
    pub fn rows(&self) -> std::slice::ChunksExact<'_, f64> {
        self.values.chunks_exact(self.width())
    }

    /// The column of `name`, if recorded.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.names.iter().position(|n| n == name)? + 1;
        Some(self.rows().map(|r| r[i]).collect())
    }

    pub fn times(&self) -> Vec<f64> {
        self.rows().map(|r| r[0]).collect()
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
        for row in self.rows() {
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
    use super::{number, Results};

    /// Rows go in and come out as they were, through both ways of appending them.
    #[test]
    fn rows_are_kept_in_order() {
        let mut r = Results::new(vec!["a".into(), "b".into()], 1);
        assert!(r.is_empty());
        r.push(&[0.0, 1.0, 2.0]);
        r.push_with(|row| row.copy_from_slice(&[0.5, 3.0, 4.0]));
        assert_eq!((r.len(), r.width()), (2, 3));
        assert_eq!(r.row(1), [0.5, 3.0, 4.0]);
        assert_eq!(r.rows().collect::<Vec<_>>(), [[0.0, 1.0, 2.0], [0.5, 3.0, 4.0]]);
        assert_eq!(r.column("b"), Some(vec![2.0, 4.0]));
        assert_eq!(r.times(), [0.0, 0.5]);
        assert_eq!(Results::from_rows(r.names.clone(), r.rows()), r);
        assert_eq!(r.to_csv(), "\"time\",\"a\",\"b\"\n0,1,2\n0.5,3,4\n");
    }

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
