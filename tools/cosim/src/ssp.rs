//! SSP system structure descriptions (`SystemStructure.ssd`, SSP 1.0) as plain data.
//!
//! The subset that describes a flat system of FMU components: `ssd:System` with
//! `ssd:Elements/ssd:Component` (name, `source`, connectors), `ssd:Connections` between
//! component connectors, `ssd:ParameterBindings` with inline `ssd:ParameterValues` or an
//! external `.ssv` parameter set, and `ssd:DefaultExperiment`. Elements are matched by local
//! name, so any namespace prefix works; annotations are skipped. Anything else that changes the
//! meaning of a system — nested systems, system-level connectors, signal dictionaries,
//! parameter mappings — is refused with its position rather than ignored.

use std::path::{Path, PathBuf};

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// A parameter value bound to a component.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: Value,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub name: String,
    /// `input`, `output`, `parameter`, `calculatedParameter`, `inout`.
    pub kind: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    pub name: String,
    /// The FMU, resolved against the folder of the `.ssd`.
    pub source: PathBuf,
    pub connectors: Vec<Connector>,
    pub parameters: Vec<Parameter>,
}

/// An output of one component feeding an input of another.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
}

/// A parsed `SystemStructure.ssd`.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemStructure {
    pub name: String,
    pub system_name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub default_experiment: Option<DefaultExperiment>,
}

/// An SSD that cannot be read, with the file and (where known) the line and column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}")]
pub struct SspError {
    pub file: PathBuf,
    pub line: usize,
    pub column: usize,
    pub message: String,
}

struct Parser<'a> {
    file: &'a Path,
    text: &'a str,
    reader: Reader<&'a [u8]>,
}

fn local_name(e: &BytesStart) -> String {
    String::from_utf8_lossy(e.local_name().as_ref()).into_owned()
}

impl<'a> Parser<'a> {
    fn new(file: &'a Path, text: &'a str) -> Parser<'a> {
        let mut reader = Reader::from_str(text);
        reader.config_mut().trim_text(true);
        Parser { file, text, reader }
    }

    fn error(&self, message: impl Into<String>) -> SspError {
        let position = (self.reader.buffer_position() as usize).min(self.text.len());
        let before = &self.text[..position];
        let line = before.matches('\n').count() + 1;
        let column = position - before.rfind('\n').map_or(0, |i| i + 1) + 1;
        SspError { file: self.file.to_owned(), line, column, message: message.into() }
    }

    fn attribute(&self, e: &BytesStart, name: &str) -> Result<Option<String>, SspError> {
        for attribute in e.attributes() {
            let attribute = attribute.map_err(|err| self.error(format!("malformed attribute: {err}")))?;
            if attribute.key.local_name().as_ref() == name.as_bytes() {
                let value = attribute
                    .unescape_value()
                    .map_err(|err| self.error(format!("attribute {name}: {err}")))?;
                return Ok(Some(value.into_owned()));
            }
        }
        Ok(None)
    }

    fn required(&self, e: &BytesStart, element: &str, name: &str) -> Result<String, SspError> {
        self.attribute(e, name)?.ok_or_else(|| self.error(format!("{element} has no {name} attribute")))
    }

    fn number(&self, e: &BytesStart, element: &str, name: &str) -> Result<Option<f64>, SspError> {
        match self.attribute(e, name)? {
            None => Ok(None),
            Some(text) => text
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .map(Some)
                .ok_or_else(|| self.error(format!("{element} {name}=\"{text}\" is not a finite number"))),
        }
    }

    fn next(&mut self) -> Result<Event<'a>, SspError> {
        self.reader.read_event().map_err(|err| self.error(format!("malformed XML: {err}")))
    }

    /// Skips the content of the element just opened (for annotations).
    fn skip(&mut self, e: &BytesStart) -> Result<(), SspError> {
        let end = e.name().as_ref().to_owned();
        self.reader
            .read_to_end(quick_xml::name::QName(&end))
            .map_err(|err| self.error(format!("malformed XML: {err}")))?;
        Ok(())
    }
}

/// Where an `ssv:Parameter` value may be read from.
fn parameter_value(p: &Parser, e: &BytesStart, kind: &str, parameter: &str) -> Result<Value, SspError> {
    let text = p.required(e, kind, "value")?;
    let bad = || p.error(format!("parameter \"{parameter}\": {kind} value \"{text}\" is not valid"));
    Ok(match kind {
        "Real" => Value::Real(text.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(bad)?),
        "Integer" | "Enumeration" => Value::Integer(text.trim().parse().map_err(|_| bad())?),
        "Boolean" => Value::Boolean(match text.trim() {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return Err(bad()),
        }),
        "String" => Value::String(text),
        other => return Err(p.error(format!("parameter \"{parameter}\": type {other} is not supported"))),
    })
}

/// Reads the parameters of an `ssv:ParameterSet`, in a `.ssv` file or inline; stops at the end
/// of `until` (the element enclosing the set).
fn parameters(p: &mut Parser, until: &[u8]) -> Result<Vec<Parameter>, SspError> {
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    loop {
        match p.next()? {
            Event::Start(e) | Event::Empty(e) if local_name(&e) == "Parameter" => {
                current = Some(p.required(&e, "ssv:Parameter", "name")?);
            }
            Event::Start(e) | Event::Empty(e)
                if matches!(local_name(&e).as_str(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration") =>
            {
                let name = current.clone().ok_or_else(|| p.error("a value outside ssv:Parameter"))?;
                let value = parameter_value(p, &e, &local_name(&e), &name)?;
                out.push(Parameter { name, value });
            }
            Event::Start(e) if local_name(&e) == "Annotations" => p.skip(&e)?,
            Event::End(e) if e.local_name().as_ref() == until => return Ok(out),
            Event::Eof => return Err(p.error("the file ends inside a parameter set")),
            _ => {}
        }
    }
}

/// Reads an external parameter set (`.ssv`).
fn parameter_file(path: &Path) -> Result<Vec<Parameter>, SspError> {
    let text = std::fs::read_to_string(path).map_err(|err| SspError {
        file: path.to_owned(),
        line: 0,
        column: 0,
        message: format!("cannot read the parameter set: {err}"),
    })?;
    let mut p = Parser::new(path, &text);
    loop {
        match p.next()? {
            Event::Start(e) if local_name(&e) == "ParameterSet" => return parameters(&mut p, b"ParameterSet"),
            Event::Eof => return Err(p.error("no ssv:ParameterSet in the file")),
            _ => {}
        }
    }
}

impl SystemStructure {
    /// Reads a `SystemStructure.ssd`; component sources and `.ssv` files are resolved against
    /// its folder.
    pub fn read(path: &Path) -> Result<SystemStructure, SspError> {
        let text = std::fs::read_to_string(path).map_err(|err| SspError {
            file: path.to_owned(),
            line: 0,
            column: 0,
            message: format!("cannot read: {err}"),
        })?;
        SystemStructure::parse(path, &text)
    }

    /// Parses SSD text that was read from `path`.
    pub fn parse(path: &Path, text: &str) -> Result<SystemStructure, SspError> {
        let base = path.parent().unwrap_or(Path::new("."));
        let mut p = Parser::new(path, text);
        let mut structure: Option<SystemStructure> = None;
        let mut depth_in_system = 0usize;
        let mut component: Option<Component> = None;
        loop {
            let event = p.next()?;
            match event {
                Event::Start(ref e) | Event::Empty(ref e) => {
                    let empty = matches!(event, Event::Empty(_));
                    let name = local_name(e);
                    match name.as_str() {
                        "SystemStructureDescription" => {
                            let version = p.attribute(e, "version")?.unwrap_or_default();
                            if !version.starts_with("1.") {
                                return Err(p.error(format!("SSP version \"{version}\" is not supported (1.0 is)")));
                            }
                            structure = Some(SystemStructure {
                                name: p.required(e, "ssd:SystemStructureDescription", "name")?,
                                system_name: String::new(),
                                components: Vec::new(),
                                connections: Vec::new(),
                                default_experiment: None,
                            });
                        }
                        "System" => {
                            let s = structure.as_mut().ok_or_else(|| p.error("ssd:System outside ssd:SystemStructureDescription"))?;
                            if depth_in_system > 0 {
                                return Err(p.error("unsupported: a nested ssd:System (only flat systems of FMUs are supported)"));
                            }
                            s.system_name = p.required(e, "ssd:System", "name")?;
                            depth_in_system = 1;
                        }
                        "Component" => {
                            let source = p.required(e, "ssd:Component", "source")?;
                            if let Some(kind) = p.attribute(e, "type")? {
                                if kind != "application/x-fmu-sharedlibrary" {
                                    return Err(p.error(format!("component type \"{kind}\" is not supported (only FMUs)")));
                                }
                            }
                            let c = Component {
                                name: p.required(e, "ssd:Component", "name")?,
                                source: base.join(source),
                                connectors: Vec::new(),
                                parameters: Vec::new(),
                            };
                            if empty {
                                structure.as_mut().ok_or_else(|| p.error("ssd:Component outside a system"))?.components.push(c);
                            } else {
                                component = Some(c);
                            }
                        }
                        "Connector" => {
                            let connector = Connector {
                                name: p.required(e, "ssd:Connector", "name")?,
                                kind: p.required(e, "ssd:Connector", "kind")?,
                            };
                            match component.as_mut() {
                                Some(c) => c.connectors.push(connector),
                                None => return Err(p.error(format!(
                                    "unsupported: system-level connector \"{}\" (connect components directly)", connector.name))),
                            }
                        }
                        "ParameterBinding" => {
                            let c = component.as_mut().ok_or_else(|| p.error("unsupported: a parameter binding on the system (bind parameters on components)"))?;
                            if p.attribute(e, "prefix")?.is_some_and(|prefix| !prefix.is_empty()) {
                                return Err(p.error("unsupported: ssd:ParameterBinding prefix"));
                            }
                            if let Some(source) = p.attribute(e, "source")? {
                                if source.starts_with('#') {
                                    return Err(p.error("unsupported: a parameter binding source that refers into the document"));
                                }
                                c.parameters.extend(parameter_file(&base.join(source))?);
                                if !empty {
                                    p.skip(e)?;
                                }
                            } else if !empty {
                                let values = parameters(&mut p, b"ParameterBinding")?;
                                component.as_mut().expect("checked above").parameters.extend(values);
                            }
                        }
                        "ParameterMapping" | "SignalDictionaries" | "SignalDictionary" => {
                            return Err(p.error(format!("unsupported: ssd:{name}")));
                        }
                        "Connection" => {
                            let s = structure.as_mut().ok_or_else(|| p.error("ssd:Connection outside a system"))?;
                            let (start, end) = (p.attribute(e, "startElement")?, p.attribute(e, "endElement")?);
                            let (Some(start_element), Some(end_element)) = (start, end) else {
                                return Err(p.error("unsupported: a connection to a system-level connector (startElement and endElement are needed)"));
                            };
                            s.connections.push(Connection {
                                start_element,
                                start_connector: p.required(e, "ssd:Connection", "startConnector")?,
                                end_element,
                                end_connector: p.required(e, "ssd:Connection", "endConnector")?,
                            });
                            if !empty {
                                p.skip(e)?;
                            }
                        }
                        "DefaultExperiment" => {
                            let s = structure.as_mut().ok_or_else(|| p.error("ssd:DefaultExperiment outside ssd:SystemStructureDescription"))?;
                            s.default_experiment = Some(DefaultExperiment {
                                start_time: p.number(e, "ssd:DefaultExperiment", "startTime")?,
                                stop_time: p.number(e, "ssd:DefaultExperiment", "stopTime")?,
                            });
                            if !empty {
                                p.skip(e)?;
                            }
                        }
                        "Annotations" | "GeometryInformation" if !empty => p.skip(e)?,
                        _ => {}
                    }
                }
                Event::End(ref e) => match e.local_name().as_ref() {
                    b"Component" => {
                        let c = component.take().ok_or_else(|| p.error("unbalanced ssd:Component"))?;
                        structure.as_mut().ok_or_else(|| p.error("ssd:Component outside a system"))?.components.push(c);
                    }
                    b"System" => depth_in_system = 0,
                    _ => {}
                },
                Event::Eof => break,
                _ => {}
            }
        }
        let s = structure.ok_or_else(|| p.error("no ssd:SystemStructureDescription element"))?;
        if s.system_name.is_empty() {
            return Err(p.error("no ssd:System in the description"));
        }
        for (i, c) in s.components.iter().enumerate() {
            if s.components[..i].iter().any(|d| d.name == c.name) {
                return Err(p.error(format!("two components are named \"{}\"", c.name)));
            }
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" name="Test" version="1.0">
  <ssd:System name="Sys">
    <ssd:Elements>
      <ssd:Component name="a" source="resources/A.fmu" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>
          <ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="p">
                <ssv:Parameters>
                  <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
                  <ssv:Parameter name="n"><ssv:Integer value="3"/></ssv:Parameter>
                  <ssv:Parameter name="on"><ssv:Boolean value="true"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source="resources/B.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>
    </ssd:Connections>
    <ssd:Annotations><ssc:Annotation type="x"><anything/></ssc:Annotation></ssd:Annotations>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="2.5"/>
</ssd:SystemStructureDescription>"#;

    #[test]
    fn reads_components_connections_parameters_and_experiment() {
        let s = SystemStructure::parse(Path::new("/x/SystemStructure.ssd"), SSD).unwrap();
        assert_eq!((s.name.as_str(), s.system_name.as_str()), ("Test", "Sys"));
        assert_eq!(s.components.len(), 2);
        assert_eq!(s.components[0].source, PathBuf::from("/x/resources/A.fmu"));
        assert_eq!(s.components[0].connectors, vec![Connector { name: "y".into(), kind: "output".into() }]);
        assert_eq!(
            s.components[0].parameters,
            vec![
                Parameter { name: "k".into(), value: Value::Real(2.5) },
                Parameter { name: "n".into(), value: Value::Integer(3) },
                Parameter { name: "on".into(), value: Value::Boolean(true) },
            ]
        );
        assert_eq!(s.connections[0], Connection { start_element: "a".into(), start_connector: "y".into(), end_element: "b".into(), end_connector: "u".into() });
        assert_eq!(s.default_experiment, Some(DefaultExperiment { start_time: Some(0.0), stop_time: Some(2.5) }));
    }

    #[test]
    fn unsupported_and_broken_descriptions_are_refused_with_a_position() {
        let cases = [
            (SSD.replace("version=\"1.0\">", "version=\"2.0\">"), "4:", "SSP version \"2.0\""),
            (SSD.replace("<ssd:Elements>", "<ssd:Elements><ssd:System name=\"inner\"/>"), "", "nested ssd:System"),
            (SSD.replace("startElement=\"a\" ", ""), "", "system-level connector"),
            (SSD.replace("<ssv:Real value=\"2.5\"/>", "<ssv:Real value=\"x\"/>"), "", "parameter \"k\": Real value \"x\""),
            (SSD.replace("name=\"b\"", "name=\"a\""), "", "two components are named \"a\""),
            (SSD.replace("stopTime=\"2.5\"", "stopTime=\"soon\""), "", "stopTime=\"soon\""),
            (SSD.replace("</ssd:System>", ""), "", "malformed XML"),
            (SSD.replace("source=\"resources/B.fmu\"", ""), "", "ssd:Component has no source attribute"),
        ];
        for (text, prefix, expected) in cases {
            let err = SystemStructure::parse(Path::new("s.ssd"), &text).unwrap_err();
            let shown = err.to_string();
            assert!(shown.starts_with(&format!("s.ssd:{prefix}")), "{shown}");
            assert!(shown.contains(expected), "{shown}");
            assert!(err.line >= 1, "{shown}");
        }
    }
}
