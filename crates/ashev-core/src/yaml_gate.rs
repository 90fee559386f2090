//! The gate every YAML file a user names passes before serde_yaml reads it (scenario, vehicle, map, rule
//! base): [`check`] holds the text to a nesting depth and to YAML 1.2's grammar in one linear pass over
//! the events of `yaml-rust2`, which stops at the first node past [`MAX_DEPTH`] or the first syntax
//! error. serde_yaml's parser (libyaml) scans ahead without a bound in deep flow collections, at a cost
//! that grows with the depth at every token, so nothing it reads may be deeper than the gate lets through.
//!
//! A cheap character scan ([`flow_depth_exceeded`]) runs first and names the position of deep nesting
//! in the common case; it only chooses the message, never lets a text through: the parser's events
//! decide.

use yaml_rust2::parser::{Event, Parser, Tag};

/// The handle YAML's own tags resolve to (`!!str` is this handle with the suffix `str`).
const CORE_HANDLE: &str = "tag:yaml.org,2002:";

/// The tags of YAML's core schema: the only ones an ashev file may carry (each means what the untagged
/// value would; any other tag would be dropped by the reader without a word).
const CORE_TAGS: [&str; 7] = ["str", "int", "float", "bool", "null", "map", "seq"];

/// Why the gate refused a text; positions are 1-based (line, column in characters).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refusal {
    /// A mapping or sequence opens deeper than [`MAX_DEPTH`] at (line, column).
    TooDeep(usize, usize),
    /// The text is not YAML: the parser's reason, at (line, column).
    Syntax {
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column of the problem, in characters.
        column: usize,
        /// The parser's reason, e.g. `invalid indentation`.
        message: String,
    },
    /// A node carries a tag that is not one of YAML's core tags (`!custom`), at (line, column).
    Tag {
        /// 1-based line of the tagged node.
        line: usize,
        /// 1-based column of the tagged node, in characters.
        column: usize,
        /// The tag as written (`!custom`, `!!binary`).
        tag: String,
    },
}

impl Refusal {
    /// The position of the refusal, 1-based (line, column).
    pub fn position(&self) -> (usize, usize) {
        match self {
            Refusal::TooDeep(l, c) => (*l, *c),
            Refusal::Syntax { line, column, .. } | Refusal::Tag { line, column, .. } => {
                (*line, *column)
            }
        }
    }

    /// The reason, for a file of the kind `file_kind` (e.g. "a scenario file"), without the position.
    pub fn message(&self, file_kind: &str) -> String {
        match self {
            Refusal::TooDeep(..) => {
                format!(
                    "nested deeper than {MAX_DEPTH} mappings and lists (the limit for {file_kind})"
                )
            }
            Refusal::Syntax { message, .. } => format!("not valid YAML: {message}"),
            Refusal::Tag { tag, .. } => format!(
                "the tag `{tag}` has no meaning here: only YAML's core tags (!!{}) may be written",
                CORE_TAGS.join(", !!")
            ),
        }
    }
}

/// Check `text` (every document of it; a leading byte-order mark is skipped): depth within
/// [`MAX_DEPTH`] and well-formed YAML, in one pass that stops at the first problem.
pub fn check(text: &str) -> Result<(), Refusal> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Some((l, c)) = flow_depth_exceeded(text) {
        return Err(Refusal::TooDeep(l, c));
    }
    let mut parser = Parser::new_from_str(text);
    let mut depth = 0usize;
    loop {
        let (event, mark) = parser.next_token().map_err(|e| {
            let (line, column) = (e.marker().line(), e.marker().col() + 1);
            // The parser's scanner runs ahead of its events and has a nesting limit of its own: when
            // it stops with more brackets open than the limit, say that (the text is refused either way).
            let before: String = text.lines().take(line).collect::<Vec<_>>().join("\n");
            match most_open(&before) > MAX_DEPTH {
                true => Refusal::TooDeep(line, column),
                false => Refusal::Syntax {
                    line,
                    column,
                    message: e.info().to_string(),
                },
            }
        })?;
        let tag = match &event {
            Event::Scalar(_, _, _, t) | Event::MappingStart(_, t) | Event::SequenceStart(_, t) => {
                t.as_ref()
            }
            _ => None,
        };
        if let Some(t) = tag.filter(|t| !is_core(t)) {
            return Err(Refusal::Tag {
                line: mark.line(),
                column: mark.col() + 1,
                tag: written(t),
            });
        }
        match event {
            Event::StreamEnd => return Ok(()),
            Event::MappingStart(..) | Event::SequenceStart(..) => {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Err(Refusal::TooDeep(mark.line(), mark.col() + 1));
                }
            }
            Event::MappingEnd | Event::SequenceEnd => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
}

fn is_core(t: &Tag) -> bool {
    t.handle == CORE_HANDLE && CORE_TAGS.contains(&t.suffix.as_str())
}

/// A tag as the user wrote it.
fn written(t: &Tag) -> String {
    match t.handle.as_str() {
        CORE_HANDLE => format!("!!{}", t.suffix),
        h => format!("{h}{}", t.suffix),
    }
}

/// The most flow brackets (`[`, `{`) open at once in `text`, quotes and comments not skipped.
fn most_open(text: &str) -> usize {
    let (mut open, mut most) = (0usize, 0usize);
    for c in text.chars() {
        match c {
            '[' | '{' => {
                open += 1;
                most = most.max(open);
            }
            ']' | '}' => open = open.saturating_sub(1),
            _ => {}
        }
    }
    most
}

/// The deepest nesting of mappings and sequences a scenario, vehicle, map or rule-base file may have
/// (the shipped files need 8).
pub const MAX_DEPTH: usize = 64;

/// The (line, column) of a flow collection (`[`, `{`) opened deeper than [`MAX_DEPTH`], if any: the
/// bound every YAML file a user names is held to before it is parsed (scenario, vehicle, map, rule
/// base), so that deep nesting cannot make the parser crawl.
///
/// One linear scan that skips quoted scalars and comments (brackets inside a block scalar are counted
/// too: only a text with more than 64 of them unclosed is refused for that).
pub fn flow_depth_exceeded(text: &str) -> Option<(usize, usize)> {
    let (mut depth, mut line, mut col) = (0usize, 1usize, 0usize);
    let mut quote: Option<char> = None;
    let mut comment = false;
    let mut prev = '\n';
    for c in text.chars() {
        col += 1;
        if c == '\n' {
            (line, col, comment, prev) = (line + 1, 0, false, c);
            continue;
        }
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if comment => {}
            None => match c {
                '#' if prev.is_whitespace() => comment = true,
                '"' | '\'' if !prev.is_alphanumeric() => quote = Some(c),
                '[' | '{' => {
                    depth += 1;
                    if depth > MAX_DEPTH {
                        return Some((line, col));
                    }
                }
                ']' | '}' => depth = depth.saturating_sub(1),
                _ => {}
            },
        }
        prev = c;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quote_the_character_scan_misreads_cannot_hide_deep_nesting() {
        // `-'` is a plain scalar in YAML; the character scan takes its `'` for a quote and sees nothing
        // after it. The parser's events still refuse the text, at the line where YAML stops making sense.
        let text = format!("x: -'\ny: {}", "[\n".repeat(100_000));
        assert_eq!(flow_depth_exceeded(&text), None);
        assert!(matches!(check(&text), Err(Refusal::Syntax { line: 3, .. })));
        // The same, indented so that it is well-formed: refused for its depth.
        let text = format!("x: -'\ny:\n{}", " [\n".repeat(100_000));
        // (The parser's scanner reads a few levels past the limit before it stops.)
        match check(&text) {
            Err(Refusal::TooDeep(line, _)) => assert!(line <= 3 + 4 * MAX_DEPTH, "{line}"),
            other => panic!("a 100 000-deep text: {other:?}"),
        }
    }

    #[test]
    fn block_nesting_is_counted_by_events_and_shallow_texts_pass() {
        let mut deep = String::new();
        for i in 0..=MAX_DEPTH {
            deep.push_str(&format!("{}k{i}:\n", " ".repeat(i)));
        }
        deep.push_str(&format!("{}leaf: 1\n", " ".repeat(MAX_DEPTH + 1)));
        assert_eq!(flow_depth_exceeded(&deep), None);
        assert!(matches!(check(&deep), Err(Refusal::TooDeep(..))));
        assert_eq!(check("a: [1, {b: 'x]]'}]\nc: \"[[\"\n"), Ok(()));
        assert_eq!(check("\u{feff}a: 1\n---\nb: 2\n"), Ok(()));
        assert_eq!(check("a: !!str 1\nb: !!float 2\nc: !!map {}\n"), Ok(()));
        let tagged = check("a: 1\nb: !custom 2\n").unwrap_err();
        assert!(
            matches!(&tagged, Refusal::Tag { line: 2, tag, .. } if tag == "!custom"),
            "{tagged:?}"
        );
        let binary = check("a: !!binary aGk=\n").unwrap_err();
        assert!(
            matches!(&binary, Refusal::Tag { tag, .. } if tag == "!!binary"),
            "{binary:?}"
        );
        let bad = check("a: [1, 2\nb: 3\n").unwrap_err();
        assert!(matches!(bad, Refusal::Syntax { .. }), "{bad:?}");
    }
}
