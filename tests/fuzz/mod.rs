//! A call-sequence fuzzer of the exported FMI 2.0 C API, through the packaged binary.
//!
//! Random sequences of FMI calls, in every state the instance reaches, with extreme arguments:
//! Reals from ±1e300, ±1e-310 (denormal), 0, NaN, ±inf and the variables' own start values
//! scaled; step sizes from 1e-300 to 1e300, zero, negative and NaN; communication points at,
//! near and far from the FMU's time; value references in and out of range; wrong array sizes
//! (always with buffers as large as the size passed) and NULL pointers. The calls come from
//! [`GENERATORS`], a table of one function per FMI call; a generator whose function the
//! library does not export ([`symbols::Symbols`]) is skipped, so the Model Exchange, FMU-state
//! and derivative functions are covered as soon as the binary has them.
//!
//! Invariants checked after every call (a broken one is a [`Finding`]):
//! - the process survives (a crash ends the run);
//! - no call returns `fmi2Fatal`;
//! - no call takes longer than [`SLOW_CALL`] (counted and reported, with the call);
//! - after `fmi2OK`, every Real reads finite (all value references are read back);
//! - a rejected call (`fmi2Error`, or `fmi2Discard` of anything but `fmi2DoStep`) changes no
//!   Real (all are compared, bit for bit, before and after);
//! - every non-OK status on a live instance comes with a log message of that status.
//!
//! The random generator is SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom
//! number generators", OOPSLA 2014), so a seed reproduces a run exactly.

pub mod symbols;

use std::collections::{BTreeMap, VecDeque};
use std::ffi::{c_int, c_void, CString};
use std::ptr::{null, null_mut};
use std::time::{Duration, Instant};

use fmu_runtime::{Causality, ModelInfo, Start};

use crate::host::{Component, Log};
use symbols::{EventInfo, Symbols};

/// A call slower than this is reported.
pub const SLOW_CALL: Duration = Duration::from_secs(1);

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;
const FATAL: c_int = 4;

/// A broken invariant, with the calls that led to it.
#[derive(Debug, Clone)]
pub struct Finding {
    pub invariant: &'static str,
    pub detail: String,
    pub history: Vec<String>,
}

/// What a run did and found.
#[derive(Debug, Default)]
pub struct Report {
    pub calls: u64,
    pub elapsed: Duration,
    /// Per function: how often it returned each status (index = fmi2Status; 6 = no status,
    /// for void functions and fmi2Instantiate).
    pub statuses: BTreeMap<&'static str, [u64; 7]>,
    pub slow_calls: Vec<(String, Duration)>,
    pub findings: Vec<Finding>,
    /// Findings beyond the first ones kept, per invariant.
    pub findings_dropped: BTreeMap<&'static str, u64>,
    pub missing_functions: Vec<&'static str>,
    pub longest_call: (String, Duration),
}

impl Report {
    /// All statuses over all functions.
    pub fn totals(&self) -> [u64; 7] {
        let mut t = [0; 7];
        for counts in self.statuses.values() {
            for (a, b) in t.iter_mut().zip(counts) {
                *a += b;
            }
        }
        t
    }
}

/// SplitMix64.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }
}

/// Reals no model is made for.
const EXTREMES: [f64; 14] = [
    0.0, -0.0, 1e300, -1e300, 1e-310, -1e-310, f64::NAN, f64::INFINITY, f64::NEG_INFINITY,
    f64::MAX, f64::MIN, f64::MIN_POSITIVE, 5e-324, 1e154,
];

/// What a generator did: the call as text, its status (`None` for a void function or one
/// returning a pointer), and whether the call may change values although rejected.
pub struct Call {
    pub function: &'static str,
    pub text: String,
    pub status: Option<c_int>,
    /// Made on a NULL or freed component: no log message can be expected.
    pub without_instance: bool,
    pub changes_when_rejected: bool,
}

/// One FMI call with random arguments, or `None` when the library lacks the function or the
/// call does not apply now.
pub type Generator = fn(&mut Fuzzer) -> Option<Call>;

/// The instance and what the fuzzer knows about it.
pub struct Fuzzer<'a> {
    pub sym: &'a Symbols,
    pub info: &'static ModelInfo,
    pub log: Box<Log>,
    pub rng: Rng,
    pub c: Component,
    /// The FMU's time as the fuzzer tracks it (end of the last successful step).
    pub time: f64,
    pub fmu_states: Vec<*mut c_void>,
    pub serialized: Vec<u8>,
    name: CString,
    guid: CString,
    n_reals: usize,
    n_integers: usize,
}

fn call(function: &'static str, text: String, status: c_int) -> Option<Call> {
    Some(Call { function, text, status: Some(status), without_instance: false, changes_when_rejected: false })
}

impl<'a> Fuzzer<'a> {
    pub fn new(sym: &'a Symbols, info: &'static ModelInfo, seed: u64) -> Fuzzer<'a> {
        let (n_reals, n_integers, _) = info.store_sizes();
        Fuzzer {
            sym,
            info,
            log: Log::new(),
            rng: Rng::new(seed),
            c: null_mut(),
            time: 0.0,
            fmu_states: Vec::new(),
            serialized: Vec::new(),
            name: CString::new("fuzz").unwrap(),
            guid: CString::new(info.guid).unwrap(),
            n_reals,
            n_integers,
        }
    }

    /// A Real: an extreme one, a start value scaled, or a magnitude from any decade.
    pub fn real(&mut self) -> f64 {
        match self.rng.below(10) {
            0..=2 => self.rng.pick(&EXTREMES),
            3..=6 => {
                let v = self.info.variables[self.rng.below(self.info.variables.len())];
                let start = if let Start::Real(s) = v.start { s } else { 1.0 };
                start * self.rng.pick(&[0.0, 0.5, 0.9, 1.0, 1.1, 2.0, 10.0, -1.0, 1e3])
            }
            _ => {
                let e = self.rng.unit() * 616.0 - 308.0;
                let sign = if self.rng.chance(0.5) { -1.0 } else { 1.0 };
                sign * 10f64.powf(e)
            }
        }
    }

    /// A value reference of the given store size: mostly valid, sometimes just past the end or
    /// far out.
    pub fn vr(&mut self, n: usize) -> u32 {
        match self.rng.below(20) {
            0 => n as u32,
            1 => self.rng.pick(&[u32::MAX, 1000, n as u32 + 1]),
            _ => self.rng.below(n.max(1)) as u32,
        }
    }

    /// A value reference of a settable Real (parameter or input) most of the time.
    pub fn settable_real_vr(&mut self) -> u32 {
        if self.rng.chance(0.8) {
            let settable: Vec<u32> = self
                .info
                .variables
                .iter()
                .filter(|v| v.is_real() && matches!(v.causality, Causality::Input | Causality::Parameter))
                .map(|v| v.value_reference)
                .collect();
            if !settable.is_empty() {
                return self.rng.pick(&settable);
            }
        }
        self.vr(self.n_reals)
    }

    /// An array length: mostly 1, sometimes 0 or a few.
    pub fn count(&mut self) -> usize {
        self.rng.pick(&[1, 1, 1, 1, 1, 2, 3, 0, 5, 8])
    }

    /// A step size.
    pub fn step(&mut self) -> f64 {
        match self.rng.below(10) {
            0 => self.rng.pick(&[0.0, -1e-3, f64::NAN, f64::INFINITY, 1e300, 1e9, 1e-300, 5e-324, 1e6, -0.0]),
            1 => 10f64.powf(self.rng.unit() * 20.0 - 15.0),
            2 => self.rng.pick(&[0.1, 1.0, 10.0]),
            _ => 1e-3,
        }
    }

    /// A communication point: mostly the FMU's time.
    pub fn communication_point(&mut self) -> f64 {
        match self.rng.below(12) {
            0 => self.real(),
            1 => self.time + self.rng.pick(&[1e-12, -1e-12, 1e-6, 0.5]) * self.time.abs().max(1.0),
            _ => self.time,
        }
    }

    /// The component to call: the live instance, or rarely NULL.
    pub fn component(&mut self) -> (Component, bool) {
        if self.c.is_null() || self.rng.chance(0.01) {
            (null_mut(), true)
        } else {
            (self.c, false)
        }
    }

    /// Reads every Real; `None` when the read is refused. What the read logs is discarded.
    pub fn read_all(&mut self) -> Option<Vec<f64>> {
        let get = self.sym.fmi2GetReal?;
        if self.c.is_null() {
            return None;
        }
        let vrs: Vec<u32> = (0..self.n_reals as u32).collect();
        let mut values = vec![0.0; vrs.len()];
        // SAFETY: a live instance; both arrays hold `len` elements.
        let status = unsafe { get(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.log.take();
        (status == OK).then_some(values)
    }

    /// Forgets the instance (after fmi2FreeInstance): its FMU states go with it.
    fn forget_instance(&mut self) {
        self.c = null_mut();
        self.fmu_states.clear();
        self.time = 0.0;
    }
}

mod generators;
pub use generators::GENERATORS;

/// Runs `calls` generated calls from `seed` against the library and checks the invariants.
pub fn run(sym: &Symbols, info: &'static ModelInfo, calls: u64, seed: u64) -> Report {
    let mut f = Fuzzer::new(sym, info, seed);
    let mut report = Report { missing_functions: sym.missing(), ..Report::default() };
    let mut history: VecDeque<String> = VecDeque::with_capacity(17);
    let mut before: Option<Vec<f64>> = None;
    let start = Instant::now();
    // `FMI2_FUZZ_TRACE=1`: every call is written to standard error as it returns, so that the
    // calls before one that does not return can be read back.
    let trace = std::env::var_os("FMI2_FUZZ_TRACE").is_some();
    while report.calls < calls {
        let generator = GENERATORS[f.rng.below(GENERATORS.len())];
        let began = Instant::now();
        let Some(done) = generator(&mut f) else { continue };
        let took = began.elapsed();
        report.calls += 1;
        let entries = f.log.take();
        if history.len() == 16 {
            history.pop_front();
        }
        history.push_back(format!("{} -> {:?}", done.text, done.status));
        if trace {
            eprintln!("{} {} -> {:?} ({:.3} s)", report.calls, done.text, done.status, took.as_secs_f64());
        }
        let counts = report.statuses.entry(done.function).or_insert([0; 7]);
        counts[done.status.map_or(6, |s| s.clamp(0, 5) as usize)] += 1;
        if took > report.longest_call.1 {
            report.longest_call = (done.text.clone(), took);
        }
        if took > SLOW_CALL {
            report.slow_calls.push((done.text.clone(), took));
        }
        let find = |report: &mut Report, invariant: &'static str, detail: String| {
            let kept = report.findings.iter().filter(|x| x.invariant == invariant).count();
            if kept < 5 {
                report.findings.push(Finding { invariant, detail, history: history.iter().cloned().collect() });
            } else {
                *report.findings_dropped.entry(invariant).or_default() += 1;
            }
        };
        let after = f.read_all();
        if let Some(status) = done.status {
            if status == FATAL {
                find(&mut report, "no fmi2Fatal", format!("{} returned fmi2Fatal: {entries:?}", done.text));
            }
            if status != OK && !done.without_instance && !entries.iter().any(|e| e.status == status) {
                find(&mut report, "a message with every non-OK status", format!("{} returned {status} with log {entries:?}", done.text));
            }
            if status == OK && !done.without_instance {
                if let Some(values) = &after {
                    if let Some((vr, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                        find(&mut report, "finite values after fmi2OK", format!("{} returned OK, then value reference {vr} reads {v}", done.text));
                    }
                }
            }
            let rejected = status == ERROR || (status == DISCARD && !done.changes_when_rejected);
            if rejected {
                if let (Some(b), Some(a)) = (&before, &after) {
                    if let Some(vr) = (0..a.len()).find(|&i| a[i].to_bits() != b[i].to_bits()) {
                        find(&mut report, "a rejected call changes nothing", format!(
                            "{} returned {status}, and value reference {vr} went from {} to {}", done.text, b[vr], a[vr]));
                    }
                }
            }
        }
        before = after;
    }
    report.elapsed = start.elapsed();
    if let Some(free) = sym.fmi2FreeInstance {
        if !f.c.is_null() {
            // SAFETY: the live instance, freed once.
            unsafe { free(f.c) };
        }
    }
    report
}

/// The report as text: calls, rate, statuses per function, slow calls, findings.
pub fn render(report: &Report) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let rate = report.calls as f64 / report.elapsed.as_secs_f64();
    let _ = writeln!(s, "{} calls in {:.1} s ({:.0} calls/s)", report.calls, report.elapsed.as_secs_f64(), rate);
    let t = report.totals();
    let _ = writeln!(s, "statuses: OK {}, Warning {}, Discard {}, Error {}, Fatal {}, Pending {}, none {}", t[0], t[1], t[2], t[3], t[4], t[5], t[6]);
    let _ = writeln!(s, "{:<34} {:>10} {:>9} {:>10} {:>6} {:>9}", "function", "OK", "Discard", "Error", "Fatal", "none");
    for (name, c) in &report.statuses {
        let _ = writeln!(s, "{name:<34} {:>10} {:>9} {:>10} {:>6} {:>9}", c[0], c[2], c[3], c[4], c[6]);
    }
    let _ = writeln!(s, "longest call: {:?} ({:.3} s)", report.longest_call.0, report.longest_call.1.as_secs_f64());
    let _ = writeln!(s, "calls slower than {SLOW_CALL:?}: {}", report.slow_calls.len());
    for (call, took) in report.slow_calls.iter().take(10) {
        let _ = writeln!(s, "  {call} ({:.2} s)", took.as_secs_f64());
    }
    let _ = writeln!(s, "functions not exported (not fuzzed): {}", if report.missing_functions.is_empty() { "none".into() } else { report.missing_functions.join(", ") });
    let _ = writeln!(s, "findings: {} (+{} not kept)", report.findings.len(), report.findings_dropped.values().sum::<u64>());
    for finding in &report.findings {
        let _ = writeln!(s, "- {}: {}", finding.invariant, finding.detail);
        for h in &finding.history {
            let _ = writeln!(s, "    {h}");
        }
    }
    s
}

/// Null pointers, for generators.
pub(crate) fn nothing<T>() -> *const T {
    null()
}
