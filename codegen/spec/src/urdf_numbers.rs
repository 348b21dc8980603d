//! The numbers a URDF gives the planar model, checked where they are written. urdf-rs
//! parses `nan`, `inf` and `-infinity` as numbers (Rust's `f64` syntax), and nothing after it
//! would say where one came from: a NaN in an origin surfaced as `null`s in `eval`, a
//! "singular inertia matrix" or a misleading dead point. Every number of the elements the
//! model reads must be finite, and is reported at its attribute's line and column.

use crate::diagnostics::{Diagnostic, Location};
use crate::source::SourceFile;

/// The attributes the model reads, by the element they sit on and its parent. A joint's
/// `<limit>` is not among them: a non-finite limit is a placeholder the sidecar may replace
/// (`linkage.limits`), refused as such by the URDF reader.
const READ: &[(&str, &str, &[&str])] = &[
    ("joint", "origin", &["xyz", "rpy"]),
    ("joint", "axis", &["xyz"]),
    ("inertial", "origin", &["xyz", "rpy"]),
    ("inertial", "mass", &["value"]),
    ("inertial", "inertia", &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]),
];

/// Every non-finite number in the joints named `joints` and the inertials of the links
/// named `links` (those the sidecar does not replace), each with the position of its
/// attribute's value.
pub fn non_finite(doc: &roxmltree::Document, source: &SourceFile, joints: &[&str], links: &[&str]) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for element in doc.root_element().children().filter(roxmltree::Node::is_element) {
        let name = element.attribute("name").unwrap_or_default();
        let (kind, holders): (&str, Vec<roxmltree::Node>) = match element.tag_name().name() {
            "joint" if joints.contains(&name) => ("joint", vec![element]),
            "link" if links.contains(&name) => {
                ("link", element.children().filter(|c| c.has_tag_name("inertial")).collect())
            }
            _ => continue,
        };
        for holder in holders {
            for child in holder.children().filter(roxmltree::Node::is_element) {
                let tag = child.tag_name().name();
                let Some((_, _, attributes)) =
                    READ.iter().find(|(parent, t, _)| *parent == holder.tag_name().name() && *t == tag)
                else {
                    continue;
                };
                for a in child.attributes().filter(|a| attributes.contains(&a.name())) {
                    let bad: Vec<&str> = a
                        .value()
                        .split_whitespace()
                        .filter(|w| w.parse::<f64>().is_ok_and(|x| !x.is_finite()))
                        .collect();
                    if bad.is_empty() {
                        continue;
                    }
                    let p = doc.text_pos_at(a.range_value().start);
                    let within =
                        if holder == element { String::new() } else { format!("<{}> ", holder.tag_name().name()) };
                    out.push(source.error(
                        Location { line: p.row as usize, column: p.col as usize },
                        format!("{kind} {name}"),
                        format!(
                            "{within}<{tag} {}=\"{}\">: {} is not a finite number (the model reads it; every number there must be finite)",
                            a.name(),
                            a.value(),
                            bad.join(", ")
                        ),
                    ));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_numbers_are_found_at_their_attribute() {
        let text = "<robot name=\"r\">\n  <link name=\"boom\">\n    <inertial>\n      <mass value=\"NaN\"/>\n      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"inf\" iyz=\"0\" izz=\"1\"/>\n    </inertial>\n  </link>\n  <joint name=\"j\" type=\"revolute\">\n    <origin xyz=\"0 0 1\" rpy=\"0 -infinity 0\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n  <joint name=\"other\" type=\"fixed\">\n    <origin xyz=\"nan 0 0\"/>\n  </joint>\n</robot>\n";
        let source = SourceFile::in_memory("r.urdf", "/nowhere/r.urdf", text);
        let doc = roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("{e}"));
        let found: Vec<String> = non_finite(&doc, &source, &["j"], &["boom"]).iter().map(ToString::to_string).collect();
        assert_eq!(
            found,
            [
                "r.urdf:4:20: link boom: <inertial> <mass value=\"NaN\">: NaN is not a finite number (the model reads it; every number there must be finite)",
                "r.urdf:5:45: link boom: <inertial> <inertia iyy=\"inf\">: inf is not a finite number (the model reads it; every number there must be finite)",
                "r.urdf:9:30: joint j: <origin rpy=\"0 -infinity 0\">: -infinity is not a finite number (the model reads it; every number there must be finite)",
            ]
        );
    }
}
