//! `docs/scenario-keys.md` lists exactly the keys the parser accepts: every key its tables
//! name is accepted, and every key the serde types accept is named there. The parser's keys
//! are taken from the parser itself: a probe key in each table is rejected with the list of
//! the table's keys ([`roadvib::scenario::UnknownName::allowed`]).

use roadvib::scenario::{Scenario, ScenarioErrorKind};
use std::collections::BTreeSet;

/// Each table (as the doc writes it) and a document that puts a probe key into it.
const PROBES: [(&str, &str); 18] = [
    ("vehicle", "[vehicle]\nzz_probe = 1\n"),
    ("vehicle.axles[]", "[vehicle]\naxles = [{ zz_probe = 1 }]\n"),
    ("profile", "[profile]\nzz_probe = 1\n"),
    ("road", "[road]\nzz_probe = 1\n"),
    ("road.layers[]", "[road]\nlayers = [{ zz_probe = 1 }]\n"),
    ("road.section", "[road.section]\nzz_probe = 1\n"),
    ("soil", "[soil]\nzz_probe = 1\n"),
    ("soil.layers[]", "[[soil.layers]]\nzz_probe = 1\n"),
    ("soil.halfspace", "[soil.halfspace]\nzz_probe = 1\n"),
    ("soil.uncertainty", "[soil.uncertainty]\nzz_probe = 1\n"),
    (
        "soil.uncertainty.layers[]",
        "[[soil.uncertainty.layers]]\nzz_probe = 1\n",
    ),
    (
        "soil.uncertainty.halfspace",
        "[soil.uncertainty.halfspace]\nzz_probe = 1\n",
    ),
    ("receivers", "[receivers]\nzz_probe = 1\n"),
    (
        "receivers.points[]",
        "[receivers]\npoints = [{ zz_probe = 1 }]\n",
    ),
    ("receivers.line", "[receivers]\nline = { zz_probe = 1 }\n"),
    ("receivers.grid", "[receivers]\ngrid = { zz_probe = 1 }\n"),
    ("computation", "[computation]\nzz_probe = 1\n"),
    ("assessment", "[assessment]\nzz_probe = 1\n"),
];

/// The keys the parser accepts, as dotted paths (`vehicle.axles[].mass_kg`).
pub fn parser_keys() -> BTreeSet<String> {
    let mut keys = BTreeSet::new();
    for (table, text) in PROBES {
        let e = Scenario::parse(text, ".".as_ref(), "probe.toml").expect_err(table);
        let ScenarioErrorKind::Unknown(u) = e.kind else {
            panic!("{table}: the probe key was not rejected as unknown: {e}");
        };
        assert_eq!(u.key, "zz_probe", "{table}");
        assert!(!u.allowed.is_empty(), "{table}");
        keys.extend(u.allowed.iter().map(|k| format!("{table}.{k}")));
    }
    keys
}

/// The keys of the doc's tables: the first cell of each row, in backticks.
fn doc_keys() -> BTreeSet<String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/scenario-keys.md");
    let text = std::fs::read_to_string(path).expect("docs/scenario-keys.md exists");
    text.lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split_once('`').map(|(k, _)| k.to_string()))
        .filter(|k| k != "key")
        .collect()
}

#[test]
fn scenario_keys_doc_matches_the_parser() {
    let (parser, doc) = (parser_keys(), doc_keys());
    assert!(parser.len() > 50, "{parser:?}");
    let undocumented: Vec<_> = parser.difference(&doc).collect();
    let unknown: Vec<_> = doc.difference(&parser).collect();
    assert!(
        undocumented.is_empty() && unknown.is_empty(),
        "keys the parser accepts but docs/scenario-keys.md lacks: {undocumented:?}; keys the doc lists that the parser rejects: {unknown:?}"
    );
}
