//! Subcommands. Each `run` takes the arguments after the subcommand name and
//! returns a message on failure.

pub mod derive;
pub mod plan;

/// Top-level help.
pub const USAGE: &str = "\
usage: flatwalk <command> [options]

commands:
  derive MODEL [--format text|latex|json]   print every derived quantity of a model
  plan [--config FILE.toml] [--out DIR]     plan the seed's gait (default model: biped2)";
