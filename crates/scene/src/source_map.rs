//! Positions of values inside a RON or JSON document, for error messages.
//!
//! ron and serde_json report line:column for syntax errors only. Validation happens after
//! deserialisation, when positions are gone, so this module re-reads the text
//! and records where each value starts, keyed by its path: `robot.base`,
//! `obstacles[2][1]`, `query.start`. `Some(..)` and named structs are
//! transparent; a JSON object's quoted keys name its fields as RON's
//! identifiers do. The scanner is best effort: on text it does not understand it
//! simply records less, and callers fall back to the enclosing path.

use std::collections::HashMap;

/// A 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, counted in characters.
    pub col: usize,
}

/// Where each value of a RON document starts.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    starts: HashMap<String, Position>,
}

impl SourceMap {
    /// Scans `text`.
    pub fn build(text: &str) -> Self {
        let tokens = tokenize(text);
        let mut map = SourceMap::default();
        let mut parser = Parser {
            tokens: &tokens,
            i: 0,
            depth: 0,
            map: &mut map,
        };
        parser.value(String::new());
        map
    }

    /// The start of the value at `path`, or of its nearest recorded ancestor.
    pub fn find(&self, path: &str) -> Option<Position> {
        let mut p = path;
        loop {
            if let Some(pos) = self.starts.get(p) {
                return Some(*pos);
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Open(char),
    Close,
    Comma,
    Colon,
    Ident(String),
    /// A double-quoted string, with its text (escapes left as written):
    /// a JSON object's key.
    Str(String),
    Scalar,
}

fn tokenize(text: &str) -> Vec<(Tok, Position)> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line, mut col) = (0usize, 1usize, 1usize);
    // Advances over one character, tracking the position.
    let step = |i: &mut usize, line: &mut usize, col: &mut usize| {
        if chars[*i] == '\n' {
            *line += 1;
            *col = 1;
        } else {
            *col += 1;
        }
        *i += 1;
    };
    while i < chars.len() {
        let c = chars[i];
        let here = Position { line, col };
        if c.is_whitespace() {
            step(&mut i, &mut line, &mut col);
        } else if c == '/' && chars.get(i + 1) == Some(&'/') {
            while i < chars.len() && chars[i] != '\n' {
                step(&mut i, &mut line, &mut col);
            }
        } else if c == '/' && chars.get(i + 1) == Some(&'*') {
            // Block comments nest in RON (as in Rust): count the depth.
            let mut depth = 0usize;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    step(&mut i, &mut line, &mut col);
                    step(&mut i, &mut line, &mut col);
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    step(&mut i, &mut line, &mut col);
                    step(&mut i, &mut line, &mut col);
                    if depth == 0 {
                        break;
                    }
                } else {
                    step(&mut i, &mut line, &mut col);
                }
            }
        } else if let Some(hashes) = raw_string_hashes(&chars[i..]) {
            // A raw string, r"…" or r#"…"#: no escapes, and it ends only at
            // a quote followed by as many hashes.
            for _ in 0..hashes + 2 {
                step(&mut i, &mut line, &mut col);
            }
            while i < chars.len() {
                let closes = chars[i] == '"'
                    && chars[i + 1..]
                        .iter()
                        .take(hashes)
                        .filter(|&&h| h == '#')
                        .count()
                        == hashes;
                if closes {
                    for _ in 0..=hashes {
                        step(&mut i, &mut line, &mut col);
                    }
                    break;
                }
                step(&mut i, &mut line, &mut col);
            }
            out.push((Tok::Scalar, here));
        } else if c == '"' || c == '\'' {
            step(&mut i, &mut line, &mut col);
            let from = i;
            while i < chars.len() && chars[i] != c {
                if chars[i] == '\\' {
                    step(&mut i, &mut line, &mut col);
                }
                if i < chars.len() {
                    step(&mut i, &mut line, &mut col);
                }
            }
            let text: String = chars[from..i].iter().collect();
            if i < chars.len() {
                step(&mut i, &mut line, &mut col);
            }
            out.push((
                if c == '"' {
                    Tok::Str(text)
                } else {
                    Tok::Scalar
                },
                here,
            ));
        } else if matches!(c, '(' | '[' | '{') {
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Open(c), here));
        } else if matches!(c, ')' | ']' | '}') {
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Close, here));
        } else if c == ',' {
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Comma, here));
        } else if c == ':' {
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Colon, here));
        } else if c.is_alphabetic() || c == '_' {
            let mut s = String::new();
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                s.push(chars[i]);
                step(&mut i, &mut line, &mut col);
            }
            out.push((Tok::Ident(s), here));
        } else {
            // Numbers and anything else: one scalar token up to a delimiter.
            while i < chars.len()
                && !chars[i].is_whitespace()
                && !matches!(chars[i], '(' | ')' | '[' | ']' | '{' | '}' | ',' | ':')
            {
                step(&mut i, &mut line, &mut col);
            }
            out.push((Tok::Scalar, here));
        }
    }
    out
}

/// Where the value that ends at `end` starts (`end` inside its last token):
/// that token's start, or for a closing bracket its opening one's. For
/// parsers that report a bad value where they finished reading it
/// (serde_json).
pub(crate) fn value_start(text: &str, end: Position) -> Option<Position> {
    let tokens = tokenize(text);
    let at = |p: Position| (p.line, p.col);
    let last = tokens.iter().rposition(|(_, p)| at(*p) <= at(end))?;
    if tokens[last].0 != Tok::Close {
        return Some(tokens[last].1);
    }
    let mut depth = 0usize;
    for (tok, pos) in tokens[..=last].iter().rev() {
        match tok {
            Tok::Close => depth += 1,
            Tok::Open(_) => {
                depth -= 1;
                if depth == 0 {
                    return Some(*pos);
                }
            }
            _ => {}
        }
    }
    None
}

/// If `rest` opens a raw string (`r"`, `r#"`, `r##"`, …), its hash count.
fn raw_string_hashes(rest: &[char]) -> Option<usize> {
    if rest.first() != Some(&'r') {
        return None;
    }
    let hashes = rest[1..].iter().take_while(|&&c| c == '#').count();
    (rest.get(1 + hashes) == Some(&'"')).then_some(hashes)
}

/// Containers nested deeper than this are skipped, not recorded: the parser
/// recurses once per level, and ron itself refuses far shallower documents
/// (its recursion limit is 128), so a scene never gets here.
const MAX_DEPTH: usize = 256;

struct Parser<'a> {
    tokens: &'a [(Tok, Position)],
    i: usize,
    depth: usize,
    map: &'a mut SourceMap,
}

impl Parser<'_> {
    fn peek(&self, k: usize) -> Option<&Tok> {
        self.tokens.get(self.i + k).map(|t| &t.0)
    }

    /// Parses one value at `path`, recording where it starts.
    fn value(&mut self, path: String) {
        let Some((tok, pos)) = self.tokens.get(self.i).cloned() else {
            return;
        };
        self.map.starts.entry(path.clone()).or_insert(pos);
        match tok {
            Tok::Ident(name) if name == "Some" => {
                // `Some(x)` is transparent: x has the same path.
                self.i += 1;
                if matches!(self.peek(0), Some(Tok::Open('('))) {
                    if self.depth >= MAX_DEPTH {
                        self.skip_container();
                        return;
                    }
                    self.i += 1;
                    self.depth += 1;
                    self.value(path);
                    self.depth -= 1;
                    while !matches!(self.peek(0), None | Some(Tok::Close)) {
                        self.i += 1;
                    }
                    self.i += 1;
                }
            }
            Tok::Ident(_) => {
                self.i += 1;
                // `Some(x)`, `Name(..)`: the parenthesised part is the value.
                if matches!(self.peek(0), Some(Tok::Open('('))) {
                    self.container(path);
                }
            }
            Tok::Open(_) => self.container(path),
            _ => self.i += 1,
        }
    }

    /// Parses a bracketed container whose opening token is next.
    fn container(&mut self, path: String) {
        let open = match self.peek(0) {
            Some(Tok::Open(c)) => *c,
            _ => return,
        };
        if self.depth >= MAX_DEPTH {
            self.skip_container();
            return;
        }
        self.depth += 1;
        self.container_items(open, path);
        self.depth -= 1;
    }

    /// Skips the container whose opening token is next, without recursion.
    fn skip_container(&mut self) {
        let mut depth = 0usize;
        while let Some(t) = self.peek(0).cloned() {
            self.i += 1;
            match t {
                Tok::Open(_) => depth += 1,
                Tok::Close => {
                    depth -= 1;
                    if depth == 0 {
                        return;
                    }
                }
                _ => {}
            }
        }
    }

    /// The items of a container whose opening token `open` is next.
    fn container_items(&mut self, open: char, path: String) {
        self.i += 1;
        let is_struct = open == '('
            && matches!(self.peek(0), Some(Tok::Ident(_)))
            && matches!(self.peek(1), Some(Tok::Colon));
        let mut index = 0usize;
        loop {
            match self.peek(0) {
                None => return,
                Some(Tok::Close) => {
                    self.i += 1;
                    return;
                }
                Some(Tok::Comma) => {
                    self.i += 1;
                }
                _ if is_struct || open == '{' => {
                    // `key: value`; for maps the key is any value.
                    let key = match self.peek(0) {
                        Some(Tok::Ident(k) | Tok::Str(k)) => k.clone(),
                        _ => format!("{index}"),
                    };
                    let start = self.i;
                    self.skip_to_colon();
                    if self.i == start {
                        self.i += 1;
                    }
                    let child = if path.is_empty() {
                        key
                    } else {
                        format!("{path}.{key}")
                    };
                    self.value(child);
                    index += 1;
                }
                _ => {
                    self.value(format!("{path}[{index}]"));
                    index += 1;
                }
            }
        }
    }

    /// Skips a key up to and including the `:` that follows it.
    fn skip_to_colon(&mut self) {
        while let Some(t) = self.peek(0) {
            match t {
                Tok::Colon => {
                    self.i += 1;
                    return;
                }
                Tok::Close | Tok::Comma => return,
                _ => self.i += 1,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_paths_of_nested_values() {
        let text = "(\n  name: \"x\",\n  obstacles: [\n    [(1.0, 2.0), (3.0, 4.0)],\n  ],\n  query: Some((start: (1.0, 1.0))),\n)";
        let m = SourceMap::build(text);
        assert_eq!(m.find("name"), Some(Position { line: 2, col: 9 }));
        assert_eq!(m.find("obstacles[0]"), Some(Position { line: 4, col: 5 }));
        assert_eq!(
            m.find("obstacles[0][1]"),
            Some(Position { line: 4, col: 18 })
        );
        assert_eq!(m.find("query.start"), Some(Position { line: 6, col: 23 }));
        // Unknown children fall back to the nearest ancestor.
        assert_eq!(
            m.find("obstacles[0][7]"),
            Some(Position { line: 4, col: 5 })
        );
    }

    #[test]
    fn json_keys_name_fields_as_ron_identifiers_do() {
        let text = "{\n  \"name\": \"x\",\n  \"obstacles\": [[[1.0, 2.0], [3.0, 4.0]]],\n  \"query\": {\"start\": [1, 1], \"goal\": null}\n}";
        let m = SourceMap::build(text);
        assert_eq!(m.find("name"), Some(Position { line: 2, col: 11 }));
        assert_eq!(
            m.find("obstacles[0][1]"),
            Some(Position { line: 3, col: 30 })
        );
        assert_eq!(m.find("query.start"), Some(Position { line: 4, col: 22 }));
        assert_eq!(m.find("query.goal"), Some(Position { line: 4, col: 38 }));
    }

    #[test]
    fn regression_deeply_nested_brackets_do_not_overflow_the_stack() {
        // 100,000 levels: the recursive scanner used to overflow the stack
        // (and its paths took memory quadratic in the depth).
        let text = format!("(a: {}1{})", "[".repeat(100_000), "]".repeat(100_000));
        let m = SourceMap::build(&text);
        assert_eq!(m.find("a"), Some(Position { line: 1, col: 5 }));
        let some = format!("(a: {}1{})", "Some(".repeat(100_000), ")".repeat(100_000));
        assert_eq!(
            SourceMap::build(&some).find("a"),
            Some(Position { line: 1, col: 5 })
        );
    }

    #[test]
    fn regression_nested_block_comments_keep_positions_right() {
        let text = "( /* outer /* inner ( */ still comment [ */\n links: [1.0, 2.0] )";
        let m = SourceMap::build(text);
        assert_eq!(m.find("links[1]"), Some(Position { line: 2, col: 15 }));
        // Deep nesting: no overflow, and the value after it is found.
        let deep = format!("({}x{}\n a: 1)", "/*".repeat(50_000), "*/".repeat(50_000));
        assert_eq!(
            SourceMap::build(&deep).find("a"),
            Some(Position { line: 2, col: 5 })
        );
    }

    #[test]
    fn regression_raw_strings_holding_brackets_are_strings() {
        let text = "(name: r#\"a ( [ \" ]\"#, links: [1.0, 2.0])";
        let m = SourceMap::build(text);
        assert_eq!(m.find("links[1]"), Some(Position { line: 1, col: 37 }));
        assert_eq!(m.find("name"), Some(Position { line: 1, col: 8 }));
    }

    #[test]
    fn comments_and_strings_do_not_confuse_the_scanner() {
        let text = "( // a (comment [\n name: \"a ) ] ,\", /* ( */ links: [1.0, 2.0] )";
        let m = SourceMap::build(text);
        assert_eq!(m.find("links[1]"), Some(Position { line: 2, col: 40 }));
    }
}
