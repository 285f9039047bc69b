//! PCFGs in NLTK's text format (model imports and `parse pcfg`).
#![no_main]
use libfuzzer_sys::fuzz_target;
use taskstudio_learn::grammar::Pcfg;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = Pcfg::parse(text);
    }
});
