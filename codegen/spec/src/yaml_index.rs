//! An index from YAML path (`cylinders.boom.bore`, `can.messages[2].id`) to the line and
//! column of the node, for the semantic errors that serde_yaml cannot place: it only knows
//! locations while it fails, and a value that parsed fine has none.
//!
//! Built from yaml-rust2's event stream, which reports a marker for every event and does not
//! expand aliases, so a hostile alias tree costs linear time here.

use std::collections::HashMap;

use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::Marker;

use crate::diagnostics::Location;

#[derive(Clone, Copy, Debug)]
struct Entry {
    /// Where the key of this node stands (mapping entries only).
    key: Option<Location>,
    /// Where the value starts.
    value: Location,
    collection: bool,
}

/// Path → location of every node of the first document.
#[derive(Clone, Debug, Default)]
pub struct SourceIndex {
    entries: HashMap<String, Entry>,
}

fn loc(mark: &Marker) -> Location {
    // yaml-rust2 counts lines from 1 and columns from 0.
    Location { line: mark.line(), column: mark.col() + 1 }
}

impl SourceIndex {
    /// Indexes `text`; returns `None` when the text is not YAML that yaml-rust2 can parse
    /// (serde_yaml reports the syntax error itself in that case).
    pub fn build(text: &str) -> Option<SourceIndex> {
        let mut builder = Builder::default();
        let mut parser = Parser::new_from_str(text);
        parser.load(&mut builder, false).ok()?;
        Some(SourceIndex { entries: builder.entries })
    }

    /// Where the node at `path` is: the key for a mapping entry whose value is a collection,
    /// else the value. A path that does not exist (an omitted optional field, a node under
    /// an alias) falls back to the nearest ancestor that does, and finally to 1:1.
    pub fn locate(&self, path: &str) -> Location {
        let mut p = path;
        while !p.is_empty() {
            if let Some(e) = self.entries.get(p) {
                return match (e.collection, e.key) {
                    (true, Some(k)) => k,
                    _ => e.value,
                };
            }
            p = parent(p).unwrap_or("");
        }
        Location::START
    }

    /// The location of the key of `path` (for "this entry should not be here" messages).
    pub fn locate_key(&self, path: &str) -> Location {
        match self.entries.get(path).and_then(|e| e.key) {
            Some(k) => k,
            None => self.locate(path),
        }
    }

    /// Whether the document has a node at `path`.
    pub fn contains(&self, path: &str) -> bool {
        self.entries.contains_key(path)
    }
}

/// `a.b[2].c` → `a.b[2]` → `a.b` → `a` → none.
fn parent(path: &str) -> Option<&str> {
    if path.is_empty() {
        return None;
    }
    let cut = path.rfind(['.', '[']).unwrap_or(0);
    Some(&path[..cut])
}

enum Frame {
    Mapping {
        path: String,
        key: Option<(String, Location)>,
        complex_key_depth: usize,
    },
    Sequence {
        path: String,
        next: usize,
    },
    /// A collection used as a mapping key: indexed by nobody.
    Ignored,
}

#[derive(Default)]
struct Builder {
    stack: Vec<Frame>,
    entries: HashMap<String, Entry>,
    documents: usize,
}

impl Builder {
    /// The path and key location a new value node gets, and advances the parent.
    /// `None` when the node is a mapping key (or inside an ignored subtree).
    fn place_value(&mut self) -> Option<(String, Option<Location>)> {
        match self.stack.last_mut() {
            None => Some((String::new(), None)),
            Some(Frame::Sequence { path, next }) => {
                let p = format!("{path}[{next}]");
                *next += 1;
                Some((p, None))
            }
            Some(Frame::Mapping { path, key, .. }) => {
                let (k, at) = key.take()?;
                let p = if path.is_empty() { k } else { format!("{path}.{k}") };
                Some((p, Some(at)))
            }
            Some(Frame::Ignored) => None,
        }
    }

    fn expecting_key(&self) -> bool {
        matches!(self.stack.last(), Some(Frame::Mapping { key: None, .. }))
    }
}

impl MarkedEventReceiver for Builder {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        if self.documents > 1 {
            return;
        }
        match ev {
            Event::DocumentStart => self.documents += 1,
            Event::Scalar(text, ..) => {
                if self.expecting_key() {
                    if let Some(Frame::Mapping { key, .. }) = self.stack.last_mut() {
                        *key = Some((text, loc(&mark)));
                    }
                } else if let Some((path, key)) = self.place_value() {
                    self.entries.insert(path, Entry { key, value: loc(&mark), collection: false });
                }
            }
            Event::Alias(_) => {
                if self.expecting_key() {
                    // An alias used as a key: give it a name nobody asks for.
                    if let Some(Frame::Mapping { key, .. }) = self.stack.last_mut() {
                        *key = Some(("*alias".into(), loc(&mark)));
                    }
                } else if let Some((path, key)) = self.place_value() {
                    self.entries.insert(path, Entry { key, value: loc(&mark), collection: false });
                }
            }
            Event::MappingStart(..) | Event::SequenceStart(..) => {
                let is_map = matches!(ev, Event::MappingStart(..));
                if self.expecting_key() {
                    if let Some(Frame::Mapping { complex_key_depth, .. }) = self.stack.last_mut() {
                        *complex_key_depth += 1;
                    }
                    self.stack.push(Frame::Ignored);
                    return;
                }
                match self.place_value() {
                    Some((path, key)) => {
                        self.entries.insert(path.clone(), Entry { key, value: loc(&mark), collection: true });
                        self.stack.push(if is_map {
                            Frame::Mapping { path, key: None, complex_key_depth: 0 }
                        } else {
                            Frame::Sequence { path, next: 0 }
                        });
                    }
                    None => self.stack.push(Frame::Ignored),
                }
            }
            Event::MappingEnd | Event::SequenceEnd => {
                let popped = self.stack.pop();
                if matches!(popped, Some(Frame::Ignored)) {
                    // The end of a complex key: the next node is its value, which we skip.
                    if let Some(Frame::Mapping { key, complex_key_depth, .. }) = self.stack.last_mut()
                        && *complex_key_depth > 0
                    {
                        *complex_key_depth -= 1;
                        *key = Some(("?complex".into(), loc(&mark)));
                    }
                }
            }
            Event::Nothing | Event::StreamStart | Event::StreamEnd | Event::DocumentEnd => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "\
machine:
  name: pc05
cylinders:
  boom:
    bore: 60 mm
    pins: [1, 2]
list:
  - name: a
    id: 1
  - name: b
";

    #[test]
    fn scalars_point_at_their_value() {
        let ix = SourceIndex::build(DOC).unwrap();
        assert_eq!(ix.locate("machine.name"), Location { line: 2, column: 9 });
        assert_eq!(ix.locate("cylinders.boom.bore"), Location { line: 5, column: 11 });
        assert_eq!(ix.locate("cylinders.boom.pins[1]"), Location { line: 6, column: 15 });
        assert_eq!(ix.locate("list[1].name"), Location { line: 10, column: 11 });
    }

    #[test]
    fn collections_point_at_their_key() {
        let ix = SourceIndex::build(DOC).unwrap();
        assert_eq!(ix.locate("cylinders.boom"), Location { line: 4, column: 3 });
        assert_eq!(ix.locate("cylinders.boom.pins"), Location { line: 6, column: 5 });
    }

    #[test]
    fn missing_paths_fall_back_to_the_nearest_ancestor() {
        let ix = SourceIndex::build(DOC).unwrap();
        assert_eq!(ix.locate("cylinders.boom.stroke"), Location { line: 4, column: 3 });
        assert_eq!(ix.locate("nothing.at.all"), Location::START);
    }

    #[test]
    fn aliases_are_located_at_the_alias() {
        let ix = SourceIndex::build("a: &x [1, 2]\nb: *x\n").unwrap();
        assert_eq!(ix.locate("b"), Location { line: 2, column: 4 });
        assert_eq!(ix.locate("b[0]"), Location { line: 2, column: 4 });
    }

    #[test]
    fn complex_keys_do_not_confuse_the_index() {
        let ix = SourceIndex::build("? [a, b]\n: 1\nc: 2\n").unwrap();
        assert_eq!(ix.locate("c"), Location { line: 3, column: 4 });
    }

    #[test]
    fn parents() {
        assert_eq!(parent("a.b[2].c"), Some("a.b[2]"));
        assert_eq!(parent("a.b[2]"), Some("a.b"));
        assert_eq!(parent("a"), Some(""));
        assert_eq!(parent(""), None);
    }
}
