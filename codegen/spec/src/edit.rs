//! Rewrites numbers in a spec's YAML text in place, keeping everything else — comments,
//! layout, the units each number was written in — and marking each changed line with where
//! its new value came from (issue 22: `identify --out` and `simulate --perturb`'s
//! `plant.yaml`). A spec is a document people annotate line by line, so it is edited as text
//! at the positions yaml-rust2 reports, never re-serialised.

use std::collections::HashMap;

use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::{Marker, TScalarStyle};

use crate::LoadedSpec;
use crate::ir::LinkInertia;
use crate::units::split_quantity;

/// What to do to the number at a path.
#[derive(Clone, Debug, PartialEq)]
pub enum Change {
    /// Multiply it, keeping its unit.
    Scale(f64),
    /// Replace it by this SI value, written in the old value's unit with `digits`
    /// significant digits.
    Set { si: f64, digits: usize },
    /// Replace it by this text (a file name), as is.
    Text(String),
}

/// One number to change.
#[derive(Clone, Debug, PartialEq)]
pub struct Edit {
    /// The YAML path, as diagnostics spell it (`linkage.boom.mass`,
    /// `linkage.boom.centre_of_mass[0]`).
    pub path: String,
    pub change: Change,
    /// Where the new value came from, for the line's comment.
    pub note: String,
}

/// A new entry in a block mapping, written before the mapping's first entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Insertion {
    /// The mapping's path (`linkage`).
    pub parent: String,
    pub key: String,
    /// The value on the key's line; `None` when `children` make a nested block.
    pub value: Option<String>,
    /// Lines of a nested block, each indented two spaces below the key.
    pub children: Vec<String>,
    pub note: String,
}

/// Where a scalar or an entry stands in the text.
#[derive(Clone, Debug)]
struct Node {
    /// Byte offset of the value's first character.
    start: usize,
    /// The scalar's text, for plain scalars.
    plain: Option<String>,
    /// Byte offset of the key, for mapping entries.
    key: Option<usize>,
}

/// Applies `edits` and `insertions` to `text`; an error names the path that could not be
/// edited and why. No edit is applied unless all can be.
pub fn apply(text: &str, edits: &[Edit], insertions: &[Insertion]) -> Result<String, String> {
    let nodes = index(text)?;
    // (start, end, replacement, (note, the old value)) per edit.
    let mut spans: Vec<(usize, usize, String, (String, String))> = Vec::new();
    for e in edits {
        let node = nodes.get(&e.path).ok_or_else(|| format!("{}: the spec has no value there", e.path))?;
        let old = node
            .plain
            .as_deref()
            .ok_or_else(|| format!("{}: the value is quoted, a collection or spans lines; write it plain", e.path))?;
        let quantity =
            || split_quantity(old).map_err(|why| format!("{}: {old:?} is not a number with a unit ({why})", e.path));
        let with_unit = |value: String, unit: &str| if unit.is_empty() { value } else { format!("{value} {unit}") };
        let new = match &e.change {
            Change::Text(text) => text.clone(),
            &Change::Scale(k) => {
                let (number, unit, _) = quantity()?;
                with_unit(significant(number * k, 10), unit)
            }
            &Change::Set { si, digits } => {
                let (_, unit, factor) = quantity()?;
                with_unit(significant(si / factor, digits), unit)
            }
        };
        spans.push((node.start, node.start + old.len(), new, (e.note.clone(), old.to_owned())));
    }
    spans.sort_by_key(|s| s.0);
    if let Some(w) = spans.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(format!("two edits of the value at byte {}", w[0].0));
    }
    let mut out = String::with_capacity(text.len() + 64 * (edits.len() + insertions.len()));
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        let end = at + line.len();
        let mine: Vec<_> = spans.iter().filter(|s| s.0 >= at && s.0 < end).collect();
        for ins in insertions.iter().filter(|i| insertion_point(text, &nodes, i) == Some(at)) {
            out.push_str(&render_insertion(line, ins));
        }
        if mine.is_empty() {
            out.push_str(line);
        } else {
            out.push_str(&rewrite_line(line, at, &mine));
        }
        at = end;
    }
    for ins in insertions {
        if insertion_point(text, &nodes, ins).is_none() {
            return Err(format!("{}: not a block mapping with entries; cannot add {} to it", ins.parent, ins.key));
        }
    }
    Ok(out)
}

/// The byte offset of the start of the line of `ins.parent`'s first entry, if it is a
/// block mapping (its entries on lines of their own).
fn insertion_point(text: &str, nodes: &HashMap<String, Node>, ins: &Insertion) -> Option<usize> {
    nodes.get(&ins.parent)?;
    let prefix = if ins.parent.is_empty() { String::new() } else { format!("{}.", ins.parent) };
    let first = nodes
        .iter()
        .filter(|(p, _)| p.strip_prefix(&prefix).is_some_and(|rest| !rest.contains(['.', '['])))
        .filter_map(|(_, n)| n.key)
        .min()?;
    let line_start = text[..first].rfind('\n').map_or(0, |i| i + 1);
    text[line_start..first].chars().all(|c| c == ' ').then_some(line_start)
}

fn render_insertion(first_entry_line: &str, ins: &Insertion) -> String {
    let indent: String = first_entry_line.chars().take_while(|c| *c == ' ').collect();
    let mut s = match &ins.value {
        Some(v) => format!("{indent}{}: {v}  # {}\n", ins.key, ins.note),
        None => format!("{indent}{}:  # {}\n", ins.key, ins.note),
    };
    for child in &ins.children {
        s.push_str(&format!("{indent}  {child}\n"));
    }
    s
}

/// The line with its spans replaced and its comment saying what changed.
fn rewrite_line(line: &str, at: usize, spans: &[&(usize, usize, String, (String, String))]) -> String {
    let (body, newline) = match line.strip_suffix('\n') {
        Some(b) => (b, "\n"),
        None => (line, ""),
    };
    let last_end = spans.iter().map(|s| s.1 - at).max().unwrap_or(0);
    let comment_at = body[last_end..].find(" #").map(|i| i + last_end);
    let (code, comment) = match comment_at {
        Some(i) => (&body[..i], Some(body[i + 2..].trim())),
        None => (body, None),
    };
    let mut new = String::new();
    let mut from = 0;
    for s in spans {
        new.push_str(&code[from..s.0 - at]);
        new.push_str(&s.2);
        from = s.1 - at;
    }
    new.push_str(code[from..].trim_end());
    // The comment stays in its column when the new code leaves room for it.
    let column = comment_at.map_or(0, |i| body[..=i].chars().count());
    let width = new.chars().count();
    new.push_str(&" ".repeat(column.saturating_sub(width).max(2)));
    // "note, was a, b" for the values of one note, "; " between notes.
    let mut notes: Vec<(String, Vec<&str>)> = Vec::new();
    for s in spans {
        match notes.last_mut() {
            Some((note, olds)) if *note == s.3.0 => olds.push(&s.3.1),
            _ => notes.push((s.3.0.clone(), vec![&s.3.1])),
        }
    }
    let notes: Vec<String> = notes.iter().map(|(n, olds)| format!("{n}, was {}", olds.join(", "))).collect();
    let mut marked = format!("{new}# {}", notes.join("; "));
    if let Some(c) = comment.filter(|c| !c.is_empty()) {
        marked.push_str(". ");
        marked.push_str(c);
    }
    marked.push_str(newline);
    marked
}

/// `x` with `digits` significant digits, in the shortest form that keeps them.
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let exponent = x.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
    if (-4..15).contains(&exponent) {
        let s = format!("{x:.decimals$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_owned() } else { s }
    } else {
        let s = format!("{x:.prec$e}", prec = digits.saturating_sub(1));
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            _ => s,
        }
    }
}

/// Every node of the first document by path.
fn index(text: &str) -> Result<HashMap<String, Node>, String> {
    // yaml-rust2's markers count characters; the edits need byte offsets.
    let bytes: Vec<usize> = text.char_indices().map(|(b, _)| b).chain([text.len()]).collect();
    let mut b = Builder { nodes: HashMap::new(), stack: Vec::new(), text, bytes };
    Parser::new_from_str(text).load(&mut b, false).map_err(|e| format!("the spec is not YAML: {e}"))?;
    Ok(b.nodes)
}

enum Frame {
    Mapping { path: String, key: Option<(String, usize)> },
    Sequence { path: String, next: usize },
    Skipped,
}

struct Builder<'a> {
    nodes: HashMap<String, Node>,
    stack: Vec<Frame>,
    text: &'a str,
    /// The byte offset of each character.
    bytes: Vec<usize>,
}

impl Builder<'_> {
    /// The path of a new value node and its key's offset; `None` for a key or a node in a
    /// skipped subtree.
    fn place(&mut self) -> Option<(String, Option<usize>)> {
        match self.stack.last_mut() {
            None => Some((String::new(), None)),
            Some(Frame::Sequence { path, next }) => {
                *next += 1;
                Some((format!("{path}[{}]", *next - 1), None))
            }
            Some(Frame::Mapping { path, key }) => {
                let (k, at) = key.take()?;
                Some((if path.is_empty() { k } else { format!("{path}.{k}") }, Some(at)))
            }
            Some(Frame::Skipped) => None,
        }
    }

    fn expecting_key(&self) -> bool {
        matches!(self.stack.last(), Some(Frame::Mapping { key: None, .. }))
    }
}

impl MarkedEventReceiver for Builder<'_> {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        let start = self.bytes.get(mark.index()).copied().unwrap_or(self.text.len());
        match ev {
            Event::Scalar(value, style, ..) => {
                if self.expecting_key() {
                    if let Some(Frame::Mapping { key, .. }) = self.stack.last_mut() {
                        *key = Some((value, start));
                    }
                } else if let Some((path, key)) = self.place() {
                    // A plain scalar on one line is its own text at its marker.
                    let plain =
                        (style == TScalarStyle::Plain && self.text[start..].starts_with(&value)).then_some(value);
                    self.nodes.insert(path, Node { start, plain, key });
                }
            }
            Event::MappingStart(..) | Event::SequenceStart(..) => {
                if self.expecting_key() {
                    self.stack.push(Frame::Skipped);
                    return;
                }
                let frame = match self.place() {
                    Some((path, key)) => {
                        self.nodes.insert(path.clone(), Node { start, plain: None, key });
                        if matches!(ev, Event::MappingStart(..)) {
                            Frame::Mapping { path, key: None }
                        } else {
                            Frame::Sequence { path, next: 0 }
                        }
                    }
                    None => Frame::Skipped,
                };
                self.stack.push(frame);
            }
            Event::MappingEnd | Event::SequenceEnd => {
                self.stack.pop();
            }
            Event::Alias(_) => {
                let _ = self.place();
            }
            _ => {}
        }
    }
}

/// The YAML keys of the three links' bodies (and of their cylinders).
pub const BODIES: [&str; 3] = ["boom", "arm", "bucket"];

fn changed(old: f64, new: f64) -> bool {
    (new - old).abs() > 1e-12 * old.abs().max(new.abs())
}

/// The edits that give a spec's links the mass properties `links`: in place where the YAML
/// gives them (a body of `linkage`, or an entry of a sidecar's `linkage.inertias`), and as
/// new entries of `linkage.inertias` for the links a URDF gives. Unchanged values stay as
/// they are.
pub fn link_inertias(
    loaded: &LoadedSpec,
    links: &[LinkInertia; 3],
    digits: usize,
    note: &str,
) -> Result<(Vec<Edit>, Vec<Insertion>), String> {
    let (mut edits, mut missing) = (Vec::new(), Vec::new());
    for (k, body) in BODIES.iter().enumerate() {
        let base = [format!("linkage.{body}"), format!("linkage.inertias.{body}")]
            .into_iter()
            .find(|b| loaded.index.contains(&format!("{b}.mass")));
        let (old, new) = (&loaded.spec.linkage.links[k], &links[k]);
        let Some(base) = base else {
            missing.push((
                body.to_string(),
                format!(
                    "{{ mass: {} kg, centre_of_mass: [{} m, {} m], pitch_inertia: {} kg m^2 }}",
                    significant(new.mass, digits),
                    significant(new.centre_of_mass[0], digits),
                    significant(new.centre_of_mass[1], digits),
                    significant(new.pitch_inertia, digits)
                ),
            ));
            continue;
        };
        if loaded.index.contains(&format!("{base}.inertia_tensor")) {
            return Err(format!(
                "{base}.inertia_tensor: the new pitch inertia cannot be written into a tensor; give pitch_inertia instead"
            ));
        }
        let values = [
            ("mass", old.mass, new.mass),
            ("centre_of_mass[0]", old.centre_of_mass[0], new.centre_of_mass[0]),
            ("centre_of_mass[1]", old.centre_of_mass[1], new.centre_of_mass[1]),
            ("pitch_inertia", old.pitch_inertia, new.pitch_inertia),
        ];
        for (field, old, new) in values {
            if changed(old, new) {
                edits.push(Edit {
                    path: format!("{base}.{field}"),
                    change: Change::Set { si: new, digits },
                    note: note.to_owned(),
                });
            }
        }
    }
    let insertions = if missing.is_empty() {
        Vec::new()
    } else if loaded.index.contains("linkage.inertias") {
        missing
            .into_iter()
            .map(|(key, value)| Insertion {
                parent: "linkage.inertias".into(),
                key,
                value: Some(value),
                children: Vec::new(),
                note: note.to_owned(),
            })
            .collect()
    } else {
        vec![Insertion {
            parent: "linkage".into(),
            key: "inertias".into(),
            value: None,
            children: missing.into_iter().map(|(key, value)| format!("{key}: {value}")).collect(),
            note: format!("{note}; these replace the URDF's inertials"),
        }]
    };
    Ok((edits, insertions))
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "\
# a machine, λ = 0.9
linkage:
  urdf: m.urdf                   # the linkage
  boom:
    mass: 165.7 kg               # DER: 227.343 kg × λ³
    centre_of_mass: [0.923 m, 0.346 m]
cylinders:
  boom:
    bore: 60 mm
";

    #[test]
    fn a_set_value_keeps_its_unit_and_the_comment() {
        let e = Edit {
            path: "cylinders.boom.bore".into(),
            change: Change::Set { si: 0.0625, digits: 4 },
            note: "n".into(),
        };
        let out = apply(DOC, &[e], &[]).unwrap();
        assert!(out.contains("    bore: 62.5 mm  # n, was 60 mm\n"), "{out}");
        let e = Edit { path: "linkage.boom.mass".into(), change: Change::Scale(1.2), note: "plant".into() };
        let out = apply(DOC, &[e], &[]).unwrap();
        assert!(
            out.contains("    mass: 198.84 kg              # plant, was 165.7 kg. DER: 227.343 kg × λ³\n"),
            "{out}"
        );
        assert!(out.starts_with("# a machine, λ = 0.9\n"));
    }

    #[test]
    fn two_values_on_a_line_share_its_comment() {
        let edits = [0, 1].map(|i| Edit {
            path: format!("linkage.boom.centre_of_mass[{i}]"),
            change: Change::Set { si: 0.5 + f64::from(i), digits: 3 },
            note: format!("x{i}"),
        });
        let out = apply(DOC, &edits, &[]).unwrap();
        assert!(out.contains("    centre_of_mass: [0.5 m, 1.5 m]  # x0, was 0.923 m; x1, was 0.346 m\n"), "{out}");
    }

    #[test]
    fn values_of_one_note_share_it() {
        let edits = [0, 1].map(|i| Edit {
            path: format!("linkage.boom.centre_of_mass[{i}]"),
            change: Change::Scale(2.0),
            note: "fit".into(),
        });
        let out = apply(DOC, &edits, &[]).unwrap();
        assert!(out.contains("    centre_of_mass: [1.846 m, 0.692 m]  # fit, was 0.923 m, 0.346 m\n"), "{out}");
    }

    #[test]
    fn an_insertion_goes_before_the_first_entry_at_its_indentation() {
        let ins = Insertion {
            parent: "linkage".into(),
            key: "inertias".into(),
            value: None,
            children: vec!["boom: { mass: 1 kg }".into()],
            note: "identified".into(),
        };
        let out = apply(DOC, &[], &[ins]).unwrap();
        assert!(out.contains("linkage:\n  inertias:  # identified\n    boom: { mass: 1 kg }\n  urdf: m.urdf"), "{out}");
    }

    #[test]
    fn what_cannot_be_edited_is_named() {
        let e = |path: &str| Edit { path: path.into(), change: Change::Scale(2.0), note: String::new() };
        assert!(
            apply(DOC, &[e("linkage.arm.mass")], &[])
                .unwrap_err()
                .starts_with("linkage.arm.mass: the spec has no value")
        );
        assert!(apply(DOC, &[e("linkage.urdf")], &[]).unwrap_err().contains("is not a number"));
        assert!(apply(DOC, &[e("linkage.boom")], &[]).unwrap_err().contains("a collection"));
        let quoted = DOC.replace("60 mm", "\"60 mm\"");
        assert!(apply(&quoted, &[e("cylinders.boom.bore")], &[]).unwrap_err().contains("quoted"));
        let ins = Insertion {
            parent: "linkage.boom.centre_of_mass".into(),
            key: "k".into(),
            value: Some("1".into()),
            children: vec![],
            note: String::new(),
        };
        assert!(apply(DOC, &[], &[ins]).unwrap_err().contains("not a block mapping"));
    }

    #[test]
    fn significant_digits() {
        assert_eq!(significant(198.839_999_999_997, 10), "198.84");
        assert_eq!(significant(0.000_123_456, 3), "0.000123");
        assert_eq!(significant(3.6e-8, 4), "3.6e-8");
        assert_eq!(significant(-2000.0, 4), "-2000");
    }
}
