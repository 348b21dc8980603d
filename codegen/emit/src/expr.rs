//! Building blocks for readable straight-line code: float literals that round-trip, linear
//! combinations with zeros and unit factors folded away, and a scope of named intermediate
//! quantities from which each function takes only the ones its result needs.

use std::collections::HashSet;

use proc_macro2::{Ident, Span, TokenStream, TokenTree};
use quote::quote;

/// An identifier in the generated code.
pub fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// A float literal for `x` that parses back to exactly `x` (Rust's shortest round-trip
/// form), negative values as a unary minus.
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

/// `constant + Σ coefficient·term`, skipping zero coefficients and writing ±1 factors as
/// plain additions and subtractions; `0.0` when nothing is left.
pub fn linear(constant: f64, terms: &[(f64, TokenStream)]) -> TokenStream {
    let mut out = TokenStream::new();
    let mut first = true;
    if constant != 0.0 {
        out = lit(constant);
        first = false;
    }
    for (coefficient, term) in terms {
        let c = *coefficient;
        if c == 0.0 {
            continue;
        }
        let magnitude = c.abs();
        let product = if magnitude == 1.0 {
            term.clone()
        } else {
            let m = lit(magnitude);
            quote!(#m * #term)
        };
        out = match (first, c < 0.0) {
            (true, false) => product,
            (true, true) => quote!(-#product),
            (false, false) => quote!(#out + #product),
            (false, true) => quote!(#out - #product),
        };
        first = false;
    }
    if first { lit(0.0) } else { out }
}

/// A quantity in generated code: a number known when emitting, or an expression.
#[derive(Clone, Debug)]
pub enum Val {
    Const(f64),
    Expr(TokenStream),
}

impl Val {
    pub fn expr(tokens: TokenStream) -> Val {
        Val::Expr(tokens)
    }

    pub fn tokens(&self) -> TokenStream {
        match self {
            Val::Const(c) => lit(*c),
            Val::Expr(e) => e.clone(),
        }
    }
}

/// a + b, folded when both are numbers and written without `+ 0.0` or `+ -x`.
pub fn add(a: &Val, b: &Val) -> Val {
    combine(a, b, 1.0)
}

/// a − b, likewise.
pub fn sub(a: &Val, b: &Val) -> Val {
    combine(a, b, -1.0)
}

/// The result is a sum, so an operand of `*` or `−` must be bound to a name or
/// parenthesised first.
fn combine(a: &Val, b: &Val, sign: f64) -> Val {
    match (a, b) {
        (Val::Const(x), Val::Const(y)) => Val::Const(x + sign * y),
        (Val::Expr(e), Val::Const(c)) => {
            let c = sign * c;
            let m = lit(c.abs());
            Val::Expr(if c == 0.0 {
                e.clone()
            } else if c > 0.0 {
                quote!(#e + #m)
            } else {
                quote!(#e - #m)
            })
        }
        (Val::Const(c), Val::Expr(e)) => Val::Expr(linear(*c, &[(sign, e.clone())])),
        (Val::Expr(x), Val::Expr(y)) => Val::Expr(linear(0.0, &[(1.0, x.clone()), (sign, y.clone())])),
    }
}

/// A sum of terms (each used with factor +1).
pub fn sum(terms: &[TokenStream]) -> TokenStream {
    let with_ones: Vec<(f64, TokenStream)> = terms.iter().map(|t| (1.0, t.clone())).collect();
    linear(0.0, &with_ones)
}

/// One `let` of a scope: the names it binds, an optional note (emitted as a doc comment
/// on the statement: prettyplease keeps attributes, not comments) and the statement.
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
    pub fn bind(&mut self, name: &str, note: Option<&str>, value: TokenStream) {
        let n = ident(name);
        self.bind_pattern(&[name], note, quote!(let #n = #value;));
    }

    /// `let (a, b) = value;`
    pub fn bind_pair(&mut self, names: [&str; 2], note: Option<&str>, value: TokenStream) {
        let (a, b) = (ident(names[0]), ident(names[1]));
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
        let statements = self.bindings.iter().zip(keep).filter(|(_, k)| *k).map(|(b, _)| {
            let statement = &b.statement;
            match &b.note {
                Some(note) => {
                    let note = format!(" {note}");
                    quote!(#[doc = #note] #statement)
                }
                None => statement.clone(),
            }
        });
        quote!(#(#statements)* #result)
    }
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

    fn text(t: TokenStream) -> String {
        t.to_string()
    }

    #[test]
    fn literals_round_trip() {
        for x in [165.7, 5e-13, 1e16, 2.0, 0.1 + 0.2, -0.0126] {
            let s = text(lit(x)).replace(' ', "");
            assert_eq!(s.parse::<f64>().ok(), Some(x), "{s}");
        }
    }

    #[test]
    fn linear_combinations_fold_zeros_and_units() {
        let (a, b) = (quote!(a), quote!(b));
        assert_eq!(text(linear(0.0, &[(1.0, a.clone()), (-1.0, b.clone())])), "a - b");
        assert_eq!(text(linear(2.5, &[(0.0, a.clone()), (-3.0, b.clone())])), "2.5 - 3.0 * b");
        assert_eq!(text(linear(0.0, &[(-1.0, a.clone())])), "- a");
        assert_eq!(text(linear(0.0, &[(0.0, a)])), "0.0");
    }

    #[test]
    fn constants_fold_and_signs_merge() {
        let x = Val::expr(quote!(x));
        assert_eq!(text(sub(&x, &Val::Const(-0.5)).tokens()), "x + 0.5");
        assert_eq!(text(add(&x, &Val::Const(0.0)).tokens()), "x");
        assert_eq!(text(sub(&Val::Const(0.0), &x).tokens()), "- x");
        assert_eq!(text(sub(&Val::Const(2.0), &Val::Const(0.5)).tokens()), "1.5");
    }

    #[test]
    fn a_body_takes_only_what_its_result_needs() {
        let mut s = Scope::new();
        s.bind("x", None, quote!(q[0]));
        s.bind("unused", None, quote!(q[1]));
        s.bind("y", Some("twice x"), quote!(2.0 * x));
        let body = text(s.body(quote!(y + 1.0)));
        assert!(body.contains("let x") && body.contains("let y") && !body.contains("unused"), "{body}");
        assert!(body.find("let x") < body.find("let y"), "{body}");
    }
}
