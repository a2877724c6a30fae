//! Reading the text files a command is given (plan configs, stage results)
//! with a size cap, so that `/dev/zero` or a mistyped path to a huge file
//! ends in a clear error instead of exhausting memory. Model files have
//! their own cap and wording (`model_dsl::derive::read_model_file`); both
//! read through `model_dsl::derive::read_capped`.

use super::CliError;
use model_dsl::derive::{ReadFailure, read_capped};
use std::path::Path;

/// Largest plan config (`--config`): the full example config is ~5 KiB.
pub const MAX_CONFIG_BYTES: u64 = 1024 * 1024;
/// Largest stage result (`STAGE.json`): a planned stage is a few KiB.
pub const MAX_STAGE_BYTES: u64 = 16 * 1024 * 1024;

/// The text of `path` (a regular UTF-8 file of at most `limit` bytes, read
/// by [`model_dsl::derive::read_capped`]); `what` names it in errors
/// (`config file`).
pub fn read_text(path: &Path, what: &str, limit: u64) -> Result<String, CliError> {
    read_capped(path, limit).map_err(|f| {
        let why = match f {
            ReadFailure::Io(e) => e.to_string(),
            ReadFailure::Folder => "it is a folder".into(),
            ReadFailure::NotRegular => "not a regular file (a FIFO, device or socket)".into(),
            ReadFailure::TooLarge => {
                format!("larger than {} KiB (the limit for a {what})", limit / 1024)
            }
            ReadFailure::NotUtf8 { offset } => {
                format!("not UTF-8 text (invalid byte at offset {offset})")
            }
        };
        CliError::Failed(format!("{}: cannot read {what}: {why}", path.display()))
    })
}

/// A plan config's text ([`MAX_CONFIG_BYTES`]).
pub fn read_config(path: &Path) -> Result<String, CliError> {
    read_text(path, "config file", MAX_CONFIG_BYTES)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caps_folders_and_encodings_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.toml");
        std::fs::write(&p, "[solver]\n").unwrap();
        assert_eq!(read_text(&p, "config file", 9).unwrap(), "[solver]\n");
        let e = read_text(&p, "config file", 8).unwrap_err().to_string();
        assert!(
            e.contains("larger than 0 KiB (the limit for a config file)"),
            "{e}"
        );
        let e = read_config(dir.path()).unwrap_err().to_string();
        assert!(e.contains("it is a folder"), "{e}");
        std::fs::write(&p, b"a = \xff\n").unwrap();
        let e = read_config(&p).unwrap_err().to_string();
        assert!(
            e.contains("not UTF-8 text (invalid byte at offset 4)"),
            "{e}"
        );
        let e = read_config(&dir.path().join("missing.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing.toml: cannot read config file"), "{e}");
    }
}
