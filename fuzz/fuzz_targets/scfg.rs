//! A stochastic action grammar (Table I's form), checked; when it has no
//! errors, the words after its first blank line parsed with Earley–Stolcke.
#![no_main]
use libfuzzer_sys::fuzz_target;
use taskstudio_learn::grammar::{ScfgOptions, check_scfg};
use taskstudio_learn::parse::{EarleyGrammar, parse_tokens};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (grammar, input) = text.split_once("\n\n").unwrap_or((text, ""));
    let report = check_scfg(
        grammar,
        ScfgOptions {
            normalise: data.len() % 2 == 0,
        },
    );
    if let Some(g) = report.grammar
        && let Ok(compiled) = EarleyGrammar::new(&g, true)
    {
        let tokens: Vec<&str> = input.split_whitespace().take(64).collect();
        let _ = parse_tokens(&compiled, &tokens);
    }
});
