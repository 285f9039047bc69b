//! A grammar drawn as the inspector's And-Or graph, shared by the methods
//! whose models are grammars (an action grammar of `scfg`, a T-AOG of
//! `taog`): nonterminals as And- or Or-nodes, terminals as leaves, each
//! node's support counted from the Viterbi parses of a corpus; and such a
//! model's export formats.

use crate::http::error::{ApiError, ApiResult};
use crate::routes::models::{GraphEdge, GraphNode, GraphView, ModelExport};
use std::collections::HashMap;
use taskstudio_learn::VerbFrame;
use taskstudio_learn::aog::LabelCount;
use taskstudio_learn::grammar::{Scfg, ScfgSymbol};
use taskstudio_learn::parse::{EarleyGrammar, ScfgTree, parse_tokens};
use taskstudio_storage::Model;

/// How often each node is used by the Viterbi parses of `corpus`.
fn usage(g: &Scfg, corpus: &[Vec<String>]) -> HashMap<(String, Vec<String>), usize> {
    fn walk(t: &ScfgTree, out: &mut HashMap<(String, Vec<String>), usize>) {
        if t.children.is_empty() {
            return;
        }
        let children: Vec<String> = t.children.iter().map(|c| c.label.clone()).collect();
        *out.entry((t.label.clone(), children)).or_default() += 1;
        for c in &t.children {
            walk(c, out);
        }
    }
    let mut out = HashMap::new();
    let Ok(compiled) = EarleyGrammar::new(g, false) else {
        return out;
    };
    for s in corpus {
        let tokens: Vec<&str> = s.iter().map(String::as_str).collect();
        if let Some(tree) = parse_tokens(&compiled, &tokens).tree {
            walk(&tree, &mut out);
        }
    }
    out
}

/// A grammar as the inspector's And-Or graph: a nonterminal with one
/// alternative of two or more symbols is an And-node; one with several
/// alternatives an Or-node, whose branches of two or more symbols are And-
/// nodes of their own; terminals are leaves. Support counts the node's uses
/// in the Viterbi parses of `corpus`.
pub fn grammar_graph(g: &Scfg, corpus: &[Vec<String>]) -> GraphView {
    let used = usage(g, corpus);
    let mut alternatives: Vec<(&str, Vec<&taskstudio_learn::grammar::ScfgRule>)> = Vec::new();
    for r in &g.rules {
        match alternatives.iter_mut().find(|(lhs, _)| *lhs == r.lhs) {
            Some((_, rs)) => rs.push(r),
            None => alternatives.push((&r.lhs, vec![r])),
        }
    }
    let mut nodes: Vec<GraphNode> = Vec::new();
    let mut edges = Vec::new();
    let mut ids: HashMap<String, usize> = HashMap::new();
    let node = |nodes: &mut Vec<GraphNode>, kind: &str, label: String, support: usize, root| {
        nodes.push(GraphNode {
            id: nodes.len(),
            kind: kind.into(),
            start_state: None,
            end_state: None,
            labels: vec![LabelCount {
                frame: VerbFrame {
                    verb: label.clone(),
                    args: Vec::new(),
                },
                count: support,
            }],
            label: Some(label),
            support,
            root,
        });
        nodes.len() - 1
    };
    let rule_uses = |lhs: &str, rhs: &[ScfgSymbol]| -> usize {
        let children: Vec<String> = rhs.iter().map(|s| s.name().to_string()).collect();
        used.get(&(lhs.to_string(), children)).copied().unwrap_or(0)
    };
    // Nonterminals first, so symbols can refer to them in any order.
    for (lhs, rules) in &alternatives {
        let support: usize = rules.iter().map(|r| rule_uses(lhs, &r.rhs)).sum();
        let kind = if rules.len() == 1 && rules[0].rhs.len() >= 2 {
            "and"
        } else {
            "or"
        };
        let id = node(&mut nodes, kind, lhs.to_string(), support, *lhs == g.start);
        ids.insert(lhs.to_string(), id);
    }
    let nonterminal = ids.clone();
    let mut terminal_counts: HashMap<&str, usize> = HashMap::new();
    for t in corpus.iter().flatten() {
        *terminal_counts.entry(t).or_default() += 1;
    }
    let mut symbol_id = |nodes: &mut Vec<GraphNode>, s: &ScfgSymbol| -> usize {
        if let Some(&id) = ids.get(s.name()) {
            return id;
        }
        let support = terminal_counts.get(s.name()).copied().unwrap_or(0);
        let id = node(nodes, "terminal", s.name().to_string(), support, false);
        ids.insert(s.name().to_string(), id);
        id
    };
    let sequence = |edges: &mut Vec<GraphEdge>, from: usize, children: &[usize]| {
        edges.extend(children.iter().enumerate().map(|(i, &c)| GraphEdge {
            from,
            to: c,
            order: Some(i),
            probability: None,
        }));
    };
    for (lhs, rules) in &alternatives {
        let from = nonterminal[*lhs];
        if nodes[from].kind == "and" {
            let children: Vec<usize> = rules[0]
                .rhs
                .iter()
                .map(|s| symbol_id(&mut nodes, s))
                .collect();
            sequence(&mut edges, from, &children);
            continue;
        }
        for (b, r) in rules.iter().enumerate() {
            let children: Vec<usize> = r.rhs.iter().map(|s| symbol_id(&mut nodes, s)).collect();
            let to = if children.len() == 1 {
                children[0]
            } else {
                let and = node(
                    &mut nodes,
                    "and",
                    format!("{lhs} ({})", b + 1),
                    rule_uses(lhs, &r.rhs),
                    false,
                );
                sequence(&mut edges, and, &children);
                and
            };
            edges.push(GraphEdge {
                from,
                to,
                order: None,
                probability: Some(r.probability),
            });
        }
    }
    GraphView { nodes, edges }
}

/// A grammar model as `json` (its body), `pcfg` (NLTK's text) or `scfg`
/// (`scfg_text`), in a file named `{stem}-v{version}.{ext}`; `kind` names
/// the model in the error for another format.
pub fn export_grammar(
    model: &Model,
    grammar: &Scfg,
    scfg_text: String,
    format: &str,
    (stem, kind): (&str, &str),
) -> ApiResult<ModelExport> {
    let (text, ext) = match format {
        "json" => (
            serde_json::to_string_pretty(&model.body).map_err(ApiError::internal)?,
            "json",
        ),
        "pcfg" => (grammar.to_nltk(), "pcfg"),
        "scfg" => (scfg_text, "scfg"),
        other => {
            return Err(ApiError::bad_request(format!(
                "unknown export format {other:?} for {kind}; use json, pcfg or scfg"
            ))
            .with_field("format"));
        }
    };
    let media_type = if ext == "json" {
        "application/json"
    } else {
        "text/plain; charset=utf-8"
    };
    Ok(ModelExport {
        text,
        media_type,
        file_name: format!("{stem}-v{}.{ext}", model.summary.version),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use taskstudio_learn::grammar::{ScfgOptions, parse_scfg};

    #[test]
    fn the_graph_has_an_or_node_with_and_branches_and_counts_uses() {
        let g = parse_scfg(
            "S -> grasp T pull [0.5] | grasp pull [0.5]\nT -> T twist [0.4] | twist [0.6]",
            ScfgOptions::default(),
        )
        .unwrap()
        .0;
        let corpus: Vec<Vec<String>> = [
            vec!["grasp", "twist", "twist", "pull"],
            vec!["grasp", "pull"],
        ]
        .iter()
        .map(|s| s.iter().map(|t| t.to_string()).collect())
        .collect();
        let view = grammar_graph(&g, &corpus);
        let by_label = |l: &str| {
            view.nodes
                .iter()
                .find(|n| n.label.as_deref() == Some(l))
                .unwrap()
        };
        let s = by_label("S");
        assert!(s.root && s.kind == "or" && s.support == 2);
        assert_eq!(by_label("T").support, 2); // T → T twist, then T → twist
        assert_eq!(by_label("twist").support, 2);
        assert_eq!(by_label("S (1)").kind, "and");
        let branches: Vec<_> = view.edges.iter().filter(|e| e.from == s.id).collect();
        assert_eq!(branches.len(), 2);
        assert!(branches.iter().all(|e| e.probability == Some(0.5)));
        // The first branch's And-node has grasp, T, pull in order.
        let and = by_label("S (1)").id;
        let order: Vec<String> = view
            .edges
            .iter()
            .filter(|e| e.from == and)
            .map(|e| view.nodes[e.to].label.clone().unwrap())
            .collect();
        assert_eq!(order, ["grasp", "T", "pull"]);
    }
}
