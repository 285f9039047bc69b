//! taskstudio's data formats and fixtures.
//!
//! - [`streams`]: the CSV and JSON forms of a numeric stream, parsed with errors
//!   that name the line (CSV) or the line, column and field (JSON).
//! - [`bundle`]: the self-describing bundle (`manifest.json` + media + stream
//!   CSVs, as a directory or a `.tar`) that moves a project between studios;
//!   reading validates everything before anything is imported.
//! - [`cloth`]: the cloth-folding simulator of the AoG paper (T-shirt
//!   demonstrations with key visual states, aligned speech and ground truth).
//! - [`boxes`]: the box-handling study of the SCFG paper (tracked hands and
//!   objects, the seven low-level detectors, the action grammars, ground truth).
//! - [`glove`]: the tactile-glove simulator of the T-AOG paper (bottle opening: IMU hand pose, saturating force sensors, force vectors, ground truth).
//! - [`corridor`]: the corridor world of the learned-symbols paper (maps, LIDAR, teleoperated behaviours, crowd instructions, planning to symbols).
//! - [`logic_words`]: the flag and bell tasks of the logic-words paper (situations, correct actions).
//! - [`sample`]: the sample project the server loads on first start (simulated cloth folding).
//! - [`transcripts`]: WebVTT, SRT, ELAN `.eaf` and Praat TextGrid readers, each
//!   with errors that name the line, and their writers.
//! - [`export`]: a demonstration's data as LeRobot v3.0 (arrow/parquet), a
//!   Rerun recording, EAF/TextGrid/WebVTT/SRT documents and CSV/JSONL tables.
//! - [`openbottle`]: the real OpenBottle action sequences and jAOG's grammar for them.
//! - [`imports`]: LeRobot v3.0 datasets and Label Studio exports as bundles.
//! - [`video`]: turning rendered frames into a WebM with Debian's `ffmpeg`.
//!
//! Pure data code, apart from reading and writing the files it is pointed at
//! and running `ffmpeg`: nothing here knows about the database or HTTP.

pub mod audio;
pub mod boxes;
pub mod bundle;
pub mod cloth;
pub mod corridor;
pub mod export;
pub mod glove;
pub mod imports;
pub mod logic_words;
pub mod openbottle;
mod random;
pub mod sample;
pub mod scene;
pub mod streams;
pub mod transcripts;
pub mod video;

pub use streams::FormatError;
