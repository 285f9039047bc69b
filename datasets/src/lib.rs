//! taskstudio's data formats and fixtures.
//!
//! - [`streams`]: the CSV and JSON forms of a numeric stream, parsed with errors
//!   that name the line (CSV) or the line, column and field (JSON).
//! - [`bundle`]: the self-describing bundle (`manifest.json` + media + stream
//!   CSVs, as a directory or a `.tar`) that moves a project between studios;
//!   reading validates everything before anything is imported.
//! - [`sample`]: the small sample project the server loads on first start.
//! - [`video`]: turning rendered frames into a WebM with Debian's `ffmpeg`.
//!
//! Pure data code, apart from reading and writing the files it is pointed at
//! and running `ffmpeg`: nothing here knows about the database or HTTP.

pub mod bundle;
pub mod sample;
pub mod streams;
pub mod video;

pub use streams::FormatError;
