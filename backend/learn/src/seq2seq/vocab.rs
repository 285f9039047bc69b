//! Words in, symbols out: the tokeniser and the two vocabularies of the
//! translation model. Following the authors' earlier translation code
//! (design note §4): lowercase, a space before `.!?`, every run of other
//! characters that are not letters a space; ids 0, 1, 2 are the start, the
//! end and unknown words; the source is read reversed, the end token
//! appended to both sides.

use std::collections::HashMap;

pub const SOS: usize = 0;
pub const EOS: usize = 1;
pub const UNK: usize = 2;

/// The words of a sentence.
pub fn tokens(text: &str) -> Vec<String> {
    let mut spaced = String::with_capacity(text.len() + 8);
    for c in text.to_lowercase().chars() {
        if c.is_alphabetic() {
            spaced.push(c);
        } else if matches!(c, '.' | '!' | '?') {
            spaced.push(' ');
            spaced.push(c);
            spaced.push(' ');
        } else {
            spaced.push(' ');
        }
    }
    spaced.split_whitespace().map(str::to_string).collect()
}

/// Words (or symbols) and their ids, the three reserved first.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Vocab {
    pub words: Vec<String>,
    index: HashMap<String, usize>,
}

impl Vocab {
    pub fn new<'a>(items: impl IntoIterator<Item = &'a str>) -> Self {
        let mut v = Self {
            words: vec!["<sos>".into(), "<eos>".into(), "<unk>".into()],
            index: HashMap::new(),
        };
        for (i, w) in v.words.iter().enumerate() {
            v.index.insert(w.clone(), i);
        }
        for w in items {
            if !v.index.contains_key(w) {
                v.index.insert(w.to_string(), v.words.len());
                v.words.push(w.to_string());
            }
        }
        v
    }

    pub fn len(&self) -> usize {
        self.words.len()
    }

    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
    }

    pub fn id(&self, word: &str) -> Option<usize> {
        self.index.get(word).copied()
    }

    /// The source ids: the words reversed, unknown ones as UNK, then EOS.
    pub fn source(&self, text: &str) -> Vec<usize> {
        let mut ids: Vec<usize> = tokens(text)
            .iter()
            .rev()
            .map(|w| self.id(w).unwrap_or(UNK))
            .collect();
        ids.push(EOS);
        ids
    }

    /// The target ids of the symbols, then EOS (None for a symbol not in the vocabulary).
    pub fn target(&self, symbols: &[String]) -> Option<Vec<usize>> {
        let mut ids = symbols
            .iter()
            .map(|s| self.id(s))
            .collect::<Option<Vec<_>>>()?;
        ids.push(EOS);
        Some(ids)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_lowercase_split_punctuation_and_drop_digits() {
        assert_eq!(
            tokens("Go LEFT at the T-junction, then stop!"),
            vec![
                "go", "left", "at", "the", "t", "junction", "then", "stop", "!"
            ]
        );
        assert_eq!(tokens("turn 90 degrees."), vec!["turn", "degrees", "."]);
    }

    #[test]
    fn the_source_is_reversed_and_ends_with_eos() {
        let v = Vocab::new(["go", "left"]);
        assert_eq!(v.id("go"), Some(3));
        assert_eq!(v.source("go left now"), vec![UNK, 4, 3, EOS]);
        let t = Vocab::new(["0", "2000"]);
        assert_eq!(
            t.target(&["0".into(), "2000".into()]),
            Some(vec![3, 4, EOS])
        );
        assert_eq!(t.target(&["7".into()]), None);
    }
}
