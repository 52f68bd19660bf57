//! Bounds on the input files, checked before a parser sees them.
//!
//! The XML parser behind urdf-rs (RustyXML) builds a tree that urdf-rs recurses over once per
//! level, which overflows the stack at a few ten thousand levels (the process aborts), and it
//! allocates some 600 bytes per element (5 million empty elements, 20 MB, took 3 GB); the YAML
//! parser takes time quadratic in the depth of nested flow collections (minutes at 100,000
//! levels). So the text is first measured by the linear scanners here, which count without
//! building anything:
//!
//! - [`xml_check`] / [`xml_depth`]: the XML parser's own tokenizer, transcribed ([`xml`]), so
//!   that it reads every tag, quote, comment, CDATA section, processing instruction and
//!   declaration exactly as the parser does; it counts the elements open (an empty-element tag
//!   `<a/>` too) and the nodes the parser allocates (elements, attributes, text runs, comments,
//!   CDATA sections, processing instructions);
//! - [`yaml_depth`]: block collections (one level per indentation step, and per compact
//!   indicator `- ` / `? ` / `: ` on one line, as in `- - - x`) plus flow collections (`[`,
//!   `{`); quoted scalars, comments, block scalars (`|`, `>`) and continuation lines of plain
//!   scalars do not nest. Lines end where libyaml ends them: LF, CR, CR LF, NEL, LS, PS.
//!
//! The YAML scan counts conservatively: where unsure it counts a level more, never one less, so
//! nothing that nests deeper reaches the parser, while real files stay far below the limits (a
//! URDF nests about 5 levels, a task file about 3).
//!
//! [`read_limited`] reads a file but stops past a size limit, so that a huge file (or a device
//! such as `/dev/zero`) is refused instead of filling memory.

mod xml;

use std::io::{self, Read};
use std::path::Path;

/// Deepest XML element nesting accepted in a URDF (real ones nest about 5 levels).
pub(crate) const MAX_XML_DEPTH: usize = 64;
/// Most XML nodes (elements, attributes, text runs, comments, CDATA sections, processing
/// instructions) accepted in a URDF. The shipped URDFs hold 192 to 781 (a robot of a few
/// hundred elements, their attributes and the white space between them); 100,000 is over 100
/// times the largest, and the parser's tree of that many takes some 60 MB and 0.1 s, where the
/// 64 MiB size limit alone let through 15 million empty elements (9.5 GB, 40 s).
pub(crate) const MAX_XML_NODES: usize = 100_000;
/// Deepest YAML nesting accepted in a task file (real ones nest about 3 levels).
pub(crate) const MAX_YAML_DEPTH: usize = 64;
/// Largest task file accepted (bytes): 4 MiB (real ones are a few kB).
pub(crate) const MAX_TASK_BYTES: u64 = 4 << 20;
/// Largest URDF accepted (bytes): 64 MiB (vendor files are a few MB, meshes referenced).
pub(crate) const MAX_URDF_BYTES: u64 = 64 << 20;

/// Where nesting first went past a limit, and the deepest it went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooDeep {
    /// The line (from 1) where the limit was first exceeded.
    pub line: usize,
    /// The column (from 1, in bytes) there.
    pub column: usize,
    /// The deepest nesting in the whole text.
    pub depth: usize,
}

/// Why [`read_limited`] returned no text.
#[derive(Debug)]
pub(crate) enum ReadError {
    /// The operating system's reason, or text that is not UTF-8.
    Io(io::Error),
    /// More bytes than the limit; `bytes` is the file's size where it is known (a regular file).
    TooLarge {
        /// The size of the file, if known.
        bytes: Option<u64>,
    },
}

/// Reads `path` as UTF-8 text of at most `limit` bytes, reading no more than `limit + 1`.
pub(crate) fn read_limited(path: &Path, limit: u64) -> Result<String, ReadError> {
    if path == Path::new("-") {
        return read_limited_from(std::io::stdin().lock(), limit, None);
    }
    let file = std::fs::File::open(path).map_err(ReadError::Io)?;
    let size = || {
        std::fs::metadata(path)
            .ok()
            .filter(|m| m.is_file())
            .map(|m| m.len())
    };
    read_limited_from(file, limit, Some(&size))
}

/// [`read_limited`] of any reader (`-` is standard input); `size` tells the whole size for the
/// message where it can be known.
fn read_limited_from(
    reader: impl Read,
    limit: u64,
    size: Option<&dyn Fn() -> Option<u64>>,
) -> Result<String, ReadError> {
    let mut bytes = Vec::new();
    reader
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            bytes: size.and_then(|f| f()),
        });
    }
    String::from_utf8(bytes).map_err(|_| {
        ReadError::Io(io::Error::new(
            io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        ))
    })
}

/// A size in bytes as a user reads it, e.g. `4194304 bytes (4.0 MiB)`.
pub(crate) fn bytes_text(bytes: u64) -> String {
    format!(
        "{bytes} bytes ({:.1} MiB)",
        bytes as f64 / (1u64 << 20) as f64
    )
}

/// Keeps the deepest level seen and where the limit was first exceeded.
struct Depth {
    limit: usize,
    max: usize,
    first: Option<(usize, usize)>,
}

impl Depth {
    fn new(limit: usize) -> Depth {
        Depth {
            limit,
            max: 0,
            first: None,
        }
    }

    fn at(&mut self, depth: usize, line: usize, column: usize) {
        self.max = self.max.max(depth);
        if depth > self.limit && self.first.is_none() {
            self.first = Some((line, column));
        }
    }

    fn result(self) -> Result<usize, TooDeep> {
        match self.first {
            None => Ok(self.max),
            Some((line, column)) => Err(TooDeep {
                line,
                column,
                depth: self.max,
            }),
        }
    }
}

/// The deepest element nesting of a URDF's XML as its parser reads it (an empty-element tag
/// `<a/>` is a level too), or where it first exceeds `limit`. Linear in the length of the text;
/// see [`xml`] for why it is the parser's own count.
#[cfg(test)]
pub(crate) fn xml_depth(text: &str, limit: usize) -> Result<usize, TooDeep> {
    xml::measure(text, limit).depth
}

/// What [`xml_check`] measured in a URDF's XML.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct XmlShape {
    /// The deepest element nesting.
    pub depth: usize,
    /// Elements, attributes, text runs, comments, CDATA sections and processing instructions.
    pub nodes: usize,
}

/// Why [`xml_check`] refuses a URDF's XML before its parser sees it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum XmlRefusal {
    /// Elements nest deeper than [`MAX_XML_DEPTH`]: the parser's tree would overflow the stack.
    TooDeep(TooDeep),
    /// More than [`MAX_XML_NODES`] nodes: the parser's tree would take gigabytes.
    TooManyNodes {
        /// The nodes of the whole text.
        nodes: usize,
    },
    /// 256 `]` in a row in a CDATA section, where the parser's 8-bit counter overflows (a
    /// panic in a debug build; in a release build `]]>` is then taken as text).
    CounterOverflow {
        /// The line (from 1) of the 256th `]`.
        line: usize,
        /// Its column (from 1, in bytes).
        column: usize,
    },
}

/// Checks a URDF's XML against [`MAX_XML_DEPTH`] and [`MAX_XML_NODES`] as its parser would
/// read it ([`xml`]), in time linear in its length; the shape where it passes.
pub(crate) fn xml_check(text: &str) -> Result<XmlShape, XmlRefusal> {
    let m = xml::measure(text, MAX_XML_DEPTH);
    let depth = m.depth.map_err(XmlRefusal::TooDeep)?;
    if let Some((line, column)) = m.overflow {
        return Err(XmlRefusal::CounterOverflow { line, column });
    }
    if m.nodes > MAX_XML_NODES {
        return Err(XmlRefusal::TooManyNodes { nodes: m.nodes });
    }
    Ok(XmlShape {
        depth,
        nodes: m.nodes,
    })
}

/// The deepest nesting of a YAML text, or where it first exceeds `limit`. Linear in the length
/// of the text; see the [module documentation](self) for what is counted.
pub(crate) fn yaml_depth(text: &str, limit: usize) -> Result<usize, TooDeep> {
    let mut scan = YamlScan {
        depth: Depth::new(limit),
        blocks: Vec::new(),
        flow: 0,
        flow_base: 0,
        flow_node: true,
        quote: None,
        block_scalar: None,
        plain_parent: None,
    };
    for (n, line) in yaml_lines(text.as_bytes()).enumerate() {
        scan.line(n + 1, line);
    }
    scan.depth.result()
}

/// The lines of a YAML text where libyaml breaks them (unsafe-libyaml's `IS_BREAK` and
/// `SKIP_LINE`, used by every scanner of lines, comments and scalars): LF, CR, CR LF (one
/// break), NEL (U+0085), LS (U+2028) and PS (U+2029); without their breaks. Splitting at LF
/// alone let `# x\r[[[…` hide a flow collection in a comment (46 s at 100,000 levels).
fn yaml_lines(text: &[u8]) -> impl Iterator<Item = &[u8]> {
    let mut rest = Some(text);
    std::iter::from_fn(move || {
        let t = rest?;
        let mut i = 0;
        while i < t.len() {
            let width = match &t[i..] {
                [b'\r', b'\n', ..] => 2,
                [b'\r' | b'\n', ..] => 1,
                [0xc2, 0x85, ..] => 2,
                [0xe2, 0x80, 0xa8 | 0xa9, ..] => 3,
                _ => 0,
            };
            if width > 0 {
                rest = Some(&t[i + width..]);
                return Some(&t[..i]);
            }
            i += 1;
        }
        rest = None;
        Some(t)
    })
}

/// The byte-order mark, which libyaml skips at the start of a line between tokens
/// (`yaml_parser_scan_to_next_token`), counting it as one column.
const BOM: &[u8] = "\u{feff}".as_bytes();

/// A block scalar (`|`, `>`) being skipped: its lines are those indented at least `indent`,
/// which when not given is libyaml's (`yaml_parser_scan_block_scalar_breaks`): the first
/// non-blank line's, if it is at least the longest blank line before it and more than
/// `parent`, the column of the collection holding it (-1 at the top level), and at least 1.
struct BlockScalar {
    parent: isize,
    indent: Option<usize>,
    /// The most spaces of a blank line before the indentation is known.
    longest_blank: usize,
}

/// The state of [`yaml_depth`] between lines.
struct YamlScan {
    depth: Depth,
    /// Open block nodes: (column where the node starts, its depth), columns increasing.
    blocks: Vec<(usize, usize)>,
    /// Open flow collections.
    flow: usize,
    /// The block depth the outermost open flow collection started at.
    flow_base: usize,
    /// Inside flow collections: whether a node may start here (after `[`, `{`, `,`, `:`).
    flow_node: bool,
    /// The quote character of a quoted scalar running on to the next line.
    quote: Option<u8>,
    /// A block scalar running on to the next lines.
    block_scalar: Option<BlockScalar>,
    /// After a line ending in a plain scalar (block context): the column of the collection
    /// holding it; lines indented more continue the scalar.
    plain_parent: Option<isize>,
}

impl YamlScan {
    /// The depth of the innermost open block node.
    fn block_depth(&self) -> usize {
        self.blocks.last().map_or(0, |&(_, d)| d)
    }

    /// The column of the innermost open block collection starting before `column` (-1 if none).
    fn parent_column(&self, column: usize) -> isize {
        self.blocks
            .iter()
            .rev()
            .find(|&&(c, _)| c < column)
            .map_or(-1, |&(c, _)| c as isize)
    }

    /// Line `no` (from 1), `b`: a document marker closes everything; the lines of a block
    /// scalar are skipped; a byte-order mark at the start counts as a space; the rest goes to
    /// [`Self::tokens`].
    fn line(&mut self, no: usize, b: &[u8]) {
        let indent = b.iter().take_while(|&&c| c == b' ').count();
        let blank = b[indent..].iter().all(|&c| c == b' ' || c == b'\t');
        let marker = b.len() >= 3
            && (b.starts_with(b"---") || b.starts_with(b"..."))
            && b.get(3).is_none_or(|&c| c == b' ' || c == b'\t');
        if marker {
            // A new document (or the end of one): nothing stays open.
            self.blocks.clear();
            self.flow = 0;
            self.quote = None;
            self.block_scalar = None;
            self.plain_parent = None;
            if b.starts_with(b"---") {
                self.scan(no, b, 3, true);
            }
            return;
        }
        if let Some(bs) = &mut self.block_scalar {
            if blank {
                if bs.indent.is_none() {
                    bs.longest_blank = bs.longest_blank.max(indent);
                }
                return;
            }
            // (a byte-order mark is not a space: the scalar ends, as in libyaml)
            match bs.indent {
                Some(m) if indent >= m => return,
                None if indent >= bs.longest_blank.max((bs.parent + 1).max(1) as usize) => {
                    bs.indent = Some(indent);
                    return;
                }
                _ => {}
            }
            self.block_scalar = None;
        }
        match b.strip_prefix(BOM) {
            Some(rest) if self.quote.is_none() => {
                // skipped as one column of indentation; a plain scalar inside a collection
                // ends there (libyaml's plain scalar needs the line indented)
                self.plain_parent = self.plain_parent.filter(|&p| p < 0);
                self.tokens(no, &[b" ", rest].concat());
            }
            _ => self.tokens(no, b),
        }
    }

    /// [`YamlScan::line`] past markers and block scalars: the line's tokens.
    fn tokens(&mut self, no: usize, b: &[u8]) {
        let indent = b.iter().take_while(|&&c| c == b' ').count();
        let blank = b[indent..].iter().all(|&c| c == b' ' || c == b'\t');
        if self.quote.is_some() || self.flow > 0 {
            self.scan(no, b, 0, self.flow_node);
            return;
        }
        if blank {
            return;
        }
        if b[indent] == b'#' {
            // a comment line ends a plain scalar running over lines
            self.plain_parent = None;
            return;
        }
        if let Some(parent) = self.plain_parent {
            if indent as isize > parent {
                // The plain scalar of the line before goes on; `'`, `[` here are its text.
                return;
            }
        }
        while self.blocks.last().is_some_and(|&(c, _)| c >= indent) {
            self.blocks.pop();
        }
        let d = self.block_depth() + 1;
        self.blocks.push((indent, d));
        self.depth.at(d, no, indent + 1);
        self.scan(no, b, indent, true);
    }

    /// Scans line `no`, `b`, from column `i`, where `node` says whether a node may start: the
    /// in-line scan of quoted scalars, flow collections, block indicators, block-scalar headers,
    /// anchors and tags, plain scalars and comments, each opening node counted at its column.
    fn scan(&mut self, no: usize, b: &[u8], mut i: usize, mut node: bool) {
        let space = |k: usize| b.get(k).is_none_or(|&c| c == b' ' || c == b'\t');
        let mut after_space = true;
        // Whether the last thing on the line is a plain scalar, and the column it began at.
        let mut plain: Option<usize> = None;
        while i < b.len() {
            let c = b[i];
            if let Some(q) = self.quote {
                let (next, closed) = quoted_step(b, i, q);
                if closed {
                    self.quote = None;
                    node = false;
                    after_space = false;
                }
                i = next;
                continue;
            }
            let flow = self.flow > 0;
            match c {
                b' ' | b'\t' => {
                    after_space = true;
                    i += 1;
                    continue;
                }
                b'#' if after_space => {
                    // a comment: the line's plain scalar (if any) ends there
                    plain = None;
                    break;
                }
                b'"' | b'\'' if node => {
                    self.quote = Some(c);
                    plain = None;
                }
                b'[' | b'{' if node || flow => {
                    self.open_flow(no, i);
                    node = true;
                    plain = None;
                }
                b']' | b'}' if flow => {
                    self.flow -= 1;
                    node = false;
                    plain = None;
                }
                b',' | b':' if flow => {
                    node = true;
                    plain = None;
                }
                b'-' | b'?' | b':' if !flow && space(i + 1) && (node || c == b':') => {
                    // `- `, `? ` and an explicit `: ` open a node on this line; the value
                    // indicator after an implicit key lets a node start.
                    if node {
                        self.open_block_node(no, b, i);
                    }
                    node = true;
                    plain = None;
                }
                b'|' | b'>' if node && !flow => {
                    self.open_block_scalar(b, i);
                    return;
                }
                b'&' | b'!' if node => {
                    // an anchor or a tag: the node starts after it
                    while i < b.len() && !matches!(b[i], b' ' | b'\t') {
                        i += 1;
                    }
                    continue;
                }
                _ => {
                    if node {
                        plain = Some(i);
                    }
                    node = false;
                }
            }
            after_space = false;
            i += 1;
        }
        self.end_line(node, plain);
    }

    /// A flow collection (`[`, `{`) opening at column `i` of line `no`: one flow level deeper,
    /// counted from the block depth the outermost open flow collection began at.
    fn open_flow(&mut self, no: usize, i: usize) {
        if self.flow == 0 {
            self.flow_base = self.block_depth();
        }
        self.flow += 1;
        self.depth.at(self.flow_base + self.flow, no, i + 1);
    }

    /// A block indicator (`- `, `? `, `: `) at `b[i]` of line `no`, where a node may start:
    /// the node at the next non-space of the line opens one block level deeper, unless the
    /// line ends or a comment begins there.
    fn open_block_node(&mut self, no: usize, b: &[u8], i: usize) {
        let content = i + 1 + b[i + 1..].iter().take_while(|&&x| x == b' ').count();
        if content < b.len() && b[content] != b'#' {
            let d = self.block_depth() + 1;
            self.blocks.push((content, d));
            self.depth.at(d, no, content + 1);
        }
    }

    /// A block scalar's header (`|`, `>`) at `b[i]`: the scalar runs over the next lines, which
    /// are skipped ([`BlockScalar`]); an indentation indicator (a digit 1-9 among the two bytes
    /// after it) fixes their indentation beyond the parent collection's column.
    fn open_block_scalar(&mut self, b: &[u8], i: usize) {
        let parent = self.parent_column(i);
        let explicit = b[i + 1..]
            .iter()
            .take(2)
            .find(|x| (b'1'..=b'9').contains(x))
            .map(|&x| usize::from(x - b'0'));
        self.block_scalar = Some(BlockScalar {
            parent,
            indent: explicit.map(|m| (parent.max(0) as usize) + m),
            longest_blank: 0,
        });
        self.plain_parent = None;
    }

    /// The end of a line's scan: inside flow collections, whether a node may start on the next
    /// line (`node`); in block context, after a plain scalar ending the line (at column
    /// `plain`, not cut by a comment), the column of the collection holding it: lines indented
    /// more continue the scalar.
    fn end_line(&mut self, node: bool, plain: Option<usize>) {
        if self.flow > 0 {
            self.flow_node = node;
        }
        self.plain_parent = match plain {
            Some(column) if self.flow == 0 && self.quote.is_none() => {
                Some(self.parent_column(column))
            }
            _ => None,
        };
    }
}

/// One step through a quoted scalar (quote `q`) at `b[i]`: the index after the byte, or after
/// the pair of an escape (`\x` in `"…"`) or a doubled quote (`''` in `'…'`); and whether the
/// byte closed the scalar.
fn quoted_step(b: &[u8], i: usize, q: u8) -> (usize, bool) {
    match b[i] {
        b'\\' if q == b'"' => (i + 2, false),
        c if c == q && q == b'\'' && b.get(i + 1) == Some(&b'\'') => (i + 2, false),
        c => (i + 1, c == q),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn yaml(text: &str) -> usize {
        yaml_depth(text, usize::MAX).unwrap()
    }

    #[test]
    fn xml_names_the_line_where_the_limit_is_passed() {
        let text = format!(
            "<robot>\n{}\n{}</robot>",
            "<a>".repeat(70),
            "</a>".repeat(70)
        );
        let e = xml_depth(&text, MAX_XML_DEPTH).unwrap_err();
        assert_eq!(
            e,
            TooDeep {
                line: 2,
                column: 3 * 63 + 1,
                depth: 71
            }
        );
    }

    #[test]
    fn shipped_urdfs_are_shallow_and_small() {
        for f in [
            "urdf/ma1400.urdf",
            "urdf/m710ic50e.urdf",
            "tests/data/fanuc_m710ic50.urdf",
            "tests/data/ur5_robot.urdf",
        ] {
            let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(f);
            let shape = xml_check(&std::fs::read_to_string(&p).unwrap()).unwrap();
            assert!((2..=7).contains(&shape.depth), "{f}: {shape:?}");
            assert!((100..1000).contains(&shape.nodes), "{f}: {shape:?}");
        }
    }

    #[test]
    fn xml_check_refuses_depth_nodes_and_the_counter_overflow() {
        let deep = format!("<r><x'>{}", "<b>".repeat(100));
        assert!(matches!(
            xml_check(&deep),
            Err(XmlRefusal::TooDeep(TooDeep { depth: 102, .. }))
        ));
        let wide = format!("<r>{}</r>", "<a/>".repeat(MAX_XML_NODES));
        assert_eq!(
            xml_check(&wide),
            Err(XmlRefusal::TooManyNodes {
                nodes: MAX_XML_NODES + 1
            })
        );
        let at_limit = format!("<r>{}</r>", "<a/>".repeat(MAX_XML_NODES - 1));
        assert!(xml_check(&at_limit).is_ok());
        let brackets = format!("<r><![CDATA[{}]]></r>", "]".repeat(300));
        assert_eq!(
            xml_check(&brackets),
            Err(XmlRefusal::CounterOverflow {
                line: 1,
                column: 12 + 256
            })
        );
    }

    #[test]
    fn yaml_block_nesting_by_indentation_and_compact_indicators() {
        assert_eq!(yaml("a: 1\nb: 2\n"), 1);
        assert_eq!(yaml("cases:\n  - deflection: 1\n    name: x\n"), 3);
        assert_eq!(yaml("- - - x\n"), 4);
        assert_eq!(yaml("a:\n  b:\n    c:\n      d: 1\n"), 4);
        // back out and in again
        assert_eq!(yaml("a:\n  b: 1\nc:\n  d: 2\n"), 2);
        // an explicit key and value holding sequences
        assert_eq!(yaml("? - a\n: - b\n"), 3);
    }

    #[test]
    fn yaml_flow_nesting_adds_to_the_block_depth() {
        assert_eq!(yaml("a: [1, [2, {b: [3]}]]\n"), 5);
        assert_eq!(yaml("[[[\n  [x]\n]]]\n"), 5);
        assert_eq!(yaml("sweep: {from: -16, to: 16, step: 0.5}\n"), 2);
    }

    #[test]
    fn yaml_quotes_comments_and_scalars_do_not_nest() {
        assert_eq!(yaml("a: '[[[['\nb: \"{{{{\"\n"), 1);
        assert_eq!(yaml("a: 'it''s [[[['\nb: \"\\\" [[[[\"\n"), 1);
        assert_eq!(yaml("a: 1 # [[[[ {{{{\n# - - - - [[[[\n"), 1);
        assert_eq!(yaml("a: x[1]\nb: y{2}\n"), 1);
        assert_eq!(yaml("a: |\n  [[[[\n    - - - -\nb: 1\n"), 1);
        assert_eq!(yaml("- >-\n  [[[[\n- x\n"), 2);
        // a quoted scalar over two lines
        assert_eq!(yaml("a: \"[[\n  [[\"\nb: [1]\n"), 2);
        // a plain scalar over two lines, its second line starting with a quote
        assert_eq!(yaml("a: plain\n  'still plain\nb: [[1]]\n"), 3);
        // a URL is a plain scalar
        assert_eq!(yaml("a: http://x/[y\nb: 1\n"), 1);
    }

    #[test]
    fn yaml_cannot_hide_depth_behind_a_block_scalar() {
        // the scalar ends at the less indented line, which then nests
        let text = format!("- - |\n    text\n  - {}x\n", "- ".repeat(100));
        assert!(yaml(&text) > 100);
    }

    #[test]
    fn yaml_lines_break_where_libyaml_breaks_them() {
        // the audit's bypass: a comment ended by CR, then flow collections
        for br in ["\n", "\r", "\r\n", "\u{85}", "\u{2028}", "\u{2029}"] {
            let text = format!("a: 1\n# x{br}{}", "[".repeat(100));
            let e = yaml_depth(&text, MAX_YAML_DEPTH).unwrap_err();
            assert_eq!((e.line, e.depth), (3, 101), "{br:?}");
            // and a quoted scalar's line, a block scalar's line
            assert_eq!(yaml(&format!("a: 'x{br}  [[[['\nb: 1\n")), 1, "{br:?}");
            assert_eq!(yaml(&format!("a: |{br}  [[[[{br}b: [1]\n")), 2, "{br:?}");
        }
        // CR LF is one break, CR alone another
        let lines: Vec<&[u8]> = yaml_lines(b"a\r\nb\rc\n\nd").collect();
        assert_eq!(lines, [&b"a"[..], b"b", b"c", b"", b"d"]);
        // NEL, LS and PS inside other characters are not breaks
        assert_eq!(yaml_lines("\u{c5}\u{2027}\u{202a}".as_bytes()).count(), 1);
    }

    #[test]
    fn yaml_a_byte_order_mark_at_a_line_start_is_skipped() {
        // libyaml skips it between tokens: what follows nests (a second mark after the one
        // parse_task strips at the start of the file)
        let text = format!("\u{feff}{}", "[".repeat(100));
        assert_eq!(yaml_depth(&text, MAX_YAML_DEPTH).unwrap_err().depth, 101);
        assert_eq!(yaml("a:\n\u{feff} - [1]\n"), 4);
        // in a quoted scalar it is text
        assert_eq!(yaml("a: 'x\n\u{feff}[[[['\n"), 1);
    }

    #[test]
    fn yaml_block_scalar_indentation_is_libyamls() {
        // at the top level a block scalar's lines are indented at least 1: column 0 ends it
        assert_eq!(yaml("|\n[[[[\n"), 5);
        assert_eq!(yaml("|\n [[[[\n"), 1);
        // a longer blank line before the first text sets the indentation
        assert_eq!(yaml("- |\n     \n  [[[[\n"), 6);
        assert_eq!(yaml("- |\n  \n  [[[[\n"), 2);
        // an explicit indentation
        assert_eq!(yaml("a: |2\n  [[[[\n   [[[[\n"), 1);
    }

    #[test]
    fn yaml_names_the_line_and_column_where_the_limit_is_passed() {
        let text = format!(
            "robot: r.urdf\ncases: {}{}\n",
            "[".repeat(70),
            "]".repeat(70)
        );
        let e = yaml_depth(&text, MAX_YAML_DEPTH).unwrap_err();
        assert_eq!(
            e,
            TooDeep {
                line: 2,
                column: 8 + 63,
                depth: 71
            }
        );
        let e = yaml_depth(&"- ".repeat(100), MAX_YAML_DEPTH).unwrap_err();
        assert_eq!((e.line, e.depth), (1, 100));
        let stairs: String = (0..100).map(|k| format!("{}k:\n", " ".repeat(k))).collect();
        assert_eq!(yaml_depth(&stairs, MAX_YAML_DEPTH).unwrap_err().line, 65);
    }

    #[test]
    fn shipped_tasks_are_shallow() {
        for dir in ["tasks", "tests/data/tasks"] {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
            for entry in std::fs::read_dir(dir).unwrap() {
                let p = entry.unwrap().path();
                if p.extension().is_some_and(|e| e == "yaml") {
                    let text = std::fs::read_to_string(&p).unwrap();
                    let d = yaml_depth(&text, MAX_YAML_DEPTH).unwrap();
                    // (a seam's points nest 6; bad_syntax.yaml leaves a flow mapping open)
                    assert!((1..=6).contains(&d), "{}: depth {d}", p.display());
                }
            }
        }
    }

    #[test]
    fn deep_inputs_are_measured_in_linear_time() {
        let n = 200_000;
        let t = std::time::Instant::now();
        let x = format!("<r>{}{}</r>", "<a>".repeat(n), "</a>".repeat(n));
        assert_eq!(xml_depth(&x, MAX_XML_DEPTH).unwrap_err().depth, n + 1);
        let y = format!("a: {}{}", "[".repeat(n), "]".repeat(n));
        assert_eq!(yaml_depth(&y, MAX_YAML_DEPTH).unwrap_err().depth, n + 1);
        let y = "- ".repeat(n);
        assert_eq!(yaml_depth(&y, MAX_YAML_DEPTH).unwrap_err().depth, n);
        assert!(t.elapsed().as_secs_f64() < 2.0, "{:?}", t.elapsed());
    }

    #[test]
    fn read_limited_stops_past_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.yaml");
        std::fs::write(&p, "x".repeat(11)).unwrap();
        assert_eq!(read_limited(&p, 11).unwrap().len(), 11);
        assert!(matches!(
            read_limited(&p, 10),
            Err(ReadError::TooLarge { bytes: Some(11) })
        ));
        #[cfg(unix)]
        assert!(matches!(
            read_limited(Path::new("/dev/zero"), 10),
            Err(ReadError::TooLarge { bytes: None })
        ));
        std::fs::write(&p, [0xff, 0xfe]).unwrap();
        assert!(matches!(read_limited(&p, 10), Err(ReadError::Io(_))));
    }
}
