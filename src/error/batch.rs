//! The error of a batch that cannot start (`kane::batch`), defined here,
//! below the join, as the constraint and URDF layers' errors are.

use thiserror::Error as ThisError;

/// A batch that cannot start (the cases never ran). Joined in
/// [`Error::Batch`](crate::Error::Batch).
#[derive(Debug, Clone, PartialEq, Eq, ThisError)]
#[non_exhaustive]
pub enum BatchError {
    /// `threads` was `Some(0)`: a batch needs at least one thread.
    #[error("batch: threads must be at least 1, got 0 (None takes rayon's default)")]
    ZeroThreads,
    /// The thread pool could not be built (the operating system refused the
    /// threads).
    #[error("batch: cannot build the thread pool (threads: {threads:?}): {message}")]
    ThreadPool {
        /// The number of threads asked for (`None`: rayon's default).
        threads: Option<usize>,
        /// The builder's message.
        message: String,
    },
}
