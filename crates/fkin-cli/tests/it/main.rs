//! Integration tests of the `fkin` command, one binary with a module per topic.

mod pose;
mod urdf;
