//! `suspension fit --measured`: the CLI's CSV parser of measured frequency responses and
//! step tests, on raw bytes (any encoding): an input error of one line naming the file,
//! or data that keeps the documented invariants (`check_measured`).
#![no_main]

#[allow(dead_code)]
#[path = "../../crates/suspension/tests/it/support/properties.rs"]
mod properties;

#[allow(dead_code)]
#[path = "../../crates/suspension-cli/tests/it/support/parsers.rs"]
mod parsers;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    parsers::check_measured(data);
});
