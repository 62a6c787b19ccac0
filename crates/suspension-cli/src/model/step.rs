//! The JSON document of `suspension step --json`.

use schemars::Schema;

/// The schema of the document; `None` while its JSON is still written by hand.
pub fn schema() -> Option<Schema> {
    None
}
