//! The CAN layout as code: one struct per message with its signals in SI, `decode` from the
//! data bytes and `encode` to them, and one const table per layout of each signal's bits,
//! scaling and range. The bit arithmetic is not generated: `excavator::__private::codec`
//! walks the tables, so each message's code is its names and numbers. Messages of the same
//! layout (the boom's, arm's and bucket's status frames) share one table.

use excavator_spec::ir::{ByteOrder, CanMessage, Direction, Signal};
use excavator_spec::{Diagnostics, LoadedSpec};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

use crate::expr::{int, lit};
use crate::names::{message_type, signal_field};

/// A row of a layout's signal table: `codec::little_endian(start bit, length, signed,
/// scale, offset, min, max)`, or `big_endian`.
fn signal_row(s: &Signal) -> TokenStream {
    let order = match s.byte_order {
        ByteOrder::LittleEndian => quote!(little_endian),
        ByteOrder::BigEndian => quote!(big_endian),
    };
    let (start, length, signed) = (Literal::u16_unsuffixed(s.start_bit), Literal::u16_unsuffixed(s.length), s.signed);
    let numbers = [s.scale, s.offset, s.min, s.max].map(lit);
    quote!(codec::#order(#start, #length, #signed, #(#numbers),*))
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
    /// The index of its signal table.
    layout: usize,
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

fn layout_name(index: usize) -> Ident {
    quote::format_ident!("LAYOUT_{index}")
}

/// The signal table of one layout, shared by the messages that have it.
fn layout_table(m: &CanMessage, index: usize, users: &[&str]) -> TokenStream {
    let name = layout_name(index);
    let n = int(m.signals.len());
    let rows = m.signals.iter().map(signal_row);
    let users = users.iter().map(|u| format!("`{u}`")).collect::<Vec<_>>().join(", ");
    let doc = format!(" The signals of {users}: start bit, length, signed, scale, offset, min, max.");
    quote! {
        #[doc = #doc]
        const #name: [codec::Signal; #n] = [#(#rows),*];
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
    let table = layout_name(layout);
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
                let #values = codec::decode(&Self::INFO, &#table, data)?;
                Ok(Self { #(#fields: values[#indices]),* })
            }

            /// The data bytes of the message; a signal outside its declared range (or not a
            /// number) is an error, never a wrapped or saturated value.
            pub fn encode(&self) -> Result<[u8; #len], CanError> {
                codec::encode(&Self::INFO, &#table, [#(self.#fields),*])
            }
        }
    };
    MessageCode { items, variant, name, layout }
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
    let layout_items = layouts.iter().enumerate().map(|(i, (_, m, users))| layout_table(m, i, users));
    let items = codes.iter().map(|(_, _, c)| &c.items);
    let variants = codes.iter().map(|(_, _, c)| &c.variant);
    let names: Vec<&Ident> = codes.iter().map(|(_, _, c)| &c.name).collect();
    let arms = codes.iter().map(|(m, _, c)| {
        let (name, variant) = (&c.name, &c.variant);
        let extended = m.extended;
        quote!((#name::ID, #extended) => #name::decode(data).map(Message::#variant),)
    });
    let variants2 = variants.clone();
    let count = int(codes.len());
    // The layout by message index, for `excavator::can::MessageSet`.
    let by_index = codes.iter().map(|(_, _, c)| {
        let (name, layout) = (&c.name, layout_name(c.layout));
        quote!(codec::message(#name::INFO, &#layout))
    });
    Ok(quote! {
        /// The machine's CAN layout: one type per message, `decode` and `encode` through
        /// the signal tables below (`excavator::__private::codec` walks them).
        pub mod can {
            pub use ::excavator::can::CanError;
            use ::excavator::__private::codec;

            #(#items)*

            #(#layout_items)*

            /// Every message with its signal table, by index in the spec's order.
            const BY_INDEX: [codec::Message; #count] = [#(#by_index),*];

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
                        #(Message::#variants2(m) => codec::frame(&#names::INFO, &m.encode()?),)*
                    })
                }
            }

            /// The layout by message index (the spec's order), with the values of each
            /// message's signals in the spec's order: `excavator-can`'s codec runs on it.
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            pub struct Layout;

            impl ::excavator::can::MessageSet for Layout {
                const MESSAGES: &'static [::excavator::can::MessageInfo] = &codec::infos(&BY_INDEX);

                fn decode_values(id: u32, extended: bool, data: &[u8], values: &mut [f64]) -> Result<usize, CanError> {
                    codec::decode_values(&BY_INDEX, id, extended, data, values)
                }

                fn encode_values(index: usize, values: &[f64], data: &mut [u8; 8]) -> Result<usize, CanError> {
                    codec::encode_values(&BY_INDEX, index, values, data)
                }
            }
        }
    })
}
