//! The co-simulation master: fixed communication steps, Jacobi or Gauss–Seidel order.
//!
//! Times follow libcosim's arithmetic so that the two masters can be compared bit for bit: the
//! clock counts integer nanoseconds, `t_k = (t₀ + k·h) ns / 1e9` as a double, and a step is
//! `t_{k+1} − t_k`. Initialization also follows libcosim: parameters bound before
//! `fmi2EnterInitializationMode`, then as many Jacobi sweeps over the connections in
//! initialization mode as there are components (bound inputs set in the first), then the last
//! transfer, `fmi2ExitInitializationMode` and the first read of the outputs.
//!
//! - Jacobi: every component's inputs come from the outputs at `t_k`; all step; all read.
//! - Gauss–Seidel: in the order of the system's components, each reads the newest outputs of
//!   those before it (at `t_{k+1}`) and those after it (at `t_k`), steps and is read.
//!
//! First-order input extrapolation ([`Options::extrapolate_inputs`], off by default): a Real
//! connection whose source declares `maxOutputDerivativeOrder ≥ 1` and whose receiver declares
//! `canInterpolateInputs` also carries the derivative. After initialization and after each step
//! the master reads the source's `fmi2GetRealOutputDerivatives` (order 1), and before each step
//! it passes them with `fmi2SetRealInputDerivatives`, so the receiver integrates the step with
//! the ramp `u(t) = y(t_k) + ẏ(t_k)·(t − t_k)` instead of holding `y(t_k)`. Under Gauss–Seidel a
//! source already stepped to `t_{k+1}` gives its value there without a derivative (extrapolating
//! it from `t_k` would double-count the step), so only feeds from later components ramp.
//!
//! Signals from outside the system ([`System::feed`], see [`crate::signals`]) are set with the
//! input bindings in initialization mode (their values at `t₀`) and after each step of their
//! component (their values at `t_{k+1}`), before its outputs are read.
//!
//! Termination: a component whose `fmi2DoStep` returns `fmi2Discard` and which then answers
//! `fmi2GetBooleanStatus(fmi2Terminated)` with true ends the run normally. No later component
//! steps; the outputs of all are read, and the last row is at the time the component reached
//! (`fmi2LastSuccessfulTime`, at least `t_k`). [`Results::ended`] says who ended it and when.
//! A Discard without Terminated is an error, as every other failed call is.

use fmi_import::{BaseType, Instance};

use crate::results::{Ending, Results};
use crate::ssp::Value;
use crate::system::System;
use crate::Error;

/// Order in which components step and exchange values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    Jacobi,
    GaussSeidel,
}

/// Settings of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Start time (s); the system's default experiment or 0 when `None`.
    pub start: Option<f64>,
    /// Stop time (s); the system's default experiment when `None`.
    pub stop: Option<f64>,
    /// Communication step (s), a whole number of nanoseconds.
    pub step: f64,
    pub algorithm: Algorithm,
    /// Variables to record as `"Component.variable"`; all outputs when empty.
    pub record: Vec<String>,
    /// Show a progress bar on the terminal.
    pub progress: bool,
    /// First-order input extrapolation where both sides support it (module documentation).
    pub extrapolate_inputs: bool,
}

/// The values a component exchanges, per type: value references and their latest values.
#[derive(Default)]
struct Ports<T> {
    vrs: Vec<u32>,
    values: Vec<T>,
}

impl<T: Copy + Default> Ports<T> {
    /// Index of `vr`, added if new.
    fn slot(&mut self, vr: u32) -> usize {
        match self.vrs.iter().position(|&v| v == vr) {
            Some(i) => i,
            None => {
                self.vrs.push(vr);
                self.values.push(T::default());
                self.vrs.len() - 1
            }
        }
    }
}

/// An input fed from slot `source` of component `from`'s outputs.
struct Feed {
    from: usize,
    source: usize,
}

#[derive(Default)]
struct Node {
    real_out: Ports<f64>,
    integer_out: Ports<i32>,
    boolean_out: Ports<bool>,
    real_in: Ports<f64>,
    integer_in: Ports<i32>,
    boolean_in: Ports<bool>,
    real_feeds: Vec<Feed>,
    integer_feeds: Vec<Feed>,
    boolean_feeds: Vec<Feed>,
    /// First derivatives of `real_out` (zero where not read).
    real_out_rate: Vec<f64>,
    /// Slots of `real_out` whose derivatives are read (they feed an interpolating receiver),
    /// with their value references and scratch values.
    rate_slots: Vec<usize>,
    rate_vrs: Vec<u32>,
    rate_values: Vec<f64>,
    /// The derivative orders passed with `rate_vrs` and `ramped_vrs` (all 1).
    orders: Vec<i32>,
    /// Indices into `real_in` whose derivatives are set (fed by a source with derivatives).
    ramped_inputs: Vec<usize>,
    ramped_vrs: Vec<u32>,
    ramped_values: Vec<f64>,
    /// Indices into the system's signal feeds of this component's inputs.
    signals: Vec<usize>,
}

struct Runner<'a> {
    system: &'a System,
    instances: Vec<Instance>,
    nodes: Vec<Node>,
    gauss_seidel: bool,
}

/// Where a recorded variable is read from.
struct Column {
    component: usize,
    base: BaseType,
    slot: usize,
}

fn set_binding(instance: &mut Instance, vr: u32, value: &Value) -> Result<(), fmi_import::Error> {
    match value {
        Value::Real(v) => instance.set_real(&[vr], &[*v]),
        Value::Integer(v) => instance.set_integer(&[vr], &[*v]),
        Value::Boolean(v) => instance.set_boolean(&[vr], &[*v]),
        Value::String(v) => instance.set_string(&[vr], &[v.as_str()]),
    }
}

impl<'a> Runner<'a> {
    /// Wraps an FMU's error with the component and the time.
    fn fail(&self, component: usize, time: f64) -> impl Fn(fmi_import::Error) -> Error + 'a {
        let system: &'a System = self.system;
        move |source| Error::Simulation { component: system.components[component].name.clone(), time, source }
    }

    /// Copies the current outputs feeding component `c` into its inputs.
    fn transfer(&mut self, c: usize) {
        let (before, rest) = self.nodes.split_at_mut(c);
        let (node, after) = rest.split_first_mut().expect("c is a component");
        let source = |from: usize| -> &Node {
            if from < c {
                &before[from]
            } else {
                &after[from - c - 1]
            }
        };
        for (i, f) in node.real_feeds.iter().enumerate() {
            node.real_in.values[i] = if f.from == c { node.real_out.values[f.source] } else { source(f.from).real_out.values[f.source] };
        }
        let gauss_seidel = self.gauss_seidel;
        for (&i, value) in node.ramped_inputs.iter().zip(node.ramped_values.iter_mut()) {
            let f = &node.real_feeds[i];
            // Under Gauss–Seidel an earlier component has already stepped: its value is at t_{k+1}.
            let stepped = gauss_seidel && f.from < c;
            *value = if stepped {
                0.0
            } else if f.from == c {
                node.real_out_rate[f.source]
            } else {
                source(f.from).real_out_rate[f.source]
            };
        }
        for (i, f) in node.integer_feeds.iter().enumerate() {
            node.integer_in.values[i] = if f.from == c { node.integer_out.values[f.source] } else { source(f.from).integer_out.values[f.source] };
        }
        for (i, f) in node.boolean_feeds.iter().enumerate() {
            node.boolean_in.values[i] = if f.from == c { node.boolean_out.values[f.source] } else { source(f.from).boolean_out.values[f.source] };
        }
    }

    fn set_inputs(&mut self, c: usize, time: f64) -> Result<(), Error> {
        let node = &self.nodes[c];
        let instance = &mut self.instances[c];
        let result = (|| {
            if !node.real_in.vrs.is_empty() {
                instance.set_real(&node.real_in.vrs, &node.real_in.values)?;
            }
            if !node.ramped_vrs.is_empty() {
                let orders = &node.orders[..node.ramped_vrs.len()];
                instance.set_real_input_derivatives(&node.ramped_vrs, orders, &node.ramped_values)?;
            }
            if !node.integer_in.vrs.is_empty() {
                instance.set_integer(&node.integer_in.vrs, &node.integer_in.values)?;
            }
            if !node.boolean_in.vrs.is_empty() {
                instance.set_boolean(&node.boolean_in.vrs, &node.boolean_in.values)?;
            }
            Ok(())
        })();
        result.map_err(self.fail(c, time))
    }

    fn read_outputs(&mut self, c: usize, time: f64) -> Result<(), Error> {
        let node = &mut self.nodes[c];
        let instance = &mut self.instances[c];
        let result = (|| {
            if !node.real_out.vrs.is_empty() {
                instance.get_real(&node.real_out.vrs, &mut node.real_out.values)?;
            }
            if !node.integer_out.vrs.is_empty() {
                instance.get_integer(&node.integer_out.vrs, &mut node.integer_out.values)?;
            }
            if !node.boolean_out.vrs.is_empty() {
                instance.get_boolean(&node.boolean_out.vrs, &mut node.boolean_out.values)?;
            }
            Ok(())
        })();
        result.map_err(self.fail(c, time))
    }

    /// Sets the inputs of `c` fed by signals to their values at `time`.
    fn apply_signals(&mut self, c: usize, time: f64) -> Result<(), Error> {
        let instance = &mut self.instances[c];
        let result = self.nodes[c].signals.iter().try_for_each(|&f| {
            let feed = &self.system.feeds[f];
            let value = feed.signal.at(time);
            let vr = [feed.value_reference];
            match feed.base_type {
                BaseType::Real => instance.set_real(&vr, &[value]),
                BaseType::Integer => instance.set_integer(&vr, &[value.round() as i32]),
                _ => instance.set_boolean(&vr, &[value != 0.0]),
            }
        });
        result.map_err(self.fail(c, time))
    }

    /// `fmi2DoStep` of `c` from `t` over `h`: `None` when the step is complete, or the time the
    /// component reached when it asks to end the simulation (Discard with Terminated).
    fn step(&mut self, c: usize, t: f64, h: f64) -> Result<Option<f64>, Error> {
        let instance = &mut self.instances[c];
        match instance.do_step(t, h) {
            Ok(()) => Ok(None),
            Err(error) if error.status() == Some(fmi_import::Status::Discard) && instance.terminate_requested().unwrap_or(false) => {
                let reached = instance.last_successful_time().ok().filter(|r| r.is_finite() && *r >= t && *r <= t + h);
                Ok(Some(reached.unwrap_or(t)))
            }
            Err(error) => Err(self.fail(c, t)(error)),
        }
    }

    /// Reads the first derivatives of the outputs of `c` that feed interpolating receivers.
    fn read_output_rates(&mut self, c: usize, time: f64) -> Result<(), Error> {
        let node = &mut self.nodes[c];
        if node.rate_vrs.is_empty() {
            return Ok(());
        }
        let orders = &node.orders[..node.rate_vrs.len()];
        let result = self.instances[c].get_real_output_derivatives(&node.rate_vrs, orders, &mut node.rate_values);
        for (&slot, &rate) in node.rate_slots.iter().zip(&node.rate_values) {
            node.real_out_rate[slot] = rate;
        }
        result.map_err(self.fail(c, time))
    }

    /// Appends the row of the recorded variables at `time` to `results`.
    fn record(&self, results: &mut Results, time: f64, columns: &[Column]) {
        results.push_with(|row| {
            row[0] = time;
            for (value, col) in row[1..].iter_mut().zip(columns) {
                let node = &self.nodes[col.component];
                *value = match col.base {
                    BaseType::Real => node.real_out.values[col.slot],
                    BaseType::Integer => node.integer_out.values[col.slot] as f64,
                    _ => node.boolean_out.values[col.slot] as u8 as f64,
                };
            }
        });
    }
}

/// Seconds to the master's nanosecond clock.
fn nanoseconds(seconds: f64, what: &str) -> Result<i64, Error> {
    let ns = (seconds * 1e9).round();
    if !ns.is_finite() || ns.abs() > 9.0e18 {
        return Err(Error::Options(format!("{what} {seconds} s is out of range")));
    }
    Ok(ns as i64)
}

fn seconds(ns: i64) -> f64 {
    ns as f64 / 1e9
}

/// Runs `system` and returns the recorded variables at every communication point.
pub fn run(system: &System, options: &Options) -> Result<Results, Error> {
    let start = options.start.or(system.start_time).unwrap_or(0.0);
    let stop = options.stop.or(system.stop_time).ok_or_else(|| {
        Error::Options("no stop time: give one, or a DefaultExperiment stopTime in the system".into())
    })?;
    let (start_ns, stop_ns, step_ns) =
        (nanoseconds(start, "start time")?, nanoseconds(stop, "stop time")?, nanoseconds(options.step, "step")?);
    if step_ns <= 0 {
        return Err(Error::Options(format!("the step must be at least 1 ns, not {} s", options.step)));
    }
    if stop_ns <= start_ns {
        return Err(Error::Options(format!("the stop time {stop} s must come after the start time {start} s")));
    }

    // Wire the ports.
    let mut nodes: Vec<Node> = system.components.iter().map(|_| Node::default()).collect();
    for link in &system.links {
        match link.base_type {
            BaseType::Real => {
                let source = nodes[link.from].real_out.slot(link.from_reference);
                let node = &mut nodes[link.to];
                node.real_in.slot(link.to_reference);
                node.real_feeds.push(Feed { from: link.from, source });
            }
            BaseType::Integer => {
                let source = nodes[link.from].integer_out.slot(link.from_reference);
                let node = &mut nodes[link.to];
                node.integer_in.slot(link.to_reference);
                node.integer_feeds.push(Feed { from: link.from, source });
            }
            BaseType::Boolean => {
                let source = nodes[link.from].boolean_out.slot(link.from_reference);
                let node = &mut nodes[link.to];
                node.boolean_in.slot(link.to_reference);
                node.boolean_feeds.push(Feed { from: link.from, source });
            }
            BaseType::String => unreachable!("System::load refuses String connections"),
        }
    }
    if options.extrapolate_inputs {
        let capability = |c: usize| {
            let cs = system.components[c].fmu.description().co_simulation.as_ref();
            (cs.is_some_and(|cs| cs.max_output_derivative_order() >= 1), cs.is_some_and(|cs| cs.can_interpolate_inputs()))
        };
        for link in system.links.iter().filter(|l| l.base_type == BaseType::Real) {
            let (provides, _) = capability(link.from);
            let (_, interpolates) = capability(link.to);
            if !(provides && interpolates) {
                continue;
            }
            let source = nodes[link.from].real_out.slot(link.from_reference);
            let from = &mut nodes[link.from];
            if !from.rate_slots.contains(&source) {
                from.rate_slots.push(source);
                from.rate_vrs.push(link.from_reference);
                from.rate_values.push(0.0);
            }
            let to = &mut nodes[link.to];
            let input = to.real_in.slot(link.to_reference);
            if !to.ramped_inputs.contains(&input) {
                to.ramped_inputs.push(input);
                to.ramped_vrs.push(link.to_reference);
                to.ramped_values.push(0.0);
            }
        }
    }
    let names = if options.record.is_empty() { system.outputs() } else { options.record.clone() };
    let mut columns = Vec::with_capacity(names.len());
    for name in &names {
        let (component, base, vr) = system.resolve(name)?;
        let node = &mut nodes[component];
        let slot = match base {
            BaseType::Real => node.real_out.slot(vr),
            BaseType::Integer => node.integer_out.slot(vr),
            _ => node.boolean_out.slot(vr),
        };
        columns.push(Column { component, base, slot });
    }
    for (c, component) in system.components.iter().enumerate() {
        for b in component.bindings.iter().filter(|b| b.is_input) {
            if system.links.iter().any(|l| l.to == c && l.to_reference == b.value_reference) {
                return Err(Error::Options(format!(
                    "input \"{}.{}\" is both connected and bound to a parameter value", component.name, b.name)));
            }
            if system.feeds.iter().any(|f| f.component == c && f.value_reference == b.value_reference) {
                return Err(Error::Options(format!(
                    "input \"{}.{}\" is both fed by a signal and bound to a value", component.name, b.name)));
            }
        }
    }
    for (f, feed) in system.feeds.iter().enumerate() {
        nodes[feed.component].signals.push(f);
    }
    // A last step shorter than the others needs canHandleVariableCommunicationStepSize.
    if (stop_ns - start_ns) % step_ns != 0 && (stop_ns - start_ns) > step_ns {
        let fixed = system.components.iter().find(|c| {
            let cs = c.fmu.description().co_simulation.as_ref();
            !cs.and_then(|cs| cs.can_handle_variable_communication_step_size).unwrap_or(false)
        });
        if let Some(component) = fixed {
            return Err(Error::Options(format!(
                "the step {} s does not divide the time from {start} s to {stop} s, and component \"{}\" cannot handle a variable communication step size",
                options.step, component.name
            )));
        }
    }

    let mut instances = Vec::with_capacity(system.components.len());
    for component in &system.components {
        let instance = component
            .fmu
            .instantiate(&component.name, component.logging_on)
            .map_err(|source| Error::Simulation { component: component.name.clone(), time: start, source })?;
        instances.push(instance);
    }
    for node in &mut nodes {
        node.real_out_rate = vec![0.0; node.real_out.vrs.len()];
        node.orders = vec![1; node.rate_vrs.len().max(node.ramped_vrs.len())];
    }
    let gauss_seidel = options.algorithm == Algorithm::GaussSeidel;
    let mut r = Runner { system, instances, nodes, gauss_seidel };
    let n = system.components.len();

    // Initialization, as libcosim does it.
    for c in 0..n {
        let fail = r.fail(c, start);
        let bindings = &system.components[c].bindings;
        for b in bindings.iter().filter(|b| !b.is_input) {
            set_binding(&mut r.instances[c], b.value_reference, &b.value).map_err(&fail)?;
        }
        r.instances[c].setup_experiment(system.tolerance, start, Some(stop)).map_err(&fail)?;
        r.instances[c].enter_initialization_mode().map_err(&fail)?;
    }
    for c in 0..n {
        r.read_outputs(c, start)?;
    }
    for sweep in 0..n {
        for c in 0..n {
            r.transfer(c);
            r.set_inputs(c, start)?;
            if sweep == 0 {
                for b in system.components[c].bindings.iter().filter(|b| b.is_input) {
                    set_binding(&mut r.instances[c], b.value_reference, &b.value).map_err(r.fail(c, start))?;
                }
                r.apply_signals(c, start)?;
            }
        }
        for c in 0..n {
            r.read_outputs(c, start)?;
        }
    }
    for c in 0..n {
        r.transfer(c);
    }
    for c in 0..n {
        r.set_inputs(c, start)?;
        r.instances[c].exit_initialization_mode().map_err(r.fail(c, start))?;
        r.read_outputs(c, start)?;
        r.read_output_rates(c, start)?;
    }

    let steps = ((stop_ns - start_ns) + step_ns - 1) / step_ns;
    let mut results = Results::new(names, steps as usize + 1);
    r.record(&mut results, start, &columns);
    let progress = if options.progress {
        indicatif::ProgressBar::new(steps as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    progress.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps, {elapsed} elapsed, {eta} left")
            .expect("a valid template"),
    );
    for k in 0..steps {
        let t = seconds(start_ns + k * step_ns);
        let t_next = seconds((start_ns + (k + 1) * step_ns).min(stop_ns));
        let h = t_next - t;
        // Set when a component asks to end the run: (component, time reached).
        let mut ending: Option<(usize, f64)> = None;
        if options.algorithm == Algorithm::Jacobi {
            for c in 0..n {
                r.transfer(c);
            }
        }
        for c in 0..n {
            if options.algorithm == Algorithm::GaussSeidel {
                r.transfer(c);
            }
            r.set_inputs(c, t)?;
            if let Some(reached) = r.step(c, t, h)? {
                ending = Some((c, reached));
                break;
            }
            r.apply_signals(c, t_next)?;
            r.read_outputs(c, t_next)?;
            r.read_output_rates(c, t_next)?;
        }
        if let Some((ended_by, reached)) = ending {
            for c in 0..n {
                r.read_outputs(c, reached)?;
            }
            r.record(&mut results, reached, &columns);
            results.ended = Some(Ending { component: system.components[ended_by].name.clone(), time: reached });
            break;
        }
        r.record(&mut results, t_next, &columns);
        if k % 1000 == 0 {
            progress.set_position(k as u64);
        }
    }
    progress.finish_and_clear();
    for c in 0..n {
        r.instances[c].terminate().map_err(r.fail(c, stop))?;
    }
    Ok(results)
}
