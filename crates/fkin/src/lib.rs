//! # fkin — forward kinematics
//!
//! Poses of every link and of the end effector (4×4 rigid transforms in the
//! base frame) from joint values, for robots described as DH tables
//! (standard or modified), products of exponentials, or URDF trees.
//!
//! ```
//! use fkin::{robots, Data, forward_kinematics_frames};
//! let model = robots::by_name("puma560").unwrap();
//! let mut data = Data::new(&model);
//! forward_kinematics_frames(&model, &mut data, &[0.1, -0.5, 0.8, 0.2, 0.4, -0.3]).unwrap();
//! let end = data.frame(model.end_effector()).unwrap();
//! assert!((end.translation[0] - 0.254108).abs() < 1e-6);
//! ```
//!
//! The design follows Pinocchio and MuJoCo: a [`model::ModelBuilder`] (what
//! every front end produces) compiles into an immutable [`Model`]; a
//! per-thread [`Data`] holds the results; algorithms are free functions.
//! Units are radians and metres throughout.
//!
//! # Features
//!
//! All on by default; `default-features = false` builds the FK core alone
//! (models, forward kinematics, Jacobians, DH and POE tables in memory,
//! conversions, the built-in robots, the batched engine on one thread),
//! which depends on `thiserror` alone.
//! - `simd`: AVX2 and FMA for the batched engine and the workspace stages
//!   on x86-64, in AVX-512's registers where the CPU has those, chosen at
//!   run time ([`simd`]; without it the engine runs its portable lanes),
//!   with `pulp`;
//! - `toml-files`: DH and POE table files ([`dh::DhTable::from_toml`],
//!   [`poe::PoeChain::from_toml`]), with `toml` and `serde`;
//! - `urdf`: the URDF reader and writer (`fkin::urdf`), with `roxmltree`;
//! - `mjcf`: the MJCF (MuJoCo XML) reader (`fkin::mjcf`), with `roxmltree`;
//! - `parallel`: the batched engine over rayon's thread pool, with `rayon`;
//! - `sdf`: the SDFormat reader (`fkin::sdf`; turns on `urdf`);
//! - `workspace`: workspace analysis (`fkin::workspace`; turns on
//!   `parallel`), with `quickhull` and `glam`;
//! - `xacro`: xacro expansion (`fkin::xacro`; turns on `urdf`), with
//!   `serde_yaml_ng`;
//! - `calibrate`: kinematic calibration ([`calibrate`]), with `nalgebra`
//!   for its singular value decompositions;
//! - `nalgebra`, `glam`, `mint` (off by default): conversions ([`interop`]).

pub mod batch;
#[cfg(feature = "calibrate")]
pub mod calibrate;
pub mod convert;
pub mod detect;
pub mod dh;
pub mod dh_extract;
pub mod diagnostic;
pub mod end_effector;
pub mod files;
pub mod interop;
pub mod jacobian;
mod kernel;
pub mod math;
#[cfg(feature = "mjcf")]
pub mod mjcf;
pub mod model;
pub mod poe;
pub mod random;
pub mod robots;
#[cfg(feature = "sdf")]
pub mod sdf;
pub mod simd;
#[cfg(feature = "urdf")]
pub mod urdf;
#[cfg(feature = "workspace")]
pub mod workspace;
#[cfg(feature = "xacro")]
pub mod xacro;
#[cfg(any(feature = "urdf", feature = "mjcf"))]
mod xml_depth;

pub use math::{Quaternion, Rotation, Transform, Twist};
pub use model::{
    forward_kinematics, forward_kinematics_frames, update_frames, Data, FkError, FrameId, JointId,
    Model, ModelBuilder, ModelError,
};
