//! `flatwalk derive` (issue 2).

/// Run the subcommand.
pub fn run(_args: &[String]) -> Result<(), String> {
    Err("`derive` is not implemented yet".into())
}
