//! Loading a table FMU's resources at instantiation: a failed load is not remembered, a good
//! one is shared by the instances of the same content, and other content gets its own table.
//! All in one process, as a host that retries after a bad resource location would run it.

use std::path::{Path, PathBuf};

use fmu_runtime::Model;
use table_model::interface::{SETTINGS_FILE, TABLE_FILE};
use table_model::TableModel;

fn resources(name: &str, table: &str, model_name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("table-loading-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(TABLE_FILE), table).unwrap();
    std::fs::write(dir.join(SETTINGS_FILE), format!("model_name = {model_name}\n")).unwrap();
    dir
}

fn error(result: Result<TableModel, String>) -> String {
    match result {
        Ok(_) => panic!("the instantiation should have failed"),
        Err(message) => message,
    }
}

#[test]
fn a_failed_load_does_not_stop_a_later_good_one() {
    // First the failures: no resources at all (a non-file: location), a folder without the
    // files, a table that does not parse.
    assert!(error(TableModel::instantiate(None)).contains("fmuResourceLocation must be a file: URI"));
    let missing = Path::new(env!("CARGO_TARGET_TMPDIR")).join("no-such-resources");
    assert!(error(TableModel::instantiate(Some(&missing))).contains("cannot read"));
    let broken = resources("broken", "time [s], F [N]\n0, 1\nnot a number, 2\n", "Broken");
    assert!(error(TableModel::instantiate(Some(&broken))).starts_with(TABLE_FILE));

    // Then a good one, twice: it loads, and the second instance shares the first's interface.
    let good = resources("good", "time [s], F [N]\n0, 1\n2, 5\n", "Good");
    let first = TableModel::instantiate(Some(&good)).expect("a good table loads after failed ones");
    let second = TableModel::instantiate(Some(&good)).expect("and again");
    assert!(std::ptr::eq(first.info(), second.info()), "the same content is loaded once");
    assert_eq!(first.info().model_name, "Good");
    assert_eq!(first.info().guid, table_model::interface::guid(
        std::fs::read(good.join(TABLE_FILE)).unwrap().as_slice(), b"model_name = Good\n"));

    // Other content in the same process is its own table, with its own GUID.
    let other = resources("other", "omega [rad/s], c [N/m]\n0, 1\n10, 3\n", "Other");
    let third = TableModel::instantiate(Some(&other)).expect("another table");
    assert_eq!(third.info().model_name, "Other");
    assert_ne!(third.info().guid, first.info().guid);
    // A failure after successes still fails, and changes none of them.
    assert!(error(TableModel::instantiate(None)).contains("file: URI"));
    assert_eq!(TableModel::instantiate(Some(&good)).unwrap().info().model_name, "Good");
}
