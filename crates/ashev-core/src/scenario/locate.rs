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

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::fmt;

/// The message of the error that signals "found"; contains a NUL so no YAML text can produce it.
const SENTINEL: &str = "\u{0}ashev-locate";

/// One step of a field path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Seg<'a> {
    /// A mapping key.
    Key(&'a str),
    /// A sequence index.
    Index(usize),
}

/// Split `a.b[2].c` into segments; `None` if the path is malformed (empty key, unclosed or non-numeric
/// index).
fn parse_path(path: &str) -> Option<Vec<Seg<'_>>> {
    let mut segs = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() {
            // Only `[i]` directly after a key or at the very start is allowed.
            if rest.is_empty() || !segs.is_empty() {
                return None;
            }
        } else {
            segs.push(Seg::Key(key));
        }
        while !rest.is_empty() {
            if !rest.starts_with('[') {
                return None;
            }
            let close = rest.find(']')?;
            let idx = rest[1..close].parse::<usize>().ok()?;
            segs.push(Seg::Index(idx));
            rest = &rest[close + 1..];
        }
    }
    if segs.is_empty() {
        None
    } else {
        Some(segs)
    }
}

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
    let segs = parse_path(field_path)?;
    // serde_yaml runs the visitor before it reports a parse error later in the document (and before it
    // rejects a second document), so check the whole text first.
    serde_yaml::from_str::<IgnoredAny>(yaml_text).ok()?;
    (1..=segs.len())
        .rev()
        .find_map(|n| locate_exact(yaml_text, &segs[..n]))
}

/// Position of exactly `path` (non-empty), or None if it is absent or the text is not YAML.
fn locate_exact(yaml_text: &str, path: &[Seg<'_>]) -> Option<(usize, usize)> {
    let de = serde_yaml::Deserializer::from_str(yaml_text);
    match (Nav { path }).deserialize(de) {
        Ok(()) => None,
        Err(e) if e.to_string().contains(SENTINEL) => e.location().map(|l| (l.line(), l.column())),
        Err(_) => None,
    }
}

/// Walks the node it is given along `path` (non-empty); returns the sentinel error when the last
/// segment is reached and `Ok(())` when the path does not exist below this node.
struct Nav<'p, 'a> {
    path: &'p [Seg<'a>],
}

impl<'de> DeserializeSeed<'de> for Nav<'_, '_> {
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

impl<'de> Visitor<'de> for Nav<'_, '_> {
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
        let (first, rest) = (self.path[0], &self.path[1..]);
        match first {
            Seg::Key(want) => {
                let mut found = false;
                while let Some(matched) = map.next_key_seed(KeySeed {
                    want,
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
            Seg::Index(_) => while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {},
        }
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let (first, rest) = (self.path[0], &self.path[1..]);
        match first {
            Seg::Index(want) => {
                let mut i = 0;
                loop {
                    let more = if i == want {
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
            Seg::Key(_) => while seq.next_element::<IgnoredAny>()?.is_some() {},
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENARIO: &str = "\
# A scenario
name: demo

vehicle:
  # masses
  sprung_mass_kg: 400.0
  unsprung_mass_kg:
    35.0
variants:
  - name: soft
    road: {kind: bumps, bumps: {height_m: 0.05, spacing_m: 10}}
  - name: hard
  - name: active
    road:
      bumps:
        height_m: 0.08
  - 7
";

    #[test]
    fn nested_mapping_key() {
        assert_eq!(locate(SCENARIO, "name"), Some((2, 1)));
        assert_eq!(locate(SCENARIO, "vehicle"), Some((4, 1)));
        assert_eq!(locate(SCENARIO, "vehicle.sprung_mass_kg"), Some((6, 3)));
    }

    #[test]
    fn reports_the_key_not_the_value() {
        // The value of unsprung_mass_kg is on the next line; the key is reported.
        assert_eq!(locate(SCENARIO, "vehicle.unsprung_mass_kg"), Some((7, 3)));
        // For contrast, serde_yaml's own type errors point at the value.
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct V {
            m_kg: f64,
        }
        let e = serde_yaml::from_str::<V>("m_kg:\n    heavy\n").unwrap_err();
        let l = e.location().unwrap();
        assert_eq!((l.line(), l.column()), (2, 5));
        assert_eq!(locate("m_kg:\n    heavy\n", "m_kg"), Some((1, 1)));
    }

    #[test]
    fn sequence_of_mappings() {
        assert_eq!(locate(SCENARIO, "variants"), Some((9, 1)));
        assert_eq!(locate(SCENARIO, "variants[1].name"), Some((12, 5)));
        assert_eq!(locate(SCENARIO, "variants[2].road"), Some((14, 5)));
        assert_eq!(
            locate(SCENARIO, "variants[2].road.bumps.height_m"),
            Some((16, 9))
        );
        // An element itself: its first node (after the dash), or the scalar.
        assert_eq!(locate(SCENARIO, "variants[0]"), Some((10, 5)));
        assert_eq!(locate(SCENARIO, "variants[3]"), Some((17, 5)));
        // A top-level sequence.
        assert_eq!(locate("- a: 1\n- b: 2\n", "[1].b"), Some((2, 3)));
        // Nested sequences.
        assert_eq!(locate("m: [[1, 2], [3, 4]]\n", "m[1][0]"), Some((1, 14)));
    }

    #[test]
    fn flow_style() {
        assert_eq!(locate("{a: 1, b: 2}", "b"), Some((1, 8)));
        assert_eq!(locate(SCENARIO, "variants[0].road.kind"), Some((11, 12)));
        assert_eq!(
            locate(SCENARIO, "variants[0].road.bumps.spacing_m"),
            Some((11, 49))
        );
        assert_eq!(
            locate("v: [{x: 1}, {y: 2, z: 3}]\n", "v[1].z"),
            Some((1, 20))
        );
    }

    #[test]
    fn missing_leaf_locates_deepest_existing_parent() {
        // The field took its default: point at its parent.
        assert_eq!(locate(SCENARIO, "vehicle.wheelbase_m"), Some((4, 1)));
        assert_eq!(
            locate(SCENARIO, "variants[1].road.bumps.height_m"),
            Some((12, 5))
        );
        assert_eq!(
            locate(SCENARIO, "variants[0].road.bumps.depth_m"),
            Some((11, 25))
        );
        // Index past the end: the sequence's key.
        assert_eq!(locate(SCENARIO, "variants[9].name"), Some((9, 1)));
        // A scalar where a mapping would be: the scalar's key.
        assert_eq!(locate(SCENARIO, "name.first"), Some((2, 1)));
        // An index into a mapping, a key into a sequence: the parent.
        assert_eq!(locate(SCENARIO, "vehicle[0]"), Some((4, 1)));
        assert_eq!(locate(SCENARIO, "variants.name"), Some((9, 1)));
    }

    #[test]
    fn comments_and_blank_lines_before_the_key() {
        let y = "\n# header\n\n   # indented comment\nroad:\n\n  # about bumps\n\n  bumps: 3 # trailing\n";
        assert_eq!(locate(y, "road.bumps"), Some((9, 3)));
        assert_eq!(locate(y, "road"), Some((5, 1)));
    }

    #[test]
    fn quoted_keys() {
        let y = "\"vehicle\":\n  'sprung_mass_kg': 400\n  \"unsprung_mass_kg\": 35\n";
        // The position of a quoted key is its opening quote.
        assert_eq!(locate(y, "vehicle"), Some((1, 1)));
        assert_eq!(locate(y, "vehicle.sprung_mass_kg"), Some((2, 3)));
        assert_eq!(locate(y, "vehicle.unsprung_mass_kg"), Some((3, 3)));
        // A plain non-string-looking key is matched by its text.
        assert_eq!(
            locate("gears:\n  1: 3.5\n  2: 2.1\n", "gears.2"),
            Some((3, 3))
        );
    }

    #[test]
    fn nonexistent_top_level_key_is_none() {
        assert_eq!(locate(SCENARIO, "driver"), None);
        assert_eq!(locate(SCENARIO, "driver.mass_kg"), None);
        assert_eq!(locate("- 1\n- 2\n", "[5]"), None);
        assert_eq!(locate("42\n", "a"), None);
    }

    #[test]
    fn not_yaml_or_bad_path_is_none() {
        assert_eq!(locate("", "a"), None);
        // A parse error after the key is still "not YAML".
        assert_eq!(locate("a: 1\nb: [1, 2\nc: 3\n", "a"), None);
        assert_eq!(locate("a: 1\n  b: 2\n", "a"), None);
        assert_eq!(locate("a: 1\n---\na: 2\n", "a"), None);
        for bad in [
            "", ".", "a..b", "a[", "a[x]", "a[-1]", "a[0]b", "a.[0]", "[0]x",
        ] {
            assert_eq!(locate(SCENARIO, bad), None, "{bad:?}");
        }
    }

    #[test]
    fn columns_count_characters() {
        // libyaml counts columns in characters, not bytes (`b` is byte 11).
        assert_eq!(locate("{äö: 1, b: 2}", "b"), Some((1, 9)));
        assert_eq!(locate("ä:\n  ü: 1\n", "ä.ü"), Some((2, 3)));
    }

    #[test]
    fn anchors_and_tags() {
        // An alias is followed to the anchored node, so the position is the anchor's.
        let y = "base: &b\n  m_kg: 1\nvehicle: *b\n";
        assert_eq!(locate(y, "vehicle.m_kg"), Some((2, 3)));
        // A tagged node is looked into.
        assert_eq!(
            locate("road: !bumps\n  height_m: 1\n", "road.height_m"),
            Some((2, 3))
        );
    }
}
