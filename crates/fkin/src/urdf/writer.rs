//! URDF XML from a [`super::Document`] or a [`crate::Model`].
