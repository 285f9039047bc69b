use super::*;

fn errors(text: &str) -> Vec<(usize, usize, String)> {
    match parse_scfg(text, ScfgOptions::default()) {
        Ok((g, _)) => panic!("expected errors, got {g:?}"),
        Err(d) => d
            .into_iter()
            .filter(|d| d.severity == Severity::Error)
            .map(|d| (d.line, d.column, d.message))
            .collect(),
    }
}

/// Table I as the paper lays it out: ⇒, tabs, alternatives on indented lines.
const TABLE_I: &str = "BEGIN\t⇒\tDROP\t\t[1.0]
DROP\t⇒\tAOBJ CONTACT ABOX LOBJ OGONE\t\t[1.0]
AOBJ\t⇒\tAOBJ\taobj\t[0.5]
\t\taobj\t\t[0.4]
\t\tSKIP\taobj\t[0.1]
ABOX\t⇒\tABOX\tabox\t[0.5]
\t\tabox\t\t[0.4]
\t\tSKIP\tabox\t[0.1]
CONTACT\t⇒\tCONTACT\tcontact\t[0.5]
\t\tcontact\t\t[0.4]
\t\tSKIP\tcontact\t[0.1]
LOBJ\t⇒\tLOBJ\tlobj\t[0.5]
\t\tlobj\t\t[0.4]
\t\tSKIP\tlobj\t[0.1]
OGONE\t⇒\tOGONE\togone\t[0.5]
\t\togone\t\t[0.4]
\t\tSKIP\togone\t[0.1]
";

#[test]
fn reads_table_i_as_printed() {
    let (g, warnings) = parse_scfg(TABLE_I, ScfgOptions::default()).unwrap();
    assert!(warnings.is_empty());
    assert_eq!(g.start, "BEGIN");
    assert_eq!(g.rules.len(), 17);
    assert_eq!(
        g.rules[4].rhs,
        [ScfgSymbol::Skip, ScfgSymbol::Terminal("aobj".into())]
    );
    assert_eq!(g.actions(), ["DROP"]);
    assert_eq!(g.terminals(), ["aobj", "abox", "contact", "lobj", "ogone"]);
}

#[test]
fn printing_and_reading_back_gives_the_same_grammar() {
    let text = "# three actions\nBEGIN -> DROP [1/3] | PLACE [1/3] | NEXTBOX [1/3]
DROP => A B [1.0]
PLACE -> B A [0.25]
  | A [0.75]   // a continuation line
NEXTBOX → a-b [1]
A -> a [0.1] | A a [0.9]
B -> SKIP b [1.0]
A -> x_2 [0.0]
";
    let (g, _) = parse_scfg(text, ScfgOptions::default()).unwrap();
    // A's two blocks are one group, in first-appearance order.
    let lhs: Vec<&str> = g.rules.iter().map(|r| r.lhs.as_str()).collect();
    assert_eq!(
        lhs,
        [
            "BEGIN", "BEGIN", "BEGIN", "DROP", "PLACE", "PLACE", "NEXTBOX", "A", "A", "A", "B"
        ]
    );
    assert_eq!(g.rules[0].probability, 1.0 / 3.0);
    let printed = g.to_text();
    let (again, _) = parse_scfg(&printed, ScfgOptions::default()).unwrap();
    assert_eq!(again, g, "{printed}");
    assert_eq!(again.to_text(), printed);
    assert_eq!(g.actions(), ["DROP", "PLACE", "NEXTBOX"]);
}

#[test]
fn syntax_errors_name_line_and_column() {
    assert_eq!(
        errors("S -> a [0.5] | b\nS -> c [0.5]"),
        [(
            1,
            17,
            "expected a [probability] at the end of the alternative".to_string()
        )]
    );
    let e = errors("S -> a [half]");
    assert_eq!((e[0].0, e[0].1), (1, 8));
    assert!(e[0].2.contains("not a probability"), "{e:?}");
    let e = errors("S -> a [1.5]");
    assert!(e[0].2.contains("not within [0, 1]"), "{e:?}");
    let e = errors("S -> Aobj [1.0]");
    assert_eq!((e[0].0, e[0].1), (1, 6));
    assert!(e[0].2.contains("mixes cases"), "{e:?}");
    let e = errors("s -> a [1.0]");
    assert!(e[0].2.contains("is a terminal"), "{e:?}");
    let e = errors("SKIP -> a [1.0]");
    assert!(e[0].2.contains("wildcard"), "{e:?}");
    let e = errors("S -> [1.0]");
    assert!(e[0].2.contains("empty alternative"), "{e:?}");
    let e = errors("S -> a [0.5] b [0.5]");
    assert_eq!((e[0].0, e[0].1), (1, 14));
    let e = errors("S -> a [1.0]\n  -> b");
    assert_eq!(e[0].0, 2);
    let e = errors("S -> a ; [1.0]");
    assert_eq!((e[0].0, e[0].1), (1, 8));
    let e = errors("S -> a [1.0\n");
    assert!(e[0].2.contains("unclosed"), "{e:?}");
    let e = errors("a b [1.0]");
    assert!(e[0].2.contains("expected a rule"), "{e:?}");
    let e = errors("# nothing\n");
    assert!(e[0].2.contains("no rules"), "{e:?}");
}

#[test]
fn grammar_errors_name_the_symbol_where_it_is() {
    let e = errors("S -> A b [1.0]\nA -> B [1.0]");
    assert_eq!((e[0].0, e[0].1), (2, 6));
    assert!(e[0].2.starts_with("B has no rules"), "{e:?}");
    let e = errors("S -> a [1.0]\nX -> a [1.0]");
    assert_eq!((e[0].0, e[0].1), (2, 1));
    assert!(e[0].2.contains("never reached"), "{e:?}");
    let e = errors("S -> a [0.5] | b [0.4]");
    assert!(e[0].2.contains("sum to 0.9"), "{e:?}");
    let e = errors("S -> A [1.0]\nA -> A a [1.0]");
    assert_eq!(e[0].0, 1);
    assert!(e[0].2.contains("never finishes"), "{e:?}");
    let e = errors("S -> a [0.5] | a [0.5]");
    assert!(e[0].2.contains("twice"), "{e:?}");
}

#[test]
fn normalising_divides_by_the_sum_with_a_warning() {
    let options = ScfgOptions { normalise: true };
    let (g, warnings) = parse_scfg("S -> a [2/10] | b [0.6]", options).unwrap();
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0].severity, Severity::Warning);
    assert!((g.rules[0].probability - 0.25).abs() < 1e-12);
    assert!((g.rules[1].probability - 0.75).abs() < 1e-12);
    // A zero sum cannot be normalised.
    assert!(parse_scfg("S -> a [0] | b [0]", options).is_err());
}

#[test]
fn check_reports_every_problem_at_once() {
    let report = check_scfg(
        "S -> A [1.0]\nA -> b [0.5]\nB -> c [1.0]\nC -> D [1.0]",
        ScfgOptions::default(),
    );
    assert!(report.grammar.is_none());
    let lines: Vec<usize> = report.errors().map(|d| d.line).collect();
    assert_eq!(lines, [2, 3, 4, 4], "{:?}", report.diagnostics);
}
