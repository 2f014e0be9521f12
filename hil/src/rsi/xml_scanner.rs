//! A bounded, allocation-free scanner for the flat XML subset RSI speaks.
//!
//! Accepts: one root element, nested elements up to [`MAX_DEPTH`], attributes in single or
//! double quotes, text content, an XML declaration or processing instructions, comments.
//! Rejects with a typed error: DOCTYPE, CDATA, entity and character references, more than
//! [`MAX_ATTRIBUTES`] attributes on an element, more elements than the caller's limit, content
//! after the root. Work is linear in the input length; nothing is allocated.

use super::codec_error::RsiDecodeError;

/// Most attributes one element may carry.
pub const MAX_ATTRIBUTES: usize = 16;

/// Deepest element nesting accepted (root is depth 1).
pub const MAX_DEPTH: usize = 8;

/// One start tag: its name (a slice of the input) and depth. Its attributes stay in the
/// scanner ([`XmlScanner::attributes`]) so events are small to move.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StartTag<'a> {
    pub name: &'a str,
    /// Nesting depth of this element (root = 1).
    pub depth: usize,
}

/// A scanner event.
#[derive(Debug, Clone, Copy)]
pub(crate) enum XmlEvent<'a> {
    /// `<name a="v">` or `<name a="v"/>` (an empty element is followed by its `End`).
    Start(StartTag<'a>),
    /// Non-blank text, trimmed, inside the element at `depth`.
    Text { text: &'a str, depth: usize },
    /// End of the element at `depth`.
    End { depth: usize },
}

/// The scanner state.
pub(crate) struct XmlScanner<'a> {
    src: &'a str,
    pos: usize,
    stack: [&'a str; MAX_DEPTH],
    depth: usize,
    elements: usize,
    max_elements: usize,
    root_closed: bool,
    pending_end: bool,
    attributes: [(&'a str, &'a str); MAX_ATTRIBUTES],
    attribute_count: usize,
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n')
}

fn is_name_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'.' | b':')
}

impl<'a> XmlScanner<'a> {
    /// Scanner over `src` accepting at most `max_elements` elements.
    pub fn new(src: &'a str, max_elements: usize) -> Self {
        Self {
            src,
            pos: 0,
            stack: [""; MAX_DEPTH],
            depth: 0,
            elements: 0,
            max_elements,
            root_closed: false,
            pending_end: false,
            attributes: [("", ""); MAX_ATTRIBUTES],
            attribute_count: 0,
        }
    }

    /// Attributes of the last `Start` event as (name, raw value) pairs, in document order.
    pub fn attributes(&self) -> &[(&'a str, &'a str)] {
        &self.attributes[..self.attribute_count]
    }

    fn bytes(&self) -> &'a [u8] {
        self.src.as_bytes()
    }

    fn malformed(&self, reason: &'static str) -> RsiDecodeError {
        RsiDecodeError::Malformed {
            at: self.pos,
            reason,
        }
    }

    fn skip_space(&mut self) {
        let b = self.bytes();
        while self.pos < b.len() && is_space(b[self.pos]) {
            self.pos += 1;
        }
    }

    fn find(&self, pattern: &str) -> Option<usize> {
        self.src[self.pos..].find(pattern).map(|i| self.pos + i)
    }

    fn name(&mut self) -> Result<&'a str, RsiDecodeError> {
        let b = self.bytes();
        let start = self.pos;
        while self.pos < b.len() && is_name_byte(b[self.pos]) {
            self.pos += 1;
        }
        if self.pos == b.len() {
            return Err(RsiDecodeError::Truncated { what: "tag" });
        }
        if self.pos == start {
            return Err(self.malformed("expected a name"));
        }
        Ok(&self.src[start..self.pos])
    }

    /// Next event, `Ok(None)` at a well-formed end of input.
    pub fn next_event(&mut self) -> Result<Option<XmlEvent<'a>>, RsiDecodeError> {
        if self.pending_end {
            self.pending_end = false;
            let depth = self.depth;
            self.close_element();
            return Ok(Some(XmlEvent::End { depth }));
        }
        let b = self.bytes();
        loop {
            // Text up to the next '<'.
            let text_start = self.pos;
            while self.pos < b.len() && b[self.pos] != b'<' {
                self.pos += 1;
            }
            let text =
                self.src[text_start..self.pos].trim_matches(|c: char| c.is_ascii_whitespace());
            if !text.is_empty() {
                if self.depth == 0 {
                    return Err(RsiDecodeError::Malformed {
                        at: text_start,
                        reason: "text outside the root element",
                    });
                }
                if text.contains('&') {
                    return Err(RsiDecodeError::Unsupported {
                        at: text_start,
                        what: "entity reference",
                    });
                }
                if text.contains('>') {
                    return Err(RsiDecodeError::Malformed {
                        at: text_start,
                        reason: "'>' in text",
                    });
                }
                return Ok(Some(XmlEvent::Text {
                    text,
                    depth: self.depth,
                }));
            }
            if self.pos >= b.len() {
                if self.depth > 0 {
                    return Err(RsiDecodeError::Truncated { what: "element" });
                }
                if !self.root_closed {
                    return Err(RsiDecodeError::Truncated {
                        what: "root element",
                    });
                }
                return Ok(None);
            }
            // b[pos] == '<'
            let rest = &self.src[self.pos..];
            if rest.starts_with("<?") {
                match self.find("?>") {
                    Some(end) => self.pos = end + 2,
                    None => {
                        return Err(RsiDecodeError::Truncated {
                            what: "processing instruction",
                        })
                    }
                }
                continue;
            }
            if rest.starts_with("<!--") {
                match self.find("-->") {
                    Some(end) => self.pos = end + 3,
                    None => return Err(RsiDecodeError::Truncated { what: "comment" }),
                }
                continue;
            }
            if rest.starts_with("<!") {
                return Err(RsiDecodeError::Unsupported {
                    at: self.pos,
                    what: "DOCTYPE or CDATA",
                });
            }
            if rest.starts_with("</") {
                self.pos += 2;
                let name = self.name()?;
                self.skip_space();
                if self.pos >= b.len() {
                    return Err(RsiDecodeError::Truncated { what: "tag" });
                }
                if b[self.pos] != b'>' {
                    return Err(self.malformed("expected '>' after an end-tag name"));
                }
                if self.depth == 0 || self.stack[self.depth - 1] != name {
                    return Err(self.malformed("end tag does not match the open element"));
                }
                self.pos += 1;
                let depth = self.depth;
                self.close_element();
                return Ok(Some(XmlEvent::End { depth }));
            }
            return self.start_tag().map(Some);
        }
    }

    fn close_element(&mut self) {
        self.depth -= 1;
        if self.depth == 0 {
            self.root_closed = true;
        }
    }

    fn start_tag(&mut self) -> Result<XmlEvent<'a>, RsiDecodeError> {
        let b = self.bytes();
        if self.depth == 0 && self.root_closed {
            return Err(self.malformed("content after the root element"));
        }
        self.pos += 1;
        let name = self.name()?;
        let tag = StartTag {
            name,
            depth: self.depth + 1,
        };
        self.attribute_count = 0;
        loop {
            let before = self.pos;
            self.skip_space();
            if self.pos >= b.len() {
                return Err(RsiDecodeError::Truncated { what: "tag" });
            }
            match b[self.pos] {
                b'>' => {
                    self.pos += 1;
                    self.open_element(name)?;
                    return Ok(XmlEvent::Start(tag));
                }
                b'/' => {
                    self.pos += 1;
                    if self.pos >= b.len() {
                        return Err(RsiDecodeError::Truncated { what: "tag" });
                    }
                    if b[self.pos] != b'>' {
                        return Err(self.malformed("expected '>' after '/'"));
                    }
                    self.pos += 1;
                    self.open_element(name)?;
                    self.pending_end = true;
                    return Ok(XmlEvent::Start(tag));
                }
                _ => {
                    if self.pos == before {
                        return Err(self.malformed("expected whitespace before an attribute"));
                    }
                    let attr = self.name()?;
                    self.skip_space();
                    if self.pos >= b.len() {
                        return Err(RsiDecodeError::Truncated { what: "tag" });
                    }
                    if b[self.pos] != b'=' {
                        return Err(self.malformed("expected '=' after an attribute name"));
                    }
                    self.pos += 1;
                    self.skip_space();
                    if self.pos >= b.len() {
                        return Err(RsiDecodeError::Truncated { what: "tag" });
                    }
                    let quote = b[self.pos];
                    if quote != b'"' && quote != b'\'' {
                        return Err(self.malformed("attribute value is not quoted"));
                    }
                    self.pos += 1;
                    let value_start = self.pos;
                    while self.pos < b.len() && b[self.pos] != quote {
                        match b[self.pos] {
                            b'<' => return Err(self.malformed("'<' in an attribute value")),
                            b'&' => {
                                return Err(RsiDecodeError::Unsupported {
                                    at: self.pos,
                                    what: "entity reference",
                                })
                            }
                            _ => self.pos += 1,
                        }
                    }
                    if self.pos >= b.len() {
                        return Err(RsiDecodeError::Truncated {
                            what: "attribute value",
                        });
                    }
                    let value = &self.src[value_start..self.pos];
                    self.pos += 1;
                    if self.attribute_count == MAX_ATTRIBUTES {
                        return Err(RsiDecodeError::TooManyAttributes {
                            max: MAX_ATTRIBUTES,
                        });
                    }
                    self.attributes[self.attribute_count] = (attr, value);
                    self.attribute_count += 1;
                }
            }
        }
    }

    fn open_element(&mut self, name: &'a str) -> Result<(), RsiDecodeError> {
        self.elements += 1;
        if self.elements > self.max_elements {
            return Err(RsiDecodeError::TooManyElements {
                max: self.max_elements,
            });
        }
        if self.depth == MAX_DEPTH {
            return Err(RsiDecodeError::TooDeep { max: MAX_DEPTH });
        }
        self.stack[self.depth] = name;
        self.depth += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collect(src: &str) -> Result<Vec<String>, RsiDecodeError> {
        let mut s = XmlScanner::new(src, 64);
        let mut out = Vec::new();
        while let Some(e) = s.next_event()? {
            out.push(match e {
                XmlEvent::Start(t) => format!("S{}:{}:{:?}", t.depth, t.name, s.attributes()),
                XmlEvent::Text { text, depth } => format!("T{depth}:{text}"),
                XmlEvent::End { depth } => format!("E{depth}"),
            });
        }
        Ok(out)
    }

    #[test]
    fn scans_nested_empty_and_text_elements() {
        // Expected events written out by hand from the document.
        let ev = collect("<?xml version=\"1.0\"?><Rob Type='KUKA'><A x=\"1\" y = \"2\"/><!-- c --><IPOC> 7 </IPOC></Rob>\n")
            .unwrap();
        assert_eq!(
            ev,
            vec![
                "S1:Rob:[(\"Type\", \"KUKA\")]",
                "S2:A:[(\"x\", \"1\"), (\"y\", \"2\")]",
                "E2",
                "S2:IPOC:[]",
                "T2:7",
                "E2",
                "E1"
            ]
        );
    }

    #[test]
    fn rejects_bad_structure_with_typed_errors() {
        assert!(matches!(
            collect("<Rob><A></B></Rob>"),
            Err(RsiDecodeError::Malformed { .. })
        ));
        assert!(matches!(
            collect("<Rob><A x=\"1"),
            Err(RsiDecodeError::Truncated { .. })
        ));
        assert!(matches!(
            collect("<Rob>"),
            Err(RsiDecodeError::Truncated { what: "element" })
        ));
        assert!(matches!(collect(""), Err(RsiDecodeError::Truncated { .. })));
        assert!(matches!(
            collect("<Rob/><Rob/>"),
            Err(RsiDecodeError::Malformed { .. })
        ));
        assert!(matches!(
            collect("<!DOCTYPE x><Rob/>"),
            Err(RsiDecodeError::Unsupported { .. })
        ));
        assert!(matches!(
            collect("<Rob a=\"&lt;\"/>"),
            Err(RsiDecodeError::Unsupported { .. })
        ));
        assert!(matches!(
            collect("<Rob a=1/>"),
            Err(RsiDecodeError::Malformed { .. })
        ));
        let deep = "<a>".repeat(MAX_DEPTH + 1);
        assert!(matches!(
            collect(&deep),
            Err(RsiDecodeError::TooDeep { .. })
        ));
        let many = format!("<Rob{}/>", " a=\"1\"".repeat(MAX_ATTRIBUTES + 1));
        assert!(matches!(
            collect(&many),
            Err(RsiDecodeError::TooManyAttributes { .. })
        ));
        let wide = format!("<Rob>{}</Rob>", "<a/>".repeat(64));
        assert!(matches!(
            collect(&wide),
            Err(RsiDecodeError::TooManyElements { max: 64 })
        ));
    }
}
