//! FMU state through the C ABI of the packaged TractorEngine binary (loaded with `dlopen`):
//! continuing from a restored state — in the same instance, or in a fresh one from the
//! serialized bytes — gives bitwise the outputs of the original continuation, with a linear
//! support (exact stepper) and with a non-linear one (Dormand–Prince, whose step-size memory is
//! part of the state); corrupted bytes, freed and foreign handles and a table FMU's state are
//! refused with a message and change nothing.

use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr::null_mut;

use fmu_tests::host::{Api, Component, Log};
use tractor_engine::interface::{vr, INFO};

const OK: c_int = 0;
const ERROR: c_int = 3;
const CO_SIMULATION: c_int = 1;
const STEP: f64 = 1e-3;

/// Every output of TractorEngine: y1, y2, phi, y_d, their velocities, F_d, F_u, delta.
const OUTPUTS: [u32; 11] = [
    vr::Y1, vr::Y2, vr::PHI, vr::Y_D, vr::Y1_DOT, vr::Y2_DOT, vr::PHI_DOT, vr::Y_D_DOT, vr::F_D, vr::F_U, vr::DELTA,
];

type State = *mut c_void;

/// One loaded FMU binary with a log and the checks the tests need.
struct Fmu {
    api: Api,
    log: Box<Log>,
    guid: CString,
    resources: Option<CString>,
}

impl Fmu {
    fn tractor() -> Fmu {
        let binary = fmu_tests::unpacked_tractor_fmu().join("binaries/linux64/TractorEngine.so");
        Fmu { api: Api::load(&binary).unwrap(), log: Log::new(), guid: CString::new(INFO.guid).unwrap(), resources: None }
    }

    /// A table FMU (a load profile) built by fmu-build and unpacked.
    fn table() -> Fmu {
        let dir = fmu_build::target_dir().join("fmu-tests").join(format!("fmu-state-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let csv = dir.join("load.csv");
        std::fs::write(&csv, "time [s], M_res [N.m]\n0, 0\n1, 500\n").unwrap();
        let fmu = fmu_build::build_table_fmu(&csv, "Load", "a load ramp", &dir, &fmu_build::Options::release()).unwrap();
        let unpacked = dir.join("Load");
        let _ = std::fs::remove_dir_all(&unpacked);
        zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap().extract(&unpacked).unwrap();
        let description = std::fs::read_to_string(unpacked.join("modelDescription.xml")).unwrap();
        let guid = description.split("guid=\"").nth(1).and_then(|rest| rest.split('"').next()).expect("a guid attribute");
        let resources = format!("file://{}", unpacked.join("resources").display());
        Fmu {
            api: Api::load(&unpacked.join("binaries/linux64/Load.so")).unwrap(),
            log: Log::new(),
            guid: CString::new(guid).unwrap(),
            resources: Some(CString::new(resources).unwrap()),
        }
    }

    fn instantiate(&self) -> Component {
        let callbacks = self.log.callbacks();
        let name = CString::new("state").unwrap();
        let resources = self.resources.as_ref().map_or(std::ptr::null(), |r| r.as_ptr());
        // SAFETY: the FMU's own function, with live C strings and callbacks that outlive the
        // instance (the log is boxed in `self`).
        let c = unsafe { (self.api.fmi2Instantiate)(name.as_ptr(), CO_SIMULATION, self.guid.as_ptr(), resources, &callbacks, 0, 0) };
        assert!(!c.is_null(), "instantiate: {:?}", self.log.take());
        c
    }

    /// An instance in StepComplete at t = 0 with `parameters` set during initialization.
    fn initialized(&self, parameters: &[(u32, f64)]) -> Component {
        let c = self.instantiate();
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        unsafe {
            assert_eq!((self.api.fmi2SetupExperiment)(c, 1, 1e-8, 0.0, 1, 20.0), OK);
            assert_eq!((self.api.fmi2EnterInitializationMode)(c), OK);
            for &(v, value) in parameters {
                assert_eq!((self.api.fmi2SetReal)(c, &v, 1, &value), OK);
            }
            assert_eq!((self.api.fmi2ExitInitializationMode)(c), OK);
        }
        c
    }

    fn set(&self, c: Component, v: u32, value: f64) {
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        assert_eq!(unsafe { (self.api.fmi2SetReal)(c, &v, 1, &value) }, OK);
    }

    fn outputs(&self, c: Component) -> [f64; OUTPUTS.len()] {
        let mut y = [0.0; OUTPUTS.len()];
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        assert_eq!(unsafe { (self.api.fmi2GetReal)(c, OUTPUTS.as_ptr(), OUTPUTS.len(), y.as_mut_ptr()) }, OK);
        y
    }

    /// Steps `from` → `to` in 1 ms steps with input changes at fixed step numbers, and returns
    /// the bits of every output after every step.
    fn run(&self, c: Component, from: usize, to: usize) -> Vec<u64> {
        self.run_on(c, from, to, false)
    }

    /// [`Fmu::run`] with a constant step (`grid` false) or as a master on a nanosecond clock
    /// steps (`grid` true): `t_i = i·10⁶ ns / 10⁹`, `h = t_{i+1} − t_i`.
    fn run_on(&self, c: Component, from: usize, to: usize, grid: bool) -> Vec<u64> {
        let clock = |i: usize| (i as u64 * 1_000_000) as f64 / 1e9;
        let mut bits = Vec::with_capacity((to - from) * OUTPUTS.len());
        for i in from..to {
            match i {
                1000 => self.set(c, vr::M_RES, 800.0),
                2500 => self.set(c, vr::Z1, 0.01),
                4000 => self.set(c, vr::OMEGA, 190.0),
                6000 => self.set(c, vr::Z2, -0.005),
                8000 => self.set(c, vr::C_D, 280e3),
                _ => {}
            }
            let (t, h) = if grid { (clock(i), clock(i + 1) - clock(i)) } else { (i as f64 * STEP, STEP) };
            // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
            let s = unsafe { (self.api.fmi2DoStep)(c, t, h, 1) };
            assert_eq!(s, OK, "step {i}: {:?}", self.log.take());
            bits.extend(self.outputs(c).map(f64::to_bits));
        }
        bits
    }

    /// Steps `from` → `to` in 1 ms steps, setting a new support stiffness, damping and engine
    /// speed before every step below `steady_from` (each step then applies the action of the
    /// exponential) and holding them after (the cached exponential). Returns the output bits.
    fn changing_run(&self, c: Component, from: usize, to: usize, steady_from: usize) -> Vec<u64> {
        let mut bits = Vec::with_capacity((to - from) * OUTPUTS.len());
        for i in from..to {
            if i < steady_from {
                let w = (i as f64 * 0.01).sin();
                self.set(c, vr::C_D, 300e3 + 50e3 * w);
                self.set(c, vr::ALPHA_D, 3000.0 - 500.0 * w);
                self.set(c, vr::OMEGA, 150.0 + 40.0 * w);
            }
            // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
            let s = unsafe { (self.api.fmi2DoStep)(c, i as f64 * STEP, STEP, 1) };
            assert_eq!(s, OK, "step {i}: {:?}", self.log.take());
            bits.extend(self.outputs(c).map(f64::to_bits));
        }
        bits
    }

    fn get_state(&self, c: Component) -> State {
        let mut state: State = null_mut();
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        assert_eq!(unsafe { (self.api.fmi2GetFMUstate)(c, &mut state) }, OK, "{:?}", self.log.take());
        assert!(!state.is_null());
        state
    }

    fn set_state(&self, c: Component, state: State) {
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        assert_eq!(unsafe { (self.api.fmi2SetFMUstate)(c, state) }, OK, "{:?}", self.log.take());
    }

    fn free_state(&self, c: Component, mut state: State) {
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        assert_eq!(unsafe { (self.api.fmi2FreeFMUstate)(c, &mut state) }, OK);
        assert!(state.is_null(), "fmi2FreeFMUstate sets *FMUstate = NULL");
    }

    fn serialize(&self, c: Component, state: State) -> Vec<u8> {
        let mut size = 0usize;
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        assert_eq!(unsafe { (self.api.fmi2SerializedFMUstateSize)(c, state, &mut size) }, OK);
        let mut bytes = vec![0u8; size];
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        assert_eq!(unsafe { (self.api.fmi2SerializeFMUstate)(c, state, bytes.as_mut_ptr() as *mut c_char, size) }, OK);
        bytes
    }

    /// `fmi2DeSerializeFMUstate` into `*state`; the status.
    fn deserialize_into(&self, c: Component, bytes: &[u8], state: &mut State) -> c_int {
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        unsafe { (self.api.fmi2DeSerializeFMUstate)(c, bytes.as_ptr() as *const c_char, bytes.len(), state) }
    }

    /// Checks a status and that exactly one error message was logged naming `fragments`.
    #[track_caller]
    fn expect_error(&self, status: c_int, fragments: &[&str]) {
        let entries = self.log.take();
        assert_eq!(status, ERROR, "{entries:?}");
        assert_eq!(entries.len(), 1, "one message expected, got {entries:?}");
        assert_eq!((entries[0].status, entries[0].category.as_str()), (ERROR, "logStatusError"), "{entries:?}");
        for fragment in fragments {
            assert!(entries[0].message.contains(fragment), "message {:?} lacks {fragment:?}", entries[0].message);
        }
    }

    fn free(&self, c: Component) {
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        unsafe { (self.api.fmi2FreeInstance)(c) }
    }
}

/// Runs 0 → 5 s, takes the state, records 5 → 10 s, then replays 5 → 10 s from the state in
/// the same instance and in a fresh one through the serialized bytes.
fn replay_is_bitwise_identical(parameters: &[(u32, f64)], grid: bool) {
    let fmu = Fmu::tractor();
    let c = fmu.initialized(parameters);
    fmu.run_on(c, 0, 5000, grid);
    let state = fmu.get_state(c);
    let original = fmu.run_on(c, 5000, 10000, grid);
    assert_eq!(original.len(), 5000 * OUTPUTS.len());

    fmu.set_state(c, state);
    assert_eq!(fmu.run_on(c, 5000, 10000, grid), original, "same instance, parameters {parameters:?}");

    let bytes = fmu.serialize(c, state);
    fmu.free_state(c, state);
    let fresh = fmu.initialized(parameters);
    let mut restored: State = null_mut();
    assert_eq!(fmu.deserialize_into(fresh, &bytes, &mut restored), OK, "{:?}", fmu.log.take());
    fmu.set_state(fresh, restored);
    assert_eq!(fmu.run_on(fresh, 5000, 10000, grid), original, "fresh instance from bytes, parameters {parameters:?}");
    // The bytes of a state of the fresh instance taken now equal those of the original now.
    let (a, b) = (fmu.get_state(c), fmu.get_state(fresh));
    assert_eq!(fmu.serialize(c, a), fmu.serialize(fresh, b));
    for (instance, s) in [(c, a), (fresh, b), (fresh, restored)] {
        fmu.free_state(instance, s);
    }
    fmu.free(c);
    fmu.free(fresh);
    assert!(fmu.log.take().is_empty());
}

/// Supports and speed changing at every step, then held: states taken in the changing stretch,
/// after a change was set but before its step, and in the held stretch. Continuing from each —
/// in the same instance, whose stepper has run ahead, and in a fresh one from the bytes — gives
/// bitwise the original's continuation, although the two exact paths (the action of the
/// exponential, the cached exponential) differ in their last bits.
#[test]
fn replay_is_bitwise_identical_where_the_form_changes_every_step() {
    let fmu = Fmu::tractor();
    for (take_at, set_before_taking) in [(300, false), (300, true), (600, false), (700, false)] {
        let c = fmu.initialized(&[(vr::OMEGA, 150.0)]);
        fmu.changing_run(c, 0, take_at, 600);
        if set_before_taking {
            fmu.set(c, vr::C_D, 280e3);
        }
        let state = fmu.get_state(c);
        let original = fmu.changing_run(c, take_at, 1000, 600);
        fmu.set_state(c, state);
        assert!(fmu.changing_run(c, take_at, 1000, 600) == original, "same instance, state at step {take_at}");
        let bytes = fmu.serialize(c, state);
        let fresh = fmu.initialized(&[(vr::OMEGA, 150.0)]);
        let mut restored: State = null_mut();
        assert_eq!(fmu.deserialize_into(fresh, &bytes, &mut restored), OK, "{:?}", fmu.log.take());
        fmu.set_state(fresh, restored);
        assert!(fmu.changing_run(fresh, take_at, 1000, 600) == original, "fresh instance, state at step {take_at}");
        for (instance, s) in [(c, state), (fresh, restored)] {
            fmu.free_state(instance, s);
        }
        fmu.free(c);
        fmu.free(fresh);
    }
    assert!(fmu.log.take().is_empty());
}

#[test]
fn replay_from_a_state_is_bitwise_identical_with_a_linear_support() {
    replay_is_bitwise_identical(&[(vr::OMEGA, 200.0)], false);
}

/// On a host's nanosecond clock the exact stepper reuses its exponential for steps that differ
/// in their last bits; the choice of step it integrates is part of the state, so a replay
/// still gives the same bits.
#[test]
fn replay_from_a_state_is_bitwise_identical_on_a_nanosecond_clock() {
    replay_is_bitwise_identical(&[(vr::OMEGA, 200.0)], true);
}

#[test]
fn replay_from_a_state_is_bitwise_identical_with_a_non_linear_support() {
    replay_is_bitwise_identical(&[(vr::OMEGA, 200.0), (vr::C_D3, 1e12)], false);
}

/// A seeded xorshift64* generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

#[test]
fn corrupted_serialized_states_are_refused_and_change_nothing() {
    let fmu = Fmu::tractor();
    let c = fmu.initialized(&[(vr::OMEGA, 200.0), (vr::C_D3, 1e12)]);
    fmu.run(c, 0, 300);
    let state = fmu.get_state(c);
    let good = fmu.serialize(c, state);
    let before = fmu.outputs(c);
    // A live state to deserialize over: a refused call must leave it as it was.
    let target = fmu.get_state(c);
    let target_bytes = fmu.serialize(c, target);

    let mut rng = Rng(0x5eed_f00d_cafe_0001);
    let mut kinds = [0usize; 3];
    for trial in 0..1000 {
        let mut bytes = good.clone();
        let kind = rng.below(3);
        kinds[kind] += 1;
        match kind {
            0 => {
                for _ in 0..1 + rng.below(4) {
                    let at = rng.below(bytes.len());
                    bytes[at] ^= 1 + rng.below(255) as u8; // never zero: the byte changes
                }
            }
            1 => bytes.truncate(rng.below(bytes.len())),
            _ => {
                for _ in 0..1 + rng.below(16) {
                    bytes.push(rng.next() as u8);
                }
            }
        }
        if bytes == good {
            continue; // two changes of one byte may cancel
        }
        let mut fresh: State = null_mut();
        let s = fmu.deserialize_into(c, &bytes, &mut fresh);
        fmu.expect_error(s, &["fmi2DeSerializeFMUstate"]);
        assert!(fresh.is_null(), "trial {trial}: no state may be returned");
        let mut over = target;
        let s = fmu.deserialize_into(c, &bytes, &mut over);
        fmu.expect_error(s, &["fmi2DeSerializeFMUstate"]);
        assert_eq!(over, target, "trial {trial}: the handle is kept");
    }
    assert!(kinds.iter().all(|&k| k > 250), "{kinds:?}");
    assert_eq!(fmu.serialize(c, target), target_bytes, "a refused deserialization changes the state it would overwrite");
    assert_eq!(fmu.outputs(c), before, "the instance is unchanged");
    let now = fmu.get_state(c);
    assert_eq!(fmu.serialize(c, now), good, "the instance's state is bit for bit what it was");
    // And the good bytes still restore.
    let mut restored: State = null_mut();
    assert_eq!(fmu.deserialize_into(c, &good, &mut restored), OK);
    for s in [state, target, now, restored] {
        fmu.free_state(c, s);
    }
    fmu.free(c);
}

#[test]
fn freed_foreign_and_other_fmus_states_are_refused() {
    let tractor = Fmu::tractor();
    let c = tractor.initialized(&[(vr::OMEGA, 200.0)]);
    tractor.run(c, 0, 100);
    let before = tractor.outputs(c);

    // A freed handle.
    let freed = tractor.get_state(c);
    tractor.free_state(c, freed);
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    let s = unsafe { (tractor.api.fmi2SetFMUstate)(c, freed) };
    tractor.expect_error(s, &["fmi2SetFMUstate", "not a live FMU state"]);
    let mut again = freed;
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    let s = unsafe { (tractor.api.fmi2FreeFMUstate)(c, &mut again) };
    tractor.expect_error(s, &["fmi2FreeFMUstate", "already freed"]);
    let mut size = 0usize;
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    let s = unsafe { (tractor.api.fmi2SerializedFMUstateSize)(c, freed, &mut size) };
    tractor.expect_error(s, &["fmi2SerializedFMUstateSize", "not a live FMU state"]);
    let mut over = freed;
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    let s = unsafe { (tractor.api.fmi2GetFMUstate)(c, &mut over) };
    tractor.expect_error(s, &["fmi2GetFMUstate", "neither NULL nor a live FMU state"]);
    assert_eq!(over, freed);
    // *FMUstate == NULL: the standard says the call is ignored.
    let mut none: State = null_mut();
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    assert_eq!(unsafe { (tractor.api.fmi2FreeFMUstate)(c, &mut none) }, OK);

    // The state of a table FMU (another library, another GUID).
    let table = Fmu::table();
    let t = table.initialized(&[]);
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    assert_eq!(unsafe { (table.api.fmi2DoStep)(t, 0.0, 0.5, 1) }, OK);
    let table_state = table.get_state(t);
    let table_bytes = table.serialize(t, table_state);
    // Its handle means nothing to the TractorEngine library ...
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    let s = unsafe { (tractor.api.fmi2SetFMUstate)(c, table_state) };
    tractor.expect_error(s, &["fmi2SetFMUstate", "not a live FMU state"]);
    let mut bytes = vec![0u8; 64];
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    let s = unsafe { (tractor.api.fmi2SerializeFMUstate)(c, table_state, bytes.as_mut_ptr() as *mut c_char, bytes.len()) };
    tractor.expect_error(s, &["fmi2SerializeFMUstate", "not a live FMU state"]);
    // ... and its bytes name the other model.
    let mut from_table: State = null_mut();
    let s = tractor.deserialize_into(c, &table_bytes, &mut from_table);
    tractor.expect_error(s, &["fmi2DeSerializeFMUstate", "serialized by model \"Load\"", "not by this FMU \"TractorEngine\""]);
    assert!(from_table.is_null());
    // The other way round, too.
    let tractor_state = tractor.get_state(c);
    let tractor_bytes = tractor.serialize(c, tractor_state);
    let mut into_table: State = null_mut();
    let s = table.deserialize_into(t, &tractor_bytes, &mut into_table);
    table.expect_error(s, &["fmi2DeSerializeFMUstate", "\"TractorEngine\""]);

    // Serialization into a buffer of the wrong size.
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    let s = unsafe { (tractor.api.fmi2SerializeFMUstate)(c, tractor_state, bytes.as_mut_ptr() as *mut c_char, bytes.len()) };
    tractor.expect_error(s, &["fmi2SerializeFMUstate", "size is 64 bytes", "fmi2SerializedFMUstateSize"]);

    assert_eq!(tractor.outputs(c), before, "refused calls change nothing");
    tractor.free_state(c, tractor_state);
    table.free_state(t, table_state);
    table.free(t);
    tractor.free(c);
}

#[test]
fn a_state_carries_the_state_machine_and_can_be_overwritten_and_shared() {
    let fmu = Fmu::tractor();
    let c = fmu.instantiate();
    // Taken in Instantiated, InitializationMode and StepComplete.
    let instantiated = fmu.get_state(c);
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    unsafe {
        assert_eq!((fmu.api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 1, 2.0), OK);
        assert_eq!((fmu.api.fmi2EnterInitializationMode)(c), OK);
    }
    let initializing = fmu.get_state(c);
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    assert_eq!(unsafe { (fmu.api.fmi2ExitInitializationMode)(c) }, OK);
    fmu.run(c, 0, 10);
    let mut state = fmu.get_state(c);
    let first = fmu.serialize(c, state);
    fmu.run(c, 10, 20);
    // Overwriting an existing state keeps its handle.
    let handle = state;
    let mut now = 0.0;
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    assert_eq!(unsafe { (fmu.api.fmi2GetRealStatus)(c, 2, &mut now) }, OK);
    // SAFETY: as above; `state` is a live handle of this instance.
    assert_eq!(unsafe { (fmu.api.fmi2GetFMUstate)(c, &mut state) }, OK);
    assert_eq!(state, handle);
    assert_ne!(fmu.serialize(c, state), first);
    // Terminated: stepping is refused until a state in StepComplete is restored.
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    assert_eq!(unsafe { (fmu.api.fmi2Terminate)(c) }, OK);
    // SAFETY: as above.
    let s = unsafe { (fmu.api.fmi2DoStep)(c, now, STEP, 1) };
    fmu.expect_error(s, &["not allowed in state Terminated"]);
    fmu.set_state(c, state);
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    assert_eq!(unsafe { (fmu.api.fmi2DoStep)(c, now, STEP, 1) }, OK);
    // Back to InitializationMode: exit is allowed again, stepping is not.
    fmu.set_state(c, initializing);
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    let s = unsafe { (fmu.api.fmi2DoStep)(c, 0.0, STEP, 1) };
    fmu.expect_error(s, &["not allowed in state InitializationMode"]);
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    assert_eq!(unsafe { (fmu.api.fmi2ExitInitializationMode)(c) }, OK);
    // Back to Instantiated: setting up is allowed again.
    fmu.set_state(c, instantiated);
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    assert_eq!(unsafe { (fmu.api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0) }, OK);
    // A state of one instance restores in another instance of the same FMU.
    let other = fmu.initialized(&[]);
    fmu.set_state(other, state);
    let mut t = 0.0;
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    assert_eq!(unsafe { (fmu.api.fmi2GetRealStatus)(other, 2, &mut t) }, OK);
    assert_eq!(t, now);
    for s in [instantiated, initializing, state] {
        fmu.free_state(c, s);
    }
    fmu.free(other);
    fmu.free(c);
    assert!(fmu.log.take().is_empty());
}

const MODEL_EXCHANGE: c_int = 0;
const STATES: usize = 7;

impl Fmu {
    /// A Model Exchange instance in Continuous-Time Mode at t = 0.
    fn continuous_time(&self) -> Component {
        let callbacks = self.log.callbacks();
        let name = CString::new("state-me").unwrap();
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        unsafe {
            let c = (self.api.fmi2Instantiate)(name.as_ptr(), MODEL_EXCHANGE, self.guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
            assert!(!c.is_null(), "instantiate: {:?}", self.log.take());
            assert_eq!((self.api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((self.api.fmi2EnterInitializationMode)(c), OK);
            assert_eq!((self.api.fmi2ExitInitializationMode)(c), OK);
            let mut info = fmu_tests::host::EventInfo::default();
            assert_eq!((self.api.fmi2NewDiscreteStates)(c, &mut info), OK);
            assert_eq!((self.api.fmi2EnterContinuousTimeMode)(c), OK);
            c
        }
    }

    /// Integrates `from` → `to` steps of 1 ms by explicit Euler, as a Model Exchange host does
    /// (derivatives, new time, new states), with input changes on the way; returns the bits of
    /// the states and outputs after every step.
    fn euler(&self, c: Component, from: usize, to: usize) -> Vec<u64> {
        let mut bits = Vec::new();
        let (mut x, mut dx) = ([0.0; STATES], [0.0; STATES]);
        // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
        unsafe {
            assert_eq!((self.api.fmi2GetContinuousStates)(c, x.as_mut_ptr(), STATES), OK);
            for i in from..to {
                if i % 700 == 0 {
                    self.set(c, vr::M_RES, 100.0 * (i as f64).sin());
                }
                assert_eq!((self.api.fmi2GetDerivatives)(c, dx.as_mut_ptr(), STATES), OK);
                for (xi, di) in x.iter_mut().zip(dx) {
                    *xi += 1e-4 * di;
                }
                assert_eq!((self.api.fmi2SetTime)(c, (i + 1) as f64 * 1e-4), OK);
                assert_eq!((self.api.fmi2SetContinuousStates)(c, x.as_ptr(), STATES), OK);
                bits.extend(x.map(f64::to_bits));
                bits.extend(self.outputs(c).map(f64::to_bits));
            }
        }
        bits
    }
}

/// FMU state in Model Exchange: a state taken in Continuous-Time Mode brings back the time,
/// the continuous states and the inputs, so the host's integration continues bitwise — in the
/// same instance and in a fresh Model Exchange instance from the bytes; a Co-Simulation
/// instance refuses it, naming the interface.
#[test]
fn model_exchange_states_restore_time_states_and_inputs() {
    let fmu = Fmu::tractor();
    let c = fmu.continuous_time();
    fmu.euler(c, 0, 2000);
    let state = fmu.get_state(c);
    let original = fmu.euler(c, 2000, 4000);
    fmu.set_state(c, state);
    assert_eq!(fmu.euler(c, 2000, 4000), original, "same Model Exchange instance");

    let bytes = fmu.serialize(c, state);
    let fresh = fmu.continuous_time();
    let mut restored: State = null_mut();
    assert_eq!(fmu.deserialize_into(fresh, &bytes, &mut restored), OK, "{:?}", fmu.log.take());
    fmu.set_state(fresh, restored);
    assert_eq!(fmu.euler(fresh, 2000, 4000), original, "fresh Model Exchange instance from bytes");

    let cs = fmu.initialized(&[]);
    let mut in_cs: State = null_mut();
    assert_eq!(fmu.deserialize_into(cs, &bytes, &mut in_cs), OK);
    // SAFETY: the FMU's own function on a live instance (or handle) of it, with arrays as long as passed.
    let s = unsafe { (fmu.api.fmi2SetFMUstate)(cs, in_cs) };
    fmu.expect_error(s, &["fmi2SetFMUstate", "Model Exchange", "Co-Simulation"]);
    for (instance, s) in [(c, state), (fresh, restored), (cs, in_cs)] {
        fmu.free_state(instance, s);
    }
    for instance in [c, fresh, cs] {
        fmu.free(instance);
    }
}
