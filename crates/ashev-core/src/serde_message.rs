//! serde's failure messages, read by kind, and worded in terms of the YAML the user wrote.
//!
//! serde_yaml 0.9's error exposes its text and its location, nothing of its kind: every
//! `serde::de::Error` constructor (`unknown_field`, `missing_field`, `invalid_type`, `unknown_variant`,
//! ...) is serde's default, which words the failure in English and hands it to `custom`, and
//! serde_path_to_error adds the path, not a kind. [`SerdeMessage::read`] (with [`split_path`] and
//! [`strip_location`]) is therefore the one place that reads serde's wording: serde 1's `de::Error`
//! defaults, and serde_yaml's leading `path: ` and trailing ` at line L column C`. The loader branches
//! on the kind it returns, and [`plain`] words each kind for the user. The tests below pin every form
//! read, so a serde release that words one differently fails here.

/// What serde says it expected, by kind.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Expected {
    /// A mapping (serde: `struct RawRoadSpec`, `a map`).
    Mapping,
    /// One of a list of names that serde does not give (`a Value::Tagged enum`, `enum Side`).
    Name,
    /// A number (`f64`, `f32`).
    Number,
    /// A non-negative integer (`u8` ... `usize`).
    NonNegativeInteger,
    /// An integer (`i8` ... `isize`).
    Integer,
    /// Anything else, in serde's words, which already read as YAML (`a string`, `` `a` or `b` ``).
    Words,
}

impl Expected {
    /// What serde's `expected ...` (a Rust type, or words) is.
    fn read(expected: &str) -> Self {
        if expected.starts_with("struct ") || expected == "a map" {
            Expected::Mapping
        } else if expected.contains("Value::Tagged") || expected.starts_with("enum ") {
            Expected::Name
        } else if expected == "f64" || expected == "f32" {
            Expected::Number
        } else if ["u8", "u16", "u32", "u64", "usize"].contains(&expected) {
            Expected::NonNegativeInteger
        } else if ["i8", "i16", "i32", "i64", "isize"].contains(&expected) {
            Expected::Integer
        } else {
            Expected::Words
        }
    }

    /// The expectation in the YAML's terms; `None` for [`Expected::Words`] (serde's words stand).
    pub(crate) fn in_yaml(&self) -> Option<&'static str> {
        match self {
            Expected::Mapping => Some("a mapping (key: value)"),
            Expected::Name => Some(NAMES_WITHHELD),
            Expected::Number => Some("a number"),
            Expected::NonNegativeInteger => Some("a non-negative integer"),
            Expected::Integer => Some("an integer"),
            Expected::Words => None,
        }
    }
}

/// How [`plain`] words [`Expected::Name`].
pub(crate) const NAMES_WITHHELD: &str = "one of the allowed names";

/// A serde failure's message (without serde_yaml's path and location), by kind.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum SerdeMessage {
    /// `` unknown field `key`, expected ... ``: `key` is the field to point at.
    UnknownField { key: String },
    /// `` missing field `key` ``: `key` is the field to point at.
    MissingField { key: String },
    /// `` unknown variant `name`, expected ... ``: `names` is serde's list of the allowed names
    /// (`` `a` or `b` ``, `` one of `a`, `b`, `c` ``).
    UnknownVariant { names: String },
    /// `` invalid type: integer `digits` as u128, ... ``: an integer too large for any integer type.
    IntegerOutOfRange { digits: String },
    /// `invalid type: string "text", expected ...`.
    StringFor { text: String, expected: Expected },
    /// `head, expected ...`, any other failure that says what was expected.
    Expected { head: String, expected: Expected },
    /// Anything else (serde's words stand).
    Other,
}

impl SerdeMessage {
    /// The kind of serde's message `msg` (without serde_yaml's path and location: see [`split_path`]
    /// and [`strip_location`]).
    pub(crate) fn read(msg: &str) -> Self {
        let key = |rest: &str| rest.split_once('`').map(|(k, _)| k.to_string());
        if let Some(key) = msg.strip_prefix("unknown field `").and_then(key) {
            return SerdeMessage::UnknownField { key };
        }
        if let Some(key) = msg.strip_prefix("missing field `").and_then(key) {
            return SerdeMessage::MissingField { key };
        }
        if let Some((_, names)) = msg
            .strip_prefix("unknown variant `")
            .and_then(|rest| rest.split_once("`, expected "))
        {
            return SerdeMessage::UnknownVariant {
                names: names.to_string(),
            };
        }
        if let Some((digits, _)) = msg
            .strip_prefix("invalid type: integer `")
            .and_then(|rest| rest.split_once("` as u128"))
        {
            return SerdeMessage::IntegerOutOfRange {
                digits: digits.to_string(),
            };
        }
        if let Some((text, expected)) = msg
            .strip_prefix("invalid type: string \"")
            .and_then(|rest| rest.split_once("\", expected "))
        {
            return SerdeMessage::StringFor {
                text: text.to_string(),
                expected: Expected::read(expected),
            };
        }
        match msg.rsplit_once(", expected ") {
            Some((head, expected)) => SerdeMessage::Expected {
                head: head.to_string(),
                expected: Expected::read(expected),
            },
            None => SerdeMessage::Other,
        }
    }

    /// `true` if serde expected one of a list of names without giving the list ([`plain`] then says
    /// "expected one of the allowed names").
    pub(crate) fn names_withheld(&self) -> bool {
        match self {
            SerdeMessage::Expected { expected, .. } => *expected == Expected::Name,
            SerdeMessage::StringFor { text, expected } => {
                *expected == Expected::Name && !is_infinite_number(text)
            }
            SerdeMessage::UnknownField { .. }
            | SerdeMessage::MissingField { .. }
            | SerdeMessage::UnknownVariant { .. }
            | SerdeMessage::IntegerOutOfRange { .. }
            | SerdeMessage::Other => false,
        }
    }
}

/// A number beyond the largest f64, which YAML reads as text (`1e400`).
fn is_infinite_number(text: &str) -> bool {
    text.parse::<f64>().is_ok_and(f64::is_infinite)
}

/// serde_yaml's leading node path (`simulation.dt_s: invalid type: ...`) split off the message:
/// `(Some(path), rest)`, or `(None, msg)` without one.
pub(crate) fn split_path(msg: &str) -> (Option<&str>, &str) {
    match msg.split_once(": ") {
        Some((path, rest))
            if !path.is_empty()
                && path
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_.[]".contains(c)) =>
        {
            (Some(path), rest)
        }
        _ => (None, msg),
    }
}

/// serde_yaml appends " at line L column C" of the value it was reading; ours is better placed.
pub(crate) fn strip_location(msg: &str) -> String {
    match msg.find(" at line ") {
        Some(p) => msg[..p].to_string(),
        None => msg.to_string(),
    }
}

/// serde's wording (without its location) without the Rust internals it leaks (type names, `u128`,
/// `Value::Tagged`), in terms of the YAML the user wrote.
pub(crate) fn plain(msg: &str) -> String {
    match split_path(msg) {
        (Some(path), rest) => format!("{path}: {}", plain_message(rest)),
        (None, msg) => plain_message(msg),
    }
}

fn plain_message(msg: &str) -> String {
    match SerdeMessage::read(msg) {
        SerdeMessage::IntegerOutOfRange { digits } => {
            format!("the integer {digits} is out of range (integers up to 2^64 - 1 are read)")
        }
        SerdeMessage::StringFor { text, .. } if is_infinite_number(&text) => format!(
            "the number {text} is out of range (a number must be at most 1.8e308 in magnitude)"
        ),
        SerdeMessage::StringFor { text, expected } => match expected.in_yaml() {
            Some(what) => format!("invalid type: string \"{text}\", expected {what}"),
            None => msg.to_string(),
        },
        SerdeMessage::Expected { head, expected } => match expected.in_yaml() {
            Some(what) => format!("{head}, expected {what}"),
            None => msg.to_string(),
        },
        SerdeMessage::UnknownField { .. }
        | SerdeMessage::MissingField { .. }
        | SerdeMessage::UnknownVariant { .. }
        | SerdeMessage::Other => msg.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Doc {
        n: f64,
        #[serde(default)]
        k: Option<u32>,
        #[serde(default)]
        side: Option<Side>,
        #[serde(default)]
        inner: Option<Inner>,
    }

    #[derive(Debug, Deserialize)]
    #[serde(rename_all = "snake_case")]
    enum Side {
        Left,
        Right,
    }

    #[derive(Debug, Deserialize)]
    #[allow(dead_code)]
    struct Inner {
        x: f64,
    }

    /// serde's own message (through a `serde_yaml::Value`, as the loader reads) for `yaml`.
    fn serde_says(yaml: &str) -> String {
        let v: serde_yaml::Value = serde_yaml::from_str(yaml).unwrap();
        let e = serde_path_to_error::deserialize::<_, Doc>(v).unwrap_err();
        strip_location(&e.into_inner().to_string())
    }

    /// serde_yaml's own message for text it cannot read as a YAML value (with the node's path in front).
    fn yaml_says(yaml: &str) -> String {
        let e = serde_yaml::from_str::<serde_yaml::Value>(yaml).unwrap_err();
        strip_location(&e.to_string())
    }

    #[test]
    fn every_form_of_serdes_wording_that_is_read_is_read_as_its_kind() {
        assert_eq!(
            SerdeMessage::read(&serde_says("n: 1\nq: 2\n")),
            SerdeMessage::UnknownField { key: "q".into() }
        );
        assert_eq!(
            SerdeMessage::read(&serde_says("k: 2\n")),
            SerdeMessage::MissingField { key: "n".into() }
        );
        assert_eq!(
            SerdeMessage::read(&serde_says("n: 1\nside: up\n")),
            SerdeMessage::UnknownVariant {
                names: "`left` or `right`".into()
            }
        );
        assert_eq!(
            SerdeMessage::read(split_path(&yaml_says("k: 99999999999999999999999999999\n")).1),
            SerdeMessage::IntegerOutOfRange {
                digits: "99999999999999999999999999999".into()
            }
        );
        assert_eq!(
            SerdeMessage::read(&serde_says("n: 1e400\n")),
            SerdeMessage::StringFor {
                text: "1e400".into(),
                expected: Expected::Number
            }
        );
        assert_eq!(
            SerdeMessage::read(&serde_says("n: 1\ninner: 3\n")),
            SerdeMessage::Expected {
                head: "invalid type: integer `3`".into(),
                expected: Expected::Mapping
            }
        );
        let m = SerdeMessage::read(&serde_says("n: 1\nside: 3\n"));
        assert!(m.names_withheld(), "{m:?}");
        assert_eq!(
            SerdeMessage::read("something else entirely"),
            SerdeMessage::Other
        );
    }

    #[test]
    fn plain_words_each_kind_in_yaml_terms() {
        assert_eq!(
            plain(&serde_says("n: 1e400\n")),
            "the number 1e400 is out of range (a number must be at most 1.8e308 in magnitude)"
        );
        assert_eq!(
            plain(&serde_says("n: abc\n")),
            "invalid type: string \"abc\", expected a number"
        );
        assert_eq!(
            plain(&serde_says("n: 1\nk: -1\n")),
            "invalid value: integer `-1`, expected a non-negative integer"
        );
        assert_eq!(
            plain(&serde_says("n: 1\ninner: 3\n")),
            "invalid type: integer `3`, expected a mapping (key: value)"
        );
        assert_eq!(
            plain(&serde_says("n: 1\nside: 3\n")),
            format!("invalid type: integer `3`, expected {NAMES_WITHHELD}")
        );
        assert_eq!(
            plain(&yaml_says("k: 99999999999999999999999999999\n")),
            "k: the integer 99999999999999999999999999999 is out of range (integers up to 2^64 - 1 are read)"
        );
        // serde_yaml's leading path stays; the rest is worded as above.
        assert_eq!(
            plain("a.b[0]: invalid type: string \"x\", expected f64"),
            "a.b[0]: invalid type: string \"x\", expected a number"
        );
        let unknown = serde_says("n: 1\nq: 2\n");
        assert_eq!(plain(&unknown), unknown);
    }

    #[test]
    fn the_location_serde_yaml_appends_is_stripped() {
        assert_eq!(strip_location("bad thing at line 3 column 7"), "bad thing");
        assert_eq!(strip_location("no location"), "no location");
    }
}
