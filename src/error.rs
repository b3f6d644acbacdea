//! The library's error type.

use std::path::PathBuf;

/// Everything that can go wrong in the library. Variants that blame the
/// input map to exit code 2 in the CLI; the rest to exit code 1.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The input file is unreadable, corrupt, unsupported or over the limits.
    #[error("{}: {cause}", path.display())]
    BadInput {
        /// The offending file.
        path: PathBuf,
        /// One line saying what is wrong.
        cause: String,
    },
    /// A parameter is out of its range.
    #[error("{0}")]
    BadParameter(String),
    /// `--backend gpu` was asked for and the GPU could not do the work (no
    /// adapter, a lost device, an image over the adapter's limits, or a
    /// build without the `gpu` feature).
    #[error("GPU backend: {0}")]
    Gpu(String),
    /// Writing an output failed.
    #[error("{}: {cause}", path.display())]
    Write {
        /// The file that could not be written.
        path: PathBuf,
        /// What went wrong.
        cause: String,
    },
}

impl Error {
    /// A [`Error::BadInput`] for `path` with `cause`.
    pub fn bad_input(path: impl Into<PathBuf>, cause: impl std::fmt::Display) -> Self {
        Error::BadInput {
            path: path.into(),
            cause: cause.to_string(),
        }
    }

    /// True when the user's input or parameters are to blame (exit code 2).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            Error::BadInput { .. } | Error::BadParameter(_) | Error::Gpu(_)
        )
    }
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
