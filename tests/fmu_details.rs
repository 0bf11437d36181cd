//! The packaged FMUs' identity and declared ranges, through their C API and their
//! `modelDescription.xml`:
//!
//! - the GUID in the model description is the one the runtime derives from the model's
//!   interface, and a description with another GUID (the old hand-written one) is refused;
//! - every model description carries a generation date in UTC;
//! - every Real variable a host may set in initialization mode accepts its declared `min` and
//!   `max`, and refuses the next double beyond with `fmi2Error` and a message, changing nothing
//!   (driven by the model description, not by a list of names; table FMUs declare no ranges);
//! - a table FMU instantiated with a resource location it cannot use is refused with a message,
//!   and a later instantiation with its `file:` location in the same process succeeds.

use std::ffi::{c_int, CString};
use std::path::{Path, PathBuf};
use std::ptr::null;

use fmu_tests::host::{Api, Component, Log};
use modeldesc::{Causality, ModelDescription, Variability};

const OK: c_int = 0;
const ERROR: c_int = 3;

/// The GUID TractorEngine's model description carried when it was a hand-written literal.
const OLD_TRACTOR_GUID: &str = "{6f0c2a51-3d8e-4b7a-9e21-0d243a082f00}";

struct Packaged {
    dir: &'static Path,
    identifier: &'static str,
    info: &'static fmu_runtime::ModelInfo,
}

fn packaged() -> [Packaged; 2] {
    [
        Packaged { dir: fmu_tests::unpacked_tractor_fmu(), identifier: "TractorEngine", info: &tractor_engine::interface::INFO },
        Packaged { dir: fmu_tests::unpacked_bouncing_mass_fmu(), identifier: "BouncingMass", info: &bouncing_mass::interface::INFO },
    ]
}

fn description(dir: &Path) -> ModelDescription {
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).expect("the FMU has a model description");
    modeldesc::read(&xml).expect("the model description reads")
}

fn binary(p: &Packaged) -> PathBuf {
    p.dir.join(format!("binaries/linux64/{}.so", p.identifier))
}

/// One instance through the raw C API, with its log.
struct Instance {
    api: Api,
    log: Box<Log>,
    c: Component,
}

impl Instance {
    fn new(library: &Path, guid: &str) -> Result<Instance, String> {
        Instance::with_resources(library, guid, None)
    }

    fn with_resources(library: &Path, guid: &str, resources: Option<&str>) -> Result<Instance, String> {
        let api = Api::load(library)?;
        let log = Log::new();
        let callbacks = log.callbacks();
        let (name, guid) = (CString::new("details").unwrap(), CString::new(guid).unwrap());
        let location = resources.map(|r| CString::new(r).unwrap());
        let location_ptr = location.as_ref().map_or(null(), |l| l.as_ptr());
        // SAFETY: valid strings (or NULL for the location) and callbacks that outlive the
        // instance (the log is kept with it).
        let c = unsafe { (api.fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), location_ptr, &callbacks, 0, 0) };
        if c.is_null() {
            let messages: Vec<String> = log.take().into_iter().map(|e| e.message).collect();
            return Err(messages.join("\n"));
        }
        Ok(Instance { api, log, c })
    }

    fn in_initialization_mode(library: &Path, guid: &str) -> Instance {
        let i = Instance::new(library, guid).expect("instantiates");
        // SAFETY: a live component.
        unsafe {
            assert_eq!((i.api.fmi2SetupExperiment)(i.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((i.api.fmi2EnterInitializationMode)(i.c), OK);
        }
        i
    }

    fn set(&self, vr: u32, value: f64) -> c_int {
        // SAFETY: one value reference and one value.
        unsafe { (self.api.fmi2SetReal)(self.c, &vr, 1, &value) }
    }

    /// What `fmi2GetReal` answers for `vr`: status, value and the messages it logged. In
    /// initialization mode a read evaluates the model, so a value the model's cross-variable
    /// check refuses (a power-unit mass above the tractor's, say) makes it fail, naming the rule.
    fn answer(&self, vr: u32) -> (c_int, u64, Vec<String>) {
        let mut value = f64::NAN;
        // SAFETY: one value reference and room for one value.
        let status = unsafe { (self.api.fmi2GetReal)(self.c, &vr, 1, &mut value) };
        (status, value.to_bits(), self.log.take().into_iter().map(|e| e.message).collect())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed once.
        unsafe { (self.api.fmi2FreeInstance)(self.c) }
    }
}

#[test]
fn the_packaged_guid_is_the_one_derived_from_the_interface() {
    for p in packaged() {
        let md = description(p.dir);
        let derived = fmu_runtime::guid::interface_guid(p.info);
        assert_eq!(md.guid, fmu_runtime::guid::as_str(&derived), "{}", p.identifier);
        assert_eq!(md.guid, p.info.guid, "{}", p.identifier);
        assert!(Instance::new(&binary(&p), &md.guid).is_ok(), "{}: its own GUID is accepted", p.identifier);
    }
}

#[test]
fn a_stale_model_description_is_refused_at_instantiation() {
    let p = &packaged()[0];
    let message = Instance::new(&binary(p), OLD_TRACTOR_GUID).err().expect("the old GUID is refused");
    assert!(message.contains("fmi2Instantiate") && message.contains(OLD_TRACTOR_GUID) && message.contains(p.info.guid), "{message}");
    assert!(message.contains("modelDescription.xml belongs to another build"), "{message}");
}

/// `YYYY-MM-DDThh:mm:ssZ` with plausible fields.
fn is_utc_date(s: &str) -> bool {
    let b = s.as_bytes();
    let digits = |r: std::ops::Range<usize>| r.clone().all(|i| b[i].is_ascii_digit());
    let number = |r: std::ops::Range<usize>| s[r].parse::<u32>().unwrap();
    b.len() == 20
        && digits(0..4) && b[4] == b'-' && digits(5..7) && b[7] == b'-' && digits(8..10) && b[10] == b'T'
        && digits(11..13) && b[13] == b':' && digits(14..16) && b[16] == b':' && digits(17..19) && b[19] == b'Z'
        && (1..=12).contains(&number(5..7)) && (1..=31).contains(&number(8..10))
        && number(11..13) < 24 && number(14..16) < 60 && number(17..19) < 60
}

#[test]
fn every_model_description_has_a_generation_date_in_utc() {
    for p in packaged() {
        let date = description(p.dir).generation_date_and_time.unwrap_or_default();
        assert!(is_utc_date(&date), "{}: generationDateAndTime \"{date}\"", p.identifier);
        assert!(date.as_str() >= "2024-01-01T00:00:00Z", "{}: {date} is before this code was written", p.identifier);
    }
}

/// Next double above `x` (toward +∞), and below.
fn next_up(x: f64) -> f64 {
    if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

#[test]
fn every_declared_bound_is_accepted_and_the_next_double_beyond_refused() {
    let (mut bounds_checked, mut read_back) = (0, 0);
    for p in packaged() {
        let md = description(p.dir);
        for v in &md.model_variables {
            let Some(real) = v.as_real() else { continue };
            let settable = matches!(v.causality(), Causality::Parameter | Causality::Input)
                && v.variability() != Variability::Constant;
            if !settable || (real.min.is_none() && real.max.is_none()) {
                continue;
            }
            let bounds = [real.min.map(|lo| (lo, next_down(lo))), real.max.map(|hi| (hi, next_up(hi)))];
            for (bound, beyond) in bounds.into_iter().flatten() {
                let i = Instance::in_initialization_mode(&binary(&p), &md.guid);
                let what = format!("{}.{} = {bound:e}", p.identifier, v.name);
                assert_eq!(i.set(v.value_reference, bound), OK, "{what}: the declared bound is refused: {:?}", i.log.take());
                let before = i.answer(v.value_reference);
                if before.0 == OK {
                    assert_eq!(f64::from_bits(before.1), bound, "{what}");
                    read_back += 1;
                } else {
                    // Only a rule across variables may refuse a value inside its declared range.
                    assert!(before.2.iter().any(|m| m.contains("must be less than") || m.contains("must exceed")), "{what}: {:?}", before.2);
                    eprintln!("{what}: accepted, but refused with the defaults of the other variables: {:?}", before.2);
                }
                if !beyond.is_finite() {
                    continue;
                }
                assert_eq!(i.set(v.value_reference, beyond), ERROR, "{what}: the next double {beyond:e} is accepted");
                let log = i.log.take();
                let message = log.iter().find(|e| e.status == ERROR).map(|e| e.message.clone()).unwrap_or_default();
                assert!(message.contains("fmi2SetReal") && message.contains(&format!("\"{}\"", v.name)) && message.contains("outside its range"),
                    "{what}: the refusal of {beyond:e} says {message:?}");
                assert_eq!(i.answer(v.value_reference), before, "{what}: the refused value changed the instance");
                bounds_checked += 1;
            }
        }
    }
    // TractorEngine bounds 17 parameters and inputs from below, BouncingMass some of its own.
    assert!(bounds_checked >= 17, "only {bounds_checked} declared bounds found");
    assert!(read_back * 4 >= bounds_checked * 3, "only {read_back} of {bounds_checked} bounds could be read back");
}

/// The field-work example's support schedule as a table FMU, built and unpacked; its folder.
fn unpacked_table_fmu() -> PathBuf {
    let root = fmu_build::workspace_root();
    let out = fmu_build::target_dir().join("fmu-tests").join(format!("details-table-{}", std::process::id()));
    let fmu = fmu_build::build_table_fmu(&root.join("examples/field-work/support-schedule.csv"), "SupportController", "schedule", &out, &fmu_build::Options::release())
        .unwrap_or_else(|e| panic!("building the table FMU: {e}"));
    let dir = out.join("unpacked");
    let _ = std::fs::remove_dir_all(&dir);
    zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap().extract(&dir).unwrap();
    dir
}

#[test]
fn a_table_fmu_refused_for_its_resource_location_instantiates_later_in_the_same_process() {
    let dir = unpacked_table_fmu();
    let md = description(&dir);
    let library = dir.join("binaries/linux64/SupportController.so");
    let file_uri = format!("file://{}", dir.join("resources").display());
    // Held for the whole test, so that every instantiation below meets the same library image
    // (and its cache), whatever the dynamic loader does when an instance's handle is closed.
    let _image = Api::load(&library).unwrap();
    for bad in [None, Some("http://example.com/SupportController/resources"), Some("file:///no/such/folder")] {
        let why = Instance::with_resources(&library, &md.guid, bad).err().unwrap_or_else(|| panic!("{bad:?} accepted"));
        assert!(why.contains("fmi2Instantiate"), "{bad:?}: {why}");
        assert!(why.contains("file: URI") || why.contains("cannot read"), "{bad:?}: {why}");
    }
    for _ in 0..2 {
        let i = Instance::with_resources(&library, &md.guid, Some(&file_uri)).expect("the good location after bad ones");
        // SAFETY: a live component.
        unsafe {
            assert_eq!((i.api.fmi2SetupExperiment)(i.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((i.api.fmi2EnterInitializationMode)(i.c), OK);
            assert_eq!((i.api.fmi2ExitInitializationMode)(i.c), OK);
        }
        let (status, _, log) = i.answer(1);
        assert_eq!(status, OK, "{log:?}");
    }
    // A failure after the successes is still a failure, with its message.
    assert!(Instance::with_resources(&library, &md.guid, None).is_err());
}
