//! Integration tests of the `fkin` command, one binary with a module per topic.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used)]

mod convert;
mod dh_detect;
mod jacobian;
mod pose;
mod urdf;
mod view;
mod workspace;
mod xacro;
