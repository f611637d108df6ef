//! Integration tests of the `fkin` command, one binary with a module per topic.

mod jacobian;
mod pose;
