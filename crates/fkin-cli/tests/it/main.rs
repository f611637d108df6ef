//! Integration tests of the `fkin` command, one binary with a module per topic.

mod convert;
mod jacobian;
mod pose;
