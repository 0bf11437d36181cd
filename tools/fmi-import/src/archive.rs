//! The `.fmu` file as an archive: unpacking it into a temporary folder, and
//! reading its model description and list of platforms without unpacking
//! or loading anything ([`Contents`], for tools that only describe an FMU).

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};

use modeldesc::ModelDescription;

use crate::error::Error;

const MODEL_DESCRIPTION: &str = "modelDescription.xml";

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io { path: path.to_owned(), source }
}

fn open_zip(path: &Path) -> Result<zip::ZipArchive<fs::File>, Error> {
    let file = fs::File::open(path).map_err(io(path))?;
    zip::ZipArchive::new(file).map_err(|source| zip_error(path, source))
}

fn zip_error(path: &Path, source: zip::result::ZipError) -> Error {
    match source {
        zip::result::ZipError::Io(source) => Error::Io { path: path.to_owned(), source },
        source => Error::NotAZip { path: path.to_owned(), source },
    }
}

/// Unpacks the FMU at `path` into a new temporary folder, after checking
/// that it has a model description at its root.
pub(crate) fn unpack(path: &Path) -> Result<tempfile::TempDir, Error> {
    let mut archive = open_zip(path)?;
    if archive.index_for_name(MODEL_DESCRIPTION).is_none() {
        return Err(Error::NoModelDescription { path: path.to_owned() });
    }
    let dir = tempfile::Builder::new().prefix("fmi-import-").tempdir().map_err(io(&std::env::temp_dir()))?;
    // Entries with absolute paths or `..` are refused by `extract`.
    archive.extract(dir.path()).map_err(|source| zip_error(path, source))?;
    Ok(dir)
}

/// Reads and parses `modelDescription.xml` of the unpacked FMU at `root`;
/// errors name `fmu`, what the user opened.
pub(crate) fn read_description(fmu: &Path, root: &Path) -> Result<ModelDescription, Error> {
    let file = root.join(MODEL_DESCRIPTION);
    if !file.is_file() {
        return Err(Error::NoModelDescription { path: fmu.to_owned() });
    }
    let xml = fs::read_to_string(&file).map_err(io(&file))?;
    parse(fmu, &xml)
}

fn parse(fmu: &Path, xml: &str) -> Result<ModelDescription, Error> {
    modeldesc::read(xml).map_err(|source| Error::ModelDescription { path: fmu.to_owned(), source })
}

/// What an FMU file holds, read without unpacking it or loading its binary.
#[derive(Debug, Clone, PartialEq)]
pub struct Contents {
    pub model_description: ModelDescription,
    /// The folders under `binaries/` (`linux64`, `win64`, ...), sorted.
    pub platforms: Vec<String>,
    /// Whether the FMU ships its C sources (`sources/`).
    pub has_sources: bool,
}

impl Contents {
    /// Reads a `.fmu` file, or the folder of an unpacked FMU.
    pub fn read(path: impl AsRef<Path>) -> Result<Contents, Error> {
        let path = path.as_ref();
        if path.is_dir() {
            return Contents::read_dir(path);
        }
        let mut archive = open_zip(path)?;
        let xml = {
            let mut entry = match archive.by_name(MODEL_DESCRIPTION) {
                Ok(entry) => entry,
                Err(zip::result::ZipError::FileNotFound) => {
                    return Err(Error::NoModelDescription { path: path.to_owned() })
                }
                Err(source) => return Err(zip_error(path, source)),
            };
            let mut xml = String::new();
            entry.read_to_string(&mut xml).map_err(io(path))?;
            xml
        };
        let names: Vec<&str> = archive.file_names().collect();
        Ok(Contents {
            model_description: parse(path, &xml)?,
            platforms: platforms(names.iter().copied()),
            has_sources: names.iter().any(|n| n.starts_with("sources/")),
        })
    }

    fn read_dir(path: &Path) -> Result<Contents, Error> {
        let model_description = read_description(path, path)?;
        let binaries = path.join("binaries");
        let mut names = Vec::new();
        if binaries.is_dir() {
            for entry in fs::read_dir(&binaries).map_err(io(&binaries))? {
                let entry = entry.map_err(io(&binaries))?;
                if entry.path().is_dir() {
                    names.push(format!("binaries/{}/", entry.file_name().to_string_lossy()));
                }
            }
        }
        Ok(Contents {
            model_description,
            platforms: platforms(names.iter().map(String::as_str)),
            has_sources: path.join("sources").is_dir(),
        })
    }
}

/// The distinct `binaries/<platform>/` folders among archive entry names.
fn platforms<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut platforms: Vec<String> = names
        .filter_map(|name| name.strip_prefix("binaries/"))
        .filter_map(|rest| rest.split_once('/'))
        .map(|(platform, _)| platform.to_owned())
        .filter(|platform| !platform.is_empty())
        .collect();
    platforms.sort();
    platforms.dedup();
    platforms
}

/// The platform folder of FMI 2.0 for the machine this runs on.
pub(crate) const PLATFORM: &str = if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
    "linux64"
} else if cfg!(target_os = "linux") {
    "linux32"
} else if cfg!(target_os = "macos") {
    "darwin64"
} else if cfg!(all(windows, target_pointer_width = "64")) {
    "win64"
} else if cfg!(windows) {
    "win32"
} else {
    "unsupported"
};

/// `binaries/<platform>/<modelIdentifier>.<so|dylib|dll>`, relative to the FMU's root.
pub(crate) fn binary_path(model_identifier: &str) -> PathBuf {
    Path::new("binaries")
        .join(PLATFORM)
        .join(format!("{model_identifier}.{}", std::env::consts::DLL_EXTENSION))
}

/// `path` as a `file:` URI (RFC 8089), bytes outside the unreserved set and
/// `/` percent-encoded, as FMI 2.0 asks for `fmuResourceLocation`.
pub(crate) fn file_uri(path: &Path) -> String {
    let text = path.to_string_lossy().replace('\\', "/");
    let mut uri = String::from("file://");
    if !text.starts_with('/') {
        uri.push('/'); // a Windows drive letter: file:///C:/...
    }
    for byte in text.bytes() {
        if byte.is_ascii_alphanumeric() || b"-._~/".contains(&byte) || (byte == b':' && cfg!(windows)) {
            uri.push(byte as char);
        } else {
            uri.push_str(&format!("%{byte:02X}"));
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris_encode_what_is_not_unreserved() {
        assert_eq!(file_uri(Path::new("/tmp/a b/résumé")), "file:///tmp/a%20b/r%C3%A9sum%C3%A9");
        assert_eq!(file_uri(Path::new("/x/resources")), "file:///x/resources");
    }

    #[test]
    fn platforms_are_the_folders_under_binaries() {
        let names = ["modelDescription.xml", "binaries/linux64/M.so", "binaries/win64/M.dll", "binaries/", "binaries/linux64/"];
        assert_eq!(platforms(names.into_iter()), ["linux64", "win64"]);
    }
}
