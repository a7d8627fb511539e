//! What both versions' export macros ([`crate::export_fmi2!`], [`crate::export_fmi3!`]) are made
//! of: the compile-time checks of an FMU's declarations, and the `extern "C"` shims, each named
//! after its version and call and checked against the header's function type.

/// The compile-time checks of `export_fmi2!` and `export_fmi3!`: the generated LogCategories are
/// the layer's, and the Model serves the Model Exchange the modelDescription.xml declares.
#[doc(hidden)]
#[macro_export]
macro_rules! check_declarations {
    ($model:ty, $categories:expr, $model_exchange:expr) => {
        const _: () = assert!(
            $crate::declares_log_categories($categories, <$model as $crate::Model>::LOGS_EVENTS),
            "LogCategories in modelDescription.xml must be the FMI layer's: logStatusError, logStatusWarning, logCalls, and logEvents if the model logs events"
        );
        const _: () = {
            let (declared, states, indicators) = $model_exchange;
            assert!(
                declared == <$model as $crate::Model>::MODEL_EXCHANGE
                    && states == <$model as $crate::Model>::CONTINUOUS_STATES
                    && indicators == <$model as $crate::Model>::EVENT_INDICATORS,
                "the Model must serve the Model Exchange that modelDescription.xml declares, with as many continuous states and event indicators"
            );
        };
    };
}

/// The `extern "C"` shims for `$model` of `$version` (`fmi2` or `fmi3`), each named `$version` +
/// the function, checked against the header's `…TYPE`, over its body in `$crate::$version::bodies`.
/// The calls of a version's list (the legal phases, its last columns, are the state table's) hand
/// their body the call, so that a body both versions share knows which one it serves; `plain`
/// functions (instantiate, which has no instance yet) get their arguments alone.
#[doc(hidden)]
#[macro_export]
macro_rules! export_shims {
    ([$version:ident $model:ty] $($call:ident($($arg:ident: $type:ty),*) -> $ret:ty => $body:ident, $($allowed:expr),*;)*) => {
        $crate::paste::paste! {
            $(
                #[doc = concat!("`", stringify!($version), stringify!($call), "`: see `", stringify!($body), "` in the FMI layer.")]
                ///
                /// # Safety
                /// The standard's contract for this function.
                #[unsafe(no_mangle)]
                #[allow(non_snake_case)]
                pub unsafe extern "C" fn [<$version $call>]($($arg: $type),*) -> $ret {
                    // SAFETY: the caller keeps the standard's contract, which is the body's.
                    unsafe { $crate::$version::bodies::$body::<$model, _>($crate::$version::Call::$call, $($arg),*) }
                }
                const _: [<$version $call TYPE>] = Some([<$version $call>]);
            )*
        }
    };
    (plain [$version:ident $model:ty] $($function:ident($($arg:ident: $type:ty),*) -> $ret:ty => $body:ident;)*) => {
        $crate::paste::paste! {
            $(
                #[doc = concat!("`", stringify!($version), stringify!($function), "`: see `", stringify!($body), "` in the FMI layer.")]
                ///
                /// # Safety
                /// The standard's contract for this function.
                #[unsafe(no_mangle)]
                #[allow(non_snake_case)]
                pub unsafe extern "C" fn [<$version $function>]($($arg: $type),*) -> $ret {
                    // SAFETY: the caller keeps the standard's contract, which is the body's.
                    unsafe { $crate::$version::bodies::$body::<$model>($($arg),*) }
                }
                const _: [<$version $function TYPE>] = Some([<$version $function>]);
            )*
        }
    };
}
