//! Signals fed into component inputs from outside the system: a time series per input, read at
//! every communication point, as an importer such as fmpy feeds a table of inputs.
//!
//! A [`Signal`] is a table of `(time, value)` rows, times not decreasing (a repeated time is a
//! jump: from that time on the later row counts). [`Interpolation::Linear`] is linear between
//! rows; [`Interpolation::Hold`] is piecewise constant, the value of the last row at or before
//! `t` — what FMI means for a `discrete` input, which changes only at events. Before the first
//! row and after the last, both give the end values.
//!
//! The master sets a signal's value at `t₀` in initialization mode and, after each step to
//! `t_{k+1}`, its value at `t_{k+1}` (before the outputs there are read, so that a recorded row
//! shows the inputs and outputs of the same instant).

use fmi_import::BaseType;

/// How a signal is read between its rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Linear between rows (continuous Real inputs).
    Linear,
    /// The last row at or before the time (discrete inputs, Integer and Boolean inputs).
    Hold,
}

/// A time series.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    time: Vec<f64>,
    values: Vec<f64>,
    interpolation: Interpolation,
}

impl Signal {
    /// A signal from rows of `time` and `values`; the reason when they do not make one (not the
    /// same length, empty, not finite, time decreasing).
    pub fn new(time: Vec<f64>, values: Vec<f64>, interpolation: Interpolation) -> Result<Signal, String> {
        if time.len() != values.len() {
            return Err(format!("{} times but {} values", time.len(), values.len()));
        }
        if time.is_empty() {
            return Err("no rows".into());
        }
        if let Some(k) = time.iter().zip(&values).position(|(t, v)| !(t.is_finite() && v.is_finite())) {
            return Err(format!("row {} is not finite", k + 1));
        }
        if let Some(k) = time.windows(2).position(|w| w[1] < w[0]) {
            return Err(format!("the time of row {} is before that of row {}", k + 2, k + 1));
        }
        Ok(Signal { time, values, interpolation })
    }

    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// The value at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        match self.interpolation {
            Interpolation::Linear => interpolate(&self.time, &self.values, t),
            Interpolation::Hold => hold(&self.time, &self.values, t),
        }
    }
}

/// Linear interpolation in rows `(time, values)` at `t`, end values outside; at a repeated time
/// the later row. `time` is not empty and not decreasing.
pub fn interpolate(time: &[f64], values: &[f64], t: f64) -> f64 {
    // Rows at or before t.
    let after = time.partition_point(|&time| time <= t);
    if after == 0 {
        return values[0];
    }
    if after == time.len() {
        return values[after - 1];
    }
    let (t0, t1) = (time[after - 1], time[after]);
    let (v0, v1) = (values[after - 1], values[after]);
    v0 + (v1 - v0) * (t - t0) / (t1 - t0)
}

/// The value of the last row at or before `t` (the first row before all of them).
pub fn hold(time: &[f64], values: &[f64], t: f64) -> f64 {
    let after = time.partition_point(|&time| time <= t);
    values[after.saturating_sub(1)]
}

/// A signal bound to an input of a component of the system.
#[derive(Debug, Clone, PartialEq)]
pub struct Feed {
    pub component: usize,
    /// The input's name, for messages.
    pub name: String,
    pub base_type: BaseType,
    pub value_reference: u32,
    pub signal: Signal,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_between_rows_held_outside_and_the_later_row_at_a_jump() {
        let s = Signal::new(vec![1.0, 2.0, 2.0, 4.0], vec![10.0, 20.0, 50.0, 70.0], Interpolation::Linear).unwrap();
        assert_eq!(s.at(0.0), 10.0);
        assert_eq!(s.at(1.5), 15.0);
        assert_eq!(s.at(2.0), 50.0);
        assert_eq!(s.at(3.0), 60.0);
        assert_eq!(s.at(9.0), 70.0);
    }

    #[test]
    fn held_signals_keep_the_last_row_at_or_before_the_time() {
        let s = Signal::new(vec![0.0, 1.0, 3.0], vec![5.0, 6.0, 8.0], Interpolation::Hold).unwrap();
        assert_eq!(s.at(-1.0), 5.0);
        assert_eq!(s.at(0.999), 5.0);
        assert_eq!(s.at(1.0), 6.0);
        assert_eq!(s.at(2.9), 6.0);
        assert_eq!(s.at(3.0), 8.0);
    }

    #[test]
    fn bad_rows_are_refused() {
        assert_eq!(Signal::new(vec![0.0], vec![], Interpolation::Linear).unwrap_err(), "1 times but 0 values");
        assert_eq!(Signal::new(vec![], vec![], Interpolation::Linear).unwrap_err(), "no rows");
        assert_eq!(Signal::new(vec![0.0, f64::NAN], vec![1.0, 2.0], Interpolation::Hold).unwrap_err(), "row 2 is not finite");
        assert_eq!(
            Signal::new(vec![1.0, 0.0], vec![1.0, 2.0], Interpolation::Hold).unwrap_err(),
            "the time of row 2 is before that of row 1"
        );
    }
}
