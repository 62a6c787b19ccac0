//! The library target's documents without a command line (`suspension_cli::documents`,
//! `suspension_cli::report`, the Python package's entry points): the same values as the
//! binary's output for the same study.

use suspension::config::Configuration;
use suspension_cli::documents::{design, Design};

use crate::support::{json, ok, temp_path};

fn configuration(sets: &[&str]) -> Configuration {
    let mut c = Configuration::preset("thesis-rig").expect("the preset");
    for s in sets {
        c.apply_set(s).expect("a valid --set");
    }
    c
}

/// `design --json` built in process equals the binary's document; each key built alone
/// equals the whole document's value under it, and `Design::KEYS` are the document's
/// keys in the order the binary prints them.
#[test]
fn design_sections_equal_the_binary_document() {
    let sets = ["weights.r=2e-10", "vehicle.body_mass=72.30000000000001"];
    let binary = json(&ok(&[
        "design", "--json", "--set", sets[0], "--set", sets[1],
    ]));
    let whole = design(configuration(&sets))
        .expect("a quarter car")
        .expect("designs");
    assert_eq!(whole, binary);
    let config = configuration(&sets);
    let d = Design::compute(&config.study)
        .expect("a quarter car")
        .expect("designs");
    let keys: Vec<&str> = binary
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(keys, Design::KEYS);
    for key in Design::KEYS {
        let section = d.section(&config, key).expect("a key").expect("built");
        assert_eq!(section, binary[key], "{key}");
    }
    assert!(d.section(&config, "nope").is_none());
    // A whole vehicle has no in-process document.
    let car = Configuration::preset("passenger-car").expect("the preset");
    assert!(Design::compute(&car.study).is_none());
}

/// The report written in process refuses a path under a file before any work, naming it.
#[test]
fn report_refuses_an_unwritable_directory() {
    let blocker = temp_path("documents-blocker");
    std::fs::write(&blocker, "a file").expect("written");
    let out = blocker.join("sub");
    let e = match suspension_cli::report::write(
        configuration(&[]),
        &out,
        Some(1),
        false,
        String::new(),
    ) {
        Err(e) => e,
        Ok(_) => panic!("a report under a file was written"),
    };
    assert!(
        e.message.contains(&blocker.display().to_string()),
        "{}",
        e.message
    );
    assert!(e.hint.is_some_and(|h| h.contains("--out")));
    assert_eq!(std::fs::read_to_string(&blocker).expect("kept"), "a file");
    let _ = std::fs::remove_file(&blocker);
}
