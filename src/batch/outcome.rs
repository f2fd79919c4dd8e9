//! One case's outcome: its value or its error, and its wall time.

use std::time::Duration;

use thiserror::Error as ThisError;

/// Why one case of a batch has no value.
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum RunError {
    /// The run returned an error (a bad parameter, a diverging integration,
    /// a failed evaluation): the error as returned, with its data.
    #[error(transparent)]
    Failed(crate::Error),
    /// The run panicked (a user closure, a bug); the panic was caught and
    /// the other cases ran on.
    #[error("the run panicked: {message}")]
    Panicked {
        /// The panic's message (its `&str` or `String` payload).
        message: String,
    },
}

/// The status of an [`Outcome`], as a table column would show it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum Status {
    /// The run returned its value.
    Ok,
    /// The run returned an error ([`RunError::Failed`]).
    Failed,
    /// The run panicked ([`RunError::Panicked`]).
    Panicked,
}

impl Status {
    /// `"ok"`, `"failed"` or `"panicked"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
            Status::Panicked => "panicked",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The outcome of one case of a batch.
///
/// With the cargo feature `serde` it serializes (one row of a results
/// table) as `{"status": "ok" | "failed" | "panicked", "error": message or
/// null, "wall_time_s": seconds, "value": the value or null}`. It does not
/// deserialize: the error's typed data is written as its message only.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome<R> {
    /// The run's value, or why there is none. The part that is
    /// deterministic: bit for bit that of the case run alone.
    pub result: Result<R, RunError>,
    /// The run's wall time, from taking the case to its result (a
    /// measurement: it varies from run to run).
    pub wall_time: Duration,
}

impl<R> Outcome<R> {
    /// The status: [`Status::Ok`], [`Status::Failed`] or [`Status::Panicked`].
    pub fn status(&self) -> Status {
        match &self.result {
            Ok(_) => Status::Ok,
            Err(RunError::Failed(_)) => Status::Failed,
            Err(RunError::Panicked { .. }) => Status::Panicked,
        }
    }

    /// The value, if the run succeeded.
    pub fn value(&self) -> Option<&R> {
        self.result.as_ref().ok()
    }

    /// The error's message, if the run failed or panicked.
    pub fn error_message(&self) -> Option<String> {
        self.result.as_ref().err().map(|e| e.to_string())
    }

    /// The wall time in seconds.
    pub fn wall_time_s(&self) -> f64 {
        self.wall_time.as_secs_f64()
    }
}

#[cfg(feature = "serde")]
impl<R: serde::Serialize> serde::Serialize for Outcome<R> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct Row<'a, R> {
            status: Status,
            error: Option<String>,
            wall_time_s: f64,
            value: Option<&'a R>,
        }
        Row {
            status: self.status(),
            error: self.error_message(),
            wall_time_s: self.wall_time_s(),
            value: self.value(),
        }
        .serialize(s)
    }
}
