//! How a call fails: a message that the exports log before they return `fmi2Error`.

/// Why a call failed; the exports log it and return `fmi2Error`.
#[derive(Debug, Clone, PartialEq)]
pub struct CallError(pub String);

pub type CallResult<T = ()> = Result<T, CallError>;

/// Returns a [`CallError`] built with `format!` from the enclosing function.
#[macro_export]
macro_rules! fail {
    ($($arg:tt)*) => {
        return Err($crate::CallError(format!($($arg)*)))
    };
}
