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
