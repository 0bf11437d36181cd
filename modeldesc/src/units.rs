//! `UnitDefinitions`: units, their mapping to SI base units, and display
//! units.
//!
//! A value `v` in a [`Unit`] is `factor * v + offset` in its [`BaseUnit`]
//! (the offset is ignored for relative quantities), and
//! `factor * v + offset` in a [`DisplayUnit`].

use serde::{Deserialize, Serialize};

use crate::xml::attr;

/// `UnitDefinitions/Unit`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unit {
    /// Unique name, e.g. "N.m" or "rad/s"; variables refer to it by this name.
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit", default, skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
    #[serde(rename = "DisplayUnit", default, skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

impl Unit {
    /// A unit with no base unit mapping and no display units.
    pub fn new(name: impl Into<String>) -> Self {
        Unit {
            name: name.into(),
            ..Default::default()
        }
    }

    /// The display unit of this unit with the given name.
    pub fn display_unit(&self, name: &str) -> Option<&DisplayUnit> {
        self.display_units.iter().find(|d| d.name == name)
    }
}

/// `Unit/BaseUnit`: exponents of the SI base units (plus `rad`), and the
/// affine conversion from the unit to that base unit.
///
/// Absent exponents are 0, an absent factor is 1 and an absent offset is 0.
/// Field names follow the attribute names: `a` is ampere (`A`) and `k` is
/// kelvin (`K`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BaseUnit {
    #[serde(rename = "@kg", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub kg: Option<i32>,
    #[serde(rename = "@m", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub m: Option<i32>,
    #[serde(rename = "@s", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub s: Option<i32>,
    /// Exponent of ampere (`A`).
    #[serde(rename = "@A", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub a: Option<i32>,
    /// Exponent of kelvin (`K`).
    #[serde(rename = "@K", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub k: Option<i32>,
    #[serde(rename = "@mol", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub mol: Option<i32>,
    #[serde(rename = "@cd", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub cd: Option<i32>,
    #[serde(rename = "@rad", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub rad: Option<i32>,
    #[serde(rename = "@factor", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub factor: Option<f64>,
    #[serde(rename = "@offset", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub offset: Option<f64>,
}

impl BaseUnit {
    /// The exponents in the order kg, m, s, A, K, mol, cd, rad, with absent
    /// ones as 0.
    pub fn exponents(&self) -> [i32; 8] {
        [self.kg, self.m, self.s, self.a, self.k, self.mol, self.cd, self.rad]
            .map(|e| e.unwrap_or(0))
    }
    pub fn factor(&self) -> f64 {
        self.factor.unwrap_or(1.0)
    }
    pub fn offset(&self) -> f64 {
        self.offset.unwrap_or(0.0)
    }
}

/// `Unit/DisplayUnit`: an alternative unit for showing values to people.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DisplayUnit {
    /// Unique among the display units of the same unit.
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@factor", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub factor: Option<f64>,
    #[serde(rename = "@offset", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub offset: Option<f64>,
}

impl DisplayUnit {
    pub fn new(name: impl Into<String>, factor: f64, offset: f64) -> Self {
        DisplayUnit {
            name: name.into(),
            factor: Some(factor),
            offset: Some(offset),
        }
    }
    pub fn factor(&self) -> f64 {
        self.factor.unwrap_or(1.0)
    }
    pub fn offset(&self) -> f64 {
        self.offset.unwrap_or(0.0)
    }
}
