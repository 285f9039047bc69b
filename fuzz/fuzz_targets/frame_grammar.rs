//! A frame grammar, then the utterances after its first blank line parsed
//! with it (or with the default cloth grammar when it does not parse).
#![no_main]
use libfuzzer_sys::fuzz_target;
use taskstudio_learn::VerbFrame;
use taskstudio_learn::frames::{FrameGrammar, default_cloth_grammar};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (grammar, utterances) = text.split_once("\n\n").unwrap_or((text, text));
    let g = FrameGrammar::parse(grammar).unwrap_or_else(|_| default_cloth_grammar());
    for line in utterances.lines().take(20) {
        let _ = g.parse_utterance(line);
        let _ = VerbFrame::parse(line);
    }
});
