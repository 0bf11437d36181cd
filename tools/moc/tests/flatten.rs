//! Flattening fixtures (tests/fixtures/flatten/*.mo): each model's flat form must equal the
//! golden `*.flat` beside it — extends with modifications, short types, constants folded,
//! instances with outer modifications, functions with named and default arguments,
//! if-equations.

#[test]
fn fixtures_flatten_to_their_golden_form() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/flatten");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "mo") {
            continue;
        }
        let file = moc::syntax::SourceFile::new(path.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&path).unwrap());
        let flat = moc::flat(&file, None).unwrap_or_else(|d| panic!("{}", d.render(&file)));
        let golden = std::fs::read_to_string(path.with_extension("flat")).unwrap();
        assert_eq!(moc::flat_text(&flat), golden, "{}", path.display());
        // Every fixture also sorts into solvable blocks.
        moc::compile(&file, None).unwrap_or_else(|d| panic!("{}", d.render(&file)));
        count += 1;
    }
    assert!(count >= 3);
}

#[test]
fn nested_calls_of_built_in_functions_are_flattened_once_per_level() {
    // Each call flattens its arguments once; flattening them twice (once to see whether they
    // are arrays, once as scalars) doubles the work at each level, 2^60 here. The watchdog
    // turns that into a failure instead of a hung test run.
    let (done, finished) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let depth = 60;
        let mut y = "x".to_owned();
        let mut k = "3".to_owned();
        for level in 0..depth {
            y = format!("sin({y})");
            if level % 2 == 0 {
                k = format!("abs(min({k}, 5))");
            }
        }
        let text = format!("model Nested\n  Real x(start = 1);\n  output Real y = {y};\n  parameter Integer k = {k};\nequation\n  der(x) = -x;\nend Nested;\n");
        let file = moc::syntax::SourceFile::new("Nested.mo", text);
        let flat = moc::flat(&file, None).map(|flat| moc::flat_text(&flat)).map_err(|d| d.render(&file));
        let _ = done.send(flat);
    });
    let flat = finished.recv_timeout(std::time::Duration::from_secs(60)).expect("flattening 60 nested calls did not end within a minute").unwrap_or_else(|e| panic!("{e}"));
    assert!(flat.contains(&format!("{}x{}", "sin(".repeat(60), ")".repeat(60))), "{flat}");
    // An Integer-valued function of Integers stays an Integer at every level, folded to 3.
    assert!(flat.contains("Parameter Local Integer k = 3;"), "{flat}");
}
