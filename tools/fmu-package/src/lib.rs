//! The packager of FMUs on the project's runtime. It knows no particular model: given a
//! model's interface, its compiled library, an HTML introduction and resource files, it writes
//! the `.fmu` archive.
//!
//! - [`interface`]: the runtime's interface table as owned data ([`Interface`]);
//! - [`description`]: the interface → `modelDescription.xml` data;
//! - [`documentation`]: the interface → `documentation/index.html`;
//! - [`date`]: the `generationDateAndTime` (`SOURCE_DATE_EPOCH` for reproducible builds);
//! - [`platform`]: the `binaries/` platforms and the Rust toolchain that builds each;
//! - this file: validating the description and zipping the `.fmu`.
//!
//! An FMU is written only if its model description passes `modeldesc::validate`. Building the
//! library is the caller's business: the product's recipes (`fmu-build`) compile workspace
//! crates, moc compiles generated ones, both with the command [`platform::Toolchain`] gives.

pub mod date;
pub mod description;
pub mod documentation;
pub mod interface;
pub mod platform;

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

pub use interface::Interface;
pub use platform::{Platform, Toolchain};

/// What can go wrong while packaging an FMU.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("I/O error on {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("writing the FMU archive {path}: {source}")]
    Zip { path: PathBuf, source: zip::result::ZipError },
    #[error("writing modelDescription.xml: {0}")]
    Xml(#[from] modeldesc::Error),
    #[error("the model description of {model} is invalid:\n{}", .errors.iter().map(|e| format!("  - {e}")).collect::<Vec<_>>().join("\n"))]
    Invalid { model: String, errors: Vec<modeldesc::ValidationError> },
    #[error("the generation date: {0}")]
    GenerationDate(String),
    #[error("an FMU needs at least one binary, and one per platform at most")]
    Binaries,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io { path: path.to_owned(), source }
}

/// A file for the FMU's `resources/` folder.
pub struct Resource<'a> {
    pub name: &'a str,
    pub bytes: &'a [u8],
}

/// A compiled library of the model and the platform it is for.
pub struct Binary<'a> {
    pub platform: Platform,
    pub library: &'a Path,
}

/// What goes into an FMU.
pub struct Contents<'a> {
    /// The model's interface, from which `modelDescription.xml` and the documentation are written.
    pub interface: &'a Interface,
    /// The compiled shared libraries, at most one per platform
    /// (`binaries/linux64/<modelIdentifier>.so`, `binaries/win64/<modelIdentifier>.dll`).
    pub binaries: &'a [Binary<'a>],
    /// The HTML introduction of the documentation, written by the model's authors.
    pub introduction: &'a str,
    pub resources: &'a [Resource<'a>],
    /// The model description's `generationTool`: `fmu-build 0.1.0`, `moc 0.1.0`.
    pub generation_tool: &'a str,
}

/// Writes `<out_dir>/<modelIdentifier>.fmu` and returns its path. The model description
/// carries the generation tool and date ([`date::generation_date_and_time`]).
pub fn write_fmu(contents: &Contents, out_dir: &Path) -> Result<PathBuf, Error> {
    let info = contents.interface;
    let mut md = description::model_description(info);
    md.generation_tool = Some(contents.generation_tool.to_owned());
    md.generation_date_and_time = Some(date::generation_date_and_time().map_err(Error::GenerationDate)?);
    if let Err(errors) = modeldesc::validate(&md) {
        return Err(Error::Invalid { model: info.model_name.clone(), errors });
    }
    let xml = modeldesc::write(&md)?;
    let mut platforms: Vec<Platform> = contents.binaries.iter().map(|b| b.platform).collect();
    platforms.sort();
    platforms.dedup();
    if platforms.is_empty() || platforms.len() != contents.binaries.len() {
        return Err(Error::Binaries);
    }
    let binaries = contents
        .binaries
        .iter()
        .map(|b| Ok((format!("binaries/{}/{}", b.platform, b.platform.binary_name(&info.model_identifier)), fs::read(b.library).map_err(io(b.library))?)))
        .collect::<Result<Vec<_>, Error>>()?;
    let html = documentation::index_html(info, contents.introduction);
    fs::create_dir_all(out_dir).map_err(io(out_dir))?;
    let path = out_dir.join(format!("{}.fmu", info.model_identifier));
    // Write beside the target and rename, so a reader never sees half an archive.
    let partial = out_dir.join(format!(".{}.fmu.partial", info.model_identifier));
    let file = fs::File::create(&partial).map_err(io(&partial))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let zipped = |e| Error::Zip { path: path.clone(), source: e };
    let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".to_owned(), xml.as_bytes())];
    entries.extend(binaries.iter().map(|(name, bytes)| (name.clone(), bytes.as_slice())));
    entries.push(("documentation/index.html".to_owned(), html.as_bytes()));
    entries.extend(contents.resources.iter().map(|r| (format!("resources/{}", r.name), r.bytes)));
    for (name, bytes) in entries {
        zip.start_file(name, options).map_err(zipped)?;
        zip.write_all(bytes).map_err(io(&partial))?;
    }
    zip.finish().map_err(zipped)?;
    fs::rename(&partial, &path).map_err(io(&path))?;
    Ok(path)
}
