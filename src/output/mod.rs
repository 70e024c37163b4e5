//! Consumers of the engine's signals: the CSV trace, the summary (JSON and table), and the
//! number formatting they share.

pub mod csv;
pub mod csv_pipe;
pub mod fmt;
pub mod paths;
pub mod rfc4180;
pub mod stdio;
pub mod summary;
