//! `flatwalk plan` (issue 4).

/// Run the subcommand.
pub fn run(_args: &[String]) -> Result<(), String> {
    Err("`plan` is not implemented yet".into())
}
