//! Serde adapters for the textual formats of FMI attribute values.
//!
//! The data types keep plain Rust values (`f64`, `bool`, `Vec<usize>`); this
//! module owns how those look inside an XML attribute:
//!
//! * floating point numbers are written with Rust's shortest round-trip
//!   formatting (scientific notation for very large or small magnitudes) and
//!   read with surrounding whitespace ignored, accepting the `xs:double`
//!   spellings `INF`, `-INF` and `NaN`;
//! * booleans are written as `true`/`false` and read from `true`, `false`,
//!   `1` or `0` (the `xs:boolean` literals);
//! * integers are written with `Display` and read trimmed;
//! * index and dependency-kind lists are space separated, and an empty
//!   attribute stays distinguishable from an absent one.
//!
//! Each adapter is a module with `serialize`/`deserialize` for use with
//! `#[serde(with = "...")]`. The `opt_*` variants are meant for fields that
//! also carry `default` and `skip_serializing_if = "Option::is_none"`.

use std::borrow::Cow;
use std::fmt::Display;
use std::str::FromStr;

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serializer};

/// Formats a float so that parsing the text gives back exactly the same value.
///
/// Uses the shortest digit string that round-trips; magnitudes below 1e-5 or
/// from 1e16 upwards use scientific notation (`1e-7`, `2.5e300`). Non-finite
/// values use the `xs:double` spellings `INF`, `-INF` and `NaN`.
pub fn format_f64(value: f64) -> String {
    if value.is_nan() {
        "NaN".to_owned()
    } else if value.is_infinite() {
        if value > 0.0 { "INF" } else { "-INF" }.to_owned()
    } else {
        let magnitude = value.abs();
        if magnitude != 0.0 && !(1e-5..1e16).contains(&magnitude) {
            format!("{value:e}")
        } else {
            format!("{value}")
        }
    }
}

/// Parses an `xs:double` literal, ignoring surrounding whitespace.
pub fn parse_f64(text: &str) -> Result<f64, String> {
    let text = text.trim();
    match text {
        "INF" | "+INF" => Ok(f64::INFINITY),
        "-INF" => Ok(f64::NEG_INFINITY),
        "NaN" => Ok(f64::NAN),
        _ => text
            .parse::<f64>()
            .map_err(|_| format!("\"{text}\" is not a floating point number")),
    }
}

/// Parses an `xs:boolean` literal, ignoring surrounding whitespace.
pub fn parse_bool(text: &str) -> Result<bool, String> {
    match text.trim() {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        other => Err(format!(
            "\"{other}\" is not a boolean (expected true, false, 1 or 0)"
        )),
    }
}

fn text<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Cow<'de, str>, D::Error> {
    Cow::<'de, str>::deserialize(deserializer)
}

fn parse_number<T, E>(text: &str) -> Result<T, E>
where
    T: FromStr,
    E: serde::de::Error,
{
    let trimmed = text.trim();
    trimmed
        .parse()
        .map_err(|_| E::custom(format!("\"{trimmed}\" is not a valid integer here")))
}

/// Optional `xs:double` attribute.
pub mod opt_f64 {
    use super::*;

    pub fn serialize<S: Serializer>(value: &Option<f64>, serializer: S) -> Result<S::Ok, S::Error> {
        match value {
            Some(v) => serializer.serialize_str(&format_f64(*v)),
            None => serializer.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<f64>, D::Error> {
        let text = text(deserializer)?;
        parse_f64(&text).map(Some).map_err(D::Error::custom)
    }
}

/// Optional `xs:boolean` attribute.
pub mod opt_bool {
    use super::*;

    pub fn serialize<S: Serializer>(value: &Option<bool>, serializer: S) -> Result<S::Ok, S::Error> {
        match value {
            Some(v) => serializer.serialize_str(if *v { "true" } else { "false" }),
            None => serializer.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<bool>, D::Error> {
        let text = text(deserializer)?;
        parse_bool(&text).map(Some).map_err(D::Error::custom)
    }
}

/// Required integer attribute.
pub mod num {
    use super::*;

    pub fn serialize<T: Display, S: Serializer>(value: &T, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(value)
    }

    pub fn deserialize<'de, T: FromStr, D: Deserializer<'de>>(deserializer: D) -> Result<T, D::Error> {
        let text = text(deserializer)?;
        parse_number(&text)
    }
}

/// Optional integer attribute.
pub mod opt_num {
    use super::*;

    pub fn serialize<T: Display, S: Serializer>(
        value: &Option<T>,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        match value {
            Some(v) => serializer.collect_str(v),
            None => serializer.serialize_none(),
        }
    }

    pub fn deserialize<'de, T: FromStr, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Option<T>, D::Error> {
        let text = text(deserializer)?;
        parse_number(&text).map(Some)
    }
}

/// Optional space-separated list attribute (`dependencies`,
/// `dependenciesKind`). An empty attribute reads as `Some(vec![])`.
pub mod opt_list {
    use super::*;

    pub fn serialize<T: Display, S: Serializer>(
        value: &Option<Vec<T>>,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        match value {
            Some(items) => {
                let joined = items
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(" ");
                serializer.serialize_str(&joined)
            }
            None => serializer.serialize_none(),
        }
    }

    pub fn deserialize<'de, T, D>(deserializer: D) -> Result<Option<Vec<T>>, D::Error>
    where
        T: FromStr,
        T::Err: Display,
        D: Deserializer<'de>,
    {
        let text = text(deserializer)?;
        text.split_whitespace()
            .map(|item| {
                item.parse::<T>()
                    .map_err(|e| D::Error::custom(format!("list item \"{item}\": {e}")))
            })
            .collect::<Result<Vec<T>, D::Error>>()
            .map(Some)
    }
}

/// Declares a module that (de)serialises a `Vec<T>` as a wrapper element
/// holding one child element per item, e.g. `<UnitDefinitions><Unit/>...`.
/// The wrapper's own name comes from the field's `rename`.
macro_rules! wrapped_list {
    ($(#[$meta:meta])* $module:ident, $item:ty, $child:literal) => {
        $(#[$meta])*
        pub mod $module {
            use serde::{Deserialize, Deserializer, Serialize, Serializer};

            #[derive(Serialize)]
            struct Out<'a> {
                #[serde(rename = $child)]
                items: &'a [$item],
            }

            #[derive(Deserialize)]
            struct In {
                #[serde(rename = $child, default)]
                items: Vec<$item>,
            }

            pub fn serialize<S: Serializer>(items: &[$item], serializer: S) -> Result<S::Ok, S::Error> {
                Out { items }.serialize(serializer)
            }

            pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec<$item>, D::Error> {
                Ok(In::deserialize(deserializer)?.items)
            }
        }
    };
}
pub(crate) use wrapped_list;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_round_trip_and_stay_readable() {
        for v in [0.0, -0.0, 1.0, 0.1, 2.0 / 3.0, 1e-7, 1e300, -5e-324, f64::MAX, 123456.789] {
            let text = format_f64(v);
            assert_eq!(parse_f64(&text).unwrap().to_bits(), v.to_bits(), "{text}");
        }
        assert_eq!(format_f64(1.0), "1");
        assert_eq!(format_f64(0.001), "0.001");
        assert_eq!(format_f64(1e-7), "1e-7");
        assert_eq!(format_f64(f64::INFINITY), "INF");
        assert!(parse_f64(" NaN ").unwrap().is_nan());
        assert_eq!(parse_f64(" 1.0E+05 ").unwrap(), 1e5);
        assert!(parse_f64("one").is_err());
    }

    #[test]
    fn booleans_accept_xsd_literals() {
        assert_eq!(parse_bool("true"), Ok(true));
        assert_eq!(parse_bool(" 1 "), Ok(true));
        assert_eq!(parse_bool("false"), Ok(false));
        assert_eq!(parse_bool("0"), Ok(false));
        assert!(parse_bool("yes").is_err());
    }
}
