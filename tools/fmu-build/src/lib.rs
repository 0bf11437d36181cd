//! The product's FMUs, built from this checkout: the recipes for TractorEngine, BouncingMass
//! and the table FMUs. A recipe compiles the model's `cdylib` crate of the workspace with cargo
//! and hands its static interface table, library, documentation and resources to the generic
//! packager (`fmu-package`), which writes the `.fmu`.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use fmu_package::{Contents, Interface, Resource};
use fmu_runtime::ModelInfo;

/// What can go wrong while building an FMU.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("I/O error on {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("writing the archive {path}: {source}")]
    Zip { path: PathBuf, source: zip::result::ZipError },
    #[error(transparent)]
    Package(#[from] fmu_package::Error),
    #[error("`cargo build -p {package}` failed ({status})")]
    Cargo { package: String, status: std::process::ExitStatus },
    #[error("{path}: {message}")]
    Table { path: PathBuf, message: String },
    #[error("cargo built no library at {0}")]
    MissingLibrary(PathBuf),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io { path: path.to_owned(), source }
}

/// The workspace this tool belongs to.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("the workspace root exists")
}

/// The cargo target directory (`CARGO_TARGET_DIR` or `<workspace>/target`).
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| workspace_root().join("target"))
}

/// Compiles the `cdylib` of workspace package `package` and returns the library's path.
pub fn build_library(package: &str, release: bool) -> Result<PathBuf, Error> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command.current_dir(workspace_root()).args(["build", "--lib", "-p", package]);
    if release {
        command.arg("--release");
    }
    let status = command.status().map_err(io(Path::new("cargo")))?;
    if !status.success() {
        return Err(Error::Cargo { package: package.to_owned(), status });
    }
    let library = target_dir()
        .join(if release { "release" } else { "debug" })
        .join(format!("lib{}.so", package.replace('-', "_")));
    if library.is_file() {
        Ok(library)
    } else {
        Err(Error::MissingLibrary(library))
    }
}

/// Packages one of the product's FMUs from its static interface table.
fn package(info: &ModelInfo, library: &Path, introduction: &str, resources: &[Resource], out_dir: &Path) -> Result<PathBuf, Error> {
    let interface = Interface::from(info);
    let generation_tool = format!("fmu-build {}", env!("CARGO_PKG_VERSION"));
    let contents = Contents { interface: &interface, library, introduction, resources, generation_tool: &generation_tool };
    Ok(fmu_package::write_fmu(&contents, out_dir)?)
}

/// Builds `TractorEngine.fmu` into `out_dir` (normally `target/fmu`).
pub fn build_tractor_engine(out_dir: &Path, release: bool) -> Result<PathBuf, Error> {
    let library = build_library("tractor-engine-fmu", release)?;
    package(&tractor_engine::interface::INFO, &library, tractor_engine::DOCUMENTATION_HTML, &[], out_dir)
}

/// Builds `BouncingMass.fmu` (the model with state events, see `bouncing_mass`) into `out_dir`.
pub fn build_bouncing_mass(out_dir: &Path, release: bool) -> Result<PathBuf, Error> {
    let library = build_library("bouncing-mass-fmu", release)?;
    package(&bouncing_mass::interface::INFO, &library, BOUNCING_MASS_INTRODUCTION, &[], out_dir)
}

const BOUNCING_MASS_INTRODUCTION: &str = "<p>A mass dropped at rest from the height <code>h0</code> onto a \
rigid floor. Each impact reverses its velocity, scaled by the coefficient of restitution <code>e</code>; a \
rebound slower than <code>v_rest</code> leaves it resting. The impacts are state events (event indicator: \
the height), located inside each communication step; <code>impacts</code> counts them and \
<code>t_impact</code> holds the time of the last. With <code>v1 = sqrt(2 g h0)</code> the first impact is at \
<code>v1/g</code> and the k-th rebound lasts <code>2 e^k v1/g</code>.</p>";

/// Builds a table FMU (see `table_model`) named `model_name` from the CSV file `table` into
/// `out_dir`: a time series when the table's first column is `time`, else a lookup in the
/// input named by the first column.
pub fn build_table_fmu(table: &Path, model_name: &str, description: &str, out_dir: &Path, release: bool) -> Result<PathBuf, Error> {
    use table_model::interface::{Settings, SETTINGS_FILE, TABLE_FILE};
    let table_bytes = fs::read(table).map_err(io(table))?;
    let text = String::from_utf8(table_bytes.clone())
        .map_err(|_| Error::Table { path: table.to_owned(), message: "not UTF-8".into() })?;
    let parsed = table_model::table::Table::parse(&text).map_err(|message| Error::Table { path: table.to_owned(), message })?;
    let settings = Settings { model_name: model_name.to_owned(), description: description.to_owned() };
    let settings_text = settings.to_text();
    // The binary re-parses the settings; parse here too so that a bad name fails now.
    Settings::parse(&settings_text).map_err(|message| Error::Table { path: table.to_owned(), message })?;
    let guid = table_model::interface::guid(&table_bytes, settings_text.as_bytes());
    let info = table_model::interface::interface(&parsed, &settings, guid)
        .map_err(|message| Error::Table { path: table.to_owned(), message })?;
    let library = build_library("table-fmu", release)?;
    let resources = [
        Resource { name: TABLE_FILE, bytes: &table_bytes },
        Resource { name: SETTINGS_FILE, bytes: settings_text.as_bytes() },
    ];
    package(info, &library, TABLE_INTRODUCTION, &resources, out_dir)
}

const TABLE_INTRODUCTION: &str = "<p>The outputs of this FMU are the columns of the table in \
<code>resources/table.csv</code>, interpolated linearly in time (first column <code>time</code>) or in \
the FMU's input (any other first column). Beyond the table's first and last rows the end values hold.</p>";
