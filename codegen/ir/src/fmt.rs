//! Numbers as messages and summaries print them: a few significant digits, never the
//! 17 of a round-trip (`0.33330000000000004`), scientific notation for the very small and
//! the very large (never 300 digits), and non-finite values by name.

/// `x` to four significant digits.
pub fn number(x: f64) -> String {
    significant(x, 4)
}

/// `x` to `digits` significant digits (1–17), in the shortest form that reads back as
/// the rounded value: `1234`, `0.3333`, `2.5e-5`, `1.5e9`, `NaN`, `inf`.
pub fn significant(x: f64, digits: usize) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = digits.clamp(1, 17);
    // Rounding through the decimal exponent form is exact: the text has the digits asked
    // for, and parsing it back gives the nearest double.
    let text = format!("{:.*e}", digits - 1, x);
    let rounded: f64 = text.parse().unwrap_or(x);
    if rounded.is_infinite() {
        // Rounded up past f64::MAX: the text is still the number's digits.
        return text;
    }
    let magnitude = rounded.abs();
    if (1e-3..1e7).contains(&magnitude) { format!("{rounded}") } else { format!("{rounded:e}") }
}

/// Two numbers a message compares, each with enough digits that they differ when the
/// numbers do (four at least): a limit and the value that broke it never print alike.
pub fn pair(a: f64, b: f64) -> (String, String) {
    for digits in 4..=17 {
        let (x, y) = (significant(a, digits), significant(b, digits));
        if x != y || a == b {
            return (x, y);
        }
    }
    (significant(a, 17), significant(b, 17))
}

/// Numbers printed together, all to the same number of significant digits: the fewest
/// (four at least) at which the printed numbers, read back, still stand as `holds` says
/// the numbers do. A message passes the rule they break, so that a value a hair past its
/// limit never prints as if it kept to it (`1 ms into 10 ms` for a sample time that does
/// not divide); a summary may pass the relations a valid spec keeps.
pub fn faithful<const N: usize>(values: [f64; N], holds: impl Fn([f64; N]) -> bool) -> [String; N] {
    for digits in 4..17 {
        let text = values.map(|x| significant(x, digits));
        if holds(text.each_ref().map(|t| t.parse().unwrap_or(f64::NAN))) {
            return text;
        }
    }
    // Seventeen digits read back as the numbers themselves.
    values.map(|x| significant(x, 17))
}

/// A 3×3 matrix (rows in brackets): each entry to four digits, and an off-diagonal entry
/// with as many as it takes to differ from its mirror image when they differ, so that a
/// matrix reported as not symmetric never prints as symmetric.
pub fn matrix(m: &[[f64; 3]; 3]) -> String {
    let rows: Vec<String> = (0..3)
        .map(|i| {
            let row: Vec<String> = (0..3).map(|j| pair(m[i][j], m[j][i]).0).collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_significant_digits_in_the_shortest_form() {
        assert_eq!(number(0.33330000000000004), "0.3333");
        assert_eq!(number(1234.5678), "1235");
        assert_eq!(number(-0.0126), "-0.0126");
        assert_eq!(number(2.0), "2");
        assert_eq!(number(12_345_678.0), "1.235e7");
        assert_eq!(number(2.5e-5), "2.5e-5");
        assert_eq!(number(1e300), "1e300");
    }

    #[test]
    fn extreme_and_non_finite_values_print_by_name_or_exponent() {
        assert_eq!(number(f64::NAN), "NaN");
        assert_eq!(number(f64::INFINITY), "inf");
        assert_eq!(number(f64::NEG_INFINITY), "-inf");
        assert_eq!(number(0.0), "0");
        // A subnormal mass is a number, not NaN.
        assert_eq!(number(5e-324), "5e-324");
        assert_eq!(number(f64::MAX), "1.798e308");
    }

    #[test]
    fn compared_numbers_never_print_alike() {
        assert_eq!(pair(0.30000001, 0.3), ("0.30000001".into(), "0.3".into()));
        assert_eq!(pair(100.0, 99.99), ("100".into(), "99.99".into()));
        assert_eq!(pair(1.0, 1.0 + f64::EPSILON), ("1".into(), "1.0000000000000002".into()));
        assert_eq!(pair(5.0, 5.0), ("5".into(), "5".into()));
        assert_eq!(pair(1.23456, 7.0), ("1.235".into(), "7".into()));
    }

    #[test]
    fn numbers_breaking_a_rule_print_as_breaking_it() {
        // 2·margin ≥ stroke: at four digits 0.18 and 0.3601 would keep to it.
        let [m, s] = faithful([0.18004, 0.36007], |[m, s]| 2.0 * m >= s);
        assert_eq!((m.as_str(), s.as_str()), ("0.18004", "0.36007"));
        // Four digits when they already do.
        assert_eq!(faithful([1.234567, 7.0], |[a, b]| a < b), ["1.235", "7"]);
        // A sample time that does not divide: not "1 ms into 10 ms".
        let [a, t] = faithful([1.000_01, 10.0], |[a, t]: [f64; 2]| ((t / a) - (t / a).round()).abs() > 1e-6);
        assert_eq!((a.as_str(), t.as_str()), ("1.00001", "10"));
        // A rule the numbers keep falls back to all their digits.
        assert_eq!(faithful([0.1], |[x]| x > 1.0), ["0.1"]);
    }

    #[test]
    fn an_asymmetric_matrix_never_prints_symmetric() {
        let m = [[1.0, 0.30001, 0.0], [0.3, 2.0, 0.0], [0.0, 0.0, 1.0 / 3.0]];
        assert_eq!(matrix(&m), "[[1, 0.30001, 0], [0.3, 2, 0], [0, 0, 0.3333]]");
    }
}
