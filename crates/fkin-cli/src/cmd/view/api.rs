//! Request routing: the page, `/api/model`, `/api/fk`, `/api/cloud`,
//! `/mesh/N.EXT`. Every answer is a [`Reply`]; bad requests get a 4xx with
//! `{"error": "..."}`, never a panic.

use fkin::{Data, Model};
use serde_json::{json, Value};

use super::cloud::Cloud;
use super::meshes::Meshes;
use super::scene::{self, Scene};
use super::{assets, cloud};
use crate::source::{Robot, RobotArgs};
use crate::CliError;

/// Longest query string accepted (a q of thousands of joints fits).
const MAX_QUERY: usize = 1 << 16;

/// An HTTP answer.
pub struct Reply {
    /// Status code.
    pub status: u16,
    /// Extra headers (Content-Type among them).
    pub headers: Vec<(&'static str, String)>,
    /// Body.
    pub body: Vec<u8>,
    /// Whether the connection may stay open for the next request (only
    /// `/api/fk`, which the page calls one at a time).
    pub keep_alive: bool,
}

impl Reply {
    fn new(status: u16, content_type: &str, body: Vec<u8>) -> Self {
        Reply {
            status,
            headers: vec![
                ("Content-Type", content_type.to_string()),
                ("X-Content-Type-Options", "nosniff".into()),
                ("Cache-Control", "no-store".into()),
            ],
            body,
            keep_alive: false,
        }
    }

    fn json(status: u16, v: &Value) -> Self {
        Reply::new(status, "application/json", v.to_string().into_bytes())
    }

    fn error(status: u16, msg: impl Into<String>) -> Self {
        Reply::json(status, &json!({"error": msg.into()}))
    }
}

/// Everything the server answers from; shared by the worker threads.
pub struct State {
    /// Name shown on the page.
    pub robot_name: String,
    /// The model.
    pub model: Model,
    /// The configuration without `q`: `fkin pose`'s (MuJoCo's qpos0 for MJCF).
    initial: Vec<f64>,
    /// The page's view of it.
    pub scene: Scene,
    model_json: Vec<u8>,
    meshes: Meshes,
    cloud: Option<Cloud>,
    /// `Host` values accepted (loopback only), empty: any.
    hosts: Vec<String>,
}

impl State {
    /// The state for a loaded robot.
    pub fn new(
        robot: Robot,
        args: &RobotArgs,
        cloud: Option<cloud::Cloud>,
    ) -> Result<Self, CliError> {
        let source = if args.urdf.is_some() {
            "urdf"
        } else if args.sdf.is_some() {
            "sdf"
        } else if args.poe.is_some() {
            "poe"
        } else if args.dh.is_some() {
            "dh"
        } else if args.mjcf.is_some() {
            "mjcf"
        } else {
            "builtin"
        };
        // As `fkin pose` without --q: MuJoCo's qpos0 for MJCF (a free body at
        // its place, joints at their ref), else the zero configuration.
        let initial = match &robot.mjcf {
            Some(m) => crate::cmd::check_mjcf::qpos0(m),
            None => robot.model.neutral(),
        };
        let mut meshes = Meshes::new(args.urdf.as_deref(), &args.package_path);
        let scene = scene::build(
            &robot.name,
            source,
            &robot.model,
            &initial,
            robot.urdf.as_ref().map(|u| &u.document),
            &mut meshes,
        );
        let mut doc = scene.json.clone();
        // The start of a `fkin pose` command for the same robot, which the
        // page completes with the frame and the configuration shown.
        doc["command"] = json!(format!("fkin pose {}", args.command_line()));
        doc["cloud"] = match &cloud {
            Some(c) => json!({"url": "/api/cloud", "points": c.points}),
            None => Value::Null,
        };
        Ok(State {
            robot_name: robot.name,
            model: robot.model,
            initial,
            model_json: doc.to_string().into_bytes(),
            scene,
            meshes,
            cloud,
            hosts: Vec::new(),
        })
    }

    /// Accept only `Host: 127.0.0.1:PORT` (and `localhost`, `[::1]`) when
    /// serving on a loopback address, so that other sites cannot reach the
    /// server through a rebound DNS name.
    pub fn with_origin(mut self, port: u16, loopback: bool) -> Self {
        if loopback {
            self.hosts = ["127.0.0.1", "localhost", "[::1]"]
                .iter()
                .map(|h| format!("{h}:{port}"))
                .collect();
        }
        self
    }

    /// Answers one request. `url` is the raw request target (path and query).
    pub fn handle(&self, method: &str, url: &str, host: Option<&str>, data: &mut Data) -> Reply {
        if !self.hosts.is_empty() && !host.is_some_and(|h| self.hosts.iter().any(|a| a == h)) {
            return Reply::error(
                403,
                "unexpected Host header: open the URL fkin view printed",
            );
        }
        if method != "GET" && method != "HEAD" {
            let mut r = Reply::error(405, format!("method {method} not allowed: use GET"));
            r.headers.push(("Allow", "GET, HEAD".into()));
            return r;
        }
        let (path, query) = url.split_once('?').unwrap_or((url, ""));
        if query.len() > MAX_QUERY {
            return Reply::error(414, "query string too long");
        }
        match path {
            "/api/model" => Reply::new(200, "application/json", self.model_json.clone()),
            "/api/fk" => {
                let mut r = self.fk(query, data);
                r.keep_alive = true;
                r
            }
            "/api/cloud" => match &self.cloud {
                Some(c) => Reply::new(200, "application/octet-stream", c.bytes.clone()),
                None => Reply::error(404, "no cloud: start fkin view with --cloud FILE.ply"),
            },
            _ => {
                if let Some(rest) = path.strip_prefix("/mesh/") {
                    return match self.meshes.read(rest) {
                        Some((kind, bytes)) => Reply::new(200, kind, bytes),
                        None => Reply::error(404, "no such mesh"),
                    };
                }
                match assets::get(path) {
                    Some((kind, bytes)) => {
                        let mut r = Reply::new(200, kind, bytes.to_vec());
                        r.headers.push((
                            "Content-Security-Policy",
                            "default-src 'self'; img-src 'self' data: blob:; \
                             style-src 'self' 'unsafe-inline'; connect-src 'self' blob: data:"
                                .into(),
                        ));
                        r
                    }
                    // The page's own paths, when it was not built: the
                    // same answer as `/` (they were a 404).
                    None if !assets::BUILT && assets::PAGE.contains(&path) => Reply::new(
                        503,
                        "text/plain; charset=utf-8",
                        format!("fkin view: {}\n", assets::NOT_BUILT).into_bytes(),
                    ),
                    // The path as asked, cut short: a 20 MB path is not echoed.
                    None => Reply::error(404, format!("not found: {}", short_path(path))),
                }
            }
        }
    }

    /// `GET /api/fk?q=V,V,...&frame=NAME`: the world pose of every shown
    /// frame and joint, and of the selected frame as matrix, xyz, rpy and
    /// quaternion (as `fkin pose`).
    fn fk(&self, query: &str, data: &mut Data) -> Reply {
        let mut q_text = None;
        let mut frame = None;
        for pair in query.split('&').filter(|p| !p.is_empty()) {
            let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
            let v = match decode(v) {
                Some(v) => v,
                None => {
                    return Reply::error(
                        400,
                        format!("parameter '{k}' is not valid UTF-8 percent-encoding"),
                    )
                }
            };
            let slot = match k {
                "q" => &mut q_text,
                "frame" => &mut frame,
                _ => return Reply::error(400, format!("unknown parameter '{k}' (q, frame)")),
            };
            if slot.is_some() {
                return Reply::error(400, format!("parameter '{k}' is given twice; give it once"));
            }
            *slot = Some(v);
        }
        let model = &self.model;
        // As `fkin pose --q` reads it: a value may carry its angle unit
        // (`90deg`; it was "not a number" here).
        let (mut q, mut units): (Vec<f64>, Vec<Option<bool>>) = match q_text {
            None => (self.initial.clone(), Vec::new()),
            Some(t) => match crate::cmd::parse_joint_values(&t, "q") {
                Ok(q) => q.into_iter().unzip(),
                // The command line's hint names --deg, which the API has not.
                Err(CliError(e)) => match e.split_once("; write plain numbers") {
                    Some((what, _)) => {
                        return Reply::error(
                            400,
                            format!("{what}; write plain numbers: radians and metres"),
                        )
                    }
                    None => return Reply::error(400, e),
                },
            },
        };
        if q.len() != model.nq() {
            return Reply::error(
                400,
                format!(
                    "q has {} values but robot '{}' has {} joint variables",
                    q.len(),
                    self.robot_name,
                    model.nq()
                ),
            );
        }
        units.resize(q.len(), None);
        // As `fkin pose` warns: a bare angle without limits past a full
        // turn reads like degrees taken as radians.
        let odd = crate::source::beyond_full_turn(model.variables(), &q, |i| units[i].is_none());
        if let Err(CliError(e)) = crate::source::in_radians(model, &mut q, &units, false, "q") {
            return Reply::error(400, e);
        }
        let selected = match frame.as_deref() {
            None => model.end_effector(),
            Some("") => {
                return Reply::error(
                    400,
                    "frame= is empty: give a frame's name, or leave frame out for the end \
                     effector"
                        .to_string(),
                )
            }
            Some(name) => match crate::cmd::lookup_frame(model, &self.robot_name, name) {
                Ok(f) => f,
                Err(CliError(e)) => return Reply::error(400, e),
            },
        };
        if let Err(e) = fkin::forward_kinematics_frames(model, data, &q) {
            return Reply::error(400, e.to_string());
        }
        let mut warnings: Vec<String> = model
            .limit_violations(&q)
            .unwrap_or_default()
            .iter()
            .map(|v| limit_warning(model, v))
            .collect();
        // As `fkin pose` warns: a mimic joint driven past its own limits.
        warnings.extend(
            model
                .mimic_limit_violations(&q)
                .unwrap_or_default()
                .iter()
                .map(|v| {
                    // With its unit, as `fkin pose` says it.
                    let angle = crate::source::turns(model, &v.joint);
                    format!(
                        "mimic joint '{}' (following '{}') = {}: move '{}' back",
                        crate::format::printable(&v.joint),
                        crate::format::printable(&v.master),
                        crate::source::outside(angle, false, v.value, v.lower, v.upper)
                            .replace("its limits", "its own limits"),
                        crate::format::printable(&v.master),
                    )
                }),
        );
        // As `fkin pose` warns: a quaternion that is not of norm 1.
        warnings.extend(
            crate::source::quaternion_norms(model, &q)
                .into_iter()
                .map(|m| format!("{m}; give a unit quaternion")),
        );
        warnings.extend(crate::source::full_turn_warning(
            &odd,
            "write them with their unit (90deg)",
        ));
        let frames: Vec<Vec<f64>> = self
            .scene
            .frames
            .iter()
            .map(|&i| scene::flat(&data.world_from_frame()[i]))
            .collect();
        let joints: Vec<Vec<f64>> = data.world_from_joint().iter().map(scene::flat).collect();
        let t = match data.frame(selected) {
            Ok(t) => t,
            Err(e) => return Reply::error(400, e.to_string()),
        };
        let quat = t.rotation.to_quaternion();
        let doc = json!({
            "q": q,
            "frames": frames,
            "joints": joints,
            "selected": {
                "name": model.frames()[selected.0].name,
                "matrix": t.to_matrix(),
                "xyz": t.translation,
                "rpy": t.rotation.to_rpy(),
                "quaternion": [quat.x, quat.y, quat.z, quat.w],
            },
            "warnings": warnings,
        });
        Reply::json(200, &doc)
    }
}

/// Decodes `%XX` escapes and `+` of a query value; `None` for a bad escape
/// or bytes that are not UTF-8.
fn decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'%' => {
                let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
                out.push(u8::from_str_radix(hex, 16).ok()?);
                i += 3;
            }
            b'+' => {
                out.push(b' ');
                i += 1;
            }
            c => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8(out).ok()
}

/// At most 200 characters of a requested path, for messages.
fn short_path(path: &str) -> String {
    match path.char_indices().nth(200) {
        Some((i, _)) => format!("{}… ({} bytes)", &path[..i], path.len()),
        None => path.to_string(),
    }
}

/// A limit violation for the page: the value and limits in their unit
/// (radians with degrees beside them for angles, metres otherwise) and how
/// to get back inside.
fn limit_warning(model: &Model, v: &fkin::model::LimitViolation) -> String {
    use fkin::dh::people_number;
    let angle =
        model.variables().get(v.index).map(|x| x.kind) == Some(fkin::model::VariableKind::Angle);
    let name = crate::format::printable(&v.name);
    if angle {
        // 1e308 rad has no finite value in degrees: shown as radians alone.
        let deg = |x: f64| {
            let d = x.to_degrees();
            if d.is_finite() {
                format!("{}°", people_number(d, 4))
            } else {
                "beyond any angle in degrees".to_string()
            }
        };
        format!(
            "joint '{name}' = {} rad ({}) is outside its limits [{}, {}] rad ([{}, {}]): move its slider back inside the range",
            people_number(v.value, 6),
            deg(v.value),
            people_number(v.lower, 6),
            people_number(v.upper, 6),
            deg(v.lower),
            deg(v.upper)
        )
    } else {
        format!(
            "joint '{name}' = {} m is outside its limits [{}, {}] m: move its slider back inside the range",
            people_number(v.value, 6),
            people_number(v.lower, 6),
            people_number(v.upper, 6)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::decode;

    #[test]
    fn decode_query_values() {
        assert_eq!(decode("0.1%2C-0.5").as_deref(), Some("0.1,-0.5"));
        assert_eq!(decode("a+b").as_deref(), Some("a b"));
        assert_eq!(decode("%zz"), None);
        assert_eq!(decode("%4"), None);
        assert_eq!(decode("%ff"), None);
    }
}
