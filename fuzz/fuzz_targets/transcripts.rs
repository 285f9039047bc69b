//! Transcript files (WebVTT, SRT, ELAN EAF, Praat TextGrid): the first byte
//! picks the format (or none, so the reader sniffs it), the rest is the file.
#![no_main]
use libfuzzer_sys::fuzz_target;
use taskstudio_datasets::transcripts::{self, Format};

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let format = [
        None,
        Some(Format::Vtt),
        Some(Format::Srt),
        Some(Format::Eaf),
        Some(Format::TextGrid),
    ][pick as usize % 5];
    if let Ok(text) = transcripts::decode_text(rest)
        && let Ok(t) = transcripts::parse(&text, format, None)
    {
        let _ = t.split(None);
    }
});
