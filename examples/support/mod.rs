//! What every example of `kane` needs, shared by inclusion:
//!
//! ```ignore
//! #[path = "../support/mod.rs"] // from examples/NAME/main.rs
//! mod support;
//! ```
//!
//! (`examples/support/` has no `main.rs`, so cargo does not take it for an
//! example of its own.)
//!
//! - [`Error`]: a failure with its message and exit status (2 for invalid
//!   options, 1 for a failed run), and [`exit`] to report it;
//! - [`create_output_dir`] and [`write_error`]: the output directory and the
//!   messages of failed writes;
//! - [`csv`]: CSV files with every value in 17 significant digits;
//! - [`drives`]: the drive torques of prescribed joints along a trajectory;
//! - [`json`]: pretty JSON files through `serde_json`;
//! - [`plot`]: PNG figures with `plotters` and a bundled font;
//! - [`num`]: the shortest round-trip text of a number, for messages.

// Each example uses only part of this module.
#![allow(dead_code)]

pub mod csv;
pub mod drives;
pub mod json;
pub mod plot;

use std::fmt;
use std::path::Path;
use std::process::ExitCode;

/// Why an example stopped, with the exit status it reports.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// The command line asks for something the example cannot do (exit status 2).
    Usage(String),
    /// The simulation or writing its output failed (exit status 1).
    Run(String),
}

impl Error {
    /// The exit status: 2 for [`Error::Usage`], 1 for [`Error::Run`].
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Error::Usage(_) => ExitCode::from(2),
            Error::Run(_) => ExitCode::FAILURE,
        }
    }

    /// The message, without the program name.
    pub fn message(&self) -> &str {
        match self {
            Error::Usage(m) | Error::Run(m) => m,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

impl std::error::Error for Error {}

/// Writes `args` to standard output. A closed pipe (`space_robot | head`)
/// drops the text instead of panicking as `print!` does; the run goes on and
/// still writes its files.
pub fn say(args: fmt::Arguments<'_>) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_fmt(args);
}

/// Prints `program: message` on stderr for a failure and returns the exit
/// status of `result`.
pub fn exit(program: &str, result: Result<(), Error>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{program}: {e}");
            e.exit_code()
        }
    }
}

/// Creates the output directory `dir` and its parents if missing.
pub fn create_output_dir(dir: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| {
        Error::Run(format!(
            "cannot create output directory '{}': {e}",
            dir.display()
        ))
    })
}

/// The failure to write `path`.
pub fn write_error(path: &Path, error: &dyn std::error::Error) -> Error {
    Error::Run(format!("cannot write '{}': {error}", path.display()))
}

/// Shortest round-trip text of `v`: plain decimals for moderate magnitudes,
/// exponent notation otherwise (`300`, `0.5`, `1e-8`).
pub fn num(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for v in [
            0.1 + 0.2,
            1e-300,
            5.7e6 + 1.0 / 3.0,
            -2.5e-17,
            123456789012345678.0,
        ] {
            assert_eq!(num(v).parse::<f64>(), Ok(v));
        }
        assert_eq!(num(300.0), "300");
        assert_eq!(num(1e-8), "1e-8");
    }

    #[test]
    fn exit_status_and_messages() {
        assert_eq!(Error::Usage("u".into()).exit_code(), ExitCode::from(2));
        assert_eq!(Error::Run("r".into()).exit_code(), ExitCode::FAILURE);
        let dir = std::env::temp_dir().join(format!("kane-support-{}", std::process::id()));
        let file = dir.join("file");
        create_output_dir(&dir).unwrap();
        std::fs::write(&file, b"x").unwrap();
        // A directory cannot be created where a file is.
        let e = create_output_dir(&file.join("sub")).unwrap_err();
        assert!(matches!(e, Error::Run(_)));
        assert!(
            e.message().contains("cannot create output directory"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
