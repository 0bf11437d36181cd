//! The parts of reading and writing that serde cannot express: keeping the
//! inner XML of annotation `Tool` elements verbatim, and checking the
//! document before and after serde sees it.
//!
//! Reading: [`prepare`] scans the document once with quick-xml's reader. It
//! reports malformed XML with its position, checks the root element and
//! `fmiVersion`, and replaces the inner XML of every
//! `VendorAnnotations/Tool` and `Annotations/Tool` by the same text escaped
//! as character data (whitespace included, as character references), so
//! that serde reads it back as the exact original string into
//! [`Tool::content`](crate::Tool).
//!
//! Writing: serde writes a unique placeholder token as each tool's text;
//! [`finish`] then makes attribute values safe (line breaks and tabs as
//! character references, unrepresentable characters refused) and puts the
//! raw content in place of the tokens. [`check_fragment`] makes sure raw
//! content is well-formed before it is spliced in.

use quick_xml::events::Event;
use quick_xml::Reader;

use crate::error::{line_column, Error};

/// A document rewritten for serde, with a map back to original offsets.
pub(super) struct Prepared {
    pub text: String,
    /// (start, end) in the original, and length of the replacement.
    replacements: Vec<(usize, usize, usize)>,
}

impl Prepared {
    /// The offset in the original document of an offset in `self.text`.
    pub fn original_offset(&self, prepared: usize) -> usize {
        let mut shift: isize = 0; // original - prepared, before the current point
        for &(start, end, new_len) in &self.replacements {
            let prepared_start = (start as isize - shift) as usize;
            if prepared < prepared_start {
                break;
            }
            if prepared < prepared_start + new_len {
                return start;
            }
            shift += (end - start) as isize - new_len as isize;
        }
        (prepared as isize + shift) as usize
    }
}

fn syntax_error(xml: &str, offset: u64, message: impl Into<String>) -> Error {
    let (line, column) = line_column(xml, offset as usize);
    Error::Syntax {
        line,
        column,
        message: message.into(),
    }
}

/// Checks the document and escapes the raw annotation content (see the
/// module documentation).
pub(super) fn prepare(xml: &str) -> Result<Prepared, Error> {
    let mut reader = Reader::from_str(xml);
    let mut stack: Vec<String> = Vec::new();
    let mut seen_root = false;
    let mut out = String::with_capacity(xml.len());
    let mut copied_up_to = 0;
    let mut replacements = Vec::new();

    loop {
        let event = reader
            .read_event()
            .map_err(|e| syntax_error(xml, reader.error_position(), e.to_string()))?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
                if !seen_root {
                    seen_root = true;
                    check_root(&name, e)?;
                }
                let is_empty = matches!(event, Event::Empty(_));
                let in_annotations = matches!(
                    stack.last().map(String::as_str),
                    Some("VendorAnnotations" | "Annotations")
                );
                if name == "Tool" && in_annotations && !is_empty {
                    let span = reader
                        .read_to_end(e.name())
                        .map_err(|err| syntax_error(xml, reader.error_position(), err.to_string()))?;
                    let (start, end) = (span.start as usize, span.end as usize);
                    let escaped = escape_as_text(&xml[start..end]);
                    out.push_str(&xml[copied_up_to..start]);
                    out.push_str(&escaped);
                    copied_up_to = end;
                    replacements.push((start, end, escaped.len()));
                } else if !is_empty {
                    stack.push(name);
                }
            }
            Event::End(_) => {
                stack.pop();
            }
            Event::Eof => {
                if let Some(open) = stack.last() {
                    return Err(syntax_error(
                        xml,
                        xml.len() as u64,
                        format!("the document ends before <{open}> is closed"),
                    ));
                }
                if !seen_root {
                    return Err(syntax_error(xml, 0, "the document has no root element"));
                }
                break;
            }
            _ => {}
        }
    }
    out.push_str(&xml[copied_up_to..]);
    Ok(Prepared {
        text: out,
        replacements,
    })
}

fn check_root(name: &str, start: &quick_xml::events::BytesStart) -> Result<(), Error> {
    if name != "fmiModelDescription" {
        return Err(Error::NotAModelDescription {
            found: name.to_owned(),
        });
    }
    for attribute in start.attributes().flatten() {
        if attribute.key.as_ref() == b"fmiVersion" {
            let version = attribute
                .unescape_value()
                .map(|v| v.trim().to_owned())
                .unwrap_or_default();
            if !version.starts_with("2.") {
                return Err(Error::UnsupportedVersion(version));
            }
        }
    }
    Ok(())
}

/// Escapes text so that an XML reader that trims whitespace still gives it
/// back unchanged.
fn escape_as_text(raw: &str) -> String {
    let mut out = String::with_capacity(raw.len() + raw.len() / 4);
    for c in raw.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            ' ' => out.push_str("&#32;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
    out
}

/// Checks that a tool's raw content is a well-formed XML fragment.
pub(super) fn check_fragment(tool: &str, content: &str) -> Result<(), Error> {
    let invalid = |message: String| Error::InvalidAnnotation {
        tool: tool.to_owned(),
        message,
    };
    let wrapped = format!("<fragment>{content}</fragment>");
    let mut reader = Reader::from_str(&wrapped);
    let mut depth = 0usize;
    loop {
        match reader.read_event() {
            Err(e) => return Err(invalid(e.to_string())),
            Ok(Event::Start(_)) => depth += 1,
            Ok(Event::End(_)) => {
                depth -= 1;
                if depth == 0 && reader.buffer_position() as usize != wrapped.len() {
                    return Err(invalid("it closes an element it did not open".to_owned()));
                }
            }
            Ok(Event::Text(t)) => {
                t.unescape().map_err(|e| invalid(e.to_string()))?;
            }
            Ok(Event::Decl(_) | Event::DocType(_)) => {
                return Err(invalid("it contains an XML declaration or DOCTYPE".to_owned()));
            }
            Ok(Event::Eof) => {
                return if depth == 0 {
                    Ok(())
                } else {
                    Err(invalid("an element is not closed".to_owned()))
                };
            }
            Ok(_) => {}
        }
    }
}

/// A set of placeholder tokens that do not occur in the serialized text
/// other than where serde put them.
pub(super) struct Placeholders {
    prefix: String,
}

impl Placeholders {
    pub fn new(nonce: u32) -> Self {
        Placeholders {
            prefix: format!("modeldesc-raw-{nonce:x}-"),
        }
    }

    pub fn token(&self, i: usize) -> String {
        format!("{}{i}-", self.prefix)
    }

    /// Whether `serialized` holds the prefix exactly `count` times.
    pub fn unambiguous_in(&self, serialized: &str, count: usize) -> bool {
        serialized.matches(self.prefix.as_str()).count() == count
    }
}

/// Turns serde's output into the final document: escapes line breaks and
/// tabs inside attribute values, refuses characters XML cannot hold, and
/// replaces each placeholder by its raw content.
pub(super) fn finish(
    serialized: &str,
    placeholders: &Placeholders,
    contents: &[String],
) -> Result<String, Error> {
    let mut out = String::with_capacity(serialized.len() + 64);
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut in_tag = false;
    let mut in_value = false;
    let mut element = String::new();
    let mut reading_name = false;
    for c in serialized.chars() {
        let code = c as u32;
        if (code < 0x20 && !matches!(c, '\t' | '\n' | '\r')) || code == 0xFFFE || code == 0xFFFF {
            return Err(Error::UnrepresentableCharacter {
                element: element.clone(),
                code,
            });
        }
        if in_tag && !in_value && reading_name {
            if c.is_whitespace() || c == '>' || c == '/' {
                reading_name = false;
            } else {
                element.push(c);
            }
        }
        match c {
            '<' if !in_tag => {
                in_tag = true;
                reading_name = true;
                element.clear();
            }
            '"' if in_tag => in_value = !in_value,
            '>' if in_tag && !in_value => in_tag = false,
            '\n' if in_value => {
                out.push_str("&#10;");
                continue;
            }
            '\r' if in_value => {
                out.push_str("&#13;");
                continue;
            }
            '\t' if in_value => {
                out.push_str("&#9;");
                continue;
            }
            _ => {}
        }
        out.push(c);
    }
    // Replace in reverse so that token 1 is never confused with a prefix of 10.
    for (i, content) in contents.iter().enumerate().rev() {
        let token = placeholders.token(i);
        if let Some(at) = out.find(&token) {
            out.replace_range(at..at + token.len(), content);
        }
    }
    out.push('\n');
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_tool_content_is_escaped_and_mapped_back() {
        let xml = "<fmiModelDescription fmiVersion=\"2.0\"><VendorAnnotations>\
                   <Tool name=\"t\"> <a x='1'>&amp;</a> </Tool></VendorAnnotations>\
                   <ModelVariables/></fmiModelDescription>";
        let prepared = prepare(xml).unwrap();
        assert!(prepared.text.contains("&#32;&lt;a&#32;x='1'&gt;&amp;amp;&lt;/a&gt;&#32;"));
        let after_prepared = prepared.text.find("</Tool>").unwrap();
        let after_original = xml.find("</Tool>").unwrap();
        assert_eq!(prepared.original_offset(after_prepared), after_original);
        assert_eq!(prepared.original_offset(5), 5);
    }

    #[test]
    fn fragments_must_be_well_formed() {
        assert!(check_fragment("t", "").is_ok());
        assert!(check_fragment("t", " text <a b=\"1\"><c/></a><!-- x --> ").is_ok());
        assert!(check_fragment("t", "<a>").is_err());
        assert!(check_fragment("t", "</fragment><b>").is_err());
        assert!(check_fragment("t", "a < b").is_err());
        assert!(check_fragment("t", "a &nbsp; b").is_err());
    }

    #[test]
    fn finish_escapes_attribute_whitespace_only() {
        let p = Placeholders::new(0);
        let serialized = format!("<a b=\"x\ny\">\n  <c>{}</c>\n</a>", p.token(0));
        let done = finish(&serialized, &p, &["<raw>\n</raw>".to_owned()]).unwrap();
        assert!(done.contains("b=\"x&#10;y\""));
        assert!(done.contains("<c><raw>\n</raw></c>\n</a>"));
        let bad = finish("<a b=\"\u{1}\"/>", &p, &[]).unwrap_err();
        assert!(matches!(bad, Error::UnrepresentableCharacter { ref element, code: 1 } if element == "a"));
    }
}
