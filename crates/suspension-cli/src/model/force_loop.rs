//! The JSON document of `suspension force-loop --json`.

use schemars::Schema;

/// The schema of the document; `None` while its JSON is still written by hand.
pub fn schema() -> Option<Schema> {
    None
}
