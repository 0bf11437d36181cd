//! [`Fmu`]: an opened FMU — its unpacked folder, model description and
//! loaded library — as a cheap cloneable handle, and the lookup of its
//! variables by name.
//!
//! Everything an FMU is made of lives in one `Shared` behind an `Arc`, which
//! every [`Fmu`] handle and every [`Instance`] holds; when the last of them
//! is dropped the library is unloaded and then the temporary folder removed.

use std::collections::HashMap;
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use modeldesc::{Causality, ModelDescription, ScalarVariable};

use crate::archive;
use crate::error::Error;
use crate::instance::Instance;
use crate::library::Api;
use crate::variable::{Value, Var};

/// An opened FMI 2.0 Co-Simulation FMU. Clones share one unpacked copy and
/// one loaded library.
#[derive(Clone)]
pub struct Fmu {
    pub(crate) shared: Arc<Shared>,
}

/// What [`Fmu`] handles and instances share. Fields drop in order: the
/// library is unloaded before its folder is removed.
pub(crate) struct Shared {
    pub api: Api,
    pub description: ModelDescription,
    /// What was opened: the `.fmu` file or the folder.
    pub path: PathBuf,
    /// The unpacked FMU (absolute).
    pub root: PathBuf,
    /// The binary, relative to `root`.
    pub library: PathBuf,
    pub model_identifier: String,
    pub guid: CString,
    pub resource_uri: CString,
    by_name: HashMap<String, usize>,
    /// Set when any call returned `fmi2Fatal`: FMI 2.0 then allows no further
    /// call on any instance of the FMU.
    pub fatal: AtomicBool,
    _unpacked: Option<tempfile::TempDir>,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.shared.path)
            .field("model_name", &self.shared.description.model_name)
            .field("root", &self.shared.root)
            .finish()
    }
}

impl Fmu {
    /// Unpacks the `.fmu` at `path` into a temporary folder (removed when
    /// the last handle and instance are dropped) and opens it.
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu, Error> {
        let path = path.as_ref();
        let unpacked = archive::unpack(path)?;
        let root = unpacked.path().to_owned();
        Fmu::load(path, root, Some(unpacked))
    }

    /// Opens the already unpacked FMU in folder `path` (left in place).
    pub fn open_dir(path: impl AsRef<Path>) -> Result<Fmu, Error> {
        let path = path.as_ref();
        let root = path.canonicalize().map_err(|source| Error::Io { path: path.to_owned(), source })?;
        Fmu::load(path, root, None)
    }

    fn load(path: &Path, root: PathBuf, unpacked: Option<tempfile::TempDir>) -> Result<Fmu, Error> {
        let description = archive::read_description(path, &root)?;
        if let Err(problems) = modeldesc::validate(&description) {
            for problem in problems {
                log::warn!("{}: modelDescription.xml breaks an FMI 2.0 rule: {problem}", path.display());
            }
        }
        let Some(co_simulation) = &description.co_simulation else {
            return Err(Error::NoCoSimulation { path: path.to_owned(), model: description.model_name.clone() });
        };
        let model_identifier = co_simulation.model_identifier.clone();
        if model_identifier.is_empty() || model_identifier.contains(['/', '\\']) || model_identifier.starts_with('.') {
            return Err(Error::InvalidModelIdentifier { path: path.to_owned(), identifier: model_identifier });
        }
        let library = archive::binary_path(&model_identifier);
        if !root.join(&library).is_file() {
            return Err(Error::MissingBinary { path: path.to_owned(), binary: library });
        }
        let api = Api::load(path, &root, &library)?;
        let nul = |what: &str| Error::NulInString { what: what.to_owned() };
        let guid = CString::new(description.guid.clone()).map_err(|_| nul("the GUID"))?;
        let resource_uri =
            CString::new(archive::file_uri(&root.join("resources"))).map_err(|_| nul("the resource location"))?;
        let by_name = description.model_variables.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
        Ok(Fmu {
            shared: Arc::new(Shared {
                api,
                description,
                path: path.to_owned(),
                root,
                library,
                model_identifier,
                guid,
                resource_uri,
                by_name,
                fatal: AtomicBool::new(false),
                _unpacked: unpacked,
            }),
        })
    }

    /// Creates a Co-Simulation instance. `logging_on` turns on the FMU's
    /// debug logging (its categories beyond the status messages).
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance, Error> {
        Instance::new(self.shared.clone(), name, logging_on)
    }

    pub fn description(&self) -> &ModelDescription {
        &self.shared.description
    }

    /// The `.fmu` file or folder this was opened from.
    pub fn path(&self) -> &Path {
        &self.shared.path
    }

    /// The folder the FMU is unpacked in.
    pub fn unpacked_dir(&self) -> &Path {
        &self.shared.root
    }

    /// The loaded binary (absolute).
    pub fn library_path(&self) -> PathBuf {
        self.shared.root.join(&self.shared.library)
    }

    /// `fmuResourceLocation` as passed to `fmi2Instantiate`.
    pub fn resource_uri(&self) -> &str {
        self.shared.resource_uri.to_str().unwrap_or_default()
    }

    /// The Co-Simulation `modelIdentifier`, also the binary's name.
    pub fn model_identifier(&self) -> &str {
        &self.shared.model_identifier
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable, Error> {
        self.shared.variable(name).map(|(_, v)| v)
    }

    /// The variables of one causality, in the order of the model description.
    pub fn variables_with(&self, causality: Causality) -> impl Iterator<Item = &ScalarVariable> {
        self.shared.description.model_variables.iter().filter(move |v| v.causality() == causality)
    }

    /// The variable called `name` as a handle of value type `T`, to resolve
    /// once and then use with [`Instance::get`] and [`Instance::set`].
    pub fn var<T: Value>(&self, name: &str) -> Result<Var<T>, Error> {
        self.shared.var(name)
    }
}

impl Shared {
    pub fn variable(&self, name: &str) -> Result<(usize, &ScalarVariable), Error> {
        match self.by_name.get(name) {
            Some(&index) => Ok((index, &self.description.model_variables[index])),
            None => Err(Error::UnknownVariable {
                name: name.to_owned(),
                model: self.description.model_name.clone(),
            }),
        }
    }

    pub fn var<T: Value>(&self, name: &str) -> Result<Var<T>, Error> {
        let (index, variable) = self.variable(name)?;
        Var::new(index, variable)
    }

    /// The name of the variable at `index`, for messages.
    pub fn name_at(&self, index: usize, value_reference: u32) -> String {
        match self.description.model_variables.get(index) {
            Some(v) => v.name.clone(),
            None => format!("value reference {value_reference}"),
        }
    }
}
