//! fmpy: the Python suite in `interop/` runs TractorEngine.fmu, the field-work example's table
//! FMUs, the FMUs moc compiles from examples/*.mo and its hybrid test models, and the event
//! model BouncingMass.fmu through fmpy (validation, the FMI 2.0 XSD, simulations against
//! independent numpy references).

#[test]
fn fmpy_suite() {
    let python = fmu_tests::python_env();
    let fmu = fmu_tests::tractor_fmu();
    let field_work = studies::field_work::assemble(&fmu_build::target_dir().join("fmu-tests/interop")).unwrap();
    let moc_fmus = fmu_build::target_dir().join("fmu-tests/interop/moc");
    for example in ["TractorEngine.mo", "RubberMount.mo", "PadIsolator.mo"] {
        let path = fmu_build::workspace_root().join("examples").join(example);
        let file = moc::syntax::SourceFile::new(example, std::fs::read_to_string(&path).unwrap());
        moc::build_fmu(&file, None, &moc_fmus).unwrap_or_else(|e| panic!("moc build {example}: {e}"));
    }
    let hybrid = fmu_build::target_dir().join("fmu-tests/interop/moc-hybrid");
    for model in ["BouncingBall", "BumpStop", "SampledPI", "Hysteresis", "Terminated"] {
        let path = fmu_build::workspace_root().join("tools/moc/tests/fixtures/hybrid").join(format!("{model}.mo"));
        let file = moc::syntax::SourceFile::new(format!("{model}.mo"), std::fs::read_to_string(&path).unwrap());
        moc::build_fmu(&file, None, &hybrid).unwrap_or_else(|e| panic!("moc build {model}: {e}"));
    }
    let bouncing = fmu_build::build_bouncing_mass(&fmu_build::target_dir().join("fmu-tests/interop"), &fmu_build::Options::release())
        .unwrap_or_else(|e| panic!("building BouncingMass.fmu: {e}"));
    let suite = fmu_build::workspace_root().join("tests/interop");
    let output = std::process::Command::new(&python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "."])
        .current_dir(&suite)
        .env("TRACTOR_FMU", fmu)
        .env("FIELD_WORK", &field_work.folder)
        .env("MOC_FMUS", &moc_fmus)
        .env("MOC_HYBRID", &hybrid)
        .env("BOUNCING_FMU", &bouncing)
        .output()
        .expect("running pytest");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    println!("{stdout}\n{stderr}");
    assert!(output.status.success(), "the fmpy interop suite failed:\n{stdout}\n{stderr}");
    assert!(stdout.contains(" passed") && !stdout.contains("skipped"), "every interop test must run:\n{stdout}");
}
