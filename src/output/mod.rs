//! Consumers of the engine's signals: the CSV trace, the summary (JSON and table), and the
//! number formatting they share.

pub mod csv;
#[cfg(target_arch = "x86_64")]
pub mod digits_avx2;
pub mod fmt;
pub mod summary;
