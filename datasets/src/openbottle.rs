//! The OpenBottle data (`datasets/fixtures/openbottle/`, MIT): 65 human
//! bottle-opening action sequences in jAOG's corpus format, the grammar
//! Tu et al.'s learner induced from them (jAOG's format and as an NLTK
//! PCFG), and the action name of each id.

pub const CORPUS: &str = include_str!("../fixtures/openbottle/sentences.txt");
pub const JAOG_GRAMMAR: &str = include_str!("../fixtures/openbottle/grammar.txt");
pub const PCFG: &str = include_str!("../fixtures/openbottle/parser_input.txt");
pub const NAMES: &str = include_str!("../fixtures/openbottle/annotation_mapping_iros2017.txt");

/// The action name of a corpus id (0-based, as in `sentences.txt`).
pub fn action_name(id: &str) -> Option<&'static str> {
    let id: usize = id.parse().ok()?;
    NAMES.lines().find_map(|l| {
        let (name, one_based) = l.split_once(',')?;
        (one_based.trim().parse::<usize>().ok()? == id + 1).then_some(name)
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn ids_have_names() {
        assert_eq!(super::action_name("0"), Some("approach"));
        assert_eq!(super::action_name("11"), Some("unpinch"));
        assert_eq!(super::action_name("12"), None);
    }
}
