//! The hydraulic model under a step budget: the bytes choose a law, up to seven actuator
//! keys (set through `Study::set`, so within validation), an input (thesis step, road
//! step, sine, start-up) and a 0.02–0.12 s duration; the run may take at most
//! `HYDRAULIC_STEP_BUDGET` integrator steps. A typed error, or finite samples
//! (`check_hydraulic`).
#![no_main]

#[allow(dead_code)]
#[path = "../../crates/suspension/tests/it/support/properties.rs"]
mod properties;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let case = properties::HydraulicCase::from_bytes(data);
    properties::check_hydraulic(&case);
});
