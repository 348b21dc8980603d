//! Arithmetic of the generated code as a small expression tree, printed with the fewest
//! parentheses that keep its meaning, and a scope of named intermediate quantities from which
//! each function takes only the ones its result needs.
//!
//! Why a tree and not pasted token streams: `quote!(-#e)` with `e = psi - a3` is `-psi - a3`,
//! not `-(psi - a3)`; token streams know nothing of precedence, and such a bug only shows on a
//! machine whose spec takes that path (it did: a bucket with `axis: -1`). An [`Expr`] is
//! printed from its structure, so an operand is parenthesised exactly when its operator binds
//! more loosely than its place needs, and the printed code evaluates the tree as built,
//! operation by operation (floating-point addition is not associative, so `a + (b + c)` keeps
//! its parentheses). The atoms — names, indexed names, calls, numbers — can only be made by
//! the constructors here, so no compound expression enters as an atom.

use std::collections::HashSet;

use proc_macro2::{Delimiter, Group, Ident, Span, TokenStream, TokenTree};
use quote::{ToTokens, quote};

/// An identifier in the generated code.
pub fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// A float literal for `x` that parses back to exactly `x` (Rust's shortest round-trip
/// form), negative values as a unary minus: for a place no operator binds (a struct field,
/// an array element). In arithmetic use [`Expr::num`].
pub fn lit(x: f64) -> TokenStream {
    let text = format!("{:?}", x.abs());
    let literal = syn::LitFloat::new(&text, Span::call_site());
    if x.is_sign_negative() && x != 0.0 { quote!(-#literal) } else { quote!(#literal) }
}

/// An unsigned literal (indices, lengths, ids).
pub fn int(x: usize) -> TokenStream {
    let literal = proc_macro2::Literal::usize_unsuffixed(x);
    quote!(#literal)
}

/// How tightly an expression binds, loosest first (Rust's operator precedence).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Precedence {
    /// A complete expression: a `let` value, a call argument.
    Top,
    /// `a + b`, `a - b`.
    Sum,
    /// `a * b`, `a / b`.
    Product,
    /// `a as T`.
    Cast,
    /// `-a`, and a negative literal.
    Unary,
    /// Names, calls, indexing, tuples, non-negative literals.
    Atom,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
}

impl BinaryOp {
    fn precedence(self) -> Precedence {
        match self {
            BinaryOp::Add | BinaryOp::Sub => Precedence::Sum,
            BinaryOp::Mul | BinaryOp::Div => Precedence::Product,
        }
    }

    fn token(self) -> TokenStream {
        match self {
            BinaryOp::Add => quote!(+),
            BinaryOp::Sub => quote!(-),
            BinaryOp::Mul => quote!(*),
            BinaryOp::Div => quote!(/),
        }
    }
}

/// An expression that needs no parentheses in any place: made only by [`Expr::var`],
/// [`Expr::index_number`], [`Expr::index`], [`Expr::call`], [`Expr::try_call`] and [`Expr::tuple`].
#[derive(Clone, Debug)]
pub struct Atom(TokenStream);

/// A floating-point expression of the generated code.
#[derive(Clone, Debug)]
pub enum Expr {
    /// A number known when emitting.
    Num(f64),
    Atom(Atom),
    Neg(Box<Expr>),
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
    /// `e as f64`.
    CastToFloat(Box<Expr>),
}

impl Expr {
    pub fn num(x: f64) -> Expr {
        Expr::Num(x)
    }

    /// A name: a local (`c2`), a path (`Self::TIP_X`) written with `::`.
    pub fn var(path: &str) -> Expr {
        Expr::Atom(Atom(path_tokens(path)))
    }

    /// An unsigned integer (an index, a cylinder number), for a call argument.
    pub fn index_number(x: usize) -> Expr {
        Expr::Atom(Atom(int(x)))
    }

    /// `name[i]`.
    pub fn index(name: &str, i: usize) -> Expr {
        let (n, i) = (ident(name), int(i));
        Expr::Atom(Atom(quote!(#n[#i])))
    }

    /// `path(args…)`, each argument a complete expression.
    pub fn call(path: &str, args: &[Expr]) -> Expr {
        let f = path_tokens(path);
        let args = args.iter().map(Expr::tokens);
        Expr::Atom(Atom(quote!(#f(#(#args),*))))
    }

    /// `path(args…)?`: a call whose error the function returns (postfix, so an atom too).
    pub fn try_call(path: &str, args: &[Expr]) -> Expr {
        let f = path_tokens(path);
        let args = args.iter().map(Expr::tokens);
        Expr::Atom(Atom(quote!(#f(#(#args),*)?)))
    }

    /// `(a, b, …)`.
    pub fn tuple(items: &[Expr]) -> Expr {
        let items = items.iter().map(Expr::tokens);
        Expr::Atom(Atom(quote!((#(#items),*))))
    }

    /// `self as f64`.
    pub fn as_float(self) -> Expr {
        Expr::CastToFloat(Box::new(self))
    }

    /// The number, when the expression is one.
    pub fn constant(&self) -> Option<f64> {
        match self {
            Expr::Num(x) => Some(*x),
            _ => None,
        }
    }

    fn precedence(&self) -> Precedence {
        match self {
            Expr::Num(x) if x.is_sign_negative() && *x != 0.0 => Precedence::Unary,
            Expr::Num(_) | Expr::Atom(_) => Precedence::Atom,
            Expr::Neg(_) => Precedence::Unary,
            Expr::Binary(op, ..) => op.precedence(),
            Expr::CastToFloat(_) => Precedence::Cast,
        }
    }

    /// The expression printed for a place that binds at least as tightly as `place`:
    /// parenthesised when it binds more loosely.
    fn print(&self, place: Precedence) -> TokenStream {
        let tokens = match self {
            Expr::Num(x) => lit(*x),
            Expr::Atom(Atom(t)) => t.clone(),
            // `-(-x)` and `-(a as f64)`: the operand binds at least as tightly as an atom.
            Expr::Neg(e) => {
                let e = e.print(Precedence::Atom);
                quote!(-#e)
            }
            // Left-associative: the right operand must bind more tightly than the operator,
            // so that `a - (b - c)` and `a * (b / c)` keep their grouping.
            Expr::Binary(op, a, b) => {
                let p = op.precedence();
                let right = match p {
                    Precedence::Sum => Precedence::Product,
                    _ => Precedence::Cast,
                };
                let (a, b, op) = (a.print(p), b.print(right), op.token());
                quote!(#a #op #b)
            }
            Expr::CastToFloat(e) => {
                let e = e.print(Precedence::Cast);
                quote!(#e as f64)
            }
        };
        if self.precedence() < place {
            TokenTree::Group(Group::new(Delimiter::Parenthesis, tokens)).into()
        } else {
            tokens
        }
    }

    /// The expression as a complete expression, for a place no operator binds: a `let`
    /// value, a call argument, a struct field, a block's value.
    pub fn tokens(&self) -> TokenStream {
        self.print(Precedence::Top)
    }
}

/// Pasted into a `quote!` the expression counts as an atom (parenthesised when compound), so
/// that whatever operator surrounds it cannot regroup it. [`Expr::tokens`] is the unbracketed
/// form for places no operator binds.
impl ToTokens for Expr {
    fn to_tokens(&self, tokens: &mut TokenStream) {
        tokens.extend(self.print(Precedence::Atom));
    }
}

fn path_tokens(path: &str) -> TokenStream {
    let segments = path.split("::").map(ident);
    quote!(#(#segments)::*)
}

impl std::ops::Add for Expr {
    type Output = Expr;
    fn add(self, b: Expr) -> Expr {
        Expr::Binary(BinaryOp::Add, Box::new(self), Box::new(b))
    }
}

impl std::ops::Sub for Expr {
    type Output = Expr;
    fn sub(self, b: Expr) -> Expr {
        Expr::Binary(BinaryOp::Sub, Box::new(self), Box::new(b))
    }
}

impl std::ops::Mul for Expr {
    type Output = Expr;
    fn mul(self, b: Expr) -> Expr {
        Expr::Binary(BinaryOp::Mul, Box::new(self), Box::new(b))
    }
}

impl std::ops::Div for Expr {
    type Output = Expr;
    fn div(self, b: Expr) -> Expr {
        Expr::Binary(BinaryOp::Div, Box::new(self), Box::new(b))
    }
}

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::Neg(Box::new(self))
    }
}

/// A name, as [`Expr::var`].
pub fn var(path: &str) -> Expr {
    Expr::var(path)
}

/// `constant + Σ coefficient·term`, skipping zero coefficients and writing ±1 factors as
/// plain additions and subtractions; `0.0` when nothing is left.
pub fn linear(constant: f64, terms: &[(f64, Expr)]) -> Expr {
    let mut out = (constant != 0.0).then_some(Expr::Num(constant));
    for (c, term) in terms {
        let c = *c;
        if c == 0.0 {
            continue;
        }
        let magnitude = c.abs();
        let product = |m: f64| if m == 1.0 { term.clone() } else { scaled(m, term) };
        out = Some(match (out, c < 0.0) {
            (None, false) => product(magnitude),
            // A leading negative coefficient as a negative literal (`-2.5 * x`), a unit one
            // as a negation.
            (None, true) if magnitude == 1.0 => negated(term),
            (None, true) => product(c),
            (Some(o), false) => o + product(magnitude),
            (Some(o), true) => o - product(magnitude),
        });
    }
    out.unwrap_or(Expr::Num(0.0))
}

/// m·term with the factor on the leftmost operand of a product or quotient (`m * a * b`,
/// `m * a / b`): the order in which the generated code has always multiplied, so that
/// folded coefficients round as they did.
fn scaled(m: f64, term: &Expr) -> Expr {
    match term {
        Expr::Binary(op @ (BinaryOp::Mul | BinaryOp::Div), a, b) => {
            Expr::Binary(*op, Box::new(scaled(m, a)), b.clone())
        }
        _ => Expr::Num(m) * term.clone(),
    }
}

/// −term, on the leftmost operand of a product or quotient (`-a * b`; negation is exact, so
/// this is the same number as `-(a * b)`), around anything else (`-(a - b)`).
fn negated(term: &Expr) -> Expr {
    match term {
        Expr::Binary(op @ (BinaryOp::Mul | BinaryOp::Div), a, b) => Expr::Binary(*op, Box::new(negated(a)), b.clone()),
        _ => -term.clone(),
    }
}

/// a + b, folded when both are numbers and written without `+ 0.0` or `+ -x`.
pub fn add(a: &Expr, b: &Expr) -> Expr {
    combine(a, b, 1.0)
}

/// a − b, likewise.
pub fn sub(a: &Expr, b: &Expr) -> Expr {
    combine(a, b, -1.0)
}

fn combine(a: &Expr, b: &Expr, sign: f64) -> Expr {
    match (a.constant(), b.constant()) {
        (Some(x), Some(y)) => Expr::Num(x + sign * y),
        (None, Some(c)) => {
            let c = sign * c;
            if c == 0.0 {
                a.clone()
            } else if c > 0.0 {
                a.clone() + Expr::Num(c)
            } else {
                a.clone() - Expr::Num(-c)
            }
        }
        (Some(c), None) => linear(c, &[(sign, b.clone())]),
        (None, None) => linear(0.0, &[(1.0, a.clone()), (sign, b.clone())]),
    }
}

/// A sum of terms (each used with factor +1).
pub fn sum(terms: &[Expr]) -> Expr {
    let with_ones: Vec<(f64, Expr)> = terms.iter().map(|t| (1.0, t.clone())).collect();
    linear(0.0, &with_ones)
}

/// a², as `a * a` (the generated code squares by multiplying: one rounding, as `powi(2)`).
pub fn square(a: &Expr) -> Expr {
    match a.constant() {
        Some(c) => Expr::Num(c * c),
        None => a.clone() * a.clone(),
    }
}

/// One `let` of a scope: the names it binds, an optional note (for the doc of the function
/// the scope's statements go into: prettyplease keeps attributes, not comments, and a doc
/// comment on a statement is not one the function's docs show) and the statement.
struct Binding {
    names: Vec<String>,
    note: Option<String>,
    statement: TokenStream,
}

/// Named intermediate quantities in dependency order. A function body takes the bindings
/// its result refers to, directly or through other bindings, and no others, so shared
/// quantities are written once and each function computes only what it needs.
#[derive(Default)]
pub struct Scope {
    bindings: Vec<Binding>,
}

impl Scope {
    pub fn new() -> Scope {
        Scope::default()
    }

    /// `let name = value;`
    pub fn bind(&mut self, name: &str, note: Option<&str>, value: Expr) {
        let (n, value) = (ident(name), value.tokens());
        self.bind_pattern(&[name], note, quote!(let #n = #value;));
    }

    /// `let (a, b) = (x, z);`
    pub fn bind_pair(&mut self, names: [&str; 2], note: Option<&str>, (x, z): (Expr, Expr)) {
        self.bind_pair_of(names, note, Expr::tuple(&[x, z]));
    }

    /// `let (a, b) = value;` for a value that is a pair (a call returning one).
    pub fn bind_pair_of(&mut self, names: [&str; 2], note: Option<&str>, value: Expr) {
        let (a, b, value) = (ident(names[0]), ident(names[1]), value.tokens());
        self.bind_pattern(&names, note, quote!(let (#a, #b) = #value;));
    }

    /// Any statement binding `names`.
    pub fn bind_pattern(&mut self, names: &[&str], note: Option<&str>, statement: TokenStream) {
        self.bindings.push(Binding {
            names: names.iter().map(|n| (*n).to_owned()).collect(),
            note: note.map(str::to_owned),
            statement,
        });
    }

    /// The statements `result` needs, in order, followed by `result`.
    pub fn body(&self, result: TokenStream) -> TokenStream {
        let mut needed = HashSet::new();
        collect_idents(&result, &mut needed);
        let mut keep = vec![false; self.bindings.len()];
        for (i, b) in self.bindings.iter().enumerate().rev() {
            if b.names.iter().any(|n| needed.contains(n)) {
                keep[i] = true;
                collect_idents(&b.statement, &mut needed);
            }
        }
        let statements = self.bindings.iter().zip(keep).filter(|(_, k)| *k).map(|(b, _)| &b.statement);
        quote!(#(#statements)* #result)
    }

    /// The notes of the bindings, in order.
    pub fn notes(&self) -> Vec<String> {
        self.bindings.iter().filter_map(|b| b.note.clone()).collect()
    }
}

/// Every identifier in `tokens`.
pub fn idents(tokens: &TokenStream) -> HashSet<String> {
    let mut out = HashSet::new();
    collect_idents(tokens, &mut out);
    out
}

fn collect_idents(tokens: &TokenStream, out: &mut HashSet<String>) {
    for t in tokens.clone() {
        match t {
            TokenTree::Ident(i) => {
                out.insert(i.to_string());
            }
            TokenTree::Group(g) => collect_idents(&g.stream(), out),
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The printed form as prettyplease would write it in the expansion.
    fn text(e: &Expr) -> String {
        let tokens = e.tokens();
        let parsed: syn::Expr = syn::parse2(tokens).unwrap_or_else(|err| panic!("{err}"));
        let file: syn::File = syn::parse_quote!(fn f() { let _ = #parsed; });
        let pretty = prettyplease::unparse(&file);
        let start = pretty.find("let _ = ").map_or(0, |i| i + "let _ = ".len());
        pretty[start..].split(';').next().unwrap_or_default().to_owned()
    }

    fn evaluate(e: &Expr, vars: &[(&str, f64)]) -> f64 {
        match e {
            Expr::Num(x) => *x,
            Expr::Atom(Atom(t)) => {
                let name = t.to_string();
                vars.iter().find(|(n, _)| *n == name).map(|(_, v)| *v).unwrap_or_else(|| panic!("{name}?"))
            }
            Expr::Neg(a) => -evaluate(a, vars),
            Expr::Binary(op, a, b) => {
                let (a, b) = (evaluate(a, vars), evaluate(b, vars));
                match op {
                    BinaryOp::Add => a + b,
                    BinaryOp::Sub => a - b,
                    BinaryOp::Mul => a * b,
                    BinaryOp::Div => a / b,
                }
            }
            Expr::CastToFloat(a) => evaluate(a, vars),
        }
    }

    /// Evaluates the printed text with Rust's own precedence, by a tiny recursive-descent
    /// parser of what the printer emits; the tree and its text must agree bit for bit.
    fn evaluate_text(s: &str, vars: &[(&str, f64)]) -> f64 {
        let tokens: Vec<String> = s
            .replace('(', " ( ")
            .replace(')', " ) ")
            .replace('+', " + ")
            .replace('*', " * ")
            .replace('/', " / ")
            .replace('-', " - ")
            .split_whitespace()
            .map(str::to_owned)
            .collect();
        let mut at = 0;
        let value = parse_sum(&tokens, &mut at, vars);
        assert_eq!(at, tokens.len(), "{s}: trailing tokens");
        value
    }

    fn parse_sum(t: &[String], at: &mut usize, vars: &[(&str, f64)]) -> f64 {
        let mut v = parse_product(t, at, vars);
        while *at < t.len() && (t[*at] == "+" || t[*at] == "-") {
            let op = t[*at].clone();
            *at += 1;
            let r = parse_product(t, at, vars);
            v = if op == "+" { v + r } else { v - r };
        }
        v
    }

    fn parse_product(t: &[String], at: &mut usize, vars: &[(&str, f64)]) -> f64 {
        let mut v = parse_cast(t, at, vars);
        while *at < t.len() && (t[*at] == "*" || t[*at] == "/") {
            let op = t[*at].clone();
            *at += 1;
            let r = parse_cast(t, at, vars);
            v = if op == "*" { v * r } else { v / r };
        }
        v
    }

    /// `x as f64` binds more loosely than a unary minus and more tightly than `*`.
    fn parse_cast(t: &[String], at: &mut usize, vars: &[(&str, f64)]) -> f64 {
        let v = parse_unary(t, at, vars);
        while *at + 1 < t.len() && t[*at] == "as" && t[*at + 1] == "f64" {
            *at += 2;
        }
        v
    }

    fn parse_unary(t: &[String], at: &mut usize, vars: &[(&str, f64)]) -> f64 {
        if t[*at] == "-" {
            *at += 1;
            return -parse_unary(t, at, vars);
        }
        if t[*at] == "(" {
            *at += 1;
            let v = parse_sum(t, at, vars);
            assert_eq!(t[*at], ")");
            *at += 1;
            return v;
        }
        let token = &t[*at];
        *at += 1;
        token.parse::<f64>().unwrap_or_else(|_| {
            vars.iter().find(|(n, _)| n == token).map(|(_, v)| *v).unwrap_or_else(|| panic!("{token}?"))
        })
    }

    fn abc() -> (Expr, Expr, Expr) {
        (var("a"), var("b"), var("c"))
    }

    const VALUES: [(&str, f64); 3] = [("a", 0.1), ("b", 0.7), ("c", 3.3)];

    fn printed_as(e: Expr, expected: &str) {
        let s = text(&e);
        assert_eq!(s, expected);
        assert_eq!(evaluate_text(&s, &VALUES).to_bits(), evaluate(&e, &VALUES).to_bits(), "{s}");
    }

    #[test]
    fn literals_round_trip() {
        for x in [165.7, 5e-13, 1e16, 2.0, 0.1 + 0.2, -0.0126] {
            let s = lit(x).to_string().replace(' ', "");
            assert_eq!(s.parse::<f64>().ok(), Some(x), "{s}");
        }
    }

    #[test]
    fn negation_of_a_compound_operand_is_parenthesised() {
        let (a, b, c) = abc();
        // The defect that made this module: −(ψ − a₃) printed as −ψ − a₃.
        printed_as(-(a.clone() - b.clone()), "-(a - b)");
        printed_as(-(a.clone() * b.clone()), "-(a * b)");
        printed_as(-(-a.clone()), "-(-a)");
        printed_as(-a.clone() - b.clone(), "-a - b");
        printed_as(-a.clone() * b.clone(), "-a * b");
        printed_as(-Expr::num(-2.0), "-(-2.0)");
        printed_as(-(c.clone().as_float()), "-(c as f64)");
        printed_as(-(a.clone() / (b + c)), "-(a / (b + c))");
    }

    #[test]
    fn subtraction_keeps_the_grouping_of_its_right_operand() {
        let (a, b, c) = abc();
        printed_as(a.clone() - (b.clone() - c.clone()), "a - (b - c)");
        printed_as(a.clone() - (b.clone() + c.clone()), "a - (b + c)");
        printed_as((a.clone() - b.clone()) - c.clone(), "a - b - c");
        printed_as(a.clone() + (b.clone() + c.clone()), "a + (b + c)");
        printed_as(a.clone() - b.clone() * c.clone(), "a - b * c");
        printed_as(a - Expr::num(-2.5), "a - -2.5");
    }

    #[test]
    fn division_parenthesises_compound_numerators_and_denominators() {
        let (a, b, c) = abc();
        printed_as((a.clone() + b.clone()) / c.clone(), "(a + b) / c");
        printed_as(a.clone() / (b.clone() * c.clone()), "a / (b * c)");
        printed_as(a.clone() / b.clone() / c.clone(), "a / b / c");
        printed_as(a.clone() * (b.clone() / c.clone()), "a * (b / c)");
        printed_as(Expr::num(-2.0) / (a - b), "-2.0 / (a - b)");
    }

    #[test]
    fn powers_of_compound_operands_square_the_whole_operand() {
        let (a, b, c) = abc();
        printed_as(square(&(a.clone() - b.clone())), "(a - b) * (a - b)");
        printed_as(square(&(-a.clone())), "-a * -a");
        printed_as(square(&(a.clone() * b.clone())) + square(&c), "a * b * (a * b) + c * c");
        printed_as(square(&(a / b)), "a / b * (a / b)");
        assert_eq!(square(&Expr::num(-3.0)).constant(), Some(9.0));
    }

    #[test]
    fn an_expression_pasted_into_quote_is_an_atom() {
        let (a, b, _) = abc();
        let e = a - b;
        assert_eq!(quote!(-#e).to_string(), "- (a - b)");
        assert_eq!(quote!(2.0 * #e).to_string(), "2.0 * (a - b)");
        assert_eq!(e.tokens().to_string(), "a - b");
    }

    #[test]
    fn linear_combinations_fold_zeros_and_units() {
        let (a, b, c) = abc();
        printed_as(linear(0.0, &[(1.0, a.clone()), (-1.0, b.clone())]), "a - b");
        printed_as(linear(2.5, &[(0.0, a.clone()), (-3.0, b.clone())]), "2.5 - 3.0 * b");
        printed_as(linear(0.0, &[(-1.0, a.clone())]), "-a");
        printed_as(linear(0.0, &[(-2.0, a.clone())]), "-2.0 * a");
        printed_as(linear(0.0, &[(0.0, a.clone())]), "0.0");
        // Compound terms keep their grouping under a coefficient or a sign.
        printed_as(linear(0.0, &[(-1.0, b.clone() - c.clone())]), "-(b - c)");
        printed_as(linear(1.0, &[(-1.0, b.clone() - c.clone())]), "1.0 - (b - c)");
        printed_as(linear(0.0, &[(3.0, b.clone() + c.clone()), (1.0, a.clone())]), "3.0 * (b + c) + a");
        // A coefficient multiplies first, a sign goes on the first factor.
        printed_as(
            linear(0.0, &[(-1.0, a.clone() * b.clone()), (0.3, b.clone() * c.clone() / a.clone())]),
            "-a * b + 0.3 * b * c / a",
        );
        printed_as(linear(0.0, &[(-0.5, a.clone() * (b.clone() - c.clone()))]), "-0.5 * a * (b - c)");
        printed_as(linear(0.0, &[(-1.0, (a - b) * c)]), "-(a - b) * c");
    }

    #[test]
    fn constants_fold_and_signs_merge() {
        let x = var("a");
        printed_as(sub(&x, &Expr::num(-0.5)), "a + 0.5");
        printed_as(add(&x, &Expr::num(0.0)), "a");
        printed_as(sub(&Expr::num(0.0), &x), "-a");
        assert_eq!(sub(&Expr::num(2.0), &Expr::num(0.5)).constant(), Some(1.5));
    }

    #[test]
    fn calls_tuples_and_casts() {
        let (a, b, c) = abc();
        let call = Expr::call("Self::f", &[a.clone() - b.clone(), Expr::num(-1.0)]);
        assert_eq!(call.tokens().to_string(), "Self :: f (a - b , - 1.0)");
        assert_eq!(Expr::tuple(&[a.clone() + b.clone(), c.clone()]).tokens().to_string(), "(a + b , c)");
        printed_as(Expr::num(2.0) * c.clone().as_float(), "2.0 * c as f64");
        printed_as((a + b).as_float(), "(a + b) as f64");
        assert_eq!(Expr::index("q", 2).tokens().to_string(), "q [2]");
    }

    #[test]
    fn a_body_takes_only_what_its_result_needs() {
        let mut s = Scope::new();
        s.bind("x", None, Expr::index("q", 0));
        s.bind("unused", None, Expr::index("q", 1));
        s.bind("y", Some("twice x"), Expr::num(2.0) * var("x"));
        let body = s.body(quote!(y + 1.0)).to_string();
        assert!(body.contains("let x") && body.contains("let y") && !body.contains("unused"), "{body}");
        assert!(body.find("let x") < body.find("let y"), "{body}");
        assert!(!body.contains("twice"), "{body}");
        assert_eq!(s.notes(), ["twice x"]);
    }
}
