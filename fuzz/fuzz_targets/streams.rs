//! Numeric streams as CSV and as JSON.
#![no_main]
use libfuzzer_sys::fuzz_target;
use taskstudio_datasets::streams::{parse_csv, parse_json};

fuzz_target!(|data: &[u8]| {
    let _ = parse_csv(data);
    let _ = parse_json(data);
});
