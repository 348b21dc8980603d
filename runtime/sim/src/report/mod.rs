//! What a run leaves behind: the CSV time series, the paper's figures, and the summary
//! numbers it is judged by.

pub mod animation;
pub mod csv;
pub mod diagram;
pub mod metrics;
pub mod plots;
pub mod tables;
pub mod view;
