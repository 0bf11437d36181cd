//! Dropping frees: 1000 instances created and dropped leak no file handles,
//! and the temporary folder goes when the last handle and instance go. One
//! test in its own binary, so no other test opens files meanwhile.

mod common;

use fmi_import::Fmu;

fn open_files() -> usize {
    std::fs::read_dir("/proc/self/fd").unwrap().count()
}

#[test]
fn instances_and_handles_free_everything_they_hold() {
    let path = common::tractor_engine();
    // Warm up once, so lazily opened files of the process are counted from the start.
    drop(Fmu::open(path).unwrap().instantiate("warm-up", false).unwrap());
    let files_before = open_files();

    let fmu = Fmu::open(path).unwrap();
    let unpacked = fmu.unpacked_dir().to_owned();
    assert!(unpacked.join("modelDescription.xml").is_file());
    for n in 0..1000 {
        let mut instance = fmu.instantiate(&format!("instance-{n}"), false).unwrap();
        if n % 100 == 0 {
            // Some go through initialization and a step, so that drop also terminates.
            instance.setup_experiment(None, 0.0, None).unwrap();
            instance.enter_initialization_mode().unwrap();
            instance.exit_initialization_mode().unwrap();
            instance.do_step(0.0, 1e-3).unwrap();
        }
    }
    assert_eq!(open_files(), files_before, "1000 instances leaked file handles");

    // An instance keeps the FMU alive after every handle is dropped.
    let clone = fmu.clone();
    let mut last = clone.instantiate("last", false).unwrap();
    drop(fmu);
    drop(clone);
    assert!(unpacked.is_dir(), "the folder stays while an instance lives");
    last.setup_experiment(None, 0.0, None).unwrap();
    drop(last);
    assert!(!unpacked.exists(), "{} is left behind", unpacked.display());

    // Opening and closing repeatedly leaves nothing behind either.
    let mut folders = Vec::new();
    for _ in 0..20 {
        let fmu = Fmu::open(path).unwrap();
        folders.push(fmu.unpacked_dir().to_owned());
        drop(fmu.instantiate("brief", false).unwrap());
    }
    assert!(folders.iter().all(|f| !f.exists()));
    assert_eq!(open_files(), files_before);

    // An unpacked folder opened in place stays.
    let dir = tempfile::tempdir().unwrap();
    let mut archive = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    archive.extract(dir.path()).unwrap();
    let fmu = Fmu::open_dir(dir.path()).unwrap();
    let mut instance = fmu.instantiate("in-place", false).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    drop(instance);
    drop(fmu);
    assert!(dir.path().join("modelDescription.xml").is_file());
}
