//! The library's error type.

use std::path::PathBuf;

/// Everything that can go wrong in the library. Variants that blame the
/// input map to exit code 2 in the CLI ([`Error::is_bad_input`]); the rest
/// to exit code 1. Causes are kept as sources, so a caller can walk the
/// chain (`std::error::Error::source`) down to the GPU's or the file
/// system's own error.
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
    /// A parameter is out of its range. Shown on one line: a value it
    /// quotes (which may come from a file's provenance) has its control
    /// characters escaped.
    #[error("{}", escape_controls(.0))]
    BadParameter(String),
    /// `--backend gpu` was asked for and the GPU could not do the work (no
    /// adapter, a lost device, an image over the adapter's limits, or a
    /// build without the `gpu` feature).
    #[error("GPU backend")]
    Gpu(#[source] GpuError),
    /// Writing an output failed.
    #[error("{}", path.display())]
    Write {
        /// The file that could not be written.
        path: PathBuf,
        /// What the file system said.
        #[source]
        source: std::io::Error,
    },
    /// A bug in fewlines, not in its input: exit code 1, never blamed on
    /// the user.
    #[error("internal error: {0}")]
    Internal(String),
}

/// Why the GPU could not do the work, the same value from the device up to
/// the command line. The message is one line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct GpuError {
    /// What went wrong, one line.
    pub message: String,
    /// True when the only adapters are software ones and only hardware ones
    /// were allowed: the expected case on a machine without a GPU, not a
    /// failure.
    pub software_only: bool,
}

impl GpuError {
    /// A GPU error with `text` (line breaks become spaces).
    pub fn new(text: impl Into<String>) -> GpuError {
        GpuError {
            message: text.into().replace('\n', " "),
            software_only: false,
        }
    }
}

impl Error {
    /// A [`Error::BadInput`] for `path` with `cause`, kept on one line: a
    /// control character the cause quotes from the input (a parser's
    /// "expected '>' not '\n'") is written as its escape.
    pub fn bad_input(path: impl Into<PathBuf>, cause: impl std::fmt::Display) -> Self {
        Error::BadInput {
            path: path.into(),
            cause: escape_controls(&cause.to_string()),
        }
    }

    /// A failure to read the file `path`, in plain words (`no such file`,
    /// `permission denied`, `is a directory`), as bad input.
    pub fn unreadable(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        let cause = match e.kind() {
            std::io::ErrorKind::NotFound => "no such file".to_string(),
            std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
            _ if e.raw_os_error() == Some(21) => "is a directory".to_string(),
            _ => e.to_string(),
        };
        Error::bad_input(path, cause)
    }

    /// True when the user's input or parameters are to blame (exit code 2).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            Error::BadInput { .. } | Error::BadParameter(_) | Error::Gpu(_)
        )
    }
}

/// `text` with every control character as its Rust escape (`\n`, `\u{1b}`).
fn escape_controls(text: &str) -> String {
    if !text.chars().any(char::is_control) {
        return text.to_string();
    }
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_debug().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    #[test]
    fn causes_are_sources_and_internal_errors_are_not_bad_input() {
        let e = Error::Gpu(GpuError::new("lost\ndevice"));
        assert_eq!(e.to_string(), "GPU backend");
        assert_eq!(e.source().unwrap().to_string(), "lost device");
        assert!(e.is_bad_input());
        let io = std::io::Error::new(std::io::ErrorKind::PermissionDenied, "denied");
        let w = Error::Write {
            path: "a.svg".into(),
            source: io,
        };
        assert_eq!(w.source().unwrap().to_string(), "denied");
        assert!(!w.is_bad_input());
        assert!(!Error::Internal("x".into()).is_bad_input());
    }

    #[test]
    fn a_bad_input_cause_quoting_control_characters_stays_on_one_line() {
        // Found by fuzzing the guide reader: roxmltree's message quotes the
        // byte it did not expect.
        let e = Error::bad_input("a.svg", "expected '>' not '\n' or '\u{1b}'");
        assert_eq!(e.to_string(), "a.svg: expected '>' not '\\n' or '\\u{1b}'");
        let plain = Error::bad_input("a.svg", "no faces, é");
        assert_eq!(plain.to_string(), "a.svg: no faces, é");
        // Found by fuzzing the provenance: a stored page quoted back.
        let page = Error::BadParameter("--page `a\nb\u{c}`: use A4".into());
        assert_eq!(page.to_string(), "--page `a\\nb\\u{c}`: use A4");
    }
}
