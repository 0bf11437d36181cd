//! A table of numbers read from CSV, and linear interpolation in it.
//!
//! Format: a header line of column names, each optionally followed by its unit in brackets
//! (`omega [rad/s]`), then rows of numbers separated by commas. The first column is the
//! abscissa and must increase strictly; the others are the interpolated columns. Blank lines
//! and lines starting with `#` are ignored. Between rows values are interpolated linearly;
//! outside the abscissa's range the first or last row holds.
//!
//! The slope of the interpolation ([`Table::slope`]) is its right-hand derivative: the slope
//! of the segment `[x_i, x_{i+1})` whose formula gives the value, so at a breakpoint it is the
//! slope of the segment that starts there (and 0 from the last breakpoint on, and before the
//! first).

/// One named column with its unit (`None`: dimensionless or not given).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub unit: Option<String>,
}

/// Where an abscissa value lies in a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// At or before the first row (or NaN): the first row holds.
    Before,
    /// In row `i`'s segment: `x[i] < at < x[i + 1]`, or `at == x[i]`.
    Within(usize),
    /// At or after the last row: the last row holds.
    After,
}

/// A parsed table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub abscissa: Column,
    pub columns: Vec<Column>,
    /// Abscissa values, strictly increasing.
    pub x: Vec<f64>,
    /// `values[row][column]`, one entry per element of `columns`.
    pub values: Vec<Vec<f64>>,
}

fn column(header: &str, line: usize) -> Result<Column, String> {
    let header = header.trim();
    let (name, unit) = match header.find('[') {
        Some(open) => {
            let close = header.rfind(']').filter(|&c| c > open && c == header.len() - 1).ok_or_else(|| {
                format!("line {line}: column header \"{header}\" opens a unit with '[' but does not end with ']'")
            })?;
            (header[..open].trim(), Some(header[open + 1..close].trim().to_owned()).filter(|u| !u.is_empty()))
        }
        None => (header, None),
    };
    let valid = !name.is_empty()
        && name.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !valid {
        return Err(format!("line {line}: column name \"{name}\" must be a letter or '_' followed by letters, digits or '_'"));
    }
    Ok(Column { name: name.to_owned(), unit })
}

impl Table {
    /// Parses CSV text; the error names the line and what is wrong.
    pub fn parse(text: &str) -> Result<Table, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (header_line, header) = lines.next().ok_or("the table is empty: a header line and at least two rows are needed")?;
        let mut headers = header.split(',').map(|h| column(h, header_line)).collect::<Result<Vec<_>, _>>()?;
        if headers.len() < 2 {
            return Err(format!("line {header_line}: the header names {} column; an abscissa and at least one value column are needed", headers.len()));
        }
        for (i, c) in headers.iter().enumerate() {
            if headers[..i].iter().any(|d| d.name == c.name) {
                return Err(format!("line {header_line}: column \"{}\" appears twice", c.name));
            }
        }
        let abscissa = headers.remove(0);
        let mut x = Vec::new();
        let mut values = Vec::new();
        for (line, row) in lines {
            let cells: Vec<&str> = row.split(',').map(str::trim).collect();
            if cells.len() != headers.len() + 1 {
                return Err(format!("line {line}: {} values, but the header names {} columns", cells.len(), headers.len() + 1));
            }
            let mut numbers = Vec::with_capacity(cells.len());
            for (cell, name) in cells.iter().zip(std::iter::once(&abscissa.name).chain(headers.iter().map(|c| &c.name))) {
                let v: f64 = cell.parse().map_err(|_| format!("line {line}: \"{cell}\" in column \"{name}\" is not a number"))?;
                if !v.is_finite() {
                    return Err(format!("line {line}: {cell} in column \"{name}\" is not a finite number"));
                }
                numbers.push(v);
            }
            if let Some(&last) = x.last() {
                if numbers[0] <= last {
                    return Err(format!("line {line}: {} = {} does not increase from {last}", abscissa.name, numbers[0]));
                }
            }
            x.push(numbers[0]);
            values.push(numbers[1..].to_vec());
        }
        if x.len() < 2 {
            return Err(format!("the table has {} row(s); at least two are needed to interpolate", x.len()));
        }
        Ok(Table { abscissa, columns: headers, x, values })
    }

    /// Column `column` at abscissa `at`: linear between rows, held beyond the ends.
    pub fn interpolate(&self, column: usize, at: f64) -> f64 {
        self.value(column, at, self.locate(at, 0))
    }

    /// Where `at` lies. The search starts at row `near`: a caller that passes the row of its
    /// last lookup finds the row of the next one in O(1) when the abscissa moves by less than a
    /// row (a time table read at successive communication points), and in O(log n) otherwise.
    pub fn locate(&self, at: f64, near: usize) -> Place {
        let n = self.x.len();
        if at <= self.x[0] || at.is_nan() {
            return Place::Before;
        }
        if at >= self.x[n - 1] {
            return Place::After;
        }
        let i = near.min(n - 2);
        if self.x[i] <= at {
            if at < self.x[i + 1] {
                return Place::Within(i);
            }
            if at < self.x[i + 2] {
                return Place::Within(i + 1); // x[n - 1] > at, so i + 2 < n here
            }
        }
        Place::Within(self.x.partition_point(|&xi| xi <= at) - 1)
    }

    /// Column `column` at `at`, which lies at `place` (from [`Table::locate`]).
    pub fn value(&self, column: usize, at: f64, place: Place) -> f64 {
        match place {
            Place::Before => self.values[0][column],
            Place::After => self.values[self.x.len() - 1][column],
            Place::Within(i) => {
                let (y0, y1) = (self.values[i][column], self.values[i + 1][column]);
                y0 + (y1 - y0) * self.weight(i, at)
            }
        }
    }

    /// Every column at `at`, which lies at `place`, into `out` (one entry per column): what
    /// [`Table::value`] gives for each, with the segment found and its weight computed once.
    pub fn values_at(&self, at: f64, place: Place, out: &mut [f64]) {
        match place {
            Place::Before => out.copy_from_slice(&self.values[0]),
            Place::After => out.copy_from_slice(&self.values[self.x.len() - 1]),
            Place::Within(i) => {
                let w = self.weight(i, at);
                for ((o, &y0), &y1) in out.iter_mut().zip(&self.values[i]).zip(&self.values[i + 1]) {
                    *o = y0 + (y1 - y0) * w;
                }
            }
        }
    }

    /// How far `at` lies along row `i`'s segment, `(at − x_i)/(x_{i+1} − x_i)`.
    fn weight(&self, i: usize, at: f64) -> f64 {
        (at - self.x[i]) / (self.x[i + 1] - self.x[i])
    }

    /// The derivative of [`Table::interpolate`] with respect to `at`, right-handed at the
    /// breakpoints (see the module documentation).
    pub fn slope(&self, column: usize, at: f64) -> f64 {
        let n = self.x.len();
        if !(at >= self.x[0] && at < self.x[n - 1]) {
            return 0.0;
        }
        let i = self.x.partition_point(|&xi| xi <= at) - 1;
        (self.values[i + 1][column] - self.values[i][column]) / (self.x[i + 1] - self.x[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PROFILE: &str = "# a comment\ntime [s], omega [rad/s], M_res [N.m]\n0, 100, 0\n1, 200, 1000\n\n3, 200, -1000\n";

    #[test]
    fn parses_names_units_and_rows() {
        let t = Table::parse(PROFILE).unwrap();
        assert_eq!(t.abscissa, Column { name: "time".into(), unit: Some("s".into()) });
        assert_eq!(t.columns[1], Column { name: "M_res".into(), unit: Some("N.m".into()) });
        assert_eq!(t.x, vec![0.0, 1.0, 3.0]);
        assert_eq!(t.values[2], vec![200.0, -1000.0]);
    }

    #[test]
    fn interpolates_linearly_and_holds_the_ends() {
        let t = Table::parse(PROFILE).unwrap();
        assert_eq!(t.interpolate(0, 0.25), 125.0);
        assert_eq!(t.interpolate(1, 2.0), 0.0);
        assert_eq!(t.interpolate(1, 1.0), 1000.0);
        assert_eq!(t.interpolate(0, -5.0), 100.0);
        assert_eq!(t.interpolate(1, 99.0), -1000.0);
        let mut row = [0.0; 2];
        t.values_at(0.25, t.locate(0.25, 0), &mut row);
        assert_eq!(row, [125.0, 250.0]);
        t.values_at(99.0, t.locate(99.0, 1), &mut row);
        assert_eq!(row, [200.0, -1000.0]);
    }

    /// A lookup started from any row finds the same row as a search from the start, so the
    /// remembered row changes no value.
    #[test]
    fn a_lookup_from_a_remembered_row_finds_the_same_row() {
        let text: String = std::iter::once("time [s], v [m]\n".to_owned())
            .chain((0..50).map(|i| format!("{}, {}\n", i as f64 * 0.5, (i * i) as f64)))
            .collect();
        let t = Table::parse(&text).unwrap();
        let mut near = 0;
        for k in -10..2600 {
            let at = k as f64 * 0.01;
            let expected = if at <= 0.0 {
                Place::Before
            } else if at >= 24.5 {
                Place::After
            } else {
                Place::Within(t.x.partition_point(|&xi| xi <= at) - 1)
            };
            for start in [near, 0, 13, 48, 49, 1000] {
                assert_eq!(t.locate(at, start), expected, "at {at} from row {start}");
            }
            if let Place::Within(i) = expected {
                near = i;
            }
            assert_eq!(t.value(0, at, expected).to_bits(), t.interpolate(0, at).to_bits());
            let mut all = [f64::NAN];
            t.values_at(at, expected, &mut all);
            assert_eq!(all[0].to_bits(), t.interpolate(0, at).to_bits());
        }
        assert_eq!(t.locate(f64::NAN, 3), Place::Before);
    }

    #[test]
    fn the_slope_is_the_right_hand_derivative() {
        let t = Table::parse(PROFILE).unwrap();
        assert_eq!(t.slope(0, -1.0), 0.0);
        assert_eq!(t.slope(0, 0.0), 100.0);
        assert_eq!(t.slope(0, 0.5), 100.0);
        assert_eq!(t.slope(0, 1.0), 0.0, "the segment starting at the breakpoint");
        assert_eq!(t.slope(1, 1.0), -1000.0);
        assert_eq!(t.slope(1, 3.0), 0.0, "held after the last row");
        // Against the difference quotient of the interpolation inside a segment.
        let h = 1e-6;
        let quotient = (t.interpolate(1, 2.0 + h) - t.interpolate(1, 2.0 - h)) / (2.0 * h);
        assert!((t.slope(1, 2.0) - quotient).abs() < 1e-6);
    }

    #[test]
    fn errors_name_the_line_and_the_problem() {
        let cases = [
            ("", "empty"),
            ("time\n0\n1\n", "at least one value column"),
            ("time, y\n0, 1\n", "at least two are needed"),
            ("time, y\n0, 1\n0, 2\n", "line 3: time = 0 does not increase from 0"),
            ("time, y\n0, 1\n1, x\n", "line 3: \"x\" in column \"y\" is not a number"),
            ("time, y\n0, 1\n1, 2, 3\n", "line 3: 3 values, but the header names 2 columns"),
            ("time, y y\n0, 1\n1, 2\n", "column name \"y y\""),
            ("time, y, y\n0, 1, 1\n1, 2, 2\n", "column \"y\" appears twice"),
            ("time, y [m\n0, 1\n1, 2\n", "does not end with ']'"),
            ("time, y\n0, 1\n1, inf\n", "not a finite number"),
        ];
        for (text, expected) in cases {
            let err = Table::parse(text).unwrap_err();
            assert!(err.contains(expected), "{text:?}: {err}");
        }
    }
}
