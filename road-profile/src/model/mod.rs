//! The road, pure Rust on the `roads` library, knowing nothing of FMI.

pub mod road;
