//! The product's FMUs, built from this checkout: the recipes for TractorEngine, BouncingMass
//! and the table FMUs. A recipe compiles the model's `cdylib` crate of the workspace with cargo,
//! once per platform of its [`Options`] (the toolchain of each found by
//! `fmu_package::Toolchain`), and hands its static interface table, libraries, documentation
//! and resources to the generic packager (`fmu-package`), which writes the `.fmu`.

use std::fs;
use std::path::{Path, PathBuf};

use fmu_package::{platform::NoToolchain, Binary, Contents, Interface, Resource};
use fmu_runtime::ModelInfo;

pub use fmu_package::{Platform, Toolchain};

/// What can go wrong while building an FMU.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("I/O error on {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("writing the archive {path}: {source}")]
    Zip { path: PathBuf, source: zip::result::ZipError },
    #[error(transparent)]
    Package(#[from] fmu_package::Error),
    #[error("`cargo build -p {package}` for {platform} failed ({status})")]
    Cargo { package: String, platform: Platform, status: std::process::ExitStatus },
    #[error(transparent)]
    NoToolchain(#[from] NoToolchain),
    #[error("this machine ({os}, {arch}) is none of the FMU platforms; name them with --platform")]
    NoHostPlatform { os: &'static str, arch: &'static str },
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

/// How the FMUs are built: optimised or not, and for which platforms.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Options {
    pub release: bool,
    /// The platforms of `binaries/`, each built once.
    pub platforms: Vec<Platform>,
}

impl Options {
    /// Optimised, for this machine's platform alone: what the tests and studies load.
    pub fn release() -> Options {
        Options { release: true, platforms: Platform::host().into_iter().collect() }
    }
}

/// Compiles the `cdylib` of workspace package `package` with `toolchain` and returns the
/// library's path.
pub fn build_library(package: &str, release: bool, toolchain: &Toolchain) -> Result<PathBuf, Error> {
    let mut command = toolchain.cargo_build(release, &target_dir());
    command.current_dir(workspace_root()).args(["-p", package]);
    let status = command.status().map_err(io(&toolchain.cargo))?;
    if !status.success() {
        return Err(Error::Cargo { package: package.to_owned(), platform: toolchain.platform, status });
    }
    let library = toolchain.library_path(&target_dir(), release, package);
    if library.is_file() {
        Ok(library)
    } else {
        Err(Error::MissingLibrary(library))
    }
}

/// Compiles package `package` for every platform of `options` and packages one of the
/// product's FMUs from its static interface table.
fn package(package: &str, info: &ModelInfo, introduction: &str, resources: &[Resource], out_dir: &Path, options: &Options) -> Result<PathBuf, Error> {
    if options.platforms.is_empty() {
        return Err(Error::NoHostPlatform { os: std::env::consts::OS, arch: std::env::consts::ARCH });
    }
    // Every platform's toolchain is found before anything is compiled.
    let toolchains = options.platforms.iter().map(|&platform| Toolchain::find(platform)).collect::<Result<Vec<_>, _>>()?;
    let libraries = toolchains
        .iter()
        .map(|toolchain| Ok((toolchain.platform, build_library(package, options.release, toolchain)?)))
        .collect::<Result<Vec<_>, Error>>()?;
    let binaries: Vec<Binary> = libraries.iter().map(|(platform, library)| Binary { platform: *platform, library }).collect();
    let interface = Interface::from(info);
    let generation_tool = format!("fmu-build {}", env!("CARGO_PKG_VERSION"));
    let contents = Contents { interface: &interface, binaries: &binaries, introduction, resources, generation_tool: &generation_tool };
    Ok(fmu_package::write_fmu(&contents, out_dir)?)
}

/// Builds `TractorEngine.fmu` into `out_dir` (normally `target/fmu`).
pub fn build_tractor_engine(out_dir: &Path, options: &Options) -> Result<PathBuf, Error> {
    package("tractor-engine-fmu", &tractor_engine::interface::INFO, tractor_engine::DOCUMENTATION_HTML, &[], out_dir, options)
}

/// Builds `BouncingMass.fmu` (the model with state events, see `bouncing_mass`) into `out_dir`.
pub fn build_bouncing_mass(out_dir: &Path, options: &Options) -> Result<PathBuf, Error> {
    package("bouncing-mass-fmu", &bouncing_mass::interface::INFO, BOUNCING_MASS_INTRODUCTION, &[], out_dir, options)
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
pub fn build_table_fmu(table: &Path, model_name: &str, description: &str, out_dir: &Path, options: &Options) -> Result<PathBuf, Error> {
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
    let resources = [
        Resource { name: TABLE_FILE, bytes: &table_bytes },
        Resource { name: SETTINGS_FILE, bytes: settings_text.as_bytes() },
    ];
    package("table-fmu", info, TABLE_INTRODUCTION, &resources, out_dir, options)
}

const TABLE_INTRODUCTION: &str = "<p>The outputs of this FMU are the columns of the table in \
<code>resources/table.csv</code>, interpolated linearly in time (first column <code>time</code>) or in \
the FMU's input (any other first column). Beyond the table's first and last rows the end values hold.</p>";
