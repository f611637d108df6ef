//! Integration tests of the fkin library, one binary with a module per topic.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used)]

mod common;
mod convert;
mod cross;
mod detect;
mod dh_extract;
mod jacobian;
mod model;
mod seed_puma;
mod workspace;
