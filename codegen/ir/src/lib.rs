//! The validated machine description (`excavator-spec` reads and checks a spec into it):
//! [`ir`], the data; [`can`], the CAN layout's bit positions, frame sizes and bus load;
//! [`fmt`], numbers as messages and summaries print them. No parser is linked here, so the
//! deployable CAN controller can use a layout without YAML or XML.

#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod can;
pub mod fmt;
pub mod ir;
