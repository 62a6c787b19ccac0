//! The configuration path through `design` and the linear analyses: the input is a TOML
//! document whose lines starting with `@` are `--set KEY=VALUE` overrides. Whatever the
//! input: a typed error of one line, or finite results (`check_configuration`).
#![no_main]

#[allow(dead_code)]
#[path = "../../crates/suspension/tests/it/support/properties.rs"]
mod properties;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (toml, sets) = properties::split_configuration_input(text);
    properties::check_configuration(&toml, &sets);
});
