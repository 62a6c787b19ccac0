//! The `suspension schema` command and the validator of the schema checks
//! (`support::schema`); each command's own schema test sits with its other tests.

use serde_json::Value;

use crate::support::schema::{assert_valid, validate};
use crate::support::{ok, run};

#[test]
fn the_validator_rejects_what_it_should() {
    let schema: Value = serde_json::json!({
        "type": "object",
        "required": ["a"],
        "properties": {
            "a": { "type": "number" },
            "b": { "$ref": "#/$defs/B" }
        },
        "$defs": { "B": { "type": "array", "items": { "enum": ["x", "y"] } } }
    });
    let check = |v: Value| {
        let mut e = Vec::new();
        validate(&schema, &schema, &v, "", &mut e);
        e.len()
    };
    assert_eq!(check(serde_json::json!({ "a": 1.5, "b": ["x", "y"] })), 0);
    assert_eq!(check(serde_json::json!({ "b": ["x"] })), 1);
    assert_eq!(check(serde_json::json!({ "a": "1" })), 1);
    assert_eq!(check(serde_json::json!({ "a": 1, "b": ["z"] })), 1);
}

#[test]
fn config_json_matches_its_schema() {
    assert_valid("config", &["config", "--list", "--json"]);
    assert_valid(
        "config",
        &["config", "--json", "--set", "hydraulic.supply=accumulator"],
    );
}

#[test]
fn schema_lists_the_documents_and_refuses_unknown_commands() {
    let list = ok(&["schema"]);
    assert!(list.contains("config"), "{list}");
    assert!(list.contains("design"), "{list}");
    let r = run(&["schema", "bogus"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("'bogus'"), "{}", r.stderr);
}
