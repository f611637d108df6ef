//! Integration tests of the fkin library, one binary with a module per topic.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used)]

#[cfg(feature = "urdf")]
mod ball;
#[cfg(all(feature = "urdf", feature = "parallel"))]
mod batch;
#[cfg(feature = "calibrate")]
mod calibrate;
mod common;
#[cfg(feature = "urdf")]
mod conformance;
#[cfg(feature = "urdf")]
mod conformance_jacobian;
mod convert;
mod craig_puma;
mod cross;
mod detect;
mod dh_extract;
#[cfg(feature = "urdf")]
mod end_effector;
mod hardening;
mod jacobian;
mod manipulability;
#[cfg(feature = "mjcf")]
mod mjcf;
#[cfg(all(feature = "mjcf", feature = "urdf"))]
mod mjcf_fuzz;
#[cfg(feature = "mjcf")]
mod mjcf_mujoco;
mod model;
#[cfg(feature = "sdf")]
mod sdf;
#[cfg(feature = "sdf")]
mod sdf_fuzz;
#[cfg(feature = "urdf")]
mod urdf;
#[cfg(feature = "urdf")]
mod urdf_fuzz;
#[cfg(feature = "urdf")]
mod urdf_large;
#[cfg(feature = "urdf")]
mod urdf_messages;
#[cfg(feature = "urdf")]
mod urdf_writer;
#[cfg(feature = "workspace")]
mod workspace;
#[cfg(feature = "xacro")]
mod xacro;
