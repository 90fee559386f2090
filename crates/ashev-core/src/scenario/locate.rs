//! Where the fields of a YAML document are: one pass over the document's events ([`Positions::of`])
//! records the line and column of every node by its field path (after [`crate::yaml_gate::check`] has
//! held the text to the nesting depth and to YAML's grammar), and notes the first
//! duplicate key at the duplicate itself. Every error about the document is then located from that one
//! index, however many errors there are.
//!
//! Positions follow libyaml's marks (what serde_yaml reports): 1-based lines, 1-based columns counted
//! in characters; the position of a mapping key is that of the **key** (its first character; for a
//! quoted key, the opening quote); of a sequence element, that of the **element's first node** (for a
//! block item `- name: x`, the `name` after the dash). The events come from `yaml-rust2`, whose parser
//! keeps a mark on every event (serde_yaml 0.9 keeps none).

use super::path::{FieldPath, Segment};
use std::collections::{HashMap, HashSet};
use yaml_rust2::parser::{Event, Parser};

use crate::yaml_gate::Refusal;
pub use crate::yaml_gate::MAX_DEPTH;

/// 1-based (line, column) of `field_path` in `yaml_text`, or of its deepest existing parent; None if
/// nothing on the path exists or the text is not YAML.
///
/// `field_path` is dotted keys with `[index]` for sequence elements, e.g. `vehicle.sprung_mass_kg`,
/// `variants[2].road.bumps.height_m`, `variants[1].name`. A path whose tail is absent from the document
/// (the field took its default) is located at its deepest existing prefix. Keys are compared with their
/// YAML scalar text, so a plain key `1` matches path segment `1`; complex (non-scalar) keys are not
/// indexed. A path through an alias (`*name`) is located inside the anchored node. Text that fails to
/// parse anywhere, holds more than one document or nests deeper than [`MAX_DEPTH`] gives None, as does a
/// malformed path (`a..b`, `a[x]`).
pub fn locate(yaml_text: &str, field_path: &str) -> Option<(usize, usize)> {
    locate_path(yaml_text, &FieldPath::parse(field_path).ok()?)
}

/// As [`locate`], for a parsed path (which may also start at an index of a document that is a
/// sequence); None for the root.
pub fn locate_path(yaml_text: &str, path: &FieldPath) -> Option<(usize, usize)> {
    Positions::of(yaml_text).ok()?.find(path)
}

/// Why a text has no [`Positions`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NotIndexed {
    /// The gate refused the text: nested too deep, or not YAML.
    Refused(Refusal),
    /// The text holds more than one document (serde_yaml says so when it reads it).
    NotOneDocument,
}

/// The line and column of every node of a YAML document, by field path.
#[derive(Debug, Default)]
pub struct Positions {
    at: HashMap<String, (usize, usize)>,
    /// Nodes that are aliases: path -> the path of the anchored node.
    aliases: HashMap<String, String>,
    /// The first key that repeats a key of its mapping: its path and position.
    duplicate: Option<(FieldPath, (usize, usize))>,
}

/// A path as a map key: each segment tagged so that a key `0` and an index `[0]` differ.
fn encode(segs: &[Segment]) -> String {
    let mut s = String::new();
    for seg in segs {
        match seg {
            Segment::Key(k) => {
                s.push('\u{1}');
                s.push_str(k);
            }
            Segment::Index(i) => {
                s.push('\u{2}');
                s.push_str(&i.to_string());
            }
        }
    }
    s
}

/// One open mapping or sequence during the pass.
struct Frame {
    /// The container's own path (None inside a complex key: not indexed).
    path: Option<Vec<Segment>>,
    kind: Kind,
    /// A sequence element that is a block mapping: located at its first key (the parser marks a block
    /// mapping where its first `:` is).
    first_key_locates: Option<String>,
}

enum Kind {
    /// A mapping: the key whose value comes next (None while a key is awaited), the keys seen.
    Map {
        key: Option<Option<String>>,
        seen: HashSet<String>,
    },
    /// A sequence: the index of the next element.
    Seq(usize),
}

impl Positions {
    /// Index `text` (one document; a leading byte-order mark is skipped).
    pub fn of(text: &str) -> Result<Positions, NotIndexed> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        crate::yaml_gate::check(text).map_err(NotIndexed::Refused)?;
        let mut out = Positions::default();
        let mut anchors: HashMap<usize, Vec<Segment>> = HashMap::new();
        let mut stack: Vec<Frame> = Vec::new();
        let mut documents = 0;
        let mut parser = Parser::new_from_str(text);
        loop {
            // The gate read the same text with the same parser: it cannot fail here.
            let (event, mark) = parser.next_token().map_err(|e| {
                NotIndexed::Refused(Refusal::Syntax {
                    line: e.marker().line(),
                    column: e.marker().col() + 1,
                    message: e.info().to_string(),
                })
            })?;
            let pos = (mark.line(), mark.col() + 1);
            let (anchor, alias, opens) = match &event {
                Event::StreamEnd => break,
                Event::DocumentStart => {
                    documents += 1;
                    if documents > 1 {
                        return Err(NotIndexed::NotOneDocument);
                    }
                    continue;
                }
                Event::MappingEnd | Event::SequenceEnd => {
                    stack.pop();
                    out.value_done(&mut stack);
                    continue;
                }
                Event::Scalar(_, _, a, _) => (*a, None, None),
                Event::Alias(a) => (0, Some(*a), None),
                Event::MappingStart(a, _) => (*a, None, Some(true)),
                Event::SequenceStart(a, _) => (*a, None, Some(false)),
                Event::Nothing | Event::StreamStart | Event::DocumentEnd => continue,
            };
            // Where this node sits: as a key, as a value under a key, or as an element.
            let path = match stack.last_mut() {
                None => Some(Vec::new()),
                Some(Frame {
                    path,
                    kind,
                    first_key_locates,
                }) => match kind {
                    Kind::Map {
                        key: k @ None,
                        seen,
                    } => {
                        // A key. Only scalar keys are indexed.
                        let name = match &event {
                            Event::Scalar(v, ..) => Some(v.clone()),
                            _ => None,
                        };
                        if let Some(element) = first_key_locates.take() {
                            out.at.insert(element, pos);
                        }
                        if let (Some(p), Some(n)) = (path.as_ref(), &name) {
                            let mut kp = p.clone();
                            kp.push(Segment::Key(n.clone()));
                            if seen.contains(n) {
                                if out.duplicate.is_none() {
                                    out.duplicate = Some((kp.into(), pos));
                                }
                            } else {
                                seen.insert(n.clone());
                                out.at.insert(encode(&kp), pos);
                            }
                        }
                        *k = Some(name);
                        if opens.is_some() {
                            // A complex key: its contents are not indexed.
                            stack.push(Frame {
                                path: None,
                                kind: new_kind(opens),
                                first_key_locates: None,
                            });
                        }
                        continue;
                    }
                    Kind::Map { key: Some(k), .. } => match (path.as_ref(), k.as_ref()) {
                        (Some(p), Some(k)) => {
                            let mut vp = p.clone();
                            vp.push(Segment::Key(k.clone()));
                            Some(vp)
                        }
                        _ => None,
                    },
                    Kind::Seq(i) => {
                        let ep = path.as_ref().map(|p| {
                            let mut ep = p.clone();
                            ep.push(Segment::Index(*i));
                            ep
                        });
                        if let Some(ep) = &ep {
                            out.at.insert(encode(ep), pos);
                        }
                        *i += 1;
                        ep
                    }
                },
            };
            if let Some(p) = &path {
                if anchor > 0 {
                    anchors.insert(anchor, p.clone());
                }
                if let Some(target) = alias.and_then(|a| anchors.get(&a)) {
                    out.aliases.insert(encode(p), encode(target));
                }
            }
            let in_seq = matches!(
                stack.last(),
                Some(Frame {
                    kind: Kind::Seq(_),
                    ..
                })
            );
            match opens {
                Some(is_map) => {
                    let first_key_locates = match (is_map && in_seq, &path) {
                        (true, Some(p)) => Some(encode(p)),
                        _ => None,
                    };
                    stack.push(Frame {
                        path,
                        kind: new_kind(opens),
                        first_key_locates,
                    });
                }
                None => out.value_done(&mut stack),
            }
        }
        Ok(out)
    }

    /// A value (scalar or closed container) is complete: its mapping awaits the next key.
    fn value_done(&mut self, stack: &mut [Frame]) {
        if let Some(Frame {
            kind: Kind::Map { key, .. },
            ..
        }) = stack.last_mut()
        {
            *key = None;
        }
    }

    /// The first duplicate key of the document: its path and (line, column).
    pub fn duplicate(&self) -> Option<&(FieldPath, (usize, usize))> {
        self.duplicate.as_ref()
    }

    /// (line, column) of `path` or of its deepest existing parent; None for the root or a path of which
    /// nothing exists.
    pub fn find(&self, path: &FieldPath) -> Option<(usize, usize)> {
        let segs = path.segments();
        (1..=segs.len()).rev().find_map(|n| self.exact(&segs[..n]))
    }

    fn exact(&self, segs: &[Segment]) -> Option<(usize, usize)> {
        let key = encode(segs);
        if let Some(p) = self.at.get(&key) {
            return Some(*p);
        }
        // Through an alias: the same tail inside the anchored node (a bounded number of hops, so a
        // document of aliases cannot make this loop).
        let mut key = key;
        for _ in 0..MAX_DEPTH {
            let (from, to) = self
                .aliases
                .iter()
                .filter(|(from, _)| key.starts_with(from.as_str()) && key.len() > from.len())
                .max_by_key(|(from, _)| from.len())?;
            let rest = &key[from.len()..];
            if !rest.starts_with(['\u{1}', '\u{2}']) {
                return None;
            }
            key = format!("{to}{rest}");
            if let Some(p) = self.at.get(&key) {
                return Some(*p);
            }
        }
        None
    }
}

fn new_kind(opens: Option<bool>) -> Kind {
    match opens {
        Some(true) => Kind::Map {
            key: None,
            seen: HashSet::new(),
        },
        _ => Kind::Seq(0),
    }
}
