//! Integration tests of the `fkin` command, one binary with a module per topic.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used)]

mod bench_batch;
mod calibrate;
mod check;
mod convert;
mod dh_detect;
mod inputs;
mod jacobian;
mod mjcf;
mod pose;
mod readme;
mod sdf;
mod urdf;
mod view;
mod workspace;
mod xacro;
