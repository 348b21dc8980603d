//! The validation context: where diagnostics go, and the conversions of YAML leaves into
//! typed values, each reporting (never panicking) when the leaf is not what the field needs.

use serde_yaml::Value;

use crate::diagnostics::{Diagnostic, Diagnostics, Location};
use crate::plausible::{Range, bare_number_warns, si_unit};
use crate::source::SourceFile;
use crate::units::{Dimension, parse_quantity, quantity_as};
use crate::yaml_index::SourceIndex;

/// Collects diagnostics against one YAML file.
pub struct Context<'a> {
    pub source: &'a SourceFile,
    pub index: &'a SourceIndex,
    /// Files the spec may refer to that are already in memory (a built-in spec's URDF):
    /// looked up by path before the disk is.
    pub companions: &'a [SourceFile],
    pub diagnostics: Diagnostics,
    /// What the spec's files say that the model does not use (URDF elements it ignores):
    /// reported, never silent, but no reason to refuse the spec.
    pub warnings: Diagnostics,
}

/// A YAML path under construction: `cylinders.boom` + `bore`.
pub fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() { key.to_owned() } else { format!("{parent}.{key}") }
}

pub fn item(parent: &str, i: usize) -> String {
    format!("{parent}[{i}]")
}

/// A leaf as the user wrote it, for "(got …)".
pub fn written(v: &Value) -> String {
    match v {
        Value::Null => "nothing".into(),
        Value::Bool(b) => b.to_string(),
        // A long float as YAML prints it (`5000000000000.0`) in the exponent form it reads as.
        Value::Number(n) => match (n.is_f64(), n.as_f64()) {
            (true, Some(x)) if n.to_string().len() > 12 => format!("{x:e}"),
            _ => n.to_string(),
        },
        Value::String(s) => format!("{s:?}"),
        Value::Sequence(s) => {
            let parts: Vec<String> = s.iter().map(written).collect();
            format!("[{}]", parts.join(", "))
        }
        Value::Mapping(_) => "a mapping".into(),
        Value::Tagged(t) => format!("!{} {}", t.tag, written(&t.value)),
    }
}

/// Whether a leaf is a number without a unit: a YAML number, or a string that holds only
/// one.
pub fn is_bare(leaf: &Value) -> bool {
    match leaf {
        Value::Number(_) => true,
        Value::String(s) => parse_quantity(s).is_ok_and(|q| q.dimension.is_none()),
        _ => false,
    }
}

/// A number for messages: four significant digits ([`crate::fmt::number`]). A message that
/// compares two numbers prints them with [`crate::fmt::pair`] instead, so that they differ
/// when the numbers do.
pub fn num(x: f64) -> String {
    crate::fmt::number(x)
}

impl<'a> Context<'a> {
    pub fn new(source: &'a SourceFile, index: &'a SourceIndex) -> Self {
        Context { source, index, companions: &[], diagnostics: Diagnostics::new(), warnings: Diagnostics::new() }
    }

    pub fn location(&self, path: &str) -> Location {
        self.index.locate(path)
    }

    /// Reports `message` at the node `path`.
    pub fn error(&mut self, path: &str, message: impl Into<String>) {
        let d = self.at(path, message.into());
        self.diagnostics.push(d);
    }

    /// A diagnostic at the node `path`.
    fn at(&self, path: &str, message: String) -> Diagnostic {
        Diagnostic {
            file: self.source.display.clone(),
            location: self.index.locate(path),
            path: path.to_owned(),
            message,
        }
    }

    /// Reports `message` at the key of `path` (for an entry that must not be there).
    pub fn error_at_key(&mut self, path: &str, message: impl Into<String>) {
        let location = self.index.locate_key(path);
        self.diagnostics.push(Diagnostic {
            file: self.source.display.clone(),
            location,
            path: path.to_owned(),
            message: message.into(),
        });
    }

    pub fn push(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    /// A required field: reports when it is absent.
    pub fn required<'v, T>(&mut self, path: &str, field: Option<&'v T>, expected: &str) -> Option<&'v T> {
        if field.is_none() {
            self.error(path, format!("missing (expected {expected})"));
        }
        field
    }

    /// A quantity of dimension `dim`: a number (SI) or a string with a unit.
    pub fn quantity(&mut self, path: &str, leaf: Option<&Value>, dim: Dimension) -> Option<f64> {
        let leaf = self.required(path, leaf, &dim.describe())?;
        self.quantity_value(path, leaf, dim)
    }

    /// An optional quantity: `None` when absent (or invalid, which is reported).
    pub fn optional_quantity(&mut self, path: &str, leaf: Option<&Value>, dim: Dimension) -> Option<f64> {
        match leaf {
            None | Some(Value::Null) => None,
            Some(v) => self.quantity_value(path, v, dim),
        }
    }

    pub fn quantity_value(&mut self, path: &str, leaf: &Value, dim: Dimension) -> Option<f64> {
        let result = match leaf {
            Value::Number(n) => match n.as_f64() {
                Some(x) if x.is_finite() => Ok(x),
                _ => Err(format!("is not a finite number (got {n}; expected {})", dim.describe())),
            },
            Value::String(s) => quantity_as(s, dim),
            other => Err(format!(
                "expected {} as a number or a string such as \"70 mm\" (got {})",
                dim.describe(),
                written(other)
            )),
        };
        match result {
            Ok(x) => {
                if x != 0.0 && bare_number_warns(dim) && is_bare(leaf) {
                    let (number, unit) = (written(leaf), si_unit(dim));
                    self.warn(
                        path,
                        format!(
                            "the bare number {number} is read in SI, as {} {unit}; write \"{} {unit}\" to say so, or the unit meant",
                            num(x),
                            number.trim_matches('"')
                        ),
                    );
                }
                Some(x)
            }
            Err(why) => {
                self.error(path, why);
                None
            }
        }
    }

    /// Reports a warning at the node `path`: something the user should know that is no
    /// reason to refuse the spec.
    pub fn warn(&mut self, path: &str, message: impl Into<String>) {
        let d = self.at(path, message.into());
        self.warnings.push(d);
    }

    /// `x`, read from `leaf` at `path`, when it lies in `range` (where a real excavator's
    /// lies: `crate::plausible`); otherwise the error, saying what a bare number was taken
    /// for and which unit would have made it plausible.
    pub fn plausible(&mut self, path: &str, leaf: Option<&Value>, x: f64, range: &Range) -> Option<f64> {
        let bare = leaf.is_some_and(is_bare);
        match crate::plausible::problem(x, range, leaf.map(written).as_deref(), bare) {
            None => Some(x),
            Some(why) => {
                self.error(path, why);
                None
            }
        }
    }

    /// Each of the `values` read from the list `leaf` at `path` in `range`, each reported at
    /// its item.
    pub fn plausible_items<const N: usize>(
        &mut self,
        path: &str,
        leaf: Option<&Value>,
        values: [f64; N],
        range: &Range,
    ) -> Option<[f64; N]> {
        let items = match leaf {
            Some(Value::Sequence(items)) => items.as_slice(),
            _ => &[],
        };
        let mut ok = true;
        for (i, x) in values.iter().enumerate() {
            ok &= self.plausible(&item(path, i), items.get(i), *x, range).is_some();
        }
        ok.then_some(values)
    }

    /// A quantity in `range` (its dimension the range's).
    pub fn quantity_in(&mut self, path: &str, leaf: Option<&Value>, range: &Range) -> Option<f64> {
        let x = self.quantity(path, leaf, range.dimension)?;
        self.plausible(path, leaf, x, range)
    }

    /// A positive quantity in `range`: "must be positive" first, then plausible.
    pub fn positive_in(&mut self, path: &str, leaf: Option<&Value>, range: &Range) -> Option<f64> {
        let x = self.positive(path, leaf, range.dimension)?;
        self.plausible(path, leaf, x, range)
    }

    /// A quantity that may be zero but not negative, in `range`.
    pub fn non_negative_in(&mut self, path: &str, leaf: Option<&Value>, range: &Range) -> Option<f64> {
        let x = self.non_negative(path, leaf, range.dimension)?;
        self.plausible(path, leaf, x, range)
    }

    /// An optional quantity in `range`: `None` when absent (or invalid, which is reported).
    pub fn optional_in(&mut self, path: &str, leaf: Option<&Value>, range: &Range) -> Option<f64> {
        let x = self.optional_quantity(path, leaf, range.dimension)?;
        self.plausible(path, leaf, x, range)
    }

    /// A positive quantity.
    pub fn positive(&mut self, path: &str, leaf: Option<&Value>, dim: Dimension) -> Option<f64> {
        let x = self.quantity(path, leaf, dim)?;
        if x > 0.0 {
            Some(x)
        } else {
            let got = leaf.map(written).unwrap_or_default();
            self.error(path, format!("must be positive (got {got}; expected {} > 0)", dim.describe()));
            None
        }
    }

    /// A quantity that may be zero but not negative.
    pub fn non_negative(&mut self, path: &str, leaf: Option<&Value>, dim: Dimension) -> Option<f64> {
        let x = self.quantity(path, leaf, dim)?;
        if x >= 0.0 {
            Some(x)
        } else {
            let got = leaf.map(written).unwrap_or_default();
            self.error(path, format!("must not be negative (got {got}; expected {} >= 0)", dim.describe()));
            None
        }
    }

    /// A list of exactly `N` quantities.
    pub fn quantities<const N: usize>(
        &mut self,
        path: &str,
        leaf: Option<&Value>,
        dims: [Dimension; N],
        what: &str,
    ) -> Option<[f64; N]> {
        let leaf = self.required(path, leaf, what)?;
        let Value::Sequence(items) = leaf else {
            self.error(path, format!("expected {what} (got {})", written(leaf)));
            return None;
        };
        if items.len() != N {
            self.error(path, format!("expected {what}: {N} entries (got {} entries: {})", items.len(), written(leaf)));
            return None;
        }
        let mut out = [0.0; N];
        let mut ok = true;
        for (i, (v, d)) in items.iter().zip(dims).enumerate() {
            match self.quantity_value(&item(path, i), v, d) {
                Some(x) => out[i] = x,
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// A point (x, z) in metres, each coordinate plausible for an excavator's body.
    pub fn point(&mut self, path: &str, leaf: Option<&Value>) -> Option<[f64; 2]> {
        let p = self.quantities(path, leaf, [Dimension::LENGTH; 2], "a point [x, z] in metres")?;
        self.plausible_items(path, leaf, p, &crate::plausible::COORDINATE)
    }

    pub fn string(&mut self, path: &str, leaf: Option<&Value>, what: &str) -> Option<String> {
        match self.required(path, leaf, what)? {
            Value::String(s) => Some(s.clone()),
            other => {
                self.error(path, format!("expected {what} (got {})", written(other)));
                None
            }
        }
    }

    /// One of a fixed set of words.
    pub fn choice<T: Copy>(&mut self, path: &str, leaf: Option<&Value>, options: &[(&str, T)]) -> Option<T> {
        let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
        let expected = format!("one of {}", names.join(", "));
        let leaf = self.required(path, leaf, &expected)?;
        if let Value::String(s) = leaf
            && let Some((_, t)) = options.iter().find(|(n, _)| n == s)
        {
            return Some(*t);
        }
        self.error(path, format!("expected {expected} (got {})", written(leaf)));
        None
    }

    pub fn boolean(&mut self, path: &str, leaf: Option<&Value>) -> Option<bool> {
        match self.required(path, leaf, "true or false")? {
            Value::Bool(b) => Some(*b),
            other => {
                self.error(path, format!("expected true or false (got {})", written(other)));
                None
            }
        }
    }

    /// An integer in `lo..=hi`; strings such as "0x181" are read as hexadecimal.
    pub fn integer(&mut self, path: &str, leaf: Option<&Value>, lo: i64, hi: i64, what: &str) -> Option<i64> {
        let expected = format!("{what}, an integer from {lo} to {hi}");
        let leaf = self.required(path, leaf, &expected)?;
        let parsed = match leaf {
            Value::Number(n) => n.as_i64(),
            Value::String(s) => {
                let t = s.trim();
                if let Some(h) = t.strip_prefix("0x").or_else(|| t.strip_prefix("0X")) {
                    i64::from_str_radix(h, 16).ok()
                } else {
                    t.parse().ok()
                }
            }
            _ => None,
        };
        match parsed {
            Some(x) if (lo..=hi).contains(&x) => Some(x),
            _ => {
                self.error(path, format!("expected {expected} (got {})", written(leaf)));
                None
            }
        }
    }
}
