//! The real OpenBottle data (copied under `datasets/fixtures/openbottle/`):
//! jAOG's corpus and grammar read and written back unchanged, every one of
//! the 65 sequences parsed under jAOG's grammar, and that grammar scored the
//! same in its own format and as the NLTK PCFG beside it.

use super::jaog::{JaogCorpus, JaogGrammar, JaogNode};
use crate::grammar::{Pcfg, Scfg};
use crate::parse::{EarleyGrammar, parse_tokens, score_corpus};

const CORPUS: &str = include_str!("../../../../datasets/fixtures/openbottle/sentences.txt");
const GRAMMAR: &str = include_str!("../../../../datasets/fixtures/openbottle/grammar.txt");
const PCFG: &str = include_str!("../../../../datasets/fixtures/openbottle/parser_input.txt");
const NAMES: &str =
    include_str!("../../../../datasets/fixtures/openbottle/annotation_mapping_iros2017.txt");

/// Corpus id (0-based) → action name.
fn action(id: &str) -> String {
    let id: usize = id.parse().unwrap();
    NAMES
        .lines()
        .find_map(|l| {
            let (name, one_based) = l.split_once(',')?;
            (one_based.trim().parse::<usize>().ok()? == id + 1).then(|| name.to_string())
        })
        .unwrap()
}

#[test]
fn the_corpus_and_the_grammar_read_and_write_back_unchanged() {
    let corpus = JaogCorpus::parse(CORPUS).unwrap();
    assert_eq!(corpus.terminals.len(), 12);
    assert_eq!(corpus.samples.len(), 65);
    assert_eq!(corpus.samples[0][1], ("3".to_string(), vec![1, 1]));
    assert_eq!(corpus.to_text().trim_end(), CORPUS.trim_end());
    let g = JaogGrammar::parse(GRAMMAR).unwrap();
    assert_eq!(g.start, 48);
    let count = |f: fn(&JaogNode) -> bool| g.nodes.values().filter(|n| f(n)).count();
    assert_eq!(count(|n| matches!(n, JaogNode::Terminal { .. })), 12);
    assert_eq!(count(|n| matches!(n, JaogNode::And { .. })), 12);
    assert_eq!(count(|n| matches!(n, JaogNode::Or { .. })), 25);
    assert_eq!(g.to_text().trim_end(), GRAMMAR.trim_end());
}

#[test]
fn every_sequence_parses_under_jaogs_grammar() {
    let corpus = JaogCorpus::parse(CORPUS).unwrap();
    let g = JaogGrammar::parse(GRAMMAR)
        .unwrap()
        .to_scfg(&|p| p.to_string());
    let compiled = EarleyGrammar::new(&g, false).unwrap();
    for (i, s) in corpus.sequences().iter().enumerate() {
        let tokens: Vec<&str> = s.iter().map(String::as_str).collect();
        let parse = parse_tokens(&compiled, &tokens);
        assert!(
            parse.inside_logprob.is_some(),
            "sequence {} ({}) has no parse",
            i + 1,
            s.join(" ")
        );
        assert_eq!(parse.path(), *s);
    }
}

#[test]
fn jaogs_grammar_scores_the_same_in_both_formats() {
    let corpus = JaogCorpus::parse(CORPUS).unwrap();
    let ids = corpus.sequences();
    let names: Vec<Vec<String>> = ids
        .iter()
        .map(|s| s.iter().map(|t| action(t)).collect())
        .collect();
    let jaog = JaogGrammar::parse(GRAMMAR)
        .unwrap()
        .to_scfg(&|p| p.to_string());
    let pcfg = Scfg::from_pcfg(&Pcfg::parse(PCFG).unwrap());
    let a = score_corpus(&jaog, &ids).unwrap();
    let b = score_corpus(&pcfg, &names).unwrap();
    assert_eq!((a.parsed, a.total), (65, 65));
    assert_eq!((b.parsed, b.total), (65, 65));
    // parser_input.txt rounds the probabilities to 12 digits.
    assert!(
        (a.loglik - b.loglik).abs() < 1e-6,
        "{} vs {}",
        a.loglik,
        b.loglik
    );
    assert!(a.loglik < 0.0);
    assert_eq!((a.and_nodes, a.or_nodes), (12, 25));
    assert_eq!(
        (a.and_nodes, a.or_nodes, a.rhs_symbols),
        (b.and_nodes, b.or_nodes, b.rhs_symbols)
    );
}

#[test]
fn malformed_files_say_where() {
    let e = JaogCorpus::parse("2\n0\n1\n\n1\n0 [0 0] 7 [1 1]\n").unwrap_err();
    assert_eq!((e.line, e.column), (6, 9));
    let e = JaogCorpus::parse("1\n0\n\n2\n0 [0 0]\n").unwrap_err();
    assert!(e.message.contains("says 2 samples"), "{e}");
    let broken = GRAMMAR.replacen("24\t[3 ] [64.0 ]", "24\t[3 99 ] [64.0 1.0 ]", 1);
    let e = JaogGrammar::parse(&broken).unwrap_err();
    assert!(e.message.contains("node 99"), "{e}");
    let e = JaogGrammar::parse("Terminal# x\n").unwrap_err();
    assert_eq!(e.line, 1);
}
