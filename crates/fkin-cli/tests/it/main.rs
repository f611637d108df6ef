//! Integration tests of the `fkin` command, one binary with a module per topic.

mod convert;
mod dh_detect;
mod jacobian;
mod pose;
