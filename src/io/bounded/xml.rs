//! A URDF's XML measured as its parser will read it: a transcription of the tokenizer of
//! RustyXML 0.3.0 (`xml::Parser`, its `src/parser.rs`), the parser that urdf-rs 0.9 builds its
//! tree with (`sort_link_joint`: `text.parse::<xml::Element>()`) before serde-xml-rs reads the
//! tree written out again.
//!
//! Why a transcription and not a well-formed-XML scanner: the two disagree on hostile text, and
//! each disagreement is a way past the limit. RustyXML takes any character after `<` but `?`,
//! `!` and `/` as the start of a tag name and ends the name only at white space, `/` or `>`, so
//! `<x'>` is an element named `x'` (a scanner that opens a quoted value at the `'` hides all
//! that follows); and it ends a processing instruction at the first `>` anywhere after a `?`, so
//! `<?p ? >` ends at its own `>` (a scanner that waits for `?>` hides all that follows). Each
//! such file overflowed the stack (exit 134) at 30,000 levels.
//!
//! Why it cannot be passed by:
//!
//! 1. [`Lexer`] has the parser's 18 states and its one counter (`level`, a `u8`) and makes the
//!    parser's transition on every character. It reads bytes where the parser reads characters;
//!    every state changes only on ASCII characters, a non-ASCII character is one "other"
//!    character to the parser and two to four "other" bytes here, and in every state an "other"
//!    transition taken again changes nothing more, so the states stay equal.
//! 2. Where the parser's transition is an error, the parser reads no further (`Parser::next`
//!    returns nothing after an error, and `Element::from_str` returns it), so the scan stops
//!    there too. The parser's other errors (an unbound namespace prefix, a duplicate attribute,
//!    an unknown entity) and the builder's (an end tag that does not match, or the root element
//!    complete) stop it earlier still, where the scan reads on: it counts more, never less.
//! 3. So up to where the parser stops the two see the same start and end tags, and the scan's
//!    open count is the depth of the builder's stack of open elements, an empty-element tag
//!    `<a/>` included (pushed and popped). The tree it builds, which urdf-rs recurses over (the
//!    `quat_xyzw` conversion, writing it out, dropping it), is no deeper than the scan's depth.
//! 4. serde-xml-rs (xml-rs) reads only that tree written out: text and attribute values escaped,
//!    comments, CDATA sections and processing instructions unable to hold their own ends (the
//!    parser ended them at the first), names raw, where xml-rs stops at the first character
//!    that cannot be in a name. So it sees the tree's depth or stops.
//! 5. The one place where the parser's behaviour is not its automaton is its counter: 256 `]`
//!    in a row in a CDATA section overflow the `u8` (a panic in a debug build, a wrap to 0 in a
//!    release build, which then takes `]]>` as text). The scan reports it
//!    ([`Measured::overflow`]) and the text is refused.
//!
//! tests/fuzz_inputs.rs checks the transcription against `xml::Parser` itself on every mutation
//! (its nesting and node count against the pre-scan's refusals; DESIGN 17.2).

use super::{Depth, TooDeep};

/// The parser's states (`enum State` of RustyXML's parser.rs), in its order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    OutsideTag,
    TagOpened,
    InProcessingInstructions,
    InTagName,
    InCloseTagName,
    InTag,
    InAttrName,
    /// With its delimiter, `"` or `'`.
    InAttrValue(u8),
    ExpectDelimiter,
    ExpectClose,
    ExpectSpaceOrClose,
    InExclamationMark,
    InCDATAOpening,
    InCDATA,
    InCommentOpening,
    InComment1,
    InComment2,
    InDoctype,
}

/// What one character did, as the parser's events.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    /// Nothing complete yet.
    Nothing,
    /// `Event::ElementStart`.
    Start,
    /// `Event::ElementEnd` (also the end of `<a/>`).
    End,
    /// A node the builder keeps other than an element: an attribute, a text run, a comment,
    /// a CDATA section, a processing instruction.
    Node,
    /// The parser's error: it reads no further.
    Error,
    /// The parser's `u8` counter would overflow (256 `]` in a CDATA section).
    Overflow,
}

/// The parser's state between characters: the state, its counter, and whether text is
/// buffered outside a tag (a `Characters` event at the next `<`).
struct Lexer {
    st: State,
    level: u8,
    text: bool,
}

impl Lexer {
    /// The parser's transition on `c` (`Parser::parse_character` and the method per state).
    fn step(&mut self, c: u8) -> Step {
        use State::*;
        // the parser's white space in tags: ' ', '\t', '\r', '\n'
        let ws = matches!(c, b' ' | b'\t' | b'\r' | b'\n');
        match self.st {
            OutsideTag => {
                if c != b'<' {
                    self.text = true;
                    return Step::Nothing;
                }
                self.st = TagOpened;
                if std::mem::take(&mut self.text) {
                    return Step::Node;
                }
            }
            TagOpened => {
                self.st = match c {
                    b'?' => InProcessingInstructions,
                    b'!' => InExclamationMark,
                    b'/' => InCloseTagName,
                    // any other character, `'`, `"`, `<`, `>` and white space included, is
                    // the first of the tag's name
                    _ => InTagName,
                }
            }
            // a `?` sets the counter, and a `>` after it, however far, ends the instruction
            InProcessingInstructions => match c {
                b'?' => self.level = 1,
                b'>' if self.level == 1 => {
                    self.level = 0;
                    self.st = OutsideTag;
                    return Step::Node;
                }
                _ => {}
            },
            InTagName | InTag if c == b'/' || c == b'>' => {
                self.st = if c == b'/' { ExpectClose } else { OutsideTag };
                return Step::Start;
            }
            InTagName => {
                if ws {
                    self.st = InTag;
                }
            }
            InTag => {
                if !ws {
                    self.st = InAttrName;
                }
            }
            InCloseTagName => {
                if c == b'>' || ws {
                    self.st = if c == b'>' {
                        OutsideTag
                    } else {
                        ExpectSpaceOrClose
                    };
                    return Step::End;
                }
            }
            // an attribute's name takes anything up to `=`, `>` and `<` included
            InAttrName => match c {
                b'=' => {
                    self.level = 0;
                    self.st = ExpectDelimiter;
                }
                _ if ws => self.level = 1,
                _ if self.level == 0 => {}
                _ => return Step::Error,
            },
            ExpectDelimiter => match c {
                b'"' | b'\'' => self.st = InAttrValue(c),
                _ if ws => {}
                _ => return Step::Error,
            },
            InAttrValue(delimiter) => {
                if c == delimiter {
                    self.st = InTag;
                    return Step::Node;
                }
            }
            ExpectClose => {
                if c != b'>' {
                    return Step::Error;
                }
                self.st = OutsideTag;
                return Step::End;
            }
            ExpectSpaceOrClose => match c {
                b'>' => self.st = OutsideTag,
                _ if ws => {}
                _ => return Step::Error,
            },
            InExclamationMark => {
                self.st = match c {
                    b'-' => InCommentOpening,
                    b'[' => InCDATAOpening,
                    b'D' => InDoctype,
                    _ => return Step::Error,
                }
            }
            _ => return self.step_rest(c, ws),
        }
        Step::Nothing
    }

    /// [`Lexer::step`] in CDATA sections, comments and the document type declaration.
    fn step_rest(&mut self, c: u8, ws: bool) -> Step {
        use State::*;
        match self.st {
            InCDATAOpening => {
                // (the parser indexes its pattern by the counter, which is 0 here)
                if b"CDATA[".get(usize::from(self.level)) != Some(&c) {
                    return Step::Error;
                }
                self.level += 1;
                if self.level == 6 {
                    self.level = 0;
                    self.st = InCDATA;
                }
            }
            InCDATA => match c {
                b']' if self.level == u8::MAX => return Step::Overflow,
                b']' => self.level += 1,
                b'>' if self.level >= 2 => {
                    self.level = 0;
                    self.st = OutsideTag;
                    return Step::Node;
                }
                _ => self.level = 0,
            },
            InCommentOpening => {
                if c != b'-' {
                    return Step::Error;
                }
                self.st = InComment1;
                self.level = 0;
            }
            // the first `--` ends the comment, and must be followed by `>`
            InComment1 => {
                self.level = if c == b'-' { self.level + 1 } else { 0 };
                if self.level == 2 {
                    self.level = 0;
                    self.st = InComment2;
                }
            }
            InComment2 => {
                if c != b'>' {
                    return Step::Error;
                }
                self.st = OutsideTag;
                return Step::Node;
            }
            // `<!D` then `OCTYPE`, one white space, and anything to the first `>` (an internal
            // subset's own `>` ends it: what follows is content)
            InDoctype => match self.level {
                0..=5 if b"OCTYPE"[usize::from(self.level)] == c => self.level += 1,
                6 if ws => self.level += 1,
                0..=6 => return Step::Error,
                _ => {
                    if c == b'>' {
                        self.level = 0;
                        self.st = OutsideTag;
                    }
                }
            },
            _ => unreachable!("step handles {:?}", self.st),
        }
        Step::Nothing
    }
}

/// What [`measure`] found.
#[derive(Debug, PartialEq, Eq)]
pub(super) struct Measured {
    /// The deepest element nesting, or where it first exceeded the limit.
    pub depth: Result<usize, TooDeep>,
    /// Elements, attributes, text runs, comments, CDATA sections and processing instructions:
    /// the nodes the parser allocates.
    pub nodes: usize,
    /// Where the parser's counter would overflow (line and byte column from 1): the scan
    /// stopped there.
    pub overflow: Option<(usize, usize)>,
    /// Where the parser stops with an error of its automaton (line and byte column from 1):
    /// the scan stopped there too.
    pub error: Option<(usize, usize)>,
}

/// Measures `text` as RustyXML's parser reads it (see the [module documentation](self)), up to
/// where the parser would stop; linear in the length of the text.
pub(super) fn measure(text: &str, limit: usize) -> Measured {
    let mut lexer = Lexer {
        st: State::OutsideTag,
        level: 0,
        text: false,
    };
    let mut depth = Depth::new(limit);
    let (mut open, mut nodes) = (0usize, 0usize);
    let (mut line, mut line_start) = (1usize, 0usize);
    // where the tag being read began, for the message
    let mut tag_at = (1usize, 1usize);
    let (mut overflow, mut error) = (None, None);
    for (i, &c) in text.as_bytes().iter().enumerate() {
        let at = (line, i - line_start + 1);
        if c == b'\n' {
            line += 1;
            line_start = i + 1;
        }
        let before = lexer.st;
        match lexer.step(c) {
            Step::Nothing => {}
            Step::Start => {
                open += 1;
                nodes += 1;
                depth.at(open, tag_at.0, tag_at.1);
            }
            Step::End => open = open.saturating_sub(1),
            Step::Node => nodes += 1,
            Step::Error => {
                error = Some(at);
                break;
            }
            Step::Overflow => {
                overflow = Some(at);
                break;
            }
        }
        if lexer.st == State::TagOpened && before != State::TagOpened {
            tag_at = at;
        }
    }
    Measured {
        depth: depth.result(),
        nodes,
        overflow,
        error,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn depth(text: &str) -> usize {
        measure(text, usize::MAX).depth.unwrap()
    }

    fn nodes(text: &str) -> usize {
        measure(text, usize::MAX).nodes
    }

    fn error(text: &str) -> Option<(usize, usize)> {
        measure(text, usize::MAX).error
    }

    #[test]
    fn elements_nest_with_their_empty_children() {
        assert_eq!(depth("<a><b><c/></b><b></b></a>"), 3);
        assert_eq!(depth("<?xml version=\"1.0\"?>\n<robot><link/></robot>"), 2);
        assert_eq!(depth("<a><b><c><d>x</d></c></b></a>"), 4);
        assert_eq!(depth("<a x='1' /><b/>"), 1);
        // an end tag with white space before its `>`
        assert_eq!(depth("<a><b></b ><b></b\n></a>"), 2);
    }

    #[test]
    fn comments_cdata_instructions_doctype_and_values_do_not_nest() {
        assert_eq!(depth("<a><!-- <b><b><b> --></a>"), 1);
        assert_eq!(depth("<a><![CDATA[<b><b><b>]]></a>"), 1);
        assert_eq!(depth("<a><![CDATA[<b>]]]]]><b></b></a>"), 2);
        assert_eq!(depth("<?pi <b><b> ?><a/>"), 1);
        assert_eq!(depth("<!DOCTYPE robot><a></a>"), 1);
        assert_eq!(depth(r#"<a x=">"><b y='/>' z="'">text</b></a>"#), 2);
    }

    #[test]
    fn a_quote_in_a_tag_name_is_part_of_the_name() {
        // the audit's bypass: `<x'>` is an element named x' to the parser
        let text = format!(
            "<robot name=\"r\"><x'>{}{}</x'></robot>",
            "<b>".repeat(99),
            "</b>".repeat(99)
        );
        assert_eq!(depth(&text), 101);
        assert_eq!(depth("<a\"><b\"></b\"></a\">"), 2);
        // so are `<`, `=` and white space right after `<`
        assert_eq!(depth("<a<b><c=d>< e>"), 3);
        // an attribute name takes `>` and `<` up to its `=`
        assert_eq!(depth("<a b><c><d>=\"v\"></a>"), 1);
    }

    #[test]
    fn an_instruction_ends_at_the_first_gt_after_a_question_mark() {
        // the audit's second bypass: `<?p ? >` is a whole instruction
        let text = format!(
            "<r><?p ? >{}{}<?q ?></r>",
            "<b>".repeat(99),
            "</b>".repeat(99)
        );
        assert_eq!(depth(&text), 100);
        assert_eq!(depth("<?a?b><c><d/></c>"), 2);
        // a `>` before any `?` does not end it
        assert_eq!(depth("<?a > <b> ?><c/>"), 1);
    }

    #[test]
    fn the_scan_stops_where_the_parser_does() {
        // a comment's `--` must be followed by `>`: the parser reads no further
        assert_eq!(error("<a><!-- x -- y --><b><b>"), Some((1, 13)));
        assert_eq!(depth("<a><!-- x -- y --><b><b>"), 1);
        assert_eq!(error("<a x y='1'/>"), Some((1, 6)));
        assert_eq!(error("<a x=1/>"), Some((1, 6)));
        assert_eq!(error("<a/ >"), Some((1, 4)));
        assert_eq!(error("<!ELEMENT a>"), Some((1, 3)));
        assert_eq!(error("<!DOCTYPEx>"), Some((1, 10)));
        assert_eq!(error("<![CDATX[]]>"), Some((1, 8)));
        assert_eq!(error("</a x>"), Some((1, 5)));
        assert_eq!(error("<a>\n<b>x</b>\n</a>"), None);
    }

    #[test]
    fn nodes_are_what_the_parser_allocates() {
        // elements, attributes, text runs (white space included), comments, CDATA, PIs
        assert_eq!(nodes("<a x='1' y='2'/>"), 3);
        assert_eq!(nodes("<a>\n  <b/>\n</a>"), 4);
        assert_eq!(nodes("<a><!--c--><![CDATA[d]]><?p?></a>"), 4);
        assert_eq!(nodes(&"<a/>".repeat(1000)), 1000);
    }

    #[test]
    fn a_run_of_256_brackets_in_cdata_is_where_the_parser_overflows() {
        let ok = format!("<a><![CDATA[{}]]></a>", "]".repeat(253));
        assert_eq!(measure(&ok, 64).overflow, None);
        let bad = format!("<a>\n<![CDATA[{}>]]></a>", "]".repeat(256));
        assert_eq!(measure(&bad, 64).overflow, Some((2, 9 + 256)));
    }

    #[test]
    fn non_ascii_text_and_names_change_nothing() {
        assert_eq!(depth("<é><ü>‹›<?π?></ü></é>"), 2);
        assert_eq!(error("<!é>"), Some((1, 3)));
        assert_eq!(error("<a b='€'\u{a0}c='1'/>"), None);
    }
}
