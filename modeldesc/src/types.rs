//! `TypeDefinitions`: named `SimpleType`s whose attributes act as defaults
//! for the variables that declare them (`declaredType`), including the
//! `Item`s of enumerations.

use serde::{Deserialize, Serialize};

use crate::xml::attr;

/// `TypeDefinitions/SimpleType`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimpleType {
    /// Unique among the type definitions and different from every variable name.
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The one `Real`, `Integer`, `Boolean`, `String` or `Enumeration` child.
    #[serde(rename = "$value")]
    pub kind: SimpleTypeKind,
}

impl Default for SimpleType {
    fn default() -> Self {
        SimpleType {
            name: String::new(),
            description: None,
            kind: SimpleTypeKind::Real(RealType::default()),
        }
    }
}

impl SimpleType {
    pub fn new(name: impl Into<String>, kind: SimpleTypeKind) -> Self {
        SimpleType {
            name: name.into(),
            description: None,
            kind,
        }
    }
}

/// Which of the five base types a `SimpleType` is, with its attributes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SimpleTypeKind {
    Real(RealType),
    Integer(IntegerType),
    Boolean,
    String,
    Enumeration(EnumerationType),
}

impl SimpleTypeKind {
    /// "Real", "Integer", "Boolean", "String" or "Enumeration".
    pub fn type_name(&self) -> &'static str {
        match self {
            SimpleTypeKind::Real(_) => "Real",
            SimpleTypeKind::Integer(_) => "Integer",
            SimpleTypeKind::Boolean => "Boolean",
            SimpleTypeKind::String => "String",
            SimpleTypeKind::Enumeration(_) => "Enumeration",
        }
    }
}

/// The `Real` attributes of a type definition.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealType {
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Name of a `UnitDefinitions/Unit`.
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Name of a `DisplayUnit` of `unit`.
    #[serde(rename = "@displayUnit", default, skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
    #[serde(rename = "@relativeQuantity", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub relative_quantity: Option<bool>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub min: Option<f64>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub max: Option<f64>,
    #[serde(rename = "@nominal", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub nominal: Option<f64>,
    #[serde(rename = "@unbounded", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub unbounded: Option<bool>,
}

impl RealType {
    pub fn relative_quantity(&self) -> bool {
        self.relative_quantity.unwrap_or(false)
    }
    pub fn unbounded(&self) -> bool {
        self.unbounded.unwrap_or(false)
    }
}

/// The `Integer` attributes of a type definition.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct IntegerType {
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub min: Option<i32>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub max: Option<i32>,
}

/// An `Enumeration` type definition: its quantity and its items.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct EnumerationType {
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// At least one; names and values unique.
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

impl EnumerationType {
    /// The item with this value.
    pub fn item(&self, value: i32) -> Option<&Item> {
        self.items.iter().find(|i| i.value == value)
    }
}

/// `Enumeration/Item`: one name/value pair.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Item {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value", with = "attr::num")]
    pub value: i32,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

impl Item {
    pub fn new(name: impl Into<String>, value: i32) -> Self {
        Item {
            name: name.into(),
            value,
            description: None,
        }
    }
}
