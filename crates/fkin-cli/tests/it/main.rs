//! Integration tests of the `fkin` command, one binary with a module per topic.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used)]

mod bench_batch;
mod convert;
mod dh_detect;
mod jacobian;
mod pose;
mod urdf;
mod workspace;
mod xacro;
