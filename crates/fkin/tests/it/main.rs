//! Integration tests of the fkin library, one binary with a module per topic.

mod common;
mod convert;
mod detect;
mod dh_extract;
mod jacobian;
mod seed_puma;
