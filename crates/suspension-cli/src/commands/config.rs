//! `suspension config`: the effective configuration as TOML, or the list of keys.

use crate::config::load;

use crate::cli::ConfigCmdArgs;
use crate::config::markdown_table;
use crate::error::CliError;

/// Run `suspension config` and return the text to print.
pub fn run(args: &ConfigCmdArgs) -> Result<String, CliError> {
    if args.markdown {
        // The table documents the keys, but a bad --config or --set is still an error.
        load(&args.config)?;
        return Ok(markdown_table());
    }
    let config = load(&args.config)?;
    Ok(if args.list {
        config.list_keys()
    } else {
        config.to_toml()
    })
}
