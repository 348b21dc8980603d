//! The CAN layout as code: one struct per message with its signals in SI, `decode` from the
//! data bytes and `encode` to them, the bit layout (Intel or Motorola sawtooth, from
//! `excavator_spec::can::signal_bits`) unrolled into byte-wise shifts and masks and the
//! scaling folded in. Messages of the same layout (the boom's, arm's and bucket's status
//! frames) share one pair of inline layout functions, which take the names for the errors.

use excavator_spec::can::signal_bits;
use excavator_spec::ir::{CanMessage, Direction, Signal};
use excavator_spec::{Diagnostics, LoadedSpec};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

use crate::expr::{Expr, add, int, lit, sub, var};
use crate::names::{message_type, signal_field};

/// A run of value bits that sit next to each other in one byte of the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Run {
    byte: usize,
    /// The run's lowest bit within the byte.
    bit: u32,
    len: u32,
    /// The value bit the run starts at.
    shift: u32,
}

/// The runs of a signal, from the value's least significant bit up.
fn runs(bits: &[u16]) -> Vec<Run> {
    let mut out: Vec<Run> = Vec::new();
    for (i, &b) in bits.iter().enumerate() {
        let (byte, bit) = (usize::from(b / 8), u32::from(b % 8));
        match out.last_mut() {
            Some(r) if r.byte == byte && r.bit + r.len == bit => r.len += 1,
            _ => out.push(Run { byte, bit, len: 1, shift: i as u32 }),
        }
    }
    out
}

fn mask(len: u32) -> u64 {
    if len >= 64 { u64::MAX } else { (1u64 << len) - 1 }
}

fn u8_lit(x: u64) -> TokenStream {
    let l = Literal::u8_unsuffixed(x as u8);
    quote!(#l)
}

fn u32_lit(x: u32) -> TokenStream {
    let l = Literal::u32_unsuffixed(x);
    quote!(#l)
}

/// The raw value of a signal read from `data`, as a `u64` (bit patterns) expression.
fn read_raw(runs: &[Run]) -> TokenStream {
    let parts = runs.iter().map(|r| {
        let byte = int(r.byte);
        let mut e = quote!(u64::from(data[#byte]));
        if r.bit > 0 {
            let b = u32_lit(r.bit);
            e = quote!((#e >> #b));
        }
        if r.bit + r.len < 8 {
            let m = u8_lit(mask(r.len));
            e = quote!((#e & #m));
        }
        if r.shift > 0 {
            let s = u32_lit(r.shift);
            e = quote!((#e << #s));
        }
        e
    });
    quote!(#(#parts)|*)
}

/// Statements or-ing the `i64` `raw` into `data`.
fn write_raw(runs: &[Run]) -> TokenStream {
    let parts = runs.iter().map(|r| {
        let byte = int(r.byte);
        let mut e = if r.shift > 0 {
            let s = u32_lit(r.shift);
            quote!((raw >> #s) as u8)
        } else {
            quote!(raw as u8)
        };
        if r.len < 8 {
            let m = u8_lit(mask(r.len));
            e = quote!((#e & #m));
        }
        if r.bit > 0 {
            let b = u32_lit(r.bit);
            e = quote!((#e << #b));
        }
        quote!(data[#byte] |= #e;)
    });
    quote!(#(#parts)*)
}

/// The raw integers whose physical values lie in the declared range (to half a count).
fn raw_bounds(s: &Signal) -> (i64, i64) {
    let a = ((s.min - s.offset) / s.scale).round();
    let b = ((s.max - s.offset) / s.scale).round();
    (a.min(b) as i64, a.max(b) as i64)
}

fn i64_lit(x: i64) -> TokenStream {
    let l = Literal::i64_unsuffixed(x.abs());
    if x < 0 { quote!(-#l) } else { quote!(#l) }
}

/// The local that holds a message's signal values (`_` when it has none) and the indices
/// of its fields in it. Signal names are only ever field names in the generated code, never
/// bindings or patterns, so no name (`data`, `Ok`, `None`, a function's) can shadow or be
/// taken for anything else.
fn values_by_index(n: usize) -> (TokenStream, Vec<TokenStream>) {
    let values = if n == 0 { quote!(_) } else { quote!(values) };
    (values, (0..n).map(int).collect())
}

struct MessageCode {
    items: TokenStream,
    variant: Ident,
    name: Ident,
}

/// What makes two messages' codecs the same code: the length and each signal's bits,
/// scaling and range (names aside).
fn layout_key(m: &CanMessage) -> String {
    let signals: Vec<String> = m
        .signals
        .iter()
        .map(|s| {
            let numbers = [s.scale, s.offset, s.min, s.max].map(f64::to_bits);
            format!("{}|{}|{:?}|{}|{numbers:?}", s.start_bit, s.length, s.byte_order, s.signed)
        })
        .collect();
    format!("{}:{}", m.length, signals.join(";"))
}

fn layout_names(index: usize) -> (Ident, Ident) {
    (quote::format_ident!("decode_layout_{index}"), quote::format_ident!("encode_layout_{index}"))
}

/// The decode and encode functions of one layout, shared by the messages that have it: the
/// bit layout unrolled into byte-wise shifts and masks and the scaling folded in, the
/// message's and signals' names (for the errors) passed in.
fn layout_functions(m: &CanMessage, index: usize, users: &[&str]) -> TokenStream {
    let (decode_name, encode_name) = layout_names(index);
    let length = int(usize::from(m.length));
    let n = int(m.signals.len());
    let mut decode = Vec::new();
    let mut encode = Vec::new();
    let mut decoded = Vec::new();
    for (k, s) in m.signals.iter().enumerate() {
        let bits = signal_bits(s.start_bit, s.length, s.byte_order, m.length).unwrap_or_default();
        let runs = runs(&bits);
        let (min, max) = (lit(s.min), lit(s.max));
        let (raw_lo, raw_hi) = raw_bounds(s);
        let (raw_lo, raw_hi) = (i64_lit(raw_lo), i64_lit(raw_hi));
        let k_lit = int(k);
        let read = read_raw(&runs);
        let bits_n = u32::from(s.length);
        let raw = if s.signed {
            let unused = u32_lit(64 - bits_n);
            quote!(((#read) << #unused) as i64 >> #unused)
        } else {
            quote!((#read) as i64)
        };
        let physical = add(&Expr::num(s.offset), &(Expr::num(s.scale) * var("raw").as_float())).tokens();
        let value = quote::format_ident!("signal_{k}");
        decode.push(quote! {
            let #value = {
                let raw = #raw;
                if !(#raw_lo..=#raw_hi).contains(&raw) {
                    return Err(CanError::OutOfRange { message, signal: signals[#k_lit], value: #physical, min: #min, max: #max });
                }
                #physical
            };
        });
        decoded.push(value);
        let raw_value = (sub(&var("value"), &Expr::num(s.offset)) / Expr::num(s.scale)).tokens();
        let write = write_raw(&runs);
        encode.push(quote! {
            let value = values[#k_lit];
            if !(#min..=#max).contains(&value) {
                return Err(CanError::OutOfRange { message, signal: signals[#k_lit], value, min: #min, max: #max });
            }
            let raw = round(#raw_value) as i64;
            #write
        });
    }
    let users = users.iter().map(|u| format!("`{u}`")).collect::<Vec<_>>().join(", ");
    let decode_doc = format!(
        " The signals of {users} from their data bytes, scaled to SI and checked against their ranges (`message` and `signals` name them in the errors)."
    );
    let encode_doc = format!(
        " The data bytes of {users}; a signal outside its declared range (or not a number) is an error, never a wrapped or saturated value."
    );
    let signals_param = if m.signals.is_empty() { quote!(_signals) } else { quote!(signals) };
    let values_param = if m.signals.is_empty() { quote!(_values) } else { quote!(values) };
    let data =
        if m.signals.is_empty() { quote!(let data = [0u8; #length];) } else { quote!(let mut data = [0u8; #length];) };
    quote! {
        #[doc = #decode_doc]
        #[inline(always)]
        fn #decode_name(message: &'static str, #signals_param: &[&'static str; #n], data: &[u8]) -> Result<[f64; #n], CanError> {
            if data.len() != #length {
                return Err(CanError::WrongLength { message, expected: #length, got: data.len() });
            }
            #(#decode)*
            Ok([#(#decoded),*])
        }

        #[doc = #encode_doc]
        #[inline(always)]
        fn #encode_name(message: &'static str, #signals_param: &[&'static str; #n], #values_param: [f64; #n]) -> Result<[u8; #length], CanError> {
            #data
            #(#encode)*
            Ok(data)
        }
    }
}

fn message(m: &CanMessage, name: Ident, fields: &[Ident], layout: usize) -> MessageCode {
    let length = usize::from(m.length);
    let message_name = &m.name;
    let mut docs = Vec::new();
    for s in &m.signals {
        let order = match s.byte_order {
            excavator_spec::ir::ByteOrder::LittleEndian => "little-endian",
            excavator_spec::ir::ByteOrder::BigEndian => "big-endian",
        };
        let unit = s.kind.unit();
        let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
        docs.push(format!(
            " {}: {}, {}{unit} in [{}, {}]{unit}; bits {}|{} {order}, {}, × {} + {}.",
            s.name,
            s.kind.spec_name(),
            if unit.is_empty() { "a plain number" } else { "in" },
            s.min,
            s.max,
            s.start_bit,
            s.length,
            if s.signed { "signed" } else { "unsigned" },
            s.scale,
            s.offset,
        ));
    }
    let id: TokenStream = match format!("0x{:X}", m.id).parse::<Literal>() {
        Ok(hex) => quote!(#hex),
        Err(_) => {
            let decimal = Literal::u32_unsuffixed(m.id);
            quote!(#decimal)
        }
    };
    let extended = m.extended;
    let cycle = lit(m.cycle_time);
    let direction = match m.direction {
        Direction::Sensor => "the machine to the controller",
        Direction::Command => "the controller to the machine",
    };
    let doc = format!(
        " `{}`: ID 0x{:X}{}, {} bytes, every {} s, from {direction}.",
        m.name,
        m.id,
        if m.extended { " (extended)" } else { "" },
        m.length,
        m.cycle_time
    );
    let len = int(length);
    let n = int(m.signals.len());
    let signal_names = m.signals.iter().map(|s| &s.name);
    let (decode_layout, encode_layout) = layout_names(layout);
    let (values, indices) = values_by_index(fields.len());
    let variant = name.clone();
    let items = quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct #name {
            #(#[doc = #docs] pub #fields: f64,)*
        }

        // A message called `decode` is the type `Decode`, whose `decode` builds it.
        #[allow(clippy::self_named_constructors)]
        impl #name {
            pub const NAME: &'static str = #message_name;
            pub const ID: u32 = #id;
            pub const EXTENDED: bool = #extended;
            /// Data bytes.
            pub const LENGTH: usize = #len;
            /// s.
            pub const CYCLE_TIME: f64 = #cycle;
            /// The signals' names, in the order of the fields.
            pub const SIGNALS: [&'static str; #n] = [#(#signal_names),*];
            /// The message as its layout lists it.
            pub const INFO: ::excavator::can::MessageInfo = ::excavator::can::MessageInfo {
                name: Self::NAME,
                id: Self::ID,
                extended: Self::EXTENDED,
                length: Self::LENGTH,
                signals: &Self::SIGNALS,
            };

            /// The message from its data bytes: every signal scaled to SI and checked against
            /// its declared range.
            pub fn decode(data: &[u8]) -> Result<Self, CanError> {
                let #values = #decode_layout(Self::NAME, &Self::SIGNALS, data)?;
                Ok(Self { #(#fields: values[#indices]),* })
            }

            /// The data bytes of the message; a signal outside its declared range (or not a
            /// number) is an error, never a wrapped or saturated value.
            pub fn encode(&self) -> Result<[u8; #len], CanError> {
                #encode_layout(Self::NAME, &Self::SIGNALS, [#(self.#fields),*])
            }
        }
    };
    MessageCode { items, variant, name }
}

/// The `can` module, or why a name cannot be used.
pub fn module(loaded: &LoadedSpec) -> Result<TokenStream, Diagnostics> {
    let mut d = Diagnostics::new();
    let mut codes = Vec::new();
    let mut types: Vec<(String, String)> = Vec::new();
    let mut layouts: Vec<(String, &CanMessage, Vec<&str>)> = Vec::new();
    for (i, m) in loaded.spec.can.messages.iter().enumerate() {
        // The validator's rules (`excavator_spec::names`): a spec that passed it passes here.
        let path = format!("can.messages[{i}].name");
        let name = match message_type(&m.name) {
            Ok(name) => name,
            Err(why) => {
                d.push(loaded.diagnostic(&path, why));
                continue;
            }
        };
        let type_name = name.to_string();
        if let Some((_, other)) = types.iter().find(|(t, _)| *t == type_name) {
            d.push(
                loaded.diagnostic(&path, format!("{:?} and {other:?} would both be the Rust type {type_name}", m.name)),
            );
            continue;
        }
        types.push((type_name, m.name.clone()));
        let mut fields = Vec::new();
        for (k, s) in m.signals.iter().enumerate() {
            match signal_field(&s.name) {
                Ok(f) => fields.push(f),
                Err(why) => d.push(loaded.diagnostic(&format!("can.messages[{i}].signals[{k}].name"), why)),
            }
        }
        if fields.len() < m.signals.len() {
            continue;
        }
        // Messages with the same layout share its codec.
        let key = layout_key(m);
        let layout = match layouts.iter().position(|(k, _, _)| *k == key) {
            Some(l) => l,
            None => {
                layouts.push((key, m, Vec::new()));
                layouts.len() - 1
            }
        };
        layouts[layout].2.push(m.name.as_str());
        codes.push((m, fields.clone(), message(m, name, &fields, layout)));
    }
    d.into_result(())?;
    let layout_items = layouts.iter().enumerate().map(|(i, (_, m, users))| layout_functions(m, i, users));
    let items = codes.iter().map(|(_, _, c)| &c.items);
    let variants = codes.iter().map(|(_, _, c)| &c.variant);
    let names: Vec<&Ident> = codes.iter().map(|(_, _, c)| &c.name).collect();
    let arms = codes.iter().map(|(m, _, c)| {
        let (name, variant) = (&c.name, &c.variant);
        let extended = m.extended;
        quote!((#name::ID, #extended) => #name::decode(data).map(Message::#variant),)
    });
    let variants2 = variants.clone();
    // The layout by message index, for `excavator::can::MessageSet`.
    let decode_arms = codes.iter().enumerate().map(|(i, (m, fields, c))| {
        let (name, extended, index) = (&c.name, m.extended, int(i));
        quote!((#name::ID, #extended) => {
            let m = #name::decode(data)?;
            put_values(values, &[#(m.#fields),*]);
            Ok(#index)
        })
    });
    let encode_arms = codes.iter().enumerate().map(|(i, (_, fields, c))| {
        let (name, index, n) = (&c.name, int(i), int(fields.len()));
        let (local, indices) = values_by_index(fields.len());
        quote!(#index => {
            let #local: [f64; #n] = signal_values(#name::NAME, values)?;
            Ok(put_bytes(data, &#name { #(#fields: values[#indices]),* }.encode()?))
        })
    });
    let infos = names.iter().map(|n| quote!(#n::INFO));
    Ok(quote! {
        /// The machine's CAN layout: one type per message, `decode` and `encode` with the
        /// scaling of every signal folded in.
        pub mod can {
            pub use ::excavator::can::CanError;
            use ::excavator::__private::{frame, put_bytes, put_values, round, signal_values};

            #(#items)*

            #(#layout_items)*

            /// Any message of the layout.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub enum Message {
                #(#variants(#names),)*
            }

            /// The message with this identifier, decoded.
            pub fn decode(id: u32, extended: bool, data: &[u8]) -> Result<Message, CanError> {
                match (id, extended) {
                    #(#arms)*
                    _ => Err(CanError::UnknownId { id, extended }),
                }
            }

            impl Message {
                /// The identifier and data bytes of the message.
                pub fn encode(&self) -> Result<(u32, bool, [u8; 8], usize), CanError> {
                    Ok(match self {
                        #(Message::#variants2(m) => frame(#names::ID, #names::EXTENDED, &m.encode()?),)*
                    })
                }
            }

            /// The layout by message index (the spec's order), with the values of each
            /// message's signals in the spec's order: `excavator-can`'s codec runs on it.
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            pub struct Layout;

            impl ::excavator::can::MessageSet for Layout {
                const MESSAGES: &'static [::excavator::can::MessageInfo] = &[#(#infos),*];

                fn decode_values(id: u32, extended: bool, data: &[u8], values: &mut [f64]) -> Result<usize, CanError> {
                    match (id, extended) {
                        #(#decode_arms)*
                        _ => Err(CanError::UnknownId { id, extended }),
                    }
                }

                fn encode_values(index: usize, values: &[f64], data: &mut [u8; 8]) -> Result<usize, CanError> {
                    match index {
                        #(#encode_arms)*
                        _ => Err(CanError::NoSuchMessage { index }),
                    }
                }
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use excavator_spec::ir::ByteOrder;

    #[test]
    fn intel_bytes_are_whole_runs() {
        let bits = signal_bits(16, 16, ByteOrder::LittleEndian, 8).unwrap_or_default();
        assert_eq!(runs(&bits), [Run { byte: 2, bit: 0, len: 8, shift: 0 }, Run { byte: 3, bit: 0, len: 8, shift: 8 }]);
    }

    #[test]
    fn motorola_runs_follow_the_sawtooth() {
        // MSB at bit 3 of byte 0, 12 bits: the top 4 value bits in byte 0 (bits 0..=3), the
        // low 8 in byte 1.
        let bits = signal_bits(3, 12, ByteOrder::BigEndian, 2).unwrap_or_default();
        assert_eq!(runs(&bits), [Run { byte: 1, bit: 0, len: 8, shift: 0 }, Run { byte: 0, bit: 0, len: 4, shift: 8 }]);
        let odd = signal_bits(2, 1, ByteOrder::LittleEndian, 1).unwrap_or_default();
        assert_eq!(runs(&odd), [Run { byte: 0, bit: 2, len: 1, shift: 0 }]);
    }
}
