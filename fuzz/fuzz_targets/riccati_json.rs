//! `suspension riccati --input`: the CLI's JSON parser of the four matrices (and of the
//! initial gain `"k"`, read from the same document), then the solver on problems with
//! n ≤ 4: a finite, symmetric, stabilising X with the residual it reports, or a typed
//! error (`check_care_json`).
#![no_main]

#[allow(dead_code)]
#[path = "../../crates/suspension/tests/it/support/properties.rs"]
mod properties;

#[allow(dead_code)]
#[path = "../../crates/suspension-cli/tests/it/support/parsers.rs"]
mod parsers;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    parsers::check_care_json(text);
});
