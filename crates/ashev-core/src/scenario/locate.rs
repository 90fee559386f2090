//! Find the line and column of a field in a YAML document, for error messages about values that were
//! checked after deserialisation.
//!
//! serde_yaml 0.9 keeps no spans, but an error raised by a visitor while serde_yaml is deserialising a
//! node gets that node's start position attached. [`locate`] therefore re-reads the document with a
//! [`DeserializeSeed`] that walks mappings by key and sequences by index along the field path and, on
//! reaching the target, raises a private sentinel error whose [`serde_yaml::Error::location`] is the
//! answer:
//!
//! * the target is a mapping key (`vehicle.sprung_mass_kg`): the sentinel is raised while the *key*
//!   scalar is being deserialised, so the position is that of the **key** (its first character; for a
//!   quoted key, the opening quote);
//! * the target is a sequence element (`variants[2]`): the sentinel is raised as the element starts, so
//!   the position is that of the **element's first node** (for a block sequence item `- name: x`, the
//!   `name` after the dash; for a scalar item, the scalar).
//!
//! (For comparison: an ordinary serde_yaml type error, e.g. a string where a number is expected, is
//! reported at the position of the offending *value*.)

use super::path::{FieldPath, Segment};
use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::fmt;

/// The message of the error that signals "found"; contains a NUL so no YAML text can produce it.
const SENTINEL: &str = "\u{0}ashev-locate";

/// 1-based (line, column) of `field_path` in `yaml_text`, or of its deepest existing parent; None if
/// nothing on the path exists or the text is not YAML.
///
/// `field_path` is dotted keys with `[index]` for sequence elements, e.g. `vehicle.sprung_mass_kg`,
/// `variants[2].road.bumps.height_m`, `variants[1].name`. For a key the position is that of the key
/// (its first character, the opening quote of a quoted key); for an index, that of the element's first
/// node. A path whose tail is absent from the document (the field took its default) is located at its
/// deepest existing prefix. Keys are compared with their YAML scalar text, so a plain key `1` matches
/// path segment `1`; complex (non-scalar) keys are not supported (the result is then None).
///
/// Columns count characters, not bytes (libyaml's marks). A path through an alias (`*name`) is located
/// inside the anchored node. Text that fails to parse anywhere, or holds more than one document, gives
/// None, as does a malformed path (`a..b`, `a[x]`).
pub fn locate(yaml_text: &str, field_path: &str) -> Option<(usize, usize)> {
    locate_path(yaml_text, &FieldPath::parse(field_path).ok()?)
}

/// As [`locate`], for a parsed path (which may also start at an index of a document that is a
/// sequence); None for the root.
pub fn locate_path(yaml_text: &str, path: &FieldPath) -> Option<(usize, usize)> {
    let segs = path.segments();
    if segs.is_empty() {
        return None;
    }
    // serde_yaml runs the visitor before it reports a parse error later in the document (and before it
    // rejects a second document), so check the whole text first.
    serde_yaml::from_str::<IgnoredAny>(yaml_text).ok()?;
    (1..=segs.len())
        .rev()
        .find_map(|n| locate_exact(yaml_text, &segs[..n]))
}

/// Position of exactly `path` (non-empty), or None if it is absent or the text is not YAML.
fn locate_exact(yaml_text: &str, path: &[Segment]) -> Option<(usize, usize)> {
    let de = serde_yaml::Deserializer::from_str(yaml_text);
    match (Nav { path }).deserialize(de) {
        Ok(()) => None,
        Err(e) if e.to_string().contains(SENTINEL) => e.location().map(|l| (l.line(), l.column())),
        Err(_) => None,
    }
}

/// Walks the node it is given along `path` (non-empty); returns the sentinel error when the last
/// segment is reached and `Ok(())` when the path does not exist below this node.
struct Nav<'p> {
    path: &'p [Segment],
}

impl<'de> DeserializeSeed<'de> for Nav<'_> {
    type Value = ();

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

/// Deserialises a mapping key and reports whether it equals the wanted key; if it does and `last`, raises
/// the sentinel instead (so the position is the key's).
struct KeySeed<'a> {
    want: &'a str,
    last: bool,
}

impl<'de> DeserializeSeed<'de> for KeySeed<'_> {
    type Value = bool;

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<bool, D::Error> {
        d.deserialize_str(self)
    }
}

impl<'de> Visitor<'de> for KeySeed<'_> {
    type Value = bool;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a scalar mapping key")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<bool, E> {
        if v != self.want {
            Ok(false)
        } else if self.last {
            Err(E::custom(SENTINEL))
        } else {
            Ok(true)
        }
    }
}

/// Raises the sentinel as soon as the node starts (used for a sequence element as the target).
struct Here;

impl<'de> DeserializeSeed<'de> for Here {
    type Value = ();

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Here {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any node")
    }

    fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_i128<E: de::Error>(self, _: i128) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_u128<E: de::Error>(self, _: u128) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_bytes<E: de::Error>(self, _: &[u8]) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_unit<E: de::Error>(self) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_none<E: de::Error>(self) -> Result<(), E> {
        Err(E::custom(SENTINEL))
    }
    fn visit_some<D: de::Deserializer<'de>>(self, _: D) -> Result<(), D::Error> {
        Err(de::Error::custom(SENTINEL))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(de::Error::custom(SENTINEL))
    }
    fn visit_map<A: MapAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(de::Error::custom(SENTINEL))
    }
    fn visit_enum<A: de::EnumAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(de::Error::custom(SENTINEL))
    }
}

impl<'de> Visitor<'de> for Nav<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any YAML node")
    }

    // Scalars: the path goes deeper than the document; not found here.
    fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_i128<E: de::Error>(self, _: i128) -> Result<(), E> {
        Ok(())
    }
    fn visit_u128<E: de::Error>(self, _: u128) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_bytes<E: de::Error>(self, _: &[u8]) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E: de::Error>(self) -> Result<(), E> {
        Ok(())
    }
    fn visit_none<E: de::Error>(self) -> Result<(), E> {
        Ok(())
    }
    fn visit_some<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        self.deserialize(d)
    }
    // A tagged node (`!tag value`): look inside the value.
    fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<(), A::Error> {
        let (IgnoredAny, variant) = data.variant()?;
        de::VariantAccess::newtype_variant_seed(variant, self)
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let (first, rest) = (&self.path[0], &self.path[1..]);
        match first {
            Segment::Key(want) => {
                let mut found = false;
                while let Some(matched) = map.next_key_seed(KeySeed {
                    want: want.as_str(),
                    last: rest.is_empty(),
                })? {
                    if matched && !found {
                        found = true;
                        map.next_value_seed(Nav { path: rest })?;
                    } else {
                        map.next_value::<IgnoredAny>()?;
                    }
                }
            }
            Segment::Index(_) => while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {},
        }
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let (first, rest) = (&self.path[0], &self.path[1..]);
        match first {
            Segment::Index(want) => {
                let mut i = 0;
                loop {
                    let more = if i == *want {
                        if rest.is_empty() {
                            seq.next_element_seed(Here)?.is_some()
                        } else {
                            seq.next_element_seed(Nav { path: rest })?.is_some()
                        }
                    } else {
                        seq.next_element::<IgnoredAny>()?.is_some()
                    };
                    if !more {
                        break;
                    }
                    i += 1;
                }
            }
            Segment::Key(_) => while seq.next_element::<IgnoredAny>()?.is_some() {},
        }
        Ok(())
    }
}
