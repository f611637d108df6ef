//! Integration tests of the fkin library, one binary with a module per topic.

mod common;
mod seed_puma;
mod conformance;
mod urdf;
