//! `ModelStructure`: the ordered lists of outputs, state derivatives and
//! initial unknowns, each entry an [`Unknown`] that points at a variable by
//! its 1-based index in `ModelVariables` and optionally says which knowns it
//! depends on.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::xml::attr::{self, wrapped_list};

/// `ModelStructure`. Empty lists are not written.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ModelStructure {
    /// Every variable with causality output, once.
    #[serde(rename = "Outputs", default, skip_serializing_if = "Vec::is_empty", with = "unknown_list")]
    pub outputs: Vec<Unknown>,
    /// The state derivatives; their order defines the state vector.
    #[serde(rename = "Derivatives", default, skip_serializing_if = "Vec::is_empty", with = "unknown_list")]
    pub derivatives: Vec<Unknown>,
    /// The unknowns of Initialization Mode, in ascending index order.
    #[serde(rename = "InitialUnknowns", default, skip_serializing_if = "Vec::is_empty", with = "unknown_list")]
    pub initial_unknowns: Vec<Unknown>,
}

wrapped_list!(unknown_list, crate::structure::Unknown, "Unknown");

/// `Unknown`: one entry of `Outputs`, `Derivatives` or `InitialUnknowns`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Unknown {
    /// 1-based index into `ModelVariables`.
    #[serde(rename = "@index", with = "attr::num")]
    pub index: usize,
    /// `None`: the attribute is absent, so the unknown depends on all knowns.
    /// `Some(vec![])`: present but empty, so it depends on none.
    /// Otherwise the 1-based indices of the knowns, ascending.
    #[serde(rename = "@dependencies", default, skip_serializing_if = "Option::is_none", with = "attr::opt_list")]
    pub dependencies: Option<Vec<usize>>,
    /// One entry per element of `dependencies` when present.
    #[serde(rename = "@dependenciesKind", default, skip_serializing_if = "Option::is_none", with = "attr::opt_list")]
    pub dependencies_kind: Option<Vec<DependencyKind>>,
}

impl Unknown {
    /// An unknown that (by omission) depends on all knowns.
    pub fn new(index: usize) -> Self {
        Unknown {
            index,
            dependencies: None,
            dependencies_kind: None,
        }
    }

    /// An unknown depending on exactly these knowns (an empty list: on none).
    pub fn with_dependencies(index: usize, dependencies: Vec<usize>) -> Self {
        Unknown {
            index,
            dependencies: Some(dependencies),
            dependencies_kind: None,
        }
    }

    /// Whether the unknown may depend on every known (no `dependencies`).
    pub fn depends_on_all(&self) -> bool {
        self.dependencies.is_none()
    }
}

/// An entry of `dependenciesKind`: how a known enters the unknown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum DependencyKind {
    /// No particular structure.
    Dependent,
    /// Constant factor, evaluated before initialization (Real unknowns only).
    Constant,
    /// Factor fixed after initialization (not in InitialUnknowns).
    Fixed,
    /// Factor that changes only when tunable parameters change (not in InitialUnknowns).
    Tunable,
    /// Factor that changes only at events (not in InitialUnknowns).
    Discrete,
}

impl DependencyKind {
    pub fn as_str(&self) -> &'static str {
        match self {
            DependencyKind::Dependent => "dependent",
            DependencyKind::Constant => "constant",
            DependencyKind::Fixed => "fixed",
            DependencyKind::Tunable => "tunable",
            DependencyKind::Discrete => "discrete",
        }
    }
}

impl fmt::Display for DependencyKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for DependencyKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "dependent" => Ok(DependencyKind::Dependent),
            "constant" => Ok(DependencyKind::Constant),
            "fixed" => Ok(DependencyKind::Fixed),
            "tunable" => Ok(DependencyKind::Tunable),
            "discrete" => Ok(DependencyKind::Discrete),
            other => Err(format!(
                "\"{other}\" is not a dependency kind (dependent, constant, fixed, tunable, discrete)"
            )),
        }
    }
}
