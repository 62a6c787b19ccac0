//! The JSON Schema checks of the command-line tests: `suspension schema COMMAND` must
//! equal the schema committed under `crates/suspension-cli/schemas/` (so a change to an
//! output's shape is a visible change of a committed file), and a command's real output
//! must validate against it. The validator covers the subset of JSON Schema that schemars
//! emits and is written here, independent of schemars.

use serde_json::Value;

use super::{json, ok};

const SCHEMAS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/schemas");

/// Resolve a local `$ref` (`#/$defs/Name`) against the root schema.
fn resolve<'a>(root: &'a Value, schema: &'a Value) -> &'a Value {
    match schema.get("$ref").and_then(Value::as_str) {
        Some(r) => {
            let pointer = r.trim_start_matches('#');
            resolve(root, root.pointer(pointer).unwrap_or(&Value::Bool(false)))
        }
        None => schema,
    }
}

fn type_matches(t: &str, v: &Value) -> bool {
    match t {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "number" => v.is_number(),
        "integer" => v.as_f64().is_some_and(|x| x.fract() == 0.0),
        _ => false,
    }
}

/// Errors of `v` against `schema` (empty when valid), with JSON-pointer-like paths.
pub fn validate(root: &Value, schema: &Value, v: &Value, path: &str, out: &mut Vec<String>) {
    let schema = resolve(root, schema);
    match schema {
        Value::Bool(true) => return,
        Value::Bool(false) => {
            out.push(format!("{path}: not allowed"));
            return;
        }
        _ => {}
    }
    if let Some(t) = schema.get("type") {
        let ok = match t {
            Value::String(t) => type_matches(t, v),
            Value::Array(ts) => ts
                .iter()
                .filter_map(Value::as_str)
                .any(|t| type_matches(t, v)),
            _ => true,
        };
        if !ok {
            out.push(format!("{path}: {v} is not of type {t}"));
            return;
        }
    }
    if let Some(c) = schema.get("const") {
        if c != v {
            out.push(format!("{path}: {v} is not {c}"));
        }
    }
    if let Some(Value::Array(options)) = schema.get("enum") {
        if !options.contains(v) {
            out.push(format!("{path}: {v} is not one of {options:?}"));
        }
    }
    for key in ["anyOf", "oneOf"] {
        if let Some(Value::Array(options)) = schema.get(key) {
            let passing = options
                .iter()
                .filter(|o| {
                    let mut e = Vec::new();
                    validate(root, o, v, path, &mut e);
                    e.is_empty()
                })
                .count();
            if passing == 0 || (key == "oneOf" && passing > 1) {
                out.push(format!("{path}: {passing} of the {key} alternatives match"));
            }
        }
    }
    if let Some(Value::Array(all)) = schema.get("allOf") {
        for s in all {
            validate(root, s, v, path, out);
        }
    }
    if let Value::Object(map) = v {
        let properties = schema.get("properties").and_then(Value::as_object);
        if let Some(Value::Array(required)) = schema.get("required") {
            for r in required.iter().filter_map(Value::as_str) {
                if !map.contains_key(r) {
                    out.push(format!("{path}: missing required key {r}"));
                }
            }
        }
        for (k, item) in map {
            match properties.and_then(|p| p.get(k)) {
                Some(s) => validate(root, s, item, &format!("{path}/{k}"), out),
                None => match schema.get("additionalProperties") {
                    Some(Value::Bool(false)) => out.push(format!("{path}: unexpected key {k}")),
                    Some(s @ Value::Object(_)) => {
                        validate(root, s, item, &format!("{path}/{k}"), out)
                    }
                    _ => {}
                },
            }
        }
    }
    if let (Value::Array(items), Some(s)) = (v, schema.get("items")) {
        for (i, item) in items.iter().enumerate() {
            validate(root, s, item, &format!("{path}/{i}"), out);
        }
    }
}

/// The schema the binary prints for `command`, equal to the committed file.
pub fn schema_of(command: &str) -> Value {
    let printed = json(&ok(&["schema", command]));
    let path = format!("{SCHEMAS}/{command}.schema.json");
    let committed = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("{path}: {e}; write it with `suspension schema {command} > {path}`")
    });
    assert_eq!(
        printed,
        json(&committed),
        "the output schema of `{command} --json` changed: if deliberate, bump \
         output::SCHEMA_VERSION when a key is renamed or removed, and re-write {path}"
    );
    printed
}

pub fn assert_valid(command: &str, args: &[&str]) {
    let schema = schema_of(command);
    let output = json(&ok(args));
    let mut errors = Vec::new();
    validate(&schema, &schema, &output, "", &mut errors);
    assert!(
        errors.is_empty(),
        "`{}` does not match its schema: {:#?}",
        args.join(" "),
        &errors[..errors.len().min(10)]
    );
}
