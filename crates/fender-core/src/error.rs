//! The crate's error type: every failure names what was wrong, where, and how to fix it.

use std::path::{Path, PathBuf};

/// Anything that can go wrong in fender, rendered as one line for the user.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Bad user input: a file, a key, a row or a value that cannot be used.
    #[error("{0}")]
    Input(#[from] InputError),
    /// A file could not be read or written.
    #[error("{path}: {action} failed: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// What was attempted ("reading", "writing", ...).
        action: &'static str,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A computation could not produce a trustworthy answer (no bracket, no convergence, ...).
    #[error("{0}")]
    Solver(String),
}

/// A problem with user input, located as precisely as the input allows.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// The file in which the problem was found.
    pub file: PathBuf,
    /// Where in the file: a key (`bullet.mass_kg`), a row and column, or an element.
    pub location: Option<String>,
    /// What is wrong.
    pub problem: String,
    /// How to fix it.
    pub fix: String,
}

impl InputError {
    /// A problem in `file` with no finer location.
    pub fn new(file: &Path, problem: impl Into<String>, fix: impl Into<String>) -> Self {
        InputError {
            file: file.to_path_buf(),
            location: None,
            problem: problem.into(),
            fix: fix.into(),
        }
    }

    /// A problem at `location` (a key, row/column or element) in `file`.
    pub fn at(
        file: &Path,
        location: impl Into<String>,
        problem: impl Into<String>,
        fix: impl Into<String>,
    ) -> Self {
        InputError {
            file: file.to_path_buf(),
            location: Some(location.into()),
            problem: problem.into(),
            fix: fix.into(),
        }
    }
}

/// Parses `text` as a finite number, or returns the located input error "`text` is not a finite
/// number" in `file` at `location()` (computed only on failure), with `fix`: the one reader of a
/// number from a text file.
///
/// ```
/// use std::path::Path;
/// let at = || "line 3, field `value`".to_string();
/// assert_eq!(fender_core::parse_finite(Path::new("x.txt"), "2.5", at, "repair it").unwrap(), 2.5);
/// let e = fender_core::parse_finite(Path::new("x.txt"), "NaN", at, "repair it").unwrap_err();
/// assert_eq!(e.to_string(), "x.txt, line 3, field `value`: `NaN` is not a finite number (repair it)");
/// ```
///
/// # Errors
///
/// When `text` is not a number, or is infinite or NaN.
pub fn parse_finite(
    file: &Path,
    text: &str,
    location: impl FnOnce() -> String,
    fix: &str,
) -> Result<f64> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(InputError::at(
            file,
            location(),
            format!("`{text}` is not a finite number"),
            fix,
        )
        .into()),
    }
}

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(location) = &self.location {
            write!(f, ", {location}")?;
        }
        write!(f, ": {}", self.problem)?;
        if !self.fix.is_empty() {
            write!(f, " ({})", self.fix)?;
        }
        Ok(())
    }
}

impl std::error::Error for InputError {}

impl Error {
    /// Wraps an I/O failure on `path`.
    pub fn io(path: &Path, action: &'static str, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            action,
            source,
        }
    }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;
