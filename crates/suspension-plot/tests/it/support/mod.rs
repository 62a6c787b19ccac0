//! A strict little XML reader for the tests: it checks well-formedness (balanced tags,
//! quoted and unique attributes, valid entity references, no raw `<`, `&` or `>` in text
//! or attribute values, one root element) and builds a tree to query. It knows only
//! what the renderer emits: an XML declaration, elements, attributes, text, comments.

#[derive(Debug, Clone)]
pub enum Child {
    Text(String),
    Element(Element),
}

#[derive(Debug, Clone)]
pub struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Child>,
}

impl Element {
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// A numeric attribute (panics with a clear message if missing or not a number).
    pub fn num(&self, name: &str) -> f64 {
        let v = self
            .attr(name)
            .unwrap_or_else(|| panic!("<{}> has no attribute {name}", self.name));
        v.parse()
            .unwrap_or_else(|_| panic!("<{}> {name}={v:?} is not a number", self.name))
    }

    pub fn has_class(&self, class: &str) -> bool {
        self.attr("class")
            .is_some_and(|c| c.split_whitespace().any(|x| x == class))
    }

    /// All text inside, children included, unescaped.
    pub fn text(&self) -> String {
        let mut out = String::new();
        for c in &self.children {
            match c {
                Child::Text(t) => out.push_str(t),
                Child::Element(e) => out.push_str(&e.text()),
            }
        }
        out
    }

    /// This element and every descendant, in document order.
    pub fn descendants(&self) -> Vec<&Element> {
        let mut out = vec![self];
        for c in &self.children {
            if let Child::Element(e) = c {
                out.extend(e.descendants());
            }
        }
        out
    }

    pub fn find_all(&self, name: &str) -> Vec<&Element> {
        self.descendants()
            .into_iter()
            .filter(|e| e.name == name)
            .collect()
    }

    pub fn with_class(&self, class: &str) -> Vec<&Element> {
        self.descendants()
            .into_iter()
            .filter(|e| e.has_class(class))
            .collect()
    }
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | ':' | '.')
}

struct Reader<'a> {
    s: &'a str,
    pos: usize,
}

impl Reader<'_> {
    fn rest(&self) -> &str {
        &self.s[self.pos..]
    }

    fn peek(&self) -> Option<char> {
        self.rest().chars().next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += c.len_utf8();
        Some(c)
    }

    fn err(&self, msg: &str) -> String {
        let start = self.pos.saturating_sub(40);
        let start = (0..=start)
            .rev()
            .find(|&i| self.s.is_char_boundary(i))
            .unwrap_or(0);
        let end = (self.pos + 40).min(self.s.len());
        let end = (end..=self.s.len())
            .find(|&i| self.s.is_char_boundary(i))
            .unwrap_or(self.s.len());
        format!("{msg} at byte {}: …{}…", self.pos, &self.s[start..end])
    }

    fn skip_ws(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.bump();
        }
    }

    fn name(&mut self) -> Result<String, String> {
        let start = self.pos;
        match self.peek() {
            Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
            _ => return Err(self.err("expected a name")),
        }
        while self.peek().is_some_and(is_name_char) {
            self.bump();
        }
        Ok(self.s[start..self.pos].to_string())
    }

    /// An entity reference after `&`, decoded.
    fn entity(&mut self) -> Result<char, String> {
        let end = self
            .rest()
            .find(';')
            .filter(|&i| i <= 10)
            .ok_or_else(|| self.err("unterminated entity reference"))?;
        let body = &self.rest()[..end];
        let c = match body {
            "amp" => '&',
            "lt" => '<',
            "gt" => '>',
            "quot" => '"',
            "apos" => '\'',
            _ if body.starts_with("#x") => u32::from_str_radix(&body[2..], 16)
                .ok()
                .and_then(char::from_u32)
                .ok_or_else(|| self.err("bad character reference"))?,
            _ if body.starts_with('#') => body[1..]
                .parse::<u32>()
                .ok()
                .and_then(char::from_u32)
                .ok_or_else(|| self.err("bad character reference"))?,
            _ => return Err(self.err(&format!("unknown entity &{body};"))),
        };
        self.pos += end + 1;
        Ok(c)
    }

    fn check_char(&self, c: char) -> Result<(), String> {
        if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') {
            return Err(self.err(&format!(
                "character U+{:04X} is not allowed in XML",
                c as u32
            )));
        }
        Ok(())
    }

    fn attr_value(&mut self) -> Result<String, String> {
        let quote = match self.bump() {
            Some(q @ ('"' | '\'')) => q,
            _ => return Err(self.err("attribute value must be quoted")),
        };
        let mut out = String::new();
        loop {
            match self.bump() {
                None => return Err(self.err("unterminated attribute value")),
                Some(c) if c == quote => return Ok(out),
                Some('<') => return Err(self.err("raw '<' in attribute value")),
                Some('&') => out.push(self.entity()?),
                Some(c) => {
                    self.check_char(c)?;
                    out.push(c);
                }
            }
        }
    }

    fn text(&mut self) -> Result<String, String> {
        let mut out = String::new();
        while let Some(c) = self.peek() {
            match c {
                '<' => break,
                '&' => {
                    self.bump();
                    out.push(self.entity()?);
                }
                '>' => return Err(self.err("raw '>' in text (the renderer escapes it)")),
                c => {
                    self.check_char(c)?;
                    self.bump();
                    out.push(c);
                }
            }
        }
        Ok(out)
    }

    fn element(&mut self) -> Result<Element, String> {
        if self.bump() != Some('<') {
            return Err(self.err("expected '<'"));
        }
        let name = self.name()?;
        let mut attrs: Vec<(String, String)> = Vec::new();
        loop {
            let had_ws = self.peek().is_some_and(char::is_whitespace);
            self.skip_ws();
            match self.peek() {
                Some('/') => {
                    self.bump();
                    if self.bump() != Some('>') {
                        return Err(self.err("expected '>' after '/'"));
                    }
                    return Ok(Element {
                        name,
                        attrs,
                        children: Vec::new(),
                    });
                }
                Some('>') => {
                    self.bump();
                    break;
                }
                Some(_) => {
                    if !had_ws {
                        return Err(self.err("attributes must be separated by white space"));
                    }
                    let n = self.name()?;
                    self.skip_ws();
                    if self.bump() != Some('=') {
                        return Err(self.err("expected '=' after attribute name"));
                    }
                    self.skip_ws();
                    let v = self.attr_value()?;
                    if attrs.iter().any(|(a, _)| *a == n) {
                        return Err(self.err(&format!("duplicate attribute {n}")));
                    }
                    attrs.push((n, v));
                }
                None => return Err(self.err("unterminated start tag")),
            }
        }
        let mut children = Vec::new();
        loop {
            let t = self.text()?;
            if !t.is_empty() {
                children.push(Child::Text(t));
            }
            if self.rest().starts_with("</") {
                self.pos += 2;
                let close = self.name()?;
                self.skip_ws();
                if self.bump() != Some('>') {
                    return Err(self.err("expected '>' in end tag"));
                }
                if close != name {
                    return Err(self.err(&format!("</{close}> closes <{name}>")));
                }
                return Ok(Element {
                    name,
                    attrs,
                    children,
                });
            } else if self.rest().starts_with("<!--") {
                let end = self
                    .rest()
                    .find("-->")
                    .ok_or_else(|| self.err("unterminated comment"))?;
                self.pos += end + 3;
            } else if self.rest().starts_with('<') {
                children.push(Child::Element(self.element()?));
            } else {
                return Err(self.err(&format!("<{name}> is never closed")));
            }
        }
    }
}

/// Parses a whole document; `Err` says what is wrong and where.
pub fn parse(doc: &str) -> Result<Element, String> {
    let mut r = Reader { s: doc, pos: 0 };
    if r.rest().starts_with("<?xml") {
        let end = r
            .rest()
            .find("?>")
            .ok_or_else(|| r.err("unterminated XML declaration"))?;
        r.pos += end + 2;
    }
    r.skip_ws();
    let root = r.element()?;
    r.skip_ws();
    if !r.rest().is_empty() {
        return Err(r.err("content after the root element"));
    }
    Ok(root)
}

/// Parses and panics with the reason when the document is not well-formed.
pub fn parse_ok(doc: &str) -> Element {
    parse(doc).unwrap_or_else(|e| panic!("not well-formed: {e}"))
}

/// The coordinates of an `M x y L x y …` path (as the renderer writes them), one
/// `Vec` per sub-path.
pub fn path_points(d: &str) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut i = 0;
    let b = d.as_bytes();
    while i < b.len() {
        let cmd = b[i] as char;
        i += 1;
        match cmd {
            'Z' => continue,
            'M' => out.push(Vec::new()),
            'L' => {}
            _ => panic!("unexpected path command {cmd:?} in {d:?}"),
        }
        let end = d[i..].find(['M', 'L', 'Z']).map_or(d.len(), |j| i + j);
        let nums: Vec<f64> = d[i..end]
            .split_whitespace()
            .map(|n| {
                n.parse()
                    .unwrap_or_else(|_| panic!("bad number {n:?} in path"))
            })
            .collect();
        assert_eq!(nums.len(), 2, "expected one point after {cmd} in {d:?}");
        out.last_mut()
            .expect("path starts with M")
            .push((nums[0], nums[1]));
        i = end;
    }
    out
}

/// The plot rectangles (x, y, width, height) from the clip paths, top to bottom.
pub fn plot_rects(root: &Element) -> Vec<(f64, f64, f64, f64)> {
    root.find_all("clipPath")
        .into_iter()
        .map(|c| {
            let r = c.find_all("rect")[0];
            (r.num("x"), r.num("y"), r.num("width"), r.num("height"))
        })
        .collect()
}

/// Texts of the elements with a class, in document order.
pub fn texts_with_class(root: &Element, class: &str) -> Vec<String> {
    root.with_class(class)
        .into_iter()
        .map(Element::text)
        .collect()
}
