//! URDF reader, validation and model building.
