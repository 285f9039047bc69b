//! jAOG's grammar and corpus formats (the T-AOG imports).
#![no_main]
use libfuzzer_sys::fuzz_target;
use taskstudio_learn::taog::jaog::{JaogCorpus, JaogGrammar};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(g) = JaogGrammar::parse(text) {
        let _ = g.to_scfg(&|p: &str| p.to_string());
    }
    let _ = JaogCorpus::parse(text);
});
