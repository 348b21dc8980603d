//! The codec a run uses: a built-in machine's generated codec (its `can::Layout`, through
//! `excavator-can`'s one adapter [`Generated`]) or, for `--spec`, the layout codec built from
//! the spec. The runtime around them is the same; `tests/codecs.rs` holds the two to the
//! same answers bit for bit.

use std::sync::Arc;

use excavator_can::codec::{Codec, DecodeError, Decoded, EncodeError, Generated, LayoutCodec};
use excavator_can::frame::Frame;
use excavator_control::can::CanMachine;
use excavator_spec::ir::CanLayout;
use excavator_spec::{Diagnostics, LoadedSpec, SourceFile};

/// The PC05 spec the generated crate was compiled from.
pub const PC05_SPEC: &str = include_str!("../../../machine-specs/pc05.yaml");
pub const PC05_PATH: &str = "machine-specs/pc05.yaml";

/// Loads and validates the built-in PC05 spec.
pub fn pc05_spec() -> Result<LoadedSpec, Diagnostics> {
    excavator_spec::load_source(SourceFile::in_memory(PC05_PATH, PC05_PATH, PC05_SPEC))
}

/// The PC05's generated codec.
pub type Pc05Codec = Generated<pc05::can::Layout>;

/// The PC05's generated codec for `layout`, which must be the PC05's.
pub fn pc05_codec(layout: &CanLayout) -> Result<Pc05Codec, String> {
    Pc05Codec::new(layout)
}

/// The codec a machine runs on.
#[derive(Clone)]
pub enum AnyCodec {
    /// A built-in machine's generated codec, and the machine's name.
    Generated(Arc<dyn Codec + Send + Sync>, String),
    Layout(LayoutCodec),
}

impl std::fmt::Debug for AnyCodec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.describe())
    }
}

impl AnyCodec {
    /// The generated codec of machine `M` (called `name`) for `layout`, its spec's; an error
    /// if the two do not describe the same messages.
    pub fn generated<M: CanMachine>(name: &str, layout: &CanLayout) -> Result<AnyCodec, String>
    where
        M::Messages: Send + Sync + 'static,
    {
        let codec = Generated::<M::Messages>::new(layout)?;
        Ok(AnyCodec::Generated(Arc::new(codec), name.to_owned()))
    }

    /// The layout codec of `layout`.
    pub fn layout(layout: &CanLayout) -> AnyCodec {
        AnyCodec::Layout(LayoutCodec::new(layout))
    }

    /// Which one it is, for messages.
    pub fn describe(&self) -> String {
        match self {
            AnyCodec::Generated(_, name) => format!("the generated codec ({name}::can)"),
            AnyCodec::Layout(_) => "the layout codec (from the spec)".to_owned(),
        }
    }
}

impl Codec for AnyCodec {
    fn layout(&self) -> &CanLayout {
        match self {
            AnyCodec::Generated(c, _) => c.layout(),
            AnyCodec::Layout(c) => c.layout(),
        }
    }

    fn decode(&self, frame: &Frame) -> Result<Decoded, DecodeError> {
        match self {
            AnyCodec::Generated(c, _) => c.decode(frame),
            AnyCodec::Layout(c) => c.decode(frame),
        }
    }

    fn encode(&self, message: usize, values: &[f64]) -> Result<Frame, EncodeError> {
        match self {
            AnyCodec::Generated(c, _) => c.encode(message, values),
            AnyCodec::Layout(c) => c.encode(message, values),
        }
    }
}
