//! The library's error types: [`Error`], and [`GpuError`], what the GPU
//! engine reports (one of `Error`'s variants). A shared leaf: it uses no
//! other module of the crate but the registry (for "did you mean").
//!
//! [`Error::Input`] is everything a user can fix by editing a study file, a
//! CSV table or a command-line value: it names the source (a file, `--set`, the
//! command line), the field and what was wrong, including the allowed values
//! and, for misspelt names, the nearest registered one. The binary exits with
//! code 2 on these and 1 on everything else.

use std::path::{Path, PathBuf};

/// A library error.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: a study file, a CSV table or a command-line value.
    #[error("{file}: field `{field}`: {message}")]
    Input {
        /// Where the value came from: a file path, `--set`, `command line`.
        file: String,
        /// The offending field, dotted for nested TOML keys (`vary.mu_seat.dist`).
        field: String,
        /// What is wrong, with the allowed values or range.
        message: String,
    },
    /// A file could not be read, written, created or renamed.
    #[error("{action} `{}`", path.display())]
    Io {
        /// What was being done ("cannot read", "cannot write", ...).
        action: &'static str,
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// An input file (a study, a space or signal table, a pulse or road
    /// file, a results directory's file) is missing, unreadable or not
    /// UTF-8 text: bad input, exit code 2, unlike an [`Error::Io`] on an
    /// output.
    #[error("cannot read `{}`", path.display())]
    Unreadable {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A CSV file could not be parsed at the record level.
    #[error("cannot parse CSV `{}`", path.display())]
    Csv {
        path: PathBuf,
        #[source]
        source: csv::Error,
    },
    /// The worker thread pool could not be built.
    #[error("cannot start the worker threads")]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),
    /// The GPU engine failed: no adapter, a device that would not start or
    /// was lost, a kernel that did not compile or run. The [`GpuError`]
    /// names the adapter and the stage; `--backend auto` falls back to the
    /// CPU on this variant alone.
    #[error("the GPU engine failed")]
    Gpu(#[from] GpuError),
    /// The run was cancelled ([`crate::run::RunOptions::cancel`]) before
    /// it finished.
    #[error("the run was interrupted")]
    Interrupted,
    /// A study file is not valid TOML.
    #[error("{}: not a valid TOML study file", path.display())]
    Toml {
        path: PathBuf,
        #[source]
        source: toml::de::Error,
    },
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An [`Error::Input`].
    pub fn input(
        file: impl Into<String>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Error::Input {
            file: clipped(file.into(), MAX_FIELD_BYTES * 2),
            field: clipped(field.into(), MAX_FIELD_BYTES),
            message: clipped(message.into(), MAX_MESSAGE_BYTES),
        }
    }

    /// An [`Error::Unreadable`] for the input file `path`.
    pub fn unreadable(path: impl AsRef<Path>, source: std::io::Error) -> Self {
        Error::Unreadable {
            path: path.as_ref().to_path_buf(),
            source,
        }
    }

    /// An [`Error::Io`] for `path`.
    pub fn io(action: &'static str, path: impl AsRef<Path>, source: std::io::Error) -> Self {
        Error::Io {
            action,
            path: path.as_ref().to_path_buf(),
            source,
        }
    }

    /// Whether the user can fix this by changing their input (exit code 2):
    /// [`Error::Input`], an input file that cannot be read, a study file
    /// that is not valid TOML, and a CSV table that cannot be parsed.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            Error::Input { .. } | Error::Unreadable { .. } | Error::Toml { .. } | Error::Csv { .. }
        )
    }
}

/// What can go wrong on the GPU side.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter (no Vulkan, Metal or DX12 driver, or none usable).
    #[error("no GPU adapter found: {0}")]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("cannot create a device on `{adapter}`: {message}")]
    RequestDevice { adapter: String, message: String },
    /// The device was lost (driver reset, hang, removal), found at `stage`.
    #[error("GPU device `{adapter}` was lost (found during {stage}): {message}")]
    DeviceLost {
        adapter: String,
        stage: &'static str,
        message: String,
    },
    /// The device ran out of memory.
    #[error("GPU `{adapter}` out of memory during {stage}: {message}")]
    OutOfMemory {
        adapter: String,
        stage: &'static str,
        message: String,
    },
    /// A validation or internal error: a shader that does not compile, a
    /// binding over a limit, a bug on either side.
    #[error("GPU `{adapter}` error during {stage}: {message}")]
    Device {
        adapter: String,
        stage: &'static str,
        message: String,
    },
    /// Results could not be read back.
    #[error("cannot read results back from GPU `{adapter}`: {message}")]
    Readback { adapter: String, message: String },
}

impl GpuError {
    /// The adapter's name, where the error concerns one.
    pub fn adapter(&self) -> Option<&str> {
        match self {
            GpuError::NoAdapter(_) => None,
            GpuError::RequestDevice { adapter, .. }
            | GpuError::DeviceLost { adapter, .. }
            | GpuError::OutOfMemory { adapter, .. }
            | GpuError::Device { adapter, .. }
            | GpuError::Readback { adapter, .. } => Some(adapter),
        }
    }

    /// What was being done: "adapter selection", "device creation",
    /// "shader compilation", "simulate", "readback", ...
    pub fn stage(&self) -> &'static str {
        match self {
            GpuError::NoAdapter(_) => "adapter selection",
            GpuError::RequestDevice { .. } => "device creation",
            GpuError::DeviceLost { stage, .. }
            | GpuError::OutOfMemory { stage, .. }
            | GpuError::Device { stage, .. } => stage,
            GpuError::Readback { .. } => "readback",
        }
    }
}

/// Longest field name and message an [`Error::Input`] carries, bytes:
/// what a user wrote is quoted in errors, and a 10 MB key must not make a
/// 10 MB message.
pub const MAX_FIELD_BYTES: usize = 160;
/// See [`MAX_FIELD_BYTES`].
pub const MAX_MESSAGE_BYTES: usize = 720;

/// `text` cut to at most `max` bytes (at a character boundary), with a
/// note of how much was cut.
pub fn clipped(text: String, max: usize) -> String {
    if text.len() <= max {
        return text;
    }
    let mut end = max.saturating_sub(32);
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} bytes cut)", &text[..end], text.len() - end)
}

/// `" did you mean `x`?"` when a near name exists, else `""`.
pub(crate) fn did_you_mean<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> String {
    match crate::registry::nearest_name(name, candidates) {
        Some(near) => format!("; did you mean `{near}`?"),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn input_error_names_file_field_and_message() {
        let e = Error::input("study.toml", "fixed.mu_seat", "must be 0 to 2, found 3");
        assert_eq!(
            e.to_string(),
            "study.toml: field `fixed.mu_seat`: must be 0 to 2, found 3"
        );
        assert!(e.is_input());
    }

    #[test]
    fn io_error_is_not_input() {
        let e = Error::io(
            "cannot read",
            "x.csv",
            std::io::Error::from(std::io::ErrorKind::NotFound),
        );
        assert!(!e.is_input());
        assert_eq!(e.to_string(), "cannot read `x.csv`");
    }

    #[test]
    fn gpu_error_is_typed_and_keeps_the_stage() {
        let e = Error::from(GpuError::Device {
            adapter: "llvmpipe".into(),
            stage: "simulate",
            message: "bad".into(),
        });
        assert!(!e.is_input());
        assert!(matches!(&e, Error::Gpu(g) if g.stage() == "simulate"));
        let source = std::error::Error::source(&e).unwrap().to_string();
        assert_eq!(source, "GPU `llvmpipe` error during simulate: bad");
    }
}
