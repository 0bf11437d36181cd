//! The root element `fmiModelDescription` and its small children: the
//! `ModelExchange` and `CoSimulation` interface descriptions (with their
//! source file lists), `LogCategories`, `DefaultExperiment` and the
//! tool-specific annotations (`VendorAnnotations` and a variable's
//! `Annotations`, whose content is kept as raw XML).
//!
//! Units, type definitions, variables and the model structure live in their
//! own modules; this one ties them together in [`ModelDescription`].

use serde::{Deserialize, Serialize};

use crate::structure::ModelStructure;
use crate::types::SimpleType;
use crate::units::Unit;
use crate::variables::ScalarVariable;
use crate::xml::attr::{self, wrapped_list};

/// A whole FMI 2.0 `modelDescription.xml`.
///
/// Optional attributes are `Option`s; methods give the value the standard
/// defines when an attribute is absent. Lists of the standard that are
/// wrapped in a container element (`UnitDefinitions`, `TypeDefinitions`,
/// `LogCategories`, `VendorAnnotations`) are plain `Vec`s here; an empty
/// `Vec` means the container element is not written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// `fmiVersion`; "2.0" for every FMI 2.0.x description.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "@author", default, skip_serializing_if = "Option::is_none")]
    pub author: Option<String>,
    #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    #[serde(rename = "@copyright", default, skip_serializing_if = "Option::is_none")]
    pub copyright: Option<String>,
    #[serde(rename = "@license", default, skip_serializing_if = "Option::is_none")]
    pub license: Option<String>,
    #[serde(rename = "@generationTool", default, skip_serializing_if = "Option::is_none")]
    pub generation_tool: Option<String>,
    /// Kept as text; the standard asks for the form `2009-12-08T14:33:22Z`.
    #[serde(rename = "@generationDateAndTime", default, skip_serializing_if = "Option::is_none")]
    pub generation_date_and_time: Option<String>,
    #[serde(rename = "@variableNamingConvention", default, skip_serializing_if = "Option::is_none")]
    pub variable_naming_convention: Option<VariableNamingConvention>,
    #[serde(
        rename = "@numberOfEventIndicators",
        default,
        skip_serializing_if = "Option::is_none",
        with = "attr::opt_num"
    )]
    pub number_of_event_indicators: Option<u32>,

    #[serde(rename = "ModelExchange", default, skip_serializing_if = "Option::is_none")]
    pub model_exchange: Option<ModelExchange>,
    #[serde(rename = "CoSimulation", default, skip_serializing_if = "Option::is_none")]
    pub co_simulation: Option<CoSimulation>,
    #[serde(rename = "UnitDefinitions", default, skip_serializing_if = "Vec::is_empty", with = "unit_list")]
    pub unit_definitions: Vec<Unit>,
    #[serde(rename = "TypeDefinitions", default, skip_serializing_if = "Vec::is_empty", with = "type_list")]
    pub type_definitions: Vec<SimpleType>,
    #[serde(rename = "LogCategories", default, skip_serializing_if = "Vec::is_empty", with = "category_list")]
    pub log_categories: Vec<Category>,
    #[serde(rename = "DefaultExperiment", default, skip_serializing_if = "Option::is_none")]
    pub default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "VendorAnnotations", default, skip_serializing_if = "Vec::is_empty", with = "tool_list")]
    pub vendor_annotations: Vec<Tool>,
    /// The `ScalarVariable`s in document order; `ModelStructure` refers to
    /// them by 1-based index (see [`ModelDescription::variable`]).
    #[serde(rename = "ModelVariables", default, with = "variable_list")]
    pub model_variables: Vec<ScalarVariable>,
    #[serde(rename = "ModelStructure", default)]
    pub model_structure: ModelStructure,
}

wrapped_list!(unit_list, crate::units::Unit, "Unit");
wrapped_list!(type_list, crate::types::SimpleType, "SimpleType");
wrapped_list!(category_list, crate::model::Category, "Category");
wrapped_list!(
    /// Also used for a variable's `Annotations`.
    tool_list,
    crate::model::Tool,
    "Tool"
);
wrapped_list!(variable_list, crate::variables::ScalarVariable, "ScalarVariable");
wrapped_list!(file_list, crate::model::SourceFile, "File");

impl Default for ModelDescription {
    fn default() -> Self {
        ModelDescription {
            fmi_version: "2.0".to_owned(),
            model_name: String::new(),
            guid: String::new(),
            description: None,
            author: None,
            version: None,
            copyright: None,
            license: None,
            generation_tool: None,
            generation_date_and_time: None,
            variable_naming_convention: None,
            number_of_event_indicators: None,
            model_exchange: None,
            co_simulation: None,
            unit_definitions: Vec::new(),
            type_definitions: Vec::new(),
            log_categories: Vec::new(),
            default_experiment: None,
            vendor_annotations: Vec::new(),
            model_variables: Vec::new(),
            model_structure: ModelStructure::default(),
        }
    }
}

impl ModelDescription {
    /// An FMI 2.0 description with the two required attributes set and
    /// everything else empty.
    pub fn new(model_name: impl Into<String>, guid: impl Into<String>) -> Self {
        ModelDescription {
            model_name: model_name.into(),
            guid: guid.into(),
            ..Default::default()
        }
    }

    /// `variableNamingConvention`, defaulting to flat.
    pub fn variable_naming_convention(&self) -> VariableNamingConvention {
        self.variable_naming_convention.unwrap_or_default()
    }

    /// `numberOfEventIndicators`, defaulting to 0.
    pub fn number_of_event_indicators(&self) -> u32 {
        self.number_of_event_indicators.unwrap_or(0)
    }

    /// The variable at a 1-based `ModelStructure` index.
    pub fn variable(&self, index: usize) -> Option<&ScalarVariable> {
        index.checked_sub(1).and_then(|i| self.model_variables.get(i))
    }

    /// The 1-based index of the variable with this name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.model_variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i + 1)
    }

    /// The unit definition with this name.
    pub fn unit(&self, name: &str) -> Option<&Unit> {
        self.unit_definitions.iter().find(|u| u.name == name)
    }

    /// The type definition with this name.
    pub fn simple_type(&self, name: &str) -> Option<&SimpleType> {
        self.type_definitions.iter().find(|t| t.name == name)
    }

    /// The number of continuous states: the length of `ModelStructure/Derivatives`.
    pub fn number_of_continuous_states(&self) -> usize {
        self.model_structure.derivatives.len()
    }
}

/// `variableNamingConvention`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum VariableNamingConvention {
    /// Names are arbitrary strings without carriage return, line feed or tab.
    #[default]
    Flat,
    /// Hierarchical names such as `a.b[2].c` and `der(x)`.
    Structured,
}

/// The `ModelExchange` element: the FMU can be integrated by the importer.
///
/// Every capability flag defaults to false when absent.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub needs_execution_tool: Option<bool>,
    #[serde(rename = "@completedIntegratorStepNotNeeded", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub completed_integrator_step_not_needed: Option<bool>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_not_use_memory_management_functions: Option<bool>,
    #[serde(rename = "@canGetAndSetFMUstate", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_get_and_set_fmu_state: Option<bool>,
    #[serde(rename = "@canSerializeFMUstate", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_serialize_fmu_state: Option<bool>,
    #[serde(rename = "@providesDirectionalDerivative", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub provides_directional_derivative: Option<bool>,
    /// `SourceFiles/File`; empty means no `SourceFiles` element.
    #[serde(rename = "SourceFiles", default, skip_serializing_if = "Vec::is_empty", with = "file_list")]
    pub source_files: Vec<SourceFile>,
}

impl ModelExchange {
    pub fn new(model_identifier: impl Into<String>) -> Self {
        ModelExchange {
            model_identifier: model_identifier.into(),
            ..Default::default()
        }
    }
    pub fn needs_execution_tool(&self) -> bool {
        self.needs_execution_tool.unwrap_or(false)
    }
    pub fn completed_integrator_step_not_needed(&self) -> bool {
        self.completed_integrator_step_not_needed.unwrap_or(false)
    }
    pub fn can_be_instantiated_only_once_per_process(&self) -> bool {
        self.can_be_instantiated_only_once_per_process.unwrap_or(false)
    }
    pub fn can_not_use_memory_management_functions(&self) -> bool {
        self.can_not_use_memory_management_functions.unwrap_or(false)
    }
    pub fn can_get_and_set_fmu_state(&self) -> bool {
        self.can_get_and_set_fmu_state.unwrap_or(false)
    }
    pub fn can_serialize_fmu_state(&self) -> bool {
        self.can_serialize_fmu_state.unwrap_or(false)
    }
    pub fn provides_directional_derivative(&self) -> bool {
        self.provides_directional_derivative.unwrap_or(false)
    }
}

/// The `CoSimulation` element: the FMU brings its own solver and is stepped
/// by the importer.
///
/// Every capability flag defaults to false and `maxOutputDerivativeOrder`
/// to 0 when absent.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub needs_execution_tool: Option<bool>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_handle_variable_communication_step_size: Option<bool>,
    #[serde(rename = "@canInterpolateInputs", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_interpolate_inputs: Option<bool>,
    #[serde(rename = "@maxOutputDerivativeOrder", default, skip_serializing_if = "Option::is_none", with = "attr::opt_num")]
    pub max_output_derivative_order: Option<u32>,
    /// Spelled as in the standard (`canRunAsynchronuously`).
    #[serde(rename = "@canRunAsynchronuously", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_run_asynchronuously: Option<bool>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_not_use_memory_management_functions: Option<bool>,
    #[serde(rename = "@canGetAndSetFMUstate", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_get_and_set_fmu_state: Option<bool>,
    #[serde(rename = "@canSerializeFMUstate", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub can_serialize_fmu_state: Option<bool>,
    #[serde(rename = "@providesDirectionalDerivative", default, skip_serializing_if = "Option::is_none", with = "attr::opt_bool")]
    pub provides_directional_derivative: Option<bool>,
    /// `SourceFiles/File`; empty means no `SourceFiles` element.
    #[serde(rename = "SourceFiles", default, skip_serializing_if = "Vec::is_empty", with = "file_list")]
    pub source_files: Vec<SourceFile>,
}

impl CoSimulation {
    pub fn new(model_identifier: impl Into<String>) -> Self {
        CoSimulation {
            model_identifier: model_identifier.into(),
            ..Default::default()
        }
    }
    pub fn needs_execution_tool(&self) -> bool {
        self.needs_execution_tool.unwrap_or(false)
    }
    pub fn can_handle_variable_communication_step_size(&self) -> bool {
        self.can_handle_variable_communication_step_size.unwrap_or(false)
    }
    pub fn can_interpolate_inputs(&self) -> bool {
        self.can_interpolate_inputs.unwrap_or(false)
    }
    pub fn max_output_derivative_order(&self) -> u32 {
        self.max_output_derivative_order.unwrap_or(0)
    }
    pub fn can_run_asynchronuously(&self) -> bool {
        self.can_run_asynchronuously.unwrap_or(false)
    }
    pub fn can_be_instantiated_only_once_per_process(&self) -> bool {
        self.can_be_instantiated_only_once_per_process.unwrap_or(false)
    }
    pub fn can_not_use_memory_management_functions(&self) -> bool {
        self.can_not_use_memory_management_functions.unwrap_or(false)
    }
    pub fn can_get_and_set_fmu_state(&self) -> bool {
        self.can_get_and_set_fmu_state.unwrap_or(false)
    }
    pub fn can_serialize_fmu_state(&self) -> bool {
        self.can_serialize_fmu_state.unwrap_or(false)
    }
    pub fn provides_directional_derivative(&self) -> bool {
        self.provides_directional_derivative.unwrap_or(false)
    }
}

/// `SourceFiles/File`: a C source file shipped in the FMU's `sources/` folder.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct SourceFile {
    /// Path relative to `sources/`, with `/` as separator.
    #[serde(rename = "@name")]
    pub name: String,
}

impl SourceFile {
    pub fn new(name: impl Into<String>) -> Self {
        SourceFile { name: name.into() }
    }
}

/// `LogCategories/Category`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// `DefaultExperiment`: suggested settings for a first simulation run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub start_time: Option<f64>,
    #[serde(rename = "@stopTime", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub stop_time: Option<f64>,
    /// Relative tolerance.
    #[serde(rename = "@tolerance", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub tolerance: Option<f64>,
    /// For co-simulation, the preferred communication step size.
    #[serde(rename = "@stepSize", default, skip_serializing_if = "Option::is_none", with = "attr::opt_f64")]
    pub step_size: Option<f64>,
}

/// A `Tool` element of `VendorAnnotations` or of a variable's `Annotations`.
///
/// `content` is the element's inner XML exactly as it appeared between
/// `<Tool ...>` and `</Tool>` (child elements, text, comments, whitespace);
/// it is written back unchanged, so it must be a well-formed XML fragment.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Tool {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "$text", default)]
    pub content: String,
}

impl Tool {
    pub fn new(name: impl Into<String>, content: impl Into<String>) -> Self {
        Tool {
            name: name.into(),
            content: content.into(),
        }
    }
}
