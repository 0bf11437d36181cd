//! A system ready to run: the SSP structure with its FMUs opened and every connection and
//! parameter binding resolved to value references and checked against the model descriptions.
//!
//! A system is also built from one FMU ([`System::single`]: what `fmu simulate` runs), and any
//! system takes bindings ([`System::bind`]) and input signals ([`System::feed`]) from outside
//! its structure, checked the same way.

use std::path::{Path, PathBuf};

use fmi_import::modeldesc::{Causality, ScalarVariable, VariableKind};
use fmi_import::{BaseType, Fmu};

use crate::signals::{Feed, Signal};
use crate::ssp::{SystemStructure, Value};
use crate::Error;

/// A component: its name in the system and its FMU.
pub struct Component {
    pub name: String,
    pub fmu: Fmu,
    /// Parameter bindings, resolved.
    pub bindings: Vec<Binding>,
    /// `loggingOn` for `fmi2Instantiate`: the FMU's debug logging.
    pub logging_on: bool,
}

/// A value bound to a variable of a component.
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    pub name: String,
    pub value_reference: u32,
    pub value: Value,
    /// Inputs are set in initialization mode; other variables before it.
    pub is_input: bool,
}

/// A connection resolved to value references.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    pub base_type: BaseType,
    pub from: usize,
    pub from_reference: u32,
    pub to: usize,
    pub to_reference: u32,
}

/// A loaded system.
pub struct System {
    pub name: String,
    pub components: Vec<Component>,
    pub links: Vec<Link>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// The relative tolerance passed to every component's `fmi2SetupExperiment` (none: undefined).
    pub tolerance: Option<f64>,
    /// Input signals from outside the system.
    pub feeds: Vec<Feed>,
    /// Where an `.ssp` archive was unpacked; removed with the system.
    _unpacked: Option<tempfile::TempDir>,
}

fn find<'a>(fmu: &'a Fmu, component: &str, variable: &str, file: &Path) -> Result<&'a ScalarVariable, Error> {
    fmu.variable(variable).map_err(|_| Error::System {
        file: file.to_owned(),
        message: format!("component \"{component}\" ({}) has no variable \"{variable}\"", fmu.path().display()),
    })
}

/// A binding of `value` to `name` of `fmu` (component `component`), checked: the variable
/// exists, is a parameter or an input, and has the value's type.
fn binding(fmu: &Fmu, component: &str, name: &str, value: &Value) -> Result<Binding, String> {
    let v = fmu.variable(name).map_err(|_| format!("component \"{component}\" ({}) has no variable \"{name}\"", fmu.path().display()))?;
    let base = BaseType::of(&v.kind);
    let matches = matches!(
        (value, base),
        (Value::Real(_), BaseType::Real)
            | (Value::Integer(_), BaseType::Integer)
            | (Value::Boolean(_), BaseType::Boolean)
            | (Value::String(_), BaseType::String)
    );
    if !matches {
        return Err(format!("parameter \"{name}\" of component \"{component}\" is bound to a value of another type than its {base} variable"));
    }
    if matches!(v.causality(), Causality::Output | Causality::Local | Causality::CalculatedParameter | Causality::Independent) {
        return Err(format!(
            "\"{name}\" of component \"{component}\" is a {} {}: only parameters and inputs can be bound",
            v.variability(),
            v.causality()
        ));
    }
    Ok(Binding { name: name.to_owned(), value_reference: v.value_reference, value: value.clone(), is_input: v.causality() == Causality::Input })
}

impl System {
    /// A system of one component, `fmu`, named after its model, without connections; start
    /// and stop time and tolerance from the FMU's default experiment.
    pub fn single(fmu: Fmu) -> System {
        let experiment = fmu.description().default_experiment.clone().unwrap_or_default();
        let name = fmu.description().model_name.clone();
        System {
            name: name.clone(),
            components: vec![Component { name, fmu, bindings: Vec::new(), logging_on: false }],
            links: Vec::new(),
            start_time: experiment.start_time,
            stop_time: experiment.stop_time,
            tolerance: experiment.tolerance,
            feeds: Vec::new(),
            _unpacked: None,
        }
    }

    /// Binds `value` to parameter or input `variable` of component `component` (set before
    /// initialization, inputs in initialization mode), replacing an earlier binding.
    pub fn bind(&mut self, component: usize, variable: &str, value: Value) -> Result<(), Error> {
        let c = &mut self.components[component];
        let binding = binding(&c.fmu, &c.name, variable, &value).map_err(Error::Options)?;
        c.bindings.retain(|b| b.value_reference != binding.value_reference || b.is_input != binding.is_input);
        c.bindings.push(binding);
        Ok(())
    }

    /// Feeds `signal` into input `variable` of component `component`; Integer and Boolean
    /// inputs take the signal rounded and as `≠ 0`. The input must not be connected or fed.
    pub fn feed(&mut self, component: usize, variable: &str, signal: Signal) -> Result<(), Error> {
        let c = &self.components[component];
        let qualified = format!("{}.{variable}", c.name);
        let v = c.fmu.variable(variable).map_err(|_| Error::UnknownVariable { name: qualified.clone() })?;
        let base_type = BaseType::of(&v.kind);
        let refuse = |why: &str| Err(Error::Options(format!("cannot feed a signal into \"{qualified}\": {why}")));
        if v.causality() != Causality::Input {
            return refuse(&format!("it is not an input but a {:?} variable", v.causality()));
        }
        if base_type == BaseType::String {
            return refuse("it is a String input");
        }
        let vr = v.value_reference;
        if self.links.iter().any(|l| l.to == component && l.to_reference == vr && l.base_type == base_type) {
            return refuse("it is connected");
        }
        if self.feeds.iter().any(|f| f.component == component && f.value_reference == vr && f.base_type == base_type) {
            return refuse("it is fed already");
        }
        self.feeds.push(Feed { component, name: variable.to_owned(), base_type, value_reference: vr, signal });
        Ok(())
    }

    /// Loads a system from an `.ssd` file, a folder holding `SystemStructure.ssd`, or an
    /// `.ssp` archive.
    pub fn load(path: &Path) -> Result<System, Error> {
        let io = |e: std::io::Error| Error::Io { path: path.to_owned(), source: e };
        let (ssd, unpacked) = if path.is_dir() {
            (path.join("SystemStructure.ssd"), None)
        } else if path.extension().is_some_and(|e| e == "ssp") {
            let dir = tempfile::Builder::new().prefix("cosim-ssp-").tempdir().map_err(io)?;
            let file = std::fs::File::open(path).map_err(io)?;
            zip::ZipArchive::new(file)
                .and_then(|mut archive| archive.extract(dir.path()))
                .map_err(|e| Error::System { file: path.to_owned(), message: format!("not a readable SSP archive: {e}") })?;
            (dir.path().join("SystemStructure.ssd"), Some(dir))
        } else {
            (path.to_owned(), None)
        };
        let structure = SystemStructure::read(&ssd)?;
        let shown: PathBuf = if unpacked.is_some() { path.join("SystemStructure.ssd") } else { ssd.clone() };
        let mut components = Vec::new();
        for c in &structure.components {
            let fmu = Fmu::open(&c.source).map_err(|source| Error::Component { component: c.name.clone(), source })?;
            let mut bindings = Vec::new();
            for p in &c.parameters {
                let binding = binding(&fmu, &c.name, &p.name, &p.value).map_err(|message| Error::System { file: shown.clone(), message })?;
                bindings.push(binding);
            }
            components.push(Component { name: c.name.clone(), fmu, bindings, logging_on: false });
        }
        let index = |name: &str| components.iter().position(|c| c.name == name);
        let mut links = Vec::new();
        for connection in &structure.connections {
            let unknown = |name: &str| Error::System { file: shown.clone(), message: format!("a connection names component \"{name}\", which the system does not have") };
            let from = index(&connection.start_element).ok_or_else(|| unknown(&connection.start_element))?;
            let to = index(&connection.end_element).ok_or_else(|| unknown(&connection.end_element))?;
            let (fc, tc) = (&components[from], &components[to]);
            let out = find(&fc.fmu, &fc.name, &connection.start_connector, &shown)?;
            let input = find(&tc.fmu, &tc.name, &connection.end_connector, &shown)?;
            if !matches!(out.causality(), Causality::Output | Causality::CalculatedParameter | Causality::Parameter) {
                return Err(Error::System {
                    file: shown.clone(),
                    message: format!("a connection starts at \"{}.{}\", which is a {:?} variable, not an output", fc.name, out.name, out.causality()),
                });
            }
            if input.causality() != Causality::Input {
                return Err(Error::System {
                    file: shown.clone(),
                    message: format!("a connection ends at \"{}.{}\", which is a {:?} variable, not an input", tc.name, input.name, input.causality()),
                });
            }
            let (a, b) = (BaseType::of(&out.kind), BaseType::of(&input.kind));
            if a != b || a == BaseType::String {
                return Err(Error::System {
                    file: shown.clone(),
                    message: format!("\"{}.{}\" ({a}) cannot feed \"{}.{}\" ({b})", fc.name, out.name, tc.name, input.name),
                });
            }
            if links.iter().any(|l: &Link| l.to == to && l.to_reference == input.value_reference && l.base_type == b) {
                return Err(Error::System { file: shown.clone(), message: format!("input \"{}.{}\" is connected twice", tc.name, input.name) });
            }
            links.push(Link { base_type: a, from, from_reference: out.value_reference, to, to_reference: input.value_reference });
        }
        let experiment = structure.default_experiment.unwrap_or_default();
        Ok(System {
            name: structure.name,
            components,
            links,
            start_time: experiment.start_time,
            stop_time: experiment.stop_time,
            tolerance: None,
            feeds: Vec::new(),
            _unpacked: unpacked,
        })
    }

    /// The component named `name`.
    pub fn component(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    /// Resolves `"Component.variable"` for recording; the variable name may itself contain
    /// dots (`Component.der(x)`, `Component.a.b`).
    pub fn resolve(&self, qualified: &str) -> Result<(usize, BaseType, u32), Error> {
        let unknown = || Error::UnknownVariable { name: qualified.to_owned() };
        let (component, variable) = qualified.split_once('.').ok_or_else(unknown)?;
        let c = self.component(component).ok_or_else(unknown)?;
        let v = self.components[c].fmu.variable(variable).map_err(|_| unknown())?;
        if matches!(v.kind, VariableKind::String(_)) {
            return Err(Error::UnknownVariable { name: format!("{qualified} (String variables cannot be recorded)") });
        }
        Ok((c, BaseType::of(&v.kind), v.value_reference))
    }

    /// Every output of every component, qualified, in component order.
    pub fn outputs(&self) -> Vec<String> {
        self.components
            .iter()
            .flat_map(|c| {
                c.fmu
                    .variables_with(Causality::Output)
                    .filter(|v| !matches!(v.kind, VariableKind::String(_)))
                    .map(move |v| format!("{}.{}", c.name, v.name))
            })
            .collect()
    }
}
