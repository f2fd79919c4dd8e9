//! The XML layer: one pass of quick-xml over the text into a flat element
//! tree with the line of every element.
//!
//! The tree is an arena (elements refer to their children by index), so
//! neither building nor dropping it recurses: no input depth can overflow
//! the stack. The same pass refuses unexpanded xacro (a `xacro:` element,
//! or a `${...}` expression in an attribute value or in text), which would
//! otherwise load as a smaller robot.

use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;

use super::UrdfError;

/// Deepest element nesting accepted. URDF needs about 5 levels
/// (robot/link/visual/geometry/mesh); a deeper file is not URDF, and the
/// limit bounds the work spent on one.
pub(super) const MAX_NESTING: usize = 64;

/// One XML element.
#[derive(Debug)]
pub(super) struct Element {
    /// The qualified name (`link`, `gazebo`, `sensor:camera`).
    pub name: String,
    /// The attributes, unescaped, in file order.
    pub attributes: Vec<(String, String)>,
    /// The 1-based line of the element's start tag.
    pub line: usize,
    /// Indices of the child elements in [`Document::elements`], in file order.
    pub children: Vec<usize>,
}

impl Element {
    /// The value of attribute `name`, if present.
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
}

/// A parsed document; element 0 is the root element.
#[derive(Debug)]
pub(super) struct Document {
    /// Every element, parents before their children.
    pub elements: Vec<Element>,
}

/// Counts lines incrementally, so that the whole pass stays linear.
struct Lines<'a> {
    bytes: &'a [u8],
    offset: usize,
    line: usize,
}

impl Lines<'_> {
    /// The 1-based line of byte `offset` (offsets must not decrease).
    fn at(&mut self, offset: u64) -> usize {
        let offset = usize::try_from(offset).map_or(self.bytes.len(), |o| o.min(self.bytes.len()));
        if offset > self.offset {
            self.line += self.bytes[self.offset..offset]
                .iter()
                .filter(|&&b| b == b'\n')
                .count();
            self.offset = offset;
        }
        self.line
    }
}

fn xacro_expression(line: usize, text: &str) -> Result<(), UrdfError> {
    match text.find("${") {
        Some(k) => {
            let end = text[k..].find('}').map_or(text.len(), |e| k + e + 1);
            let shown: String = text[k..end].chars().take(60).collect();
            Err(UrdfError::Xacro {
                line,
                what: format!("the expression `{shown}`"),
            })
        }
        None => Ok(()),
    }
}

fn element(
    start: &BytesStart<'_>,
    line: usize,
    reader: &Reader<&[u8]>,
) -> Result<Element, UrdfError> {
    let xml = |message: String| UrdfError::Xml { line, message };
    let name = String::from_utf8_lossy(start.name().as_ref()).into_owned();
    if name.starts_with("xacro:") {
        return Err(UrdfError::Xacro {
            line,
            what: format!("the element <{name}>"),
        });
    }
    let mut attributes = Vec::new();
    for a in start.attributes() {
        let a = a.map_err(|e| xml(format!("<{name}>: {e}")))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .decode_and_unescape_value(reader.decoder())
            .map_err(|e| xml(format!("<{name} {key}>: {e}")))?
            .into_owned();
        xacro_expression(line, &value)?;
        attributes.push((key, value));
    }
    Ok(Element {
        name,
        attributes,
        line,
        children: Vec::new(),
    })
}

/// Parses `text` into a [`Document`] whose root element is `<robot>`.
pub(super) fn parse(text: &str) -> Result<Document, UrdfError> {
    let mut reader = Reader::from_str(text);
    let mut lines = Lines {
        bytes: text.as_bytes(),
        offset: 0,
        line: 1,
    };
    let mut elements: Vec<Element> = Vec::new();
    // Open elements, innermost last.
    let mut open: Vec<usize> = Vec::new();
    loop {
        let start = reader.buffer_position();
        let event = reader.read_event().map_err(|e| UrdfError::Xml {
            line: lines.at(reader.error_position()),
            message: e.to_string(),
        })?;
        let line = lines.at(start);
        match event {
            Event::Start(ref s) | Event::Empty(ref s) => {
                let e = element(s, line, &reader)?;
                let index = elements.len();
                match open.last() {
                    Some(&p) => elements[p].children.push(index),
                    None if elements.is_empty() => {
                        if e.name != "robot" {
                            return Err(UrdfError::Xml {
                                line,
                                message: format!(
                                    "the root element is <{}>, a URDF's is <robot>",
                                    e.name
                                ),
                            });
                        }
                    }
                    None => {
                        return Err(UrdfError::Xml {
                            line,
                            message: format!(
                                "<{}> after the end of <robot>: a URDF has one root element",
                                e.name
                            ),
                        });
                    }
                }
                if matches!(event, Event::Start(_)) {
                    if open.len() >= MAX_NESTING {
                        return Err(UrdfError::Xml {
                            line,
                            message: format!(
                                "elements are nested deeper than {MAX_NESTING} levels"
                            ),
                        });
                    }
                    open.push(elements.len());
                }
                elements.push(e);
            }
            Event::End(_) => {
                open.pop();
            }
            Event::Text(t) => {
                if let Ok(s) = t.decode() {
                    xacro_expression(line, &s)?;
                }
            }
            Event::CData(t) => xacro_expression(line, &String::from_utf8_lossy(&t))?,
            Event::Eof => break,
            // Comments, declarations, processing instructions, entity
            // references in text: nothing a URDF carries.
            _ => {}
        }
    }
    if let Some(&e) = open.last() {
        let e = &elements[e];
        return Err(UrdfError::Xml {
            line: e.line,
            message: format!("<{}> is not closed before the end of the text", e.name),
        });
    }
    if elements.is_empty() {
        return Err(UrdfError::Xml {
            line: lines.at(text.len() as u64),
            message: "no <robot> element".to_owned(),
        });
    }
    Ok(Document { elements })
}
