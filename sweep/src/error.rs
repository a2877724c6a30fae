//! Why a sweep could not run (a point that fails to plan is a row, not an error).

use std::path::PathBuf;

/// One clear error per kind of bad input or failure to write.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A `--vary` argument that does not parse.
    #[error("--vary `{arg}`: {reason}")]
    Vary {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        reason: String,
    },
    /// An axis whose values make no grid.
    #[error("--vary {name}: {reason}")]
    Range {
        /// The axis.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// No `--vary` at all.
    #[error("nothing to sweep: give at least one --vary NAME=START:STOP:COUNT")]
    NoAxes,
    /// A name that is neither a model parameter nor a plan setting.
    #[error(
        "unknown NAME `{name}`: not a parameter of model `{model}` ({parameters}) nor a plan setting ({settings})"
    )]
    UnknownName {
        /// The name asked for.
        name: String,
        /// The model's name.
        model: String,
        /// Its parameters, comma-separated.
        parameters: String,
        /// The plan settings' leaf names, comma-separated.
        settings: String,
    },
    /// A name of the old flat settings layout.
    #[error("unknown NAME `{name}`: the plan setting `{name}` is now `{path}`")]
    Moved {
        /// The name asked for.
        name: String,
        /// Its dotted path now.
        path: &'static str,
    },
    /// A leaf name found in several tables of the settings.
    #[error("ambiguous NAME `{name}`: it is {paths}; write the dotted path")]
    Ambiguous {
        /// The name asked for.
        name: String,
        /// The matching dotted paths.
        paths: String,
    },
    /// `--chain NAME` where NAME is not a varied axis.
    #[error("--chain `{name}`: not a varied name; the axes are {axes}")]
    Chain {
        /// The name asked for.
        name: String,
        /// The axes' names.
        axes: String,
    },
    /// A `--set` argument that does not parse or does not fit its setting.
    #[error("--set `{arg}`: {reason}")]
    Set {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        reason: String,
    },
    /// Settings that do not validate at some point of the grid.
    #[error("{at}: {reason}")]
    Settings {
        /// Where (`point 0004 (eps = 0.5)`, or the config file).
        at: String,
        /// The planner's message.
        reason: String,
    },
    /// A bad `--shard K/N`.
    #[error("--shard `{arg}`: {reason}")]
    Shard {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        reason: String,
    },
    /// The output folder holds a sweep of another grid or other settings.
    #[error("{dir}: {reason}")]
    Mismatch {
        /// The folder.
        dir: PathBuf,
        /// What differs.
        reason: String,
    },
    /// The file system.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A file that does not parse.
    #[error("{path}: {reason}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// Writing a point's plan files or a figure.
    #[error("{0}")]
    Output(String),
}

impl SweepError {
    /// An [`SweepError::Io`] at `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> SweepError {
        let path = path.into();
        move |source| SweepError::Io { path, source }
    }
}
