//! Physical quantities written as datasheets write them: `70 mm`, `210 bar`, `20 L/min`,
//! `1.5 t`, `45 deg`, `250 kbit/s`, `5e-13 m^3/(s Pa)`, converted to SI.
//!
//! A plain number (or a string that holds only a number) is taken as SI already.
//! A unit is checked against the dimension the field expects, so `stroke: 210 bar` is an
//! error rather than a 21-megametre cylinder.

use std::fmt;

/// Exponents of the base dimensions, stored doubled so that the √Pa of a valve flow gain
/// is exact. Radians and bits are carried for the wording of messages only: in a
/// comparison they count as dimensionless, as they are in SI.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Dimension {
    m: i8,
    kg: i8,
    s: i8,
    v: i8,
    rad: i8,
    bit: i8,
}

const fn dim(m: i8, kg: i8, s: i8, v: i8) -> Dimension {
    Dimension { m: 2 * m, kg: 2 * kg, s: 2 * s, v: 2 * v, rad: 0, bit: 0 }
}

impl Dimension {
    pub const NONE: Dimension = dim(0, 0, 0, 0);
    pub const LENGTH: Dimension = dim(1, 0, 0, 0);
    pub const AREA: Dimension = dim(2, 0, 0, 0);
    pub const VOLUME: Dimension = dim(3, 0, 0, 0);
    pub const MASS: Dimension = dim(0, 1, 0, 0);
    pub const TIME: Dimension = dim(0, 0, 1, 0);
    pub const FREQUENCY: Dimension = dim(0, 0, -1, 0);
    pub const PER_SECOND_SQUARED: Dimension = dim(0, 0, -2, 0);
    pub const VELOCITY: Dimension = dim(1, 0, -1, 0);
    pub const ACCELERATION: Dimension = dim(1, 0, -2, 0);
    pub const FORCE: Dimension = dim(1, 1, -2, 0);
    pub const TORQUE: Dimension = dim(2, 1, -2, 0);
    pub const PRESSURE: Dimension = dim(-1, 1, -2, 0);
    pub const FLOW_RATE: Dimension = dim(3, 0, -1, 0);
    pub const VOLTAGE: Dimension = dim(0, 0, 0, 1);
    pub const INERTIA: Dimension = dim(2, 1, 0, 0);
    /// N·s/m: cylinder viscous friction, translational target damping.
    pub const DAMPING: Dimension = dim(0, 1, -1, 0);
    /// N·m·s/rad: rotational target damping.
    pub const ROTATIONAL_DAMPING: Dimension = dim(2, 1, -1, 0);
    /// N/m.
    pub const STIFFNESS: Dimension = dim(0, 1, -2, 0);
    /// N·m/rad.
    pub const ROTATIONAL_STIFFNESS: Dimension = dim(2, 1, -2, 0);
    /// m³/(s·Pa).
    pub const LEAKAGE: Dimension = dim(4, -1, 1, 0);
    pub const ANGLE: Dimension = Dimension { rad: 2, ..Dimension::NONE };
    pub const ANGULAR_VELOCITY: Dimension = Dimension { rad: 2, ..Dimension::FREQUENCY };
    pub const BIT_RATE: Dimension = Dimension { bit: 2, ..Dimension::FREQUENCY };
    /// m³/(s·V·√Pa), the orifice constant K of eq. 25.
    pub const FLOW_GAIN: Dimension = Dimension { m: 7, kg: -1, s: 0, v: -2, rad: 0, bit: 0 };

    /// Same dimension, counting radians and bits as dimensionless.
    pub fn matches(self, other: Dimension) -> bool {
        (self.m, self.kg, self.s, self.v) == (other.m, other.kg, other.s, other.v)
    }

    fn mul(self, o: Dimension) -> Dimension {
        Dimension {
            m: self.m + o.m,
            kg: self.kg + o.kg,
            s: self.s + o.s,
            v: self.v + o.v,
            rad: self.rad + o.rad,
            bit: self.bit + o.bit,
        }
    }

    /// Raises to `half_power / 2`; `None` on overflow.
    fn pow_half(self, half_power: i32) -> Option<Dimension> {
        let f = |e: i8| -> Option<i8> {
            let x = i32::from(e) * half_power;
            if x % 2 != 0 {
                return None;
            }
            i8::try_from(x / 2).ok()
        };
        Some(Dimension {
            m: f(self.m)?,
            kg: f(self.kg)?,
            s: f(self.s)?,
            v: f(self.v)?,
            rad: f(self.rad)?,
            bit: f(self.bit)?,
        })
    }

    /// What a quantity of this dimension is, in words: "a length", "a pressure".
    pub fn describe(self) -> String {
        const NAMES: &[(Dimension, &str)] = &[
            (Dimension::LENGTH, "a length"),
            (Dimension::AREA, "an area"),
            (Dimension::VOLUME, "a volume"),
            (Dimension::MASS, "a mass"),
            (Dimension::TIME, "a time"),
            (Dimension::BIT_RATE, "a bit rate"),
            (Dimension::ANGULAR_VELOCITY, "an angular velocity"),
            (Dimension::FREQUENCY, "a frequency"),
            (Dimension::PER_SECOND_SQUARED, "a quantity in 1/s^2"),
            (Dimension::VELOCITY, "a velocity"),
            (Dimension::ACCELERATION, "an acceleration"),
            (Dimension::FORCE, "a force"),
            (Dimension::TORQUE, "a torque"),
            (Dimension::PRESSURE, "a pressure"),
            (Dimension::FLOW_RATE, "a flow rate"),
            (Dimension::VOLTAGE, "a voltage"),
            (Dimension::INERTIA, "a moment of inertia"),
            (Dimension::DAMPING, "a damping coefficient (N s/m)"),
            (Dimension::ROTATIONAL_DAMPING, "a rotational damping coefficient (N m s/rad)"),
            (Dimension::STIFFNESS, "a stiffness (N/m)"),
            (Dimension::ROTATIONAL_STIFFNESS, "a rotational stiffness (N m/rad)"),
            (Dimension::LEAKAGE, "a leakage coefficient (m^3/(s Pa))"),
            (Dimension::FLOW_GAIN, "a valve flow gain (m^3/(s V Pa^0.5))"),
            (Dimension::ANGLE, "an angle"),
            (Dimension::NONE, "a plain number"),
        ];
        // Exact match first (so that an angle is not called a plain number), then by SI
        // dimension alone.
        if let Some((_, n)) = NAMES.iter().find(|(d, _)| *d == self) {
            return (*n).to_owned();
        }
        if let Some((_, n)) = NAMES.iter().find(|(d, _)| d.matches(self)) {
            return (*n).to_owned();
        }
        format!("a quantity in {self}")
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for (sym, e) in [("m", self.m), ("kg", self.kg), ("s", self.s), ("V", self.v)] {
            if e == 0 {
                continue;
            }
            if !first {
                f.write_str(" ")?;
            }
            first = false;
            match (e % 2 == 0, e / 2) {
                (true, 1) => write!(f, "{sym}")?,
                (true, p) => write!(f, "{sym}^{p}")?,
                (false, _) => write!(f, "{sym}^{}", f64::from(e) / 2.0)?,
            }
        }
        if first {
            f.write_str("1")?;
        }
        Ok(())
    }
}

/// A value converted to SI, with the dimension its unit had.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantity {
    pub si: f64,
    /// `None` for a bare number: SI is assumed and any dimension is accepted.
    pub dimension: Option<Dimension>,
}

/// Parses `"70 mm"`, `"-10 V"`, `"45°"`, `"1.5e-8"`.
pub fn parse_quantity(text: &str) -> Result<Quantity, String> {
    let t = text.trim();
    // Rust's own spellings of the non-finite, which are no numbers of a datasheet.
    let unsigned = t.trim_start_matches(['+', '-', '−']).to_ascii_lowercase();
    if unsigned.starts_with("nan") || unsigned.starts_with("inf") {
        return Err("is not a finite number".into());
    }
    let (number, rest) = split_number(t).ok_or_else(|| "does not start with a number".to_owned())?;
    if !number.is_finite() {
        return Err("is not a finite number".into());
    }
    let rest = rest.trim();
    if rest.is_empty() {
        return Ok(Quantity { si: number, dimension: None });
    }
    let (factor, dimension) = parse_unit(rest)?;
    let si = number * factor;
    if !si.is_finite() {
        return Err("is out of the range of a 64-bit float once converted to SI".into());
    }
    Ok(Quantity { si, dimension: Some(dimension) })
}

/// Parses `text` and checks its dimension: the SI value, or the message
/// `expected a length, got "210 bar" (a pressure)`.
pub fn quantity_as(text: &str, expected: Dimension) -> Result<f64, String> {
    let q = parse_quantity(text).map_err(|why| format!("{text:?} {why} (expected {})", expected.describe()))?;
    match q.dimension {
        Some(d) if !d.matches(expected) => {
            Err(format!("expected {}, got {text:?} ({})", expected.describe(), d.describe()))
        }
        _ => Ok(q.si),
    }
}

/// `"60 mm"` → (60, `"mm"`, 0.001): the number as written, its unit and the unit's factor
/// to SI (1 for a bare number), for rewriting a value in the unit it was given in.
pub fn split_quantity(text: &str) -> Result<(f64, &str, f64), String> {
    let t = text.trim();
    let (number, rest) = split_number(t).ok_or_else(|| "does not start with a number".to_owned())?;
    let unit = rest.trim();
    let factor = if unit.is_empty() { 1.0 } else { parse_unit(unit)?.0 };
    Ok((number, unit, factor))
}

/// Splits a leading decimal number (`-1.5e-3`, `+2`, `.5`, `−10` with a Unicode minus) from
/// the rest.
fn split_number(t: &str) -> Option<(f64, &str)> {
    let (negative, body) = if let Some(r) = t.strip_prefix('−') {
        (true, r)
    } else if let Some(r) = t.strip_prefix('-') {
        (true, r)
    } else if let Some(r) = t.strip_prefix('+') {
        (false, r)
    } else {
        (false, t)
    };
    let bytes = body.as_bytes();
    let mut i = 0;
    let digits = |i: &mut usize| {
        let start = *i;
        while *i < bytes.len() && (bytes[*i].is_ascii_digit() || bytes[*i] == b'_') {
            *i += 1;
        }
        *i > start
    };
    let int = digits(&mut i);
    let mut frac = false;
    if i < bytes.len() && bytes[i] == b'.' {
        i += 1;
        frac = digits(&mut i);
    }
    if !int && !frac {
        return None;
    }
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        let mut j = i + 1;
        if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
            j += 1;
        }
        if j < bytes.len() && bytes[j].is_ascii_digit() {
            i = j;
            digits(&mut i);
        }
    }
    let literal: String = body[..i].chars().filter(|c| *c != '_').collect();
    let value: f64 = literal.parse().ok()?;
    Some((if negative { -value } else { value }, &body[i..]))
}

/// (symbol, SI factor, dimension). Symbols are whole words: no prefix arithmetic, so `min`
/// is a minute and never a milli-inch.
const UNITS: &[(&str, f64, Dimension)] = &[
    ("m", 1.0, Dimension::LENGTH),
    ("mm", 1e-3, Dimension::LENGTH),
    ("cm", 1e-2, Dimension::LENGTH),
    ("dm", 1e-1, Dimension::LENGTH),
    ("km", 1e3, Dimension::LENGTH),
    ("um", 1e-6, Dimension::LENGTH),
    ("µm", 1e-6, Dimension::LENGTH),
    ("μm", 1e-6, Dimension::LENGTH),
    ("in", 0.0254, Dimension::LENGTH),
    ("ft", 0.3048, Dimension::LENGTH),
    ("kg", 1.0, Dimension::MASS),
    ("g", 1e-3, Dimension::MASS),
    ("t", 1e3, Dimension::MASS),
    ("s", 1.0, Dimension::TIME),
    ("ms", 1e-3, Dimension::TIME),
    ("us", 1e-6, Dimension::TIME),
    ("µs", 1e-6, Dimension::TIME),
    ("μs", 1e-6, Dimension::TIME),
    ("min", 60.0, Dimension::TIME),
    ("h", 3600.0, Dimension::TIME),
    ("Hz", 1.0, Dimension::FREQUENCY),
    ("kHz", 1e3, Dimension::FREQUENCY),
    ("N", 1.0, Dimension::FORCE),
    ("kN", 1e3, Dimension::FORCE),
    ("MN", 1e6, Dimension::FORCE),
    ("lbf", 4.448_221_615_260_5, Dimension::FORCE),
    // Datasheets print digging forces in kilogram-force (a Komatsu sheet: 23 100 kgf).
    ("kgf", 9.806_65, Dimension::FORCE),
    ("Pa", 1.0, Dimension::PRESSURE),
    ("kPa", 1e3, Dimension::PRESSURE),
    ("MPa", 1e6, Dimension::PRESSURE),
    ("GPa", 1e9, Dimension::PRESSURE),
    ("bar", 1e5, Dimension::PRESSURE),
    ("mbar", 1e2, Dimension::PRESSURE),
    ("psi", 6_894.757_293_168, Dimension::PRESSURE),
    ("L", 1e-3, Dimension::VOLUME),
    ("l", 1e-3, Dimension::VOLUME),
    ("mL", 1e-6, Dimension::VOLUME),
    ("ml", 1e-6, Dimension::VOLUME),
    ("cc", 1e-6, Dimension::VOLUME),
    ("V", 1.0, Dimension::VOLTAGE),
    ("mV", 1e-3, Dimension::VOLTAGE),
    ("J", 1.0, Dimension::TORQUE),
    ("kJ", 1e3, Dimension::TORQUE),
    ("W", 1.0, dim(2, 1, -3, 0)),
    ("kW", 1e3, dim(2, 1, -3, 0)),
    ("%", 0.01, Dimension::NONE),
    ("rad", 1.0, Dimension::ANGLE),
    ("mrad", 1e-3, Dimension::ANGLE),
    ("deg", std::f64::consts::PI / 180.0, Dimension::ANGLE),
    ("°", std::f64::consts::PI / 180.0, Dimension::ANGLE),
    ("bit", 1.0, Dimension { bit: 2, ..Dimension::NONE }),
    ("kbit", 1e3, Dimension { bit: 2, ..Dimension::NONE }),
    ("Mbit", 1e6, Dimension { bit: 2, ..Dimension::NONE }),
    ("bps", 1.0, Dimension::BIT_RATE),
    ("kbps", 1e3, Dimension::BIT_RATE),
    ("Mbps", 1e6, Dimension::BIT_RATE),
];

const MAX_UNIT_CHARS: usize = 64;

/// Parses a unit expression such as `N s/m`, `m^3/(s*Pa)`, `kg m²`, `L/min`.
fn parse_unit(expr: &str) -> Result<(f64, Dimension), String> {
    if expr.chars().count() > MAX_UNIT_CHARS {
        return Err(format!("has a unit longer than {MAX_UNIT_CHARS} characters"));
    }
    let chars: Vec<char> = expr.chars().collect();
    let mut p = UnitParser { chars: &chars, pos: 0, depth: 0 };
    let out = p.product()?;
    p.skip_space();
    if p.pos != chars.len() {
        let rest: String = chars[p.pos..].iter().collect();
        return Err(format!("has an unreadable unit near {rest:?}"));
    }
    Ok(out)
}

struct UnitParser<'a> {
    chars: &'a [char],
    pos: usize,
    depth: usize,
}

fn is_symbol_char(c: char) -> bool {
    c.is_alphabetic() || c == '°' || c == 'µ' || c == 'μ' || c == '%'
}

impl UnitParser<'_> {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    fn skip_space(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.pos += 1;
        }
    }

    fn product(&mut self) -> Result<(f64, Dimension), String> {
        let mut acc = self.factor()?;
        loop {
            let save = self.pos;
            self.skip_space();
            match self.peek() {
                Some('*' | '·' | '⋅' | '.') => {
                    self.pos += 1;
                    self.skip_space();
                    let f = self.factor()?;
                    acc = (acc.0 * f.0, acc.1.mul(f.1));
                }
                Some('/') => {
                    self.pos += 1;
                    self.skip_space();
                    let f = self.factor()?;
                    let inv = f.1.pow_half(-2).ok_or("has a unit with too large an exponent")?;
                    acc = (acc.0 / f.0, acc.1.mul(inv));
                }
                Some(c) if (is_symbol_char(c) || c == '(') && self.pos > save => {
                    let f = self.factor()?;
                    acc = (acc.0 * f.0, acc.1.mul(f.1));
                }
                _ => {
                    self.pos = save;
                    return Ok(acc);
                }
            }
        }
    }

    fn factor(&mut self) -> Result<(f64, Dimension), String> {
        // "1/s": a literal one as the numerator of a reciprocal unit.
        if self.peek() == Some('1') {
            self.pos += 1;
            return Ok((1.0, Dimension::NONE));
        }
        let (base, is_symbol) = if self.peek() == Some('(') {
            self.depth += 1;
            if self.depth > 8 {
                return Err("has a unit nested too deeply".into());
            }
            self.pos += 1;
            self.skip_space();
            let inner = self.product()?;
            self.skip_space();
            if self.peek() != Some(')') {
                return Err("has an unclosed parenthesis in its unit".into());
            }
            self.pos += 1;
            self.depth -= 1;
            (inner, false)
        } else {
            let start = self.pos;
            while self.peek().is_some_and(is_symbol_char) {
                self.pos += 1;
            }
            if self.pos == start {
                let rest: String = self.chars[start..].iter().collect();
                return Err(format!("has an unreadable unit near {rest:?}"));
            }
            let sym: String = self.chars[start..self.pos].iter().collect();
            let (_, factor, d) =
                UNITS.iter().find(|(s, _, _)| *s == sym).ok_or_else(|| format!("has an unknown unit {sym:?}"))?;
            ((*factor, *d), true)
        };
        let half_power = self.exponent(is_symbol)?;
        if half_power == 2 {
            return Ok(base);
        }
        let d = base.1.pow_half(half_power).ok_or("has a unit with an exponent that does not fit")?;
        Ok((base.0.powf(f64::from(half_power) / 2.0), d))
    }

    /// The exponent after a factor, doubled: `^3` → 6, `^0.5` → 1, `²` → 4, `3` → 6 (after a
    /// symbol, as in `m3`). No exponent → 2.
    fn exponent(&mut self, after_symbol: bool) -> Result<i32, String> {
        const SUPERSCRIPTS: &[(char, i32)] =
            &[('⁰', 0), ('¹', 1), ('²', 2), ('³', 3), ('⁴', 4), ('⁵', 5), ('⁶', 6), ('⁷', 7), ('⁸', 8), ('⁹', 9)];
        if self.peek() == Some('^') {
            self.pos += 1;
            let paren = self.peek() == Some('(');
            if paren {
                self.pos += 1;
            }
            let start = self.pos;
            while self.peek().is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '.' || (paren && c == '/')) {
                self.pos += 1;
            }
            let text: String = self.chars[start..self.pos].iter().collect();
            if paren {
                if self.peek() != Some(')') {
                    return Err("has an unclosed parenthesis in a unit exponent".into());
                }
                self.pos += 1;
            }
            let value = if let Some((n, d)) = text.split_once('/') {
                let n: f64 = n.parse().map_err(|_| format!("has an unreadable unit exponent {text:?}"))?;
                let d: f64 = d.parse().map_err(|_| format!("has an unreadable unit exponent {text:?}"))?;
                n / d
            } else {
                text.parse().map_err(|_| format!("has an unreadable unit exponent {text:?}"))?
            };
            let doubled = value * 2.0;
            if doubled.fract() != 0.0 || doubled.abs() > 20.0 {
                return Err(format!("has a unit exponent {text:?} that is not a multiple of 1/2"));
            }
            return Ok(doubled as i32);
        }
        let mut negative = false;
        if self.peek() == Some('⁻') {
            negative = true;
            self.pos += 1;
        }
        if let Some(c) = self.peek() {
            if let Some((_, v)) = SUPERSCRIPTS.iter().find(|(s, _)| *s == c) {
                self.pos += 1;
                return Ok(2 * if negative { -v } else { *v });
            }
            if negative {
                return Err("has a '⁻' without a superscript digit".into());
            }
            if after_symbol && c.is_ascii_digit() {
                self.pos += 1;
                return Ok(2 * c.to_digit(10).map_or(1, |d| d as i32));
            }
        }
        Ok(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn si(text: &str, d: Dimension) -> f64 {
        quantity_as(text, d).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
    }

    #[test]
    fn datasheet_quantities() {
        assert!(close(si("70 mm", Dimension::LENGTH), 0.07));
        assert!(close(si("3 %", Dimension::NONE), 0.03));
        assert!(close(si("23100 kgf", Dimension::FORCE), 23100.0 * 9.80665));
        assert!(close(si("210 bar", Dimension::PRESSURE), 2.1e7));
        assert!(close(si("20 L/min", Dimension::FLOW_RATE), 20e-3 / 60.0));
        assert!(close(si("1.5 t", Dimension::MASS), 1500.0));
        assert!(close(si("45 deg", Dimension::ANGLE), std::f64::consts::FRAC_PI_4));
        assert!(close(si("45°", Dimension::ANGLE), std::f64::consts::FRAC_PI_4));
        assert!(close(si("250 kbit/s", Dimension::BIT_RATE), 250e3));
        assert!(close(si("250 kbps", Dimension::BIT_RATE), 250e3));
        assert!(close(si("1 GPa", Dimension::PRESSURE), 1e9));
        assert!(close(si("10 ms", Dimension::TIME), 0.01));
        assert!(close(si("-10 V", Dimension::VOLTAGE), -10.0));
        assert!(close(si("−10 V", Dimension::VOLTAGE), -10.0));
        assert!(close(si("2000 N s/m", Dimension::DAMPING), 2000.0));
        assert!(close(si("2 kN*s/m", Dimension::DAMPING), 2000.0));
        assert!(close(si("40 kg m^2", Dimension::INERTIA), 40.0));
        assert!(close(si("40 kg·m²", Dimension::INERTIA), 40.0));
        assert!(close(si("5e-13 m^3/(s Pa)", Dimension::LEAKAGE), 5e-13));
        assert!(close(si("5e-13 m3/(s*Pa)", Dimension::LEAKAGE), 5e-13));
        assert!(close(si("1.8e-8 m^3/(s V Pa^0.5)", Dimension::FLOW_GAIN), 1.8e-8));
        assert!(close(si("1.8e-8 m^3/(s*V*Pa^(1/2))", Dimension::FLOW_GAIN), 1.8e-8));
        assert!(close(si("0.1 L", Dimension::VOLUME), 1e-4));
        assert!(close(si("9.81 m/s^2", Dimension::ACCELERATION), 9.81));
        assert!(close(si("9.81 m s⁻²", Dimension::ACCELERATION), 9.81));
        assert!(close(si("100 cm^2", Dimension::AREA), 0.01));
        assert!(close(si("5 1/s", Dimension::FREQUENCY), 5.0));
        assert!(close(si("2500 1/s^2", Dimension::PER_SECOND_SQUARED), 2500.0));
    }

    #[test]
    fn bare_numbers_are_si() {
        assert_eq!(si("0.46", Dimension::LENGTH), 0.46);
        assert_eq!(si("1_000", Dimension::MASS), 1000.0);
        assert_eq!(si(".5", Dimension::TIME), 0.5);
        assert_eq!(si("1e4", Dimension::PRESSURE), 1e4);
    }

    #[test]
    fn wrong_dimension_names_both() {
        let e = quantity_as("210 bar", Dimension::LENGTH).unwrap_err();
        assert_eq!(e, "expected a length, got \"210 bar\" (a pressure)");
        let e = quantity_as("45 deg", Dimension::LENGTH).unwrap_err();
        assert_eq!(e, "expected a length, got \"45 deg\" (an angle)");
        let e = quantity_as("3 m/s", Dimension::FLOW_GAIN).unwrap_err();
        assert!(e.contains("a valve flow gain"), "{e}");
        let e = quantity_as("3 kg^2 m", Dimension::LENGTH).unwrap_err();
        assert!(e.contains("a quantity in m kg^2"), "{e}");
    }

    #[test]
    fn malformed_units_are_errors() {
        for bad in ["mm", "", "10 furlongs", "10 m^x", "10 (m", "10 m^0.3", "10 m/", "nan", "inf m", "1e400 m"] {
            assert!(quantity_as(bad, Dimension::LENGTH).is_err(), "{bad} was accepted");
        }
        for non_finite in ["nan", "NaN m", "inf", "-inf mm", "+Infinity m", "−inf m", "1e400 m", "-1e309"] {
            let e = quantity_as(non_finite, Dimension::LENGTH).unwrap_err();
            assert!(e.contains("finite") || e.contains("range of a 64-bit float"), "{non_finite}: {e}");
        }
    }

    #[test]
    fn minutes_are_not_milli_inches() {
        assert!(close(si("1 min", Dimension::TIME), 60.0));
    }
}
