//! Integration tests of the fkin library, one binary with a module per topic.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used)]

mod common;
mod conformance;
mod conformance_jacobian;
mod convert;
mod cross;
mod detect;
mod dh_extract;
mod end_effector;
mod jacobian;
mod model;
mod seed_puma;
mod urdf;
mod urdf_fuzz;
mod urdf_large;
mod urdf_messages;
mod urdf_writer;
mod workspace;
mod xacro;
