//! Robots from files (by content), built-in names, Python DH rows and screws.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use fkin::dh::{Convention, DhJoint, DhRow, DhTable};
use fkin::math::Twist;
use fkin::poe::PoeChain;
use fkin::urdf::{resources::Resolver, ModelOptions};
use fkin::Transform;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::read_f64;
use crate::errors::{err, file_err, model_err};
use crate::pickle::Recipe;
use crate::robot::Robot;

/// What a robot file holds, judged from its content.
enum Kind {
    Urdf,
    Xacro,
    Dh,
    Poe,
}

fn kind_of(path: &Path, text: &str) -> Kind {
    let xacro_name = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"));
    let body = text.trim_start_matches('\u{feff}').trim_start();
    if xacro_name {
        return Kind::Xacro;
    }
    // By the name first: an empty or broken `.urdf` is a URDF error, not a
    // DH table's.
    let xml_name = path.extension().is_some_and(|e| {
        ["urdf", "xml", "sdf", "world"]
            .iter()
            .any(|x| e.eq_ignore_ascii_case(x))
    });
    if xml_name || body.starts_with('<') {
        return Kind::Urdf;
    }
    // A product-of-exponentials file has a [home] pose and a screw frame.
    match text.parse::<toml::Table>() {
        Ok(t) if t.contains_key("home") || t.contains_key("frame") => Kind::Poe,
        _ => Kind::Dh,
    }
}

/// Whether some line reads as TOML (a `[table]` header or a `key =`), so
/// that a broken table gets its TOML error with the line and column.
fn looks_like_toml(text: &str) -> bool {
    text.lines().map(str::trim).any(|l| {
        l.starts_with('[')
            || l.split_once('=').is_some_and(|(k, _)| {
                let k = k.trim().trim_matches('"');
                !k.is_empty()
                    && k.chars()
                        .all(|c| c.is_alphanumeric() || "_-.\" ".contains(c))
            })
    })
}

/// "MJCF" or "SDFormat" when the document's first element says so.
fn other_xml(text: &str) -> Option<&'static str> {
    let mut rest = text.trim_start_matches('\u{feff}');
    // Past the declaration, comments and processing instructions.
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix("<?") {
            rest = r.split_once("?>")?.1;
        } else if let Some(r) = rest.strip_prefix("<!--") {
            rest = r.split_once("-->")?.1;
        } else {
            break;
        }
    }
    let name: String = rest
        .strip_prefix('<')?
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
        .collect();
    match name.as_str() {
        "mujoco" => Some("MJCF"),
        "sdf" => Some("SDFormat"),
        _ => None,
    }
}

/// Most bytes read from a stream (a pipe, a device such as `/dev/zero`):
/// the command line's limit.
const STREAM_LIMIT: u64 = 64 << 20;

/// A file's bytes; a stream's only up to [`STREAM_LIMIT`], so that one
/// that never ends is an error, not a read that fills the memory.
fn read_bounded(path: &Path) -> std::io::Result<Vec<u8>> {
    if std::fs::metadata(path)?.is_file() {
        return std::fs::read(path);
    }
    fkin::files::read_bounded(path, STREAM_LIMIT)?
        .ok_or_else(|| std::io::Error::other("more than 64 MiB from a stream; save it to a file"))
}

fn read_text(py: Python<'_>, path: &Path) -> PyResult<String> {
    let bytes = read_bounded(path).map_err(|e| match crate::errors::os_error(&e, path) {
        Some(os) => os,
        None => {
            let msg = format!("cannot read '{}': {e}", path.display());
            if e.kind() == std::io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err(msg)
            } else {
                PyOSError::new_err(msg)
            }
        }
    })?;
    String::from_utf8(bytes).map_err(|e| {
        // At the first bad byte, as the command line reports it.
        let (line, column, what) = fkin::diagnostic::not_utf8(&e);
        let file = path.display().to_string();
        file_err(
            py,
            "FileError",
            format!("{file}:{line}:{column}: error: {what}"),
            &file,
            Some(line),
            Some(column),
        )
    })
}

/// A library message as Python callers give the option it names: the
/// command line's `--package-path DIR` is `package_dirs=[DIR]` here.
fn for_python(message: &str) -> String {
    message.replace("--package-path DIR", "package_dirs=[DIR]")
}

/// A `FILE:LINE:COL: error: ...` message with the offending line, numbered,
/// and a caret, as the command line shows it.
fn with_caret(message: &str, line: usize, source_line: &str, column: usize) -> String {
    format!(
        "{message}\n{}",
        fkin::diagnostic::caret(line, source_line, column)
    )
}

/// Reads a URDF file, or a xacro file (by its `.xacro` extension or the
/// xacro namespace in its text) expanded in memory with `xacro_args` and
/// `package_dirs` for `$(find)`, as the CLI does, and builds its model with
/// `options`: the model and the warnings. Errors and warnings in an
/// expansion point at the xacro source that wrote what is at fault.
/// Besides the warnings, those the command line prints on every load (see
/// [`Loaded::said`]).
fn read_urdf(
    py: Python<'_>,
    path: &Path,
    text: &str,
    package_dirs: &[PathBuf],
    xacro_args: &[(String, String)],
    options: &ModelOptions,
) -> PyResult<Loaded> {
    let mut file = path.display().to_string();
    let mut warnings: Vec<String> = Vec::new();
    let mut said: Vec<String> = Vec::new();
    let expanded;
    let mut text = text;
    let mut map = None;
    if matches!(kind_of(path, text), Kind::Xacro) || fkin::xacro::is_xacro(text) {
        let options = fkin::xacro::Options {
            package_paths: package_dirs.to_vec(),
            ..fkin::xacro::Options::default()
        };
        let expansion = fkin::xacro::expand_str(text, path, xacro_args.iter().cloned(), &options)
            .map_err(|e| {
            let (at, line, column) = match &e.location {
                Some(l) => (l.file.clone(), Some(l.line), Some(l.column)),
                None => (file.clone(), None, None),
            };
            file_err(
                py,
                "XacroError",
                for_python(&e.with_source()),
                &at,
                line,
                column,
            )
        })?;
        warnings.extend(expansion.warnings.iter().map(|w| w.to_string()));
        said.extend(expansion.warnings.iter().map(|w| w.to_string()));
        expanded = expansion.xml;
        text = &expanded;
        file.push_str("[xacro]");
        map = Some(expansion.source_map);
    } else if !xacro_args.is_empty() {
        let given: Vec<String> = xacro_args
            .iter()
            .map(|(k, v)| format!("{k}:={v}"))
            .collect();
        let w = format!(
            "{file}: warning: xacro_args {} ignored: this is not a xacro file",
            given.join(" ")
        );
        crate::warn(py, &w)?;
        warnings.push(w);
    }
    // Faults in an expansion are shown where the xacro source wrote them,
    // as the command line shows them.
    let at_source = |l: &mut fkin::urdf::Location| -> String {
        map.as_ref().map_or_else(String::new, |m| m.relocate(l))
    };
    let urdf_err = |mut e: fkin::urdf::UrdfError| {
        let stack = map
            .as_ref()
            .map_or_else(String::new, |m| m.relocate_error(&mut e));
        file_err(
            py,
            "UrdfError",
            format!("{}{stack}", e.with_source()),
            &e.location.file,
            Some(e.location.line),
            Some(e.location.column),
        )
    };
    let mut urdf = fkin::urdf::parse(text, &file).map_err(urdf_err)?;
    for w in &mut urdf.warnings {
        at_source(&mut w.location);
    }
    // The root's inertia matters exactly when the base floats, as asked.
    let floating = options.floating_base.is_some();
    // Limits read as "no limit", and angles that look like degrees: what
    // the command line prints on every load.
    said.extend(
        urdf.warnings
            .iter()
            .filter(|w| {
                matches!(
                    w.kind,
                    fkin::urdf::WarningKind::LimitOrder { .. }
                        | fkin::urdf::WarningKind::AngleInDegrees { .. }
                        | fkin::urdf::WarningKind::LimitInDegrees { .. }
                )
            })
            .map(|w| w.to_string()),
    );
    warnings.extend(
        urdf.warnings
            .iter()
            .filter(|w| !(floating && matches!(w.kind, fkin::urdf::WarningKind::RootInertia(_))))
            .map(|w| w.to_string()),
    );
    let resolver = Resolver::new(Some(path), package_dirs);
    if let Some(mut w) = resolver.check(&urdf.document, text, &file) {
        at_source(&mut w.location);
        warnings.push(for_python(&w.to_string()));
    }
    let model = urdf.build(text, &file, options).map_err(urdf_err)?;
    let recipe = Recipe::Urdf {
        text: text.to_string(),
        file,
        floating_base: options.floating_base.clone(),
    };
    Ok(Loaded {
        model,
        warnings,
        recipe,
        said,
    })
}

/// What [`read_urdf`] read.
struct Loaded {
    model: fkin::Model,
    /// Every warning, as `fkin check` lists them.
    warnings: Vec<String>,
    recipe: Recipe,
    /// The warnings `fkin.load` gives as `UserWarning`, as the command line
    /// prints them whenever it loads the file: the xacro expansion's (an
    /// argument given but not used), limits read as "no limit", angles that
    /// look like degrees.
    said: Vec<String>,
}

/// `xacro_args`: a mapping of argument names to values; a number is
/// written as Python writes it (`str(value)`), as on a xacro command line.
fn args_vec(args: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(String, String)>> {
    let Some(args) = args else {
        return Ok(Vec::new());
    };
    let items = args.call_method0("items").map_err(|_| {
        PyTypeError::new_err(format!(
            "xacro_args: expected a dict of argument names to values, got {}",
            type_name(args)
        ))
    })?;
    let mut out = BTreeMap::new();
    for item in items.try_iter()? {
        let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item?.extract()?;
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "xacro_args: argument names are str, got {}",
                type_name(&k)
            ))
        })?;
        let value = if let Ok(s) = v.extract::<String>() {
            s
        } else if v.is_instance_of::<pyo3::types::PyInt>()
            || v.is_instance_of::<pyo3::types::PyFloat>()
        {
            v.str()?.to_string()
        } else {
            return Err(PyTypeError::new_err(format!(
                "xacro_args['{key}']: expected a str (or a number), got {}",
                type_name(&v)
            )));
        };
        out.insert(key, value);
    }
    Ok(out.into_iter().collect())
}

/// The Python type name of `o`, for messages.
pub(crate) fn type_name(o: &Bound<'_, PyAny>) -> String {
    o.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// `package_dirs`: one folder (str or os.PathLike) or a sequence of them.
fn dirs_vec(dirs: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<PathBuf>> {
    let Some(dirs) = dirs else {
        return Ok(Vec::new());
    };
    if let Ok(one) = dirs.extract::<PathBuf>() {
        return Ok(vec![one]);
    }
    let fail = || {
        PyTypeError::new_err(format!(
            "package_dirs: expected a folder or a list of folders (str or os.PathLike), got {}",
            type_name(dirs)
        ))
    };
    let mut out = Vec::new();
    for d in dirs.try_iter().map_err(|_| fail())? {
        out.push(d?.extract::<PathBuf>().map_err(|_| fail())?);
    }
    Ok(out)
}

/// The file `fkin.<call>` reads: a str or os.PathLike. A robot's text
/// given instead of its path (bytes, or a string of XML) is told so, not
/// looked up as a file name.
fn path_arg(call: &str, path: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    let contents = |what: &str| {
        PyTypeError::new_err(format!(
            "fkin.{call} takes a file's path (str or os.PathLike), not {what}: write the text to a \
             file (e.g. robot.urdf) and pass its path"
        ))
    };
    if path.is_instance_of::<pyo3::types::PyBytes>()
        || path.is_instance_of::<pyo3::types::PyByteArray>()
    {
        return Err(contents("bytes"));
    }
    if let Ok(text) = path.extract::<String>() {
        if text.trim_start().starts_with('<') {
            return Err(contents("a robot's XML text"));
        }
    }
    path.extract::<PathBuf>().map_err(|_| {
        PyTypeError::new_err(format!(
            "fkin.{call} takes a file's path (str or os.PathLike), got {}",
            type_name(path)
        ))
    })
}

/// Loads a robot file: URDF or xacro (XML), a DH table or a product of
/// exponentials (TOML), recognised by content.
#[pyfunction]
#[pyo3(signature = (path, *, package_dirs=None, floating_base=false, xacro_args=None))]
pub(crate) fn load(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    package_dirs: Option<Bound<'_, PyAny>>,
    floating_base: bool,
    xacro_args: Option<Bound<'_, PyAny>>,
) -> PyResult<Robot> {
    let path = path_arg("load", path)?;
    let xacro_args = args_vec(xacro_args.as_ref())?;
    let package_dirs = dirs_vec(package_dirs.as_ref())?;
    let text = read_text(py, &path)?;
    let file = path.display().to_string();
    let kind = kind_of(&path, &text);
    if floating_base && !matches!(kind, Kind::Urdf | Kind::Xacro) {
        return Err(PyValueError::new_err(format!(
            "floating_base=True is for URDF robots; '{file}' is a DH or POE file"
        )));
    }
    match kind {
        Kind::Urdf | Kind::Xacro => {
            if let Some(format) = other_xml(&text) {
                return Err(file_err(
                    py,
                    "UrdfError",
                    format!(
                        "{file}: error: this is {format}: fkin.load reads URDF, xacro, DH and POE \
                         files; the command line reads {format} (fkin pose --{} {file})",
                        if format == "MJCF" { "mjcf" } else { "sdf" }
                    ),
                    &file,
                    None,
                    None,
                ));
            }
            let dirs = package_dirs;
            let options = if floating_base {
                ModelOptions::floating()
            } else {
                ModelOptions::default()
            };
            let loaded = read_urdf(py, &path, &text, &dirs, &xacro_args, &options)?;
            for w in &loaded.said {
                crate::warn(py, w)?;
            }
            let mut robot = Robot::new(loaded.model, None, "URDF").with_recipe(loaded.recipe);
            robot.warnings = loaded.warnings;
            // A default frame picked among equals is said, not only listed.
            if let Some(note) = robot.tie_note() {
                crate::warn(py, note)?;
            }
            Ok(robot)
        }
        Kind::Dh => {
            // Text that is neither XML nor TOML is no robot file at all:
            // said as `fkin check` says it, not as a DH table's TOML error.
            if text.parse::<toml::Table>().is_err() && !looks_like_toml(&text) {
                return Err(file_err(
                    py,
                    "FileError",
                    format!(
                        "{file}:1:1: error: not a robot file: neither XML (a URDF or xacro starts \
                         with '<robot' or '<?xml') nor TOML (a DH table or a product of \
                         exponentials, with [[joint]] rows)"
                    ),
                    &file,
                    Some(1),
                    Some(1),
                ));
            }
            // With its warnings: angle columns that look like the other unit.
            let parsed = fkin::dh::DhFile::parse(&text, &file).map_err(|e| {
                file_err(
                    py,
                    "DhFileError",
                    with_caret(&e.to_string(), e.line, &e.source_line, e.column),
                    &file,
                    Some(e.line),
                    Some(e.column),
                )
            })?;
            let warnings: Vec<String> = parsed.warnings.iter().map(|w| w.to_string()).collect();
            let table = parsed.table;
            let model = table.to_model().map_err(|e| {
                file_err(
                    py,
                    "DhFileError",
                    format!("{file}: error: {e}"),
                    &file,
                    None,
                    None,
                )
            })?;
            // Angle columns that look like the other unit change the
            // numbers: said as fkin.DH says them.
            for w in &warnings {
                crate::warn(py, w)?;
            }
            let mut robot = Robot::new(model, Some(table), "DH");
            robot.warnings = warnings;
            Ok(robot)
        }
        Kind::Poe => {
            let (chain, warnings) =
                PoeChain::from_toml_with_warnings(&text, &file).map_err(|e| {
                    file_err(
                        py,
                        "PoeFileError",
                        with_caret(&e.to_string(), e.line, &e.source_line, e.column),
                        &file,
                        Some(e.line),
                        Some(e.column),
                    )
                })?;
            let model = fkin::convert::poe_to_model(&chain).map_err(|e| {
                file_err(
                    py,
                    "PoeFileError",
                    format!("{file}: error: {e}"),
                    &file,
                    None,
                    None,
                )
            })?;
            let mut robot = Robot::new(model, None, "POE").with_recipe(Recipe::Poe(chain));
            robot.warnings = warnings.iter().map(|w| w.to_string()).collect();
            for w in &robot.warnings {
                crate::warn(py, w)?;
            }
            Ok(robot)
        }
    }
}

/// The warnings of a robot file (for URDF: like check_urdf, plus mesh files
/// that cannot be found); raises the file's error if it has one.
#[pyfunction]
#[pyo3(signature = (path, *, package_dirs=None, xacro_args=None))]
pub(crate) fn check(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    package_dirs: Option<Bound<'_, PyAny>>,
    xacro_args: Option<Bound<'_, PyAny>>,
) -> PyResult<Vec<String>> {
    let file = path_arg("check", path)?;
    let xacro_args = args_vec(xacro_args.as_ref())?;
    let dirs = dirs_vec(package_dirs.as_ref())?;
    let text = read_text(py, &file)?;
    match kind_of(&file, &text) {
        Kind::Urdf | Kind::Xacro => {
            let options = ModelOptions::default();
            let warnings = read_urdf(py, &file, &text, &dirs, &xacro_args, &options)?.warnings;
            Ok(warnings)
        }
        Kind::Dh | Kind::Poe => Ok(load(py, path, None, false, None)?.warnings),
    }
}

/// A built-in robot by name (see fkin.robots()).
#[pyfunction]
pub(crate) fn robot(py: Python<'_>, name: &str) -> PyResult<Robot> {
    let Some(table) = fkin::robots::dh(name) else {
        let names: Vec<String> = fkin::robots::ALL.iter().map(|r| r.0.to_string()).collect();
        return Err(crate::robot::unknown(
            py,
            "built-in robot",
            name,
            names.iter(),
        ));
    };
    let model = table.to_model().map_err(|e| model_err(py, &e))?;
    Ok(Robot::new(model, Some(table), "built-in"))
}

/// The built-in robots: (name, description) pairs.
#[pyfunction]
#[pyo3(name = "robots")]
pub(crate) fn builtin_robots() -> Vec<(&'static str, &'static str)> {
    fkin::robots::ALL.to_vec()
}

pub(crate) fn parse_convention(convention: &str) -> PyResult<Convention> {
    // The names DH files take (also "mdh", "craig"; "sdh", "dh").
    Convention::from_name(convention).ok_or_else(|| {
        PyValueError::new_err(format!(
            "convention= is \"modified\" (Craig: Rx(alpha) Tx(a) Rz(theta) Tz(d)) or \"standard\" (Rz(theta) Tz(d) Tx(a) Rx(alpha)), got {convention:?}"
        ))
    })
}

/// A 4x4 rigid transform from an array-like.
pub(crate) fn transform(py: Python<'_>, obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Transform> {
    let a = read_f64(obj, what)?;
    let v = a
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))?;
    if v.len() != 16 || numpy::PyUntypedArrayMethods::shape(&*a) != [4, 4] {
        return Err(err(
            py,
            "ShapeError",
            format!("{what} must be a 4x4 matrix"),
        ));
    }
    let mut m = [[0.0; 4]; 4];
    for (r, row) in m.iter_mut().enumerate() {
        row.copy_from_slice(&v[4 * r..4 * r + 4]);
    }
    Transform::from_matrix(&m).map_err(|e| err(py, "ModelError", format!("{what}: {e}")))
}

/// One DH row from a tuple (alpha, a, d[, theta]) or a dict.
fn dh_row(py: Python<'_>, i: usize, item: &Bound<'_, PyAny>) -> PyResult<DhRow> {
    if let Ok(d) = item.cast::<PyDict>() {
        let mut alpha = None;
        let mut a = None;
        let mut dd = None;
        let mut theta = 0.0;
        let mut joint = DhJoint::Revolute;
        let mut name = String::new();
        let (mut lower, mut upper) = (None, None);
        for (k, v) in d.iter() {
            let k: String = k.extract()?;
            let num = |v: &Bound<'_, PyAny>| -> PyResult<f64> {
                crate::arrays::real_number(v, &format!("rows[{i}]['{k}']"))
            };
            match k.as_str() {
                "alpha" => alpha = Some(num(&v)?),
                "a" => a = Some(num(&v)?),
                "d" => dd = Some(num(&v)?),
                "theta" => theta = num(&v)?,
                "lower" => lower = Some(num(&v)?),
                "upper" => upper = Some(num(&v)?),
                "name" => name = v.extract()?,
                "type" => {
                    let t: String = v.extract()?;
                    joint = match t.as_str() {
                        "revolute" => DhJoint::Revolute,
                        "prismatic" => DhJoint::Prismatic,
                        other => {
                            return Err(PyValueError::new_err(format!(
                                "rows[{i}]['type']: \"revolute\" or \"prismatic\", got {other:?}"
                            )))
                        }
                    };
                }
                other => {
                    return Err(PyValueError::new_err(format!(
                        "rows[{i}]: unknown key '{other}' (keys: alpha, a, d, theta, type, name, lower, upper)"
                    )))
                }
            }
        }
        let need = |v: Option<f64>, key: &str| {
            v.ok_or_else(|| PyValueError::new_err(format!("rows[{i}]: '{key}' is missing")))
        };
        let mut row = DhRow {
            name,
            joint,
            a: need(a, "a")?,
            alpha: need(alpha, "alpha")?,
            d: need(dd, "d")?,
            theta,
            limits: None,
        };
        match (lower, upper) {
            (None, None) => {}
            (lo, hi) => {
                row.limits = Some((lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY)))
            }
        }
        return Ok(row);
    }
    let shape = || {
        PyTypeError::new_err(format!(
            "rows[{i}]: expected a tuple (alpha, a, d) or (alpha, a, d, theta) of numbers, or a dict"
        ))
    };
    let values: Vec<f64> = item
        .try_iter()
        .map_err(|_| shape())?
        .enumerate()
        .map(|(k, v)| {
            let v = v?;
            crate::arrays::real_number(&v, &format!("rows[{i}][{k}]"))
        })
        .collect::<PyResult<_>>()?;
    match values.as_slice() {
        [alpha, a, d] => Ok(DhRow::revolute(*a, *alpha, *d, 0.0)),
        [alpha, a, d, theta] => Ok(DhRow::revolute(*a, *alpha, *d, *theta)),
        _ => Err(err(
            py,
            "ShapeError",
            format!(
                "rows[{i}] has {} numbers; give (alpha, a, d) or (alpha, a, d, theta)",
                values.len()
            ),
        )),
    }
}

/// A robot from DH rows (radians and metres), each `(alpha, a, d)` or
/// `(alpha, a, d, theta)` — in modified DH alpha and a are alpha_{i-1} and
/// a_{i-1} — or a dict with keys alpha, a, d, theta, type, name, lower, upper.
#[pyfunction]
#[pyo3(name = "DH", signature = (rows, convention="modified", *, name="dh", base=None, tool=None))]
pub(crate) fn dh(
    py: Python<'_>,
    rows: &Bound<'_, PyAny>,
    convention: &str,
    name: &str,
    base: Option<&Bound<'_, PyAny>>,
    tool: Option<&Bound<'_, PyAny>>,
) -> PyResult<Robot> {
    let convention = parse_convention(convention)?;
    // Any iterable of rows: a list, a tuple, a 2-D numpy array.
    let not_rows = || {
        PyTypeError::new_err(
            "rows must be a sequence of DH rows (a list, or an N × 3 or N × 4 array)",
        )
    };
    if rows.is_instance_of::<pyo3::types::PyString>() || rows.is_instance_of::<PyDict>() {
        return Err(not_rows());
    }
    let iter = rows.try_iter().map_err(|_| not_rows())?;
    let mut out = Vec::new();
    for (i, item) in iter.enumerate() {
        out.push(dh_row(py, i, &item?)?);
    }
    if out.is_empty() {
        return Err(err(py, "ShapeError", "a DH table needs at least one row"));
    }
    let mut table = DhTable::new(name, convention, out);
    if let Some(b) = base {
        table.base = transform(py, b, "base")?;
    }
    if let Some(t) = tool {
        table.tool = Some(transform(py, t, "tool")?);
    }
    let model = table.to_model().map_err(|e| model_err(py, &e))?;
    let warnings = unit_warnings(&table);
    for w in &warnings {
        crate::warn(py, w)?;
    }
    let mut robot = Robot::new(model, Some(table), "DH");
    robot.warnings = warnings;
    Ok(robot)
}

/// The unit checks of a DH file, for rows given in Python (radians and
/// metres): an angle beyond a full turn reads as degrees, a length beyond
/// 20 m as millimetres. One warning per kind, at the first such row.
fn unit_warnings(table: &DhTable) -> Vec<String> {
    let mut out = Vec::new();
    let angles = table.rows.iter().enumerate().find_map(|(i, r)| {
        [("alpha", r.alpha), ("theta", r.theta)]
            .into_iter()
            .find(|(_, v)| v.abs() > std::f64::consts::TAU + 1e-9)
            .map(|(c, v)| (i, c, v))
    });
    if let Some((i, column, v)) = angles {
        out.push(format!(
            "fkin.DH rows[{i}]: {column} = {v} rad is {:.1}°; fkin.DH takes radians (if the table is \
             in degrees, pass numpy.radians of its angles)",
            v.to_degrees()
        ));
    }
    let lengths = table.rows.iter().enumerate().find_map(|(i, r)| {
        [("a", r.a), ("d", r.d)]
            .into_iter()
            .find(|(_, v)| v.abs() > 20.0)
            .map(|(c, v)| (i, c, v))
    });
    if let Some((i, column, v)) = lengths {
        out.push(format!(
            "fkin.DH rows[{i}]: {column} = {v} m; fkin.DH takes metres (if the table is in \
             millimetres, divide its lengths by 1000)"
        ));
    }
    // A revolute row's limits beyond a full turn read as degrees, as the
    // file's `limit` check has them (±170 rad would never be reached, and
    // sampling would draw over ±27 turns).
    let limits = table.rows.iter().enumerate().find_map(|(i, r)| {
        let (lo, hi) = r.limits.filter(|_| r.joint == DhJoint::Revolute)?;
        [("lower", lo), ("upper", hi)]
            .into_iter()
            .find(|(_, v)| v.is_finite() && v.abs() > std::f64::consts::TAU + 1e-9)
            .map(|(c, v)| (i, c, v))
    });
    if let Some((i, column, v)) = limits {
        out.push(limit_warning(
            &format!("fkin.DH rows[{i}]['{column}']"),
            v,
            "fkin.DH",
        ));
    }
    out
}

/// The warning for a revolute joint's limit beyond a full turn.
fn limit_warning(what: &str, v: f64, taker: &str) -> String {
    format!(
        "{what} = {v} rad is {:.1}°; {taker} takes radians (if the limits are in degrees, pass \
         numpy.radians of them)",
        v.to_degrees()
    )
}

/// A robot from a product of exponentials: screws (n, 6) as [w; v] (Modern
/// Robotics' order), in the base frame (frame="space", S_i) or the tool
/// frame (frame="body", B_i), and the home pose M (4x4) at q = 0.
#[pyfunction]
#[pyo3(name = "POE", signature = (screws, home, frame="space", *, name="poe", joint_names=None, lower=None, upper=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn poe(
    py: Python<'_>,
    screws: &Bound<'_, PyAny>,
    home: &Bound<'_, PyAny>,
    frame: &str,
    name: &str,
    joint_names: Option<Vec<String>>,
    lower: Option<Vec<f64>>,
    upper: Option<Vec<f64>>,
) -> PyResult<Robot> {
    let home = transform(py, home, "home")?;
    let s = read_f64(screws, "screws")?;
    let shape = numpy::PyUntypedArrayMethods::shape(&*s).to_vec();
    let n = match shape.as_slice() {
        [n, 6] => *n,
        _ => {
            return Err(err(
                py,
                "ShapeError",
                format!(
                    "screws has shape {shape:?}, expected (n, 6) rows [wx, wy, wz, vx, vy, vz]"
                ),
            ))
        }
    };
    let v = s
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("screws: {e}")))?;
    let mut space = Vec::with_capacity(n);
    for row in v.chunks_exact(6) {
        let mut wv = [0.0; 6];
        wv.copy_from_slice(row);
        let t = Twist::from_wv(wv);
        space.push(match frame {
            "space" => t,
            "body" => home.act_twist(&t),
            other => {
                return Err(PyValueError::new_err(format!(
                    "frame= is \"space\" or \"body\", got {other:?}"
                )))
            }
        });
    }
    // Only what was given is named when its length is wrong.
    let given = [
        ("joint_names", joint_names.as_ref().map(Vec::len)),
        ("lower", lower.as_ref().map(Vec::len)),
        ("upper", upper.as_ref().map(Vec::len)),
    ];
    let wrong: Vec<String> = given
        .iter()
        .filter_map(|(what, len)| len.filter(|&l| l != n).map(|l| format!("{what}= has {l}")))
        .collect();
    if !wrong.is_empty() {
        return Err(err(
            py,
            "ShapeError",
            format!("{n} screws, but {}: give one per screw", wrong.join(", ")),
        ));
    }
    let joint_names = joint_names.unwrap_or_else(|| (1..=n).map(|i| format!("q{i}")).collect());
    let lower = lower.unwrap_or_else(|| vec![f64::NEG_INFINITY; n]);
    let upper = upper.unwrap_or_else(|| vec![f64::INFINITY; n]);
    let chain = PoeChain {
        name: name.to_string(),
        space,
        home,
        joint_names,
        limits: lower.into_iter().zip(upper).collect(),
    };
    // Revolute screws' limits beyond a full turn read as degrees.
    let mut warnings = Vec::new();
    let degrees_like = chain
        .space
        .iter()
        .zip(&chain.limits)
        .enumerate()
        .find_map(|(i, (t, l))| {
            let revolute = fkin::math::norm(t.angular) > 0.0;
            [("lower", l.0), ("upper", l.1)]
                .into_iter()
                .find(|(_, v)| revolute && v.is_finite() && v.abs() > std::f64::consts::TAU + 1e-9)
                .map(|(c, v)| (i, c, v))
        });
    if let Some((i, column, v)) = degrees_like {
        warnings.push(limit_warning(
            &format!("fkin.POE {column}[{i}]"),
            v,
            "fkin.POE",
        ));
    }
    let model =
        fkin::convert::poe_to_model(&chain).map_err(|e| err(py, "ModelError", e.to_string()))?;
    for w in &warnings {
        crate::warn(py, w)?;
    }
    let mut robot = Robot::new(model, None, "POE").with_recipe(Recipe::Poe(chain));
    robot.warnings = warnings;
    Ok(robot)
}
