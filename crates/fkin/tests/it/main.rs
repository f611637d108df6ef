//! Integration tests of the fkin library, one binary with a module per topic.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used)]

mod common;
#[cfg(feature = "urdf")]
mod conformance;
#[cfg(feature = "urdf")]
mod conformance_jacobian;
mod convert;
mod cross;
mod detect;
mod dh_extract;
mod hardening;
mod jacobian;
mod model;
mod seed_puma;
#[cfg(feature = "urdf")]
mod urdf;
#[cfg(feature = "urdf")]
mod urdf_fuzz;
#[cfg(feature = "workspace")]
mod workspace;
mod xacro;
