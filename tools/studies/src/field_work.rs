//! The field-work example of `examples/field-work/`: a ploughing cycle (LoadProfile.fmu) drives
//! the tractor's engine speed and resistance moment, and an adaptive support controller
//! (SupportController.fmu) sets the power-unit supports from the engine speed.
//!
//! [`assemble`] builds the three FMUs and lays the system out as SSP: a folder with
//! `SystemStructure.ssd` and `resources/*.fmu`, and the same zipped as `field-work.ssp`.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The example's sources in the repository.
pub fn sources() -> PathBuf {
    fmu_build::workspace_root().join("examples/field-work")
}

/// The assembled system: the SSP folder and the `.ssp` archive.
pub struct Assembled {
    pub folder: PathBuf,
    pub archive: PathBuf,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> fmu_build::Error + '_ {
    move |source| fmu_build::Error::Io { path: path.to_owned(), source }
}

/// Builds the FMUs and writes `<out>/field-work/` and `<out>/field-work.ssp`.
pub fn assemble(out: &Path) -> Result<Assembled, fmu_build::Error> {
    assemble_with(out, "field-work", &sources().join("support-schedule.csv"))
}

/// [`assemble`] with the support controller's table from `schedule` (a CSV in the table-FMU
/// format `omega [rad/s], c_d [N/m], alpha_d [N.s/m]`), into `<out>/<name>/` and
/// `<out>/<name>.ssp`.
pub fn assemble_with(out: &Path, name: &str, schedule: &Path) -> Result<Assembled, fmu_build::Error> {
    let src = sources();
    let folder = out.join(name);
    let resources = folder.join("resources");
    std::fs::create_dir_all(&resources).map_err(io(&resources))?;
    let options = fmu_build::Options::release();
    fmu_build::build_tractor_engine(&resources, &options)?;
    fmu_build::build_table_fmu(&src.join("ploughing.csv"), "LoadProfile", "Ploughing cycle with load surges: engine speed and resistance moment", &resources, &options)?;
    fmu_build::build_table_fmu(
        schedule,
        "SupportController",
        "Adaptive power-unit support: stiffness and damping scheduled on engine speed",
        &resources,
        &options,
    )?;
    let ssd = folder.join("SystemStructure.ssd");
    std::fs::copy(src.join("SystemStructure.ssd"), &ssd).map_err(io(&ssd))?;
    let archive = out.join(format!("{name}.ssp"));
    let file = std::fs::File::create(&archive).map_err(io(&archive))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let zipped = |source| fmu_build::Error::Zip { path: archive.clone(), source };
    let mut entries = vec![("SystemStructure.ssd".to_owned(), ssd.clone())];
    for name in ["LoadProfile.fmu", "SupportController.fmu", "TractorEngine.fmu"] {
        entries.push((format!("resources/{name}"), resources.join(name)));
    }
    for (name, path) in entries {
        let bytes = std::fs::read(&path).map_err(io(&path))?;
        zip.start_file(name, options).map_err(zipped)?;
        zip.write_all(&bytes).map_err(io(&archive))?;
    }
    zip.finish().map_err(zipped)?;
    Ok(Assembled { folder, archive })
}

/// The variables the example records.
pub const RECORDED: &[&str] = &[
    "LoadProfile.omega",
    "LoadProfile.M_res",
    "SupportController.c_d",
    "SupportController.alpha_d",
    "TractorEngine.y_d",
    "TractorEngine.phi",
    "TractorEngine.F_d",
];
