//! Pickling a `fkin.Robot` (for `multiprocessing`, `concurrent.futures`,
//! joblib, dask): the robot is rebuilt from what it was built from, its DH
//! table, its product-of-exponentials chain or its URDF text (after xacro
//! expansion), every number as the exact `float`, so the robot unpickled
//! gives the same poses bit for bit.
//!
//! The state is a tuple of plain Python values:
//! `("fkin.Robot", 1, source, warnings, kind, payload)` with `kind` one of
//! `"dh"`, `"poe"`, `"urdf"`.

use fkin::dh::{Convention, DhJoint, DhRow, DhTable};
use fkin::math::{Rotation, Transform, Twist};
use fkin::poe::PoeChain;
use fkin::urdf::ModelOptions;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::{err, model_err};
use crate::robot::Robot;

/// What a robot is rebuilt from when it is unpickled.
#[derive(Clone)]
pub(crate) enum Recipe {
    /// The robot's DH table (`Robot::dh`).
    Dh,
    /// A product-of-exponentials chain.
    Poe(PoeChain),
    /// A URDF document's text (xacro already expanded), the name its
    /// messages give, and the floating base joint added, if any.
    Urdf {
        text: String,
        file: String,
        floating_base: Option<String>,
    },
}

const TAG: &str = "fkin.Robot";
const VERSION: u32 = 1;

type Pose = [f64; 12];

fn pose(t: &Transform) -> Pose {
    let r = t.rotation.0;
    let p = t.translation;
    [
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2], p[0],
        p[1], p[2],
    ]
}

fn transform(p: &Pose) -> Transform {
    Transform::new(
        Rotation([[p[0], p[1], p[2]], [p[3], p[4], p[5]], [p[6], p[7], p[8]]]),
        [p[9], p[10], p[11]],
    )
}

type DhRowState = (String, bool, f64, f64, f64, f64, Option<(f64, f64)>);
type DhState = (String, String, Vec<DhRowState>, Pose, Option<Pose>);
type PoeState = (String, Vec<[f64; 6]>, Pose, Vec<String>, Vec<(f64, f64)>);
type UrdfState = (String, String, Option<String>);

/// `(callable, args)` for `Robot.__reduce__`.
pub(crate) fn reduce<'py>(
    py: Python<'py>,
    robot: &Robot,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
    let restore = py.import("fkin._fkin")?.getattr("_restore_robot")?;
    let (kind, payload): (&str, Bound<'py, PyAny>) = match (&robot.recipe, &robot.dh) {
        (Recipe::Dh, Some(t)) => {
            let rows: Vec<DhRowState> = t
                .rows
                .iter()
                .map(|r| {
                    let prismatic = r.joint == DhJoint::Prismatic;
                    (
                        r.name.clone(),
                        prismatic,
                        r.a,
                        r.alpha,
                        r.d,
                        r.theta,
                        r.limits,
                    )
                })
                .collect();
            let state: DhState = (
                t.name.clone(),
                t.convention.as_str().to_string(),
                rows,
                pose(&t.base),
                t.tool.as_ref().map(pose),
            );
            ("dh", state.into_pyobject(py)?.into_any())
        }
        (Recipe::Poe(c), _) => {
            let screws: Vec<[f64; 6]> = c
                .space
                .iter()
                .map(|s| {
                    let (w, v) = (s.angular, s.linear);
                    [w[0], w[1], w[2], v[0], v[1], v[2]]
                })
                .collect();
            let state: PoeState = (
                c.name.clone(),
                screws,
                pose(&c.home),
                c.joint_names.clone(),
                c.limits.clone(),
            );
            ("poe", state.into_pyobject(py)?.into_any())
        }
        (
            Recipe::Urdf {
                text,
                file,
                floating_base,
            },
            _,
        ) => {
            let state: UrdfState = (text.clone(), file.clone(), floating_base.clone());
            ("urdf", state.into_pyobject(py)?.into_any())
        }
        (Recipe::Dh, None) => {
            return Err(err(
                py,
                "Error",
                format!(
                    "robot '{}' cannot be pickled: it has no DH table",
                    robot.model.name()
                ),
            ))
        }
    };
    let args = (
        TAG,
        VERSION,
        robot.source,
        robot.warnings.clone(),
        kind,
        payload,
    )
        .into_pyobject(py)?;
    Ok((restore, PyTuple::new(py, [args])?))
}

/// The `source` strings a robot may have, as `&'static str`.
fn source_of(s: &str) -> PyResult<&'static str> {
    ["built-in", "DH", "POE", "URDF"]
        .into_iter()
        .find(|k| *k == s)
        .ok_or_else(|| PyValueError::new_err(format!("not a pickled fkin.Robot: source '{s}'")))
}

/// Rebuilds a pickled robot (the callable of `Robot.__reduce__`).
#[pyfunction]
pub(crate) fn _restore_robot(py: Python<'_>, state: &Bound<'_, PyTuple>) -> PyResult<Robot> {
    let not_ours = || PyValueError::new_err("not a pickled fkin.Robot");
    let (tag, version, source, warnings, kind, payload): (
        String,
        u32,
        String,
        Vec<String>,
        String,
        Bound<'_, PyAny>,
    ) = state.extract().map_err(|_| not_ours())?;
    if tag != TAG {
        return Err(not_ours());
    }
    if version != VERSION {
        return Err(PyValueError::new_err(format!(
            "a fkin.Robot pickled in format {version}; this fkin reads format {VERSION}"
        )));
    }
    let source = source_of(&source)?;
    let mut robot = match kind.as_str() {
        "dh" => {
            let (name, convention, rows, base, tool): DhState =
                payload.extract().map_err(|_| not_ours())?;
            let convention = match convention.as_str() {
                "standard" => Convention::Standard,
                "modified" => Convention::Modified,
                _ => return Err(not_ours()),
            };
            let rows = rows
                .into_iter()
                .map(|(name, prismatic, a, alpha, d, theta, limits)| DhRow {
                    name,
                    joint: if prismatic {
                        DhJoint::Prismatic
                    } else {
                        DhJoint::Revolute
                    },
                    a,
                    alpha,
                    d,
                    theta,
                    limits,
                })
                .collect();
            let table = DhTable {
                name,
                convention,
                rows,
                base: transform(&base),
                tool: tool.as_ref().map(transform),
            };
            let model = table.to_model().map_err(|e| model_err(py, &e))?;
            Robot::new(model, Some(table), source)
        }
        "poe" => {
            let (name, screws, home, joint_names, limits): PoeState =
                payload.extract().map_err(|_| not_ours())?;
            let chain = PoeChain {
                name,
                space: screws
                    .iter()
                    .map(|s| Twist {
                        angular: [s[0], s[1], s[2]],
                        linear: [s[3], s[4], s[5]],
                    })
                    .collect(),
                home: transform(&home),
                joint_names,
                limits,
            };
            let model = fkin::convert::poe_to_model(&chain)
                .map_err(|e| err(py, "ModelError", e.to_string()))?;
            Robot::new(model, None, source).with_recipe(Recipe::Poe(chain))
        }
        "urdf" => {
            let (text, file, floating_base): UrdfState =
                payload.extract().map_err(|_| not_ours())?;
            let options = ModelOptions {
                floating_base: floating_base.clone(),
            };
            let model = fkin::urdf::parse(&text, &file)
                .and_then(|u| u.build(&text, &file, &options))
                .map_err(|e| err(py, "UrdfError", e.with_source()))?;
            Robot::new(model, None, source).with_recipe(Recipe::Urdf {
                text,
                file,
                floating_base,
            })
        }
        _ => return Err(not_ours()),
    };
    robot.warnings = warnings;
    Ok(robot)
}
