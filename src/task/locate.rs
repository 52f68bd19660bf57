//! Everything of the task file that depends on serde_yaml: parsing the document, and locating
//! a field's line and column for messages. The locator walks the YAML events down a field path
//! and raises a marker error at the node, whose position serde_yaml attaches; it recognises its
//! own error by the marker text, and [`yaml_error`] strips serde_yaml's own position suffix from
//! its messages. Leaving serde_yaml touches this file only.

use super::error::{Position, TaskError};
use super::schema;
use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::path::Path;

/// A serde_yaml position as a [`Position`].
fn position_of(l: serde_yaml::Location) -> Position {
    Position::new(l.line(), l.column())
}

/// The document as written, or the refusal of its syntax, types and keys.
pub(super) fn parse_yaml(text: &str, path: &Path) -> Result<schema::Task, TaskError> {
    serde_yaml::from_str(text).map_err(|e| {
        if matches!(serde_yaml::from_str(text), Ok(serde_yaml::Value::Null)) {
            TaskError::Yaml {
                path: path.to_path_buf(),
                at: None,
                message: "the file holds no YAML document (it is empty or only comments); a \
                          task needs `robot` and `cases` or `sweep`"
                    .into(),
            }
        } else {
            yaml_error(path, text, &e)
        }
    })
}

/// One step of a field path.
#[derive(Clone, Copy, Debug)]
pub(super) enum Seg<'a> {
    Key(&'a str),
    Index(usize),
    /// The value of the n-th key of a mapping (keys chosen by the user, e.g. `controller`'s
    /// joint names).
    Entry(usize),
}

/// `cases[3].deflection`.
pub(super) fn field_name(segs: &[Seg]) -> String {
    let mut s = String::new();
    for seg in segs {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
            Seg::Entry(i) => s.push_str(&format!(".<entry {i}>")),
        }
    }
    s
}

/// The marker the locating pass raises at the node sought; serde_yaml attaches the node's mark.
const HERE: &str = "wristcross task locator: node found";

/// Walks the YAML events down `segs` and fails, with the node's position, on reaching it.
struct Nav<'a>(&'a [Seg<'a>]);

impl<'de> DeserializeSeed<'de> for Nav<'_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        match self.0.first() {
            None => d.deserialize_any(Here),
            Some(Seg::Key(_) | Seg::Entry(_)) => d.deserialize_map(self),
            Some(Seg::Index(_)) => d.deserialize_seq(self),
        }
    }
}

impl<'de> Visitor<'de> for Nav<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a mapping or sequence")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let (Some(seg), rest) = (self.0.first(), &self.0[1..]) else {
            return Ok(());
        };
        if let (Seg::Entry(n), true) = (seg, rest.is_empty()) {
            // the entry's key itself
            for _ in 0..*n {
                if map.next_key::<IgnoredAny>()?.is_none() {
                    return Ok(());
                }
                map.next_value::<IgnoredAny>()?;
            }
            map.next_key_seed(Nav(&[]))?;
            return Ok(());
        }
        let mut i = 0;
        while let Some(k) = map.next_key::<String>()? {
            let here = match seg {
                Seg::Key(key) => k == *key,
                Seg::Entry(n) => i == *n,
                Seg::Index(_) => false,
            };
            i += 1;
            if here {
                map.next_value_seed(Nav(rest))?;
            } else {
                map.next_value::<IgnoredAny>()?;
            }
        }
        Ok(())
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let (Some(Seg::Index(index)), rest) = (self.0.first(), &self.0[1..]) else {
            return Ok(());
        };
        let mut i = 0;
        loop {
            let more = if i == *index {
                seq.next_element_seed(Nav(rest))?.is_some()
            } else {
                seq.next_element::<IgnoredAny>()?.is_some()
            };
            if !more {
                return Ok(());
            }
            i += 1;
        }
    }
}

/// Refuses whatever node it is given, so that the error carries the node's position.
struct Here;

impl Visitor<'_> for Here {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(HERE)
    }
}

/// The position of the node at `segs` in `text`, if it is there.
/// The key of serde_yaml's "duplicate field `KEY`" message.
fn duplicate_key(message: &str) -> Option<&str> {
    let at = message.find("duplicate field `")? + "duplicate field `".len();
    let rest = &message[at..];
    Some(&rest[..rest.find('`')?])
}

/// The second `key:` of the block mapping that starts at `start`: the lines from there on, at
/// the mapping's column, until a line indented less ends it. Read again from the file, as the
/// error does not carry the text.
fn second_key(path: &Path, key: &str, start: Position) -> Option<Position> {
    let text = crate::io::bounded::read_limited(path, super::MAX_TASK_BYTES).ok()?;
    let col = start.column as usize;
    let mut seen = 0;
    for (i, line) in text
        .lines()
        .enumerate()
        .skip((start.line as usize).saturating_sub(1))
    {
        let indent = line.len() - line.trim_start().len();
        let body = line.trim_start();
        if body.is_empty() || body.starts_with('#') {
            continue;
        }
        // the column of the line's first key, past any `- ` of a sequence item
        let here = body.trim_start_matches("- ");
        let at = indent + 1 + (body.len() - here.len());
        if at < col {
            break;
        }
        if at == col
            && here
                .strip_prefix(key)
                .is_some_and(|r| r.trim_start().starts_with(':'))
        {
            seen += 1;
            if seen == 2 {
                return Some(Position::new(i + 1, col));
            }
        }
    }
    None
}

pub(super) fn locate(text: &str, segs: &[Seg]) -> Option<Position> {
    match Nav(segs).deserialize(serde_yaml::Deserializer::from_str(text)) {
        Err(e) if e.to_string().contains(HERE) => e.location().map(position_of),
        _ => None,
    }
}

/// The plain scalar that starts at `at` in `text`, up to a space, comment or flow indicator.
fn scalar_at(text: &str, at: Position) -> Option<&str> {
    let line = text.lines().nth((at.line as usize).checked_sub(1)?)?;
    let start = line
        .char_indices()
        .nth((at.column as usize).checked_sub(1)?)
        .map(|(i, _)| i)?;
    let rest = &line[start..];
    let end = rest
        .find(|c: char| c.is_whitespace() || matches!(c, ',' | ']' | '}' | '#'))
        .unwrap_or(rest.len());
    Some(&rest[..end])
}

/// The notation of an integer written in YAML 1.1's `0x`, `0o` or `0b` form (serde_yaml reads
/// them as integers), with its article: `a hexadecimal`, `an octal`, `a binary`; `None` for
/// anything else.
pub(super) fn non_decimal_integer(written: &str) -> Option<&'static str> {
    let digits = written.strip_prefix(['-', '+']).unwrap_or(written);
    let (kind, rest) = match digits.get(..2)? {
        "0x" => ("a hexadecimal", &digits[2..]),
        "0o" => ("an octal", &digits[2..]),
        "0b" => ("a binary", &digits[2..]),
        _ => return None,
    };
    let radix = match &digits[..2] {
        "0x" => 16,
        "0o" => 8,
        _ => 2,
    };
    (!rest.is_empty() && rest.chars().all(|c| c.is_digit(radix) || c == '_')).then_some(kind)
}

/// The integer written at `at` in `text` in a notation other than decimal, with its notation.
pub(super) fn non_decimal_at(text: &str, at: Position) -> Option<(&str, &'static str)> {
    let written = scalar_at(text, at)?;
    non_decimal_integer(written).map(|kind| (written, kind))
}

/// A serde_yaml error as a [`TaskError::Yaml`], its position moved to the front; a number
/// field given an integer in hexadecimal, octal or binary (YAML 1.1, which serde_yaml reads as
/// an integer and then refuses as "invalid type: integer") is [`TaskError::NotDecimal`].
fn yaml_error(path: &Path, text: &str, e: &serde_yaml::Error) -> TaskError {
    let mut at = e.location().map(position_of);
    let mut message = e.to_string();
    if let Some(l) = e.location() {
        message = message.replacen(
            &format!(" at line {} column {}", l.line(), l.column()),
            "",
            1,
        );
    }
    if let (Some((field, _)), Some(p)) = (message.split_once(": invalid type: integer `"), at) {
        if let Some((written, notation)) = non_decimal_at(text, p) {
            return TaskError::NotDecimal {
                path: path.to_path_buf(),
                at,
                field: field.to_string(),
                written: written.to_string(),
                notation,
            };
        }
    }
    // serde_yaml puts a duplicate key at the start of its mapping: point at the key itself
    if let (Some(key), Some(p)) = (duplicate_key(&message), at) {
        if let Some(second) = second_key(path, key, p) {
            at = Some(second);
        }
    }
    TaskError::Yaml {
        path: path.to_path_buf(),
        at,
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::error::number_kind;

    #[test]
    fn integers_in_yaml_1_1_notations_are_told_apart_from_decimals() {
        for (w, kind) in [
            ("0x2", Some("a hexadecimal")),
            ("-0xA_f", Some("a hexadecimal")),
            ("0o17", Some("an octal")),
            ("+0b101", Some("a binary")),
            ("0x", None),
            ("0x2.5", None),
            ("0o8", None),
            ("010", None),
            ("2", None),
            ("1e3", None),
        ] {
            assert_eq!(non_decimal_integer(w), kind, "{w}");
        }
        let text = "a: 1\nb: [0x1, 2]\n";
        assert_eq!(
            non_decimal_at(text, Position::new(2, 5)),
            Some(("0x1", "a hexadecimal"))
        );
        assert_eq!(number_kind("cases[2].seam.arc.from"), "an angle in degrees");
        assert_eq!(
            number_kind("posture.near.elbow_joint"),
            "an angle in degrees"
        );
        assert_eq!(
            number_kind("cases[0].seam.line.start[1]"),
            "a coordinate in metres"
        );
    }
}
