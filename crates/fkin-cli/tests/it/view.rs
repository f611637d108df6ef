//! `fkin view`: the HTTP server, over real sockets — status codes, exact
//! poses, path traversal attempts, malformed q, concurrent requests,
//! Ctrl-C.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use serde_json::Value;

/// A running `fkin view`, killed when dropped.
struct Viewer {
    child: Option<Child>,
    port: u16,
    first_line: String,
}

impl Viewer {
    fn start(args: &[&str]) -> Viewer {
        let mut child = Command::new(env!("CARGO_BIN_EXE_fkin"))
            .arg("view")
            .args(args)
            .env_remove("ROS_PACKAGE_PATH")
            .env_remove("AMENT_PREFIX_PATH")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run fkin view");
        let mut line = String::new();
        BufReader::new(child.stdout.as_mut().unwrap())
            .read_line(&mut line)
            .unwrap();
        let port = line
            .split("http://127.0.0.1:")
            .nth(1)
            .and_then(|r| r.split('/').next())
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| {
                let mut err = String::new();
                child.stderr.take().unwrap().read_to_string(&mut err).ok();
                panic!("no URL in {line:?}; stderr: {err}")
            });
        Viewer {
            child: Some(child),
            port,
            first_line: line,
        }
    }

    /// Sends raw request bytes; returns status, head and body.
    fn raw(&self, request: &str) -> (u16, String, Vec<u8>) {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
        s.write_all(request.as_bytes()).unwrap();
        let mut buf = Vec::new();
        s.read_to_end(&mut buf).unwrap();
        let split = buf
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .expect("HTTP head");
        let head = String::from_utf8_lossy(&buf[..split]).into_owned();
        let status = head.split(' ').nth(1).unwrap().parse().unwrap();
        (status, head, buf[split + 4..].to_vec())
    }

    fn request(&self, method: &str, target: &str) -> (u16, String, Vec<u8>) {
        self.raw(&format!(
            "{method} {target} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nConnection: close\r\n\r\n",
            self.port
        ))
    }

    fn get(&self, target: &str) -> (u16, Vec<u8>) {
        let (status, _, body) = self.request("GET", target);
        (status, body)
    }

    fn json(&self, target: &str) -> (u16, Value) {
        let (status, body) = self.get(target);
        let v = serde_json::from_slice(&body).unwrap_or_else(|e| {
            panic!(
                "{target}: not JSON ({e}): {}",
                String::from_utf8_lossy(&body)
            )
        });
        (status, v)
    }

    /// Sends SIGINT (Ctrl-C) and waits: exit code, stdout after the first line, stderr.
    fn interrupt(mut self) -> (Option<i32>, String, String) {
        let child = self.child.take().unwrap();
        let ok = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(ok.success());
        let out = child.wait_with_output().unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        if let Some(c) = &mut self.child {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn data(name: &str) -> String {
    format!(
        "{}/../fkin/tests/data/urdf/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn pose_matrix(args: &[&str]) -> Value {
    let (code, out, err) = crate::pose::fkin(args);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    v["frames"][0]["matrix"].clone()
}

#[test]
fn fk_endpoint_is_exactly_fkin_pose() {
    let q = "0.1,-0.5,0.8,0.2,0.4,-0.3";
    let v = Viewer::start(&["--robot", "puma560"]);
    assert!(v.first_line.contains("robot puma560"), "{}", v.first_line);
    let (status, model) = v.json("/api/model");
    assert_eq!(status, 200);
    assert_eq!(model["variables"].as_array().unwrap().len(), 6);
    assert_eq!(model["skeleton"], true);
    assert!(!model["visuals"].as_array().unwrap().is_empty());
    // The page's command line starts as `fkin pose` for the same robot.
    assert_eq!(model["command"], "fkin pose --robot puma560");
    for frame in ["link3", model["end_effector"].as_str().unwrap()] {
        let (status, fk) = v.json(&format!("/api/fk?q={q}&frame={frame}"));
        assert_eq!(status, 200, "{fk}");
        let expected = pose_matrix(&["pose", "--q", q, "--frame", frame, "--format", "json"]);
        assert_eq!(fk["selected"]["matrix"], expected, "{frame}");
        assert_eq!(fk["selected"]["name"], frame);
        let m = &fk["selected"]["matrix"];
        for k in 0..3 {
            assert_eq!(fk["selected"]["xyz"][k], m[k][3]);
        }
        // The quaternion is of unit length and matches the rotation's trace.
        let quat: Vec<f64> = (0..4)
            .map(|k| fk["selected"]["quaternion"][k].as_f64().unwrap())
            .collect();
        let n: f64 = quat.iter().map(|x| x * x).sum();
        assert!((n - 1.0).abs() < 1e-12);
        let trace: f64 = (0..3).map(|k| m[k][k].as_f64().unwrap()).sum();
        assert!((4.0 * quat[3] * quat[3] - 1.0 - trace).abs() < 1e-12);
    }
}

#[test]
fn urdf_model_lists_mimic_joints_without_a_variable_and_poses_match_fkin_pose() {
    let file = data("all_joint_types.urdf");
    let v = Viewer::start(&["--urdf", &file, "--package-path", "some dir"]);
    let (_, model) = v.json("/api/model");
    // The command line, quoted for a shell, names the file and the folder.
    assert_eq!(
        model["command"],
        format!("fkin pose --urdf {file} --package-path 'some dir'")
    );
    let names: Vec<&str> = model["variables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["name"].as_str().unwrap())
        .collect();
    assert!(!names.contains(&"wrist_follow") && !names.contains(&"finger_b"));
    let follow = model["joints"]
        .as_array()
        .unwrap()
        .iter()
        .find(|j| j["name"] == "wrist_follow")
        .unwrap();
    assert_eq!(follow["mimic"]["master"], "elbow");
    assert_eq!(follow["mimic"]["multiplier"], -0.5);
    // A continuous joint has no limits (the page gives it ±π).
    let wheel = model["variables"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["name"] == "wheel")
        .unwrap();
    assert!(wheel["lower"].is_null() && wheel["upper"].is_null());
    let nq = names.len();
    let q: Vec<String> = (0..nq)
        .map(|i| format!("{}", 0.05 * i as f64 + 0.1))
        .collect();
    let q = q.join(",");
    let (status, fk) = v.json(&format!("/api/fk?q={q}"));
    assert_eq!(status, 200, "{fk}");
    let frame = fk["selected"]["name"].as_str().unwrap().to_string();
    let expected = pose_matrix(&[
        "pose", "--urdf", &file, "--q", &q, "--frame", &frame, "--format", "json",
    ]);
    assert_eq!(fk["selected"]["matrix"], expected);
    // The missing mesh of the test robot is a warning, not a failure.
    assert!(
        model["warnings"].to_string().contains("finger.stl"),
        "{}",
        model["warnings"]
    );
}

#[test]
fn malformed_q_and_bad_requests_get_4xx_json_and_the_server_keeps_answering() {
    let v = Viewer::start(&["--robot", "puma560"]);
    let long = format!("/api/fk?q={}", "1,".repeat(40_000));
    let cases: &[(&str, u16, &str)] = &[
        ("/api/fk?q=abc", 400, "not a number"),
        ("/api/fk?q=1,2", 400, "has 2 values"),
        ("/api/fk?q=", 400, "has 0 values"),
        ("/api/fk?q=0,0,0,0,0,nan", 400, "not finite"),
        ("/api/fk?q=0,0,0,0,0,inf", 400, "not finite"),
        ("/api/fk?q=0,0,0,0,0,1e999", 400, "not finite"),
        ("/api/fk?q=%zz", 400, "percent-encoding"),
        ("/api/fk?q=%ff%fe", 400, "percent-encoding"),
        ("/api/fk?q=0,0,0,0,0,0&frame=nope", 400, "no frame 'nope'"),
        ("/api/fk?q=0,0,0,0,0,0&frame=", 400, "frame= is empty"),
        ("/api/fk?x=1", 400, "unknown parameter"),
        (&long, 414, "too long"),
        ("/api/nothing", 404, "not found"),
        ("/mesh/0.stl", 404, "no such mesh"),
        ("/api/cloud", 404, "--cloud"),
    ];
    for (target, status, text) in cases {
        let (got, body) = v.json(target);
        assert_eq!(got, *status, "{target}: {body}");
        let msg = body["error"].as_str().unwrap();
        assert!(msg.contains(text), "{target}: {msg}");
        // The API has no command-line options to suggest.
        assert!(!msg.contains("--deg"), "{target}: {msg}");
    }
    // An angle unit, as `fkin pose --q` takes it (it was "not a number").
    let (status, fk) = v.json("/api/fk?q=90deg,0,0,0,0,0");
    assert_eq!(status, 200, "{fk}");
    assert_eq!(fk["q"][0], std::f64::consts::FRAC_PI_2);
    assert_eq!(fk["warnings"], serde_json::json!([]), "{fk}");
    // A bare 90 on a joint without limits reads like degrees, as `fkin
    // pose` warns of it; with its unit it is meant.
    let (status, fk) = v.json("/api/fk?q=90,0,0,0,0,0");
    assert_eq!(status, 200, "{fk}");
    let said = fk["warnings"].to_string();
    assert!(
        said.contains("q1 = 90 rad is more than a full turn"),
        "{said}"
    );
    assert!(
        said.contains("(90deg)") && !said.contains("--deg"),
        "{said}"
    );
    let (_, fk) = v.json("/api/fk?q=90rad,0,0,0,0,0");
    assert_eq!(fk["warnings"], serde_json::json!([]), "{fk}");
    // Percent-encoded commas separate values; q is read as `fkin pose --q` reads it.
    let (status, fk) = v.json("/api/fk?q=0.1%2C-0.5%2C0.8%2C0.2,0.4,-0.3");
    assert_eq!(status, 200, "{fk}");
    assert_eq!(fk["q"][3], 0.2);
    let (code, _, pose_err) = crate::pose::fkin(&["pose", "--q", "0.1,-0.5,0.8 0.2,0.4,-0.3"]);
    let (status, body) = v.json("/api/fk?q=0.1,-0.5,0.8+0.2,0.4,-0.3");
    assert_eq!(status == 200, code == 0, "{body} / {pose_err}");
    let (status, _, body) = v.request("POST", "/api/fk");
    assert_eq!(status, 405);
    assert!(String::from_utf8_lossy(&body).contains("use GET"));
    // A request for another host name (DNS rebinding) is refused.
    let (status, _, _) =
        v.raw("GET /api/model HTTP/1.1\r\nHost: evil.example:80\r\nConnection: close\r\n\r\n");
    assert_eq!(status, 403);
    let (status, _, _) = v.raw("GET /api/model HTTP/1.1\r\nConnection: close\r\n\r\n");
    assert!(status == 400 || status == 403, "{status}");
    // Garbage on the socket does not stop the server.
    let mut s = TcpStream::connect(("127.0.0.1", v.port)).unwrap();
    s.write_all(b"\x00\x01\x02 nonsense\r\n\r\n").unwrap();
    drop(s);
    let (status, _) = v.json("/api/model");
    assert_eq!(status, 200);
}

#[test]
fn the_page_is_served_or_the_missing_build_is_named() {
    let v = Viewer::start(&[]);
    let (status, head, body) = v.request("GET", "/");
    let text = String::from_utf8_lossy(&body);
    match status {
        200 => {
            assert!(head.contains("text/html"), "{head}");
            assert!(text.contains("/app.js"), "{text}");
            let (s, js) = v.get("/app.js");
            assert_eq!(s, 200);
            assert!(js.len() > 100_000, "the bundle holds three.js");
        }
        503 => {
            assert!(text.contains("npm ci --prefix web"), "{text}");
            // The page's other paths say the same (they were a 404).
            for path in ["/index.html", "/app.js"] {
                let (s, _, body) = v.request("GET", path);
                assert_eq!(s, 503, "{path}");
                assert!(String::from_utf8_lossy(&body).contains("npm ci --prefix web"));
            }
        }
        _ => panic!("GET / answered {status}"),
    }
}

/// A one-triangle ASCII STL.
const STL: &str = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.1 0\nendloop\nendfacet\nendsolid t\n";
const SECRET: &str = "solid secret-outside-the-package\nendsolid secret\n";

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fkin-view-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

#[test]
fn only_referenced_meshes_are_served_never_another_path() {
    let root = temp_dir("traversal");
    let pkg = root.join("pkgs");
    write(&pkg.join("arm/meshes/base.stl"), STL);
    write(&pkg.join("arm/meshes/unreferenced.stl"), STL);
    write(&root.join("outside/secret.stl"), SECRET);
    write(&root.join("outside/secret.txt"), SECRET);
    #[cfg(unix)]
    std::os::unix::fs::symlink(
        root.join("outside/secret.stl"),
        pkg.join("arm/meshes/link.stl"),
    )
    .unwrap();
    let urdf = root.join("robot/robot.urdf");
    write(
        &urdf,
        r#"<robot name="r">
  <link name="a">
    <visual><geometry><mesh filename="package://arm/meshes/base.stl"/></geometry></visual>
    <visual><geometry><mesh filename="package://arm/meshes/link.stl"/></geometry></visual>
    <visual><geometry><mesh filename="package://arm/../../outside/secret.stl"/></geometry></visual>
    <visual><geometry><mesh filename="../outside/secret.stl"/></geometry></visual>
    <visual><geometry><mesh filename="package://arm/../../outside/secret.txt"/></geometry></visual>
  </link>
  <link name="b"/>
  <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
</robot>"#,
    );
    let v = Viewer::start(&[
        "--urdf",
        urdf.to_str().unwrap(),
        "--package-path",
        pkg.to_str().unwrap(),
    ]);
    let (_, model) = v.json("/api/model");
    let urls: Vec<&str> = model["visuals"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|x| x["geometry"]["url"].as_str())
        .collect();
    assert_eq!(urls, ["/mesh/0.stl"], "{model}");
    let warnings = model["warnings"].to_string();
    assert!(
        warnings.contains("link.stl") && warnings.contains("not served"),
        "{warnings}"
    );
    assert!(warnings.contains("../outside/secret.stl"), "{warnings}");
    assert!(warnings.contains("STL, COLLADA"), "{warnings}");
    let (status, body) = v.get("/mesh/0.stl");
    assert_eq!(status, 200);
    assert_eq!(body, STL.as_bytes());

    let secret = root.join("outside/secret.stl");
    let abs = secret.to_str().unwrap();
    let attempts = [
        "/mesh/1.stl".to_string(),
        "/mesh/2.stl".into(),
        "/mesh/00.stl".into(),
        "/mesh/0.obj".into(),
        "/mesh/0.STL".into(),
        "/mesh/-1.stl".into(),
        "/mesh/0.stl/../1.stl".into(),
        "/mesh/../../outside/secret.stl".into(),
        "/mesh/..%2f..%2foutside%2fsecret.stl".into(),
        "/mesh/%2e%2e/%2e%2e/outside/secret.stl".into(),
        "/mesh/%2E%2E%5C%2E%2E%5Coutside%5Csecret.stl".into(),
        format!("/mesh/{abs}"),
        format!("/mesh//{abs}"),
        format!("/{abs}"),
        format!("//{abs}"),
        "/../../outside/secret.stl".into(),
        "/%2e%2e/%2e%2e/outside/secret.stl".into(),
        "/mesh/unreferenced.stl".into(),
        "/mesh/arm/meshes/unreferenced.stl".into(),
        "/mesh/0.stl%00".into(),
        "/mesh/0".into(),
        "/mesh/".into(),
        "/etc/passwd".into(),
        "/index.html/../../Cargo.toml".into(),
        "/app.js/..".into(),
    ];
    for target in &attempts {
        let (status, body) = v.get(target);
        assert_eq!(status, 404, "{target}");
        let text = String::from_utf8_lossy(&body);
        assert!(!text.contains("secret-outside"), "{target} leaked the file");
    }
    // Also through an absolute-form request target.
    let (status, _, body) = v.raw(&format!(
        "GET http://127.0.0.1:{}/mesh/../../outside/secret.stl HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nConnection: close\r\n\r\n",
        v.port, v.port
    ));
    assert!(status == 404 || status == 400, "{status}");
    assert!(!String::from_utf8_lossy(&body).contains("secret-outside"));
    drop(v);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
#[cfg(unix)]
fn regression_a_symlink_install_workspace_serves_its_meshes() {
    // `colcon build --symlink-install`: install/share/arm/meshes/base.stl is
    // a link into src/arm, a package (package.xml) outside the package
    // folder given. Its meshes used to be refused as lying outside.
    let root = temp_dir("symlink-install");
    let src = root.join("src/repo/arm");
    write(
        &src.join("package.xml"),
        "<package><name>arm</name></package>",
    );
    write(&src.join("meshes/base.stl"), STL);
    let share = root.join("install/share/arm");
    std::fs::create_dir_all(share.join("meshes")).unwrap();
    std::os::unix::fs::symlink(src.join("meshes/base.stl"), share.join("meshes/base.stl")).unwrap();
    let urdf = share.join("robot.urdf");
    write(
        &urdf,
        r#"<robot name="r">
  <link name="a">
    <visual><geometry><mesh filename="package://arm/meshes/base.stl"/></geometry></visual>
  </link>
  <link name="b"/>
  <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
</robot>"#,
    );
    let v = Viewer::start(&[
        "--urdf",
        urdf.to_str().unwrap(),
        "--package-path",
        root.join("install/share").to_str().unwrap(),
    ]);
    let (_, model) = v.json("/api/model");
    assert_eq!(
        model["visuals"][0]["geometry"]["url"], "/mesh/0.stl",
        "{model}"
    );
    let (status, body) = v.get("/mesh/0.stl");
    assert_eq!(status, 200);
    assert_eq!(body, STL.as_bytes());
    drop(v);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn concurrent_requests_each_get_their_own_configuration() {
    let v = Viewer::start(&["--robot", "puma560"]);
    let model = fkin::robots::by_name("puma560").unwrap();
    let end = model.end_effector();
    let port = v.port;
    let handles: Vec<_> = (0..8)
        .map(|t| {
            let model = model.clone();
            std::thread::spawn(move || {
                let viewer = Viewer {
                    child: None,
                    port,
                    first_line: String::new(),
                };
                for k in 0..25 {
                    let q: Vec<f64> = (0..6).map(|i| 0.1 * (t * 7 + k + i) as f64 - 1.0).collect();
                    let text: Vec<String> = q.iter().map(|x| x.to_string()).collect();
                    let (status, fk) = viewer.json(&format!("/api/fk?q={}", text.join(",")));
                    assert_eq!(status, 200, "{fk}");
                    let t = fkin::model::frame_pose(&model, &q, end)
                        .unwrap()
                        .to_matrix();
                    for r in 0..4 {
                        for c in 0..4 {
                            // serde_json's default parser may be one ulp off.
                            let got = fk["selected"]["matrix"][r][c].as_f64().unwrap();
                            assert!((got - t[r][c]).abs() < 1e-15, "{got} {}", t[r][c]);
                        }
                    }
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
}

#[test]
fn ctrl_c_stops_the_server_cleanly() {
    let v = Viewer::start(&["--robot", "ur5"]);
    assert_eq!(v.json("/api/model").0, 200);
    let (code, out, _) = v.interrupt();
    assert_eq!(code, Some(0));
    assert!(out.contains("fkin view: stopped"), "{out}");
}

#[test]
fn another_bind_address_warns() {
    let v = Viewer::start(&["--bind", "0.0.0.0"]);
    assert_eq!(v.json("/api/model").0, 200);
    let (code, _, err) = v.interrupt();
    assert_eq!(code, Some(0));
    assert!(err.contains("warning: listening on 0.0.0.0"), "{err}");
}

#[test]
fn cloud_is_served_as_float_triples_and_a_bad_file_is_an_error() {
    let root = temp_dir("cloud");
    let ply = root.join("ws.ply");
    let (code, _, err) = crate::pose::fkin(&[
        "workspace",
        "--robot",
        "planar2",
        "--samples",
        "500",
        "--ply",
        ply.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v = Viewer::start(&["--robot", "planar2", "--cloud", ply.to_str().unwrap()]);
    let (_, model) = v.json("/api/model");
    let n = model["cloud"]["points"].as_u64().unwrap() as usize;
    assert!(n > 0);
    let (status, body) = v.get("/api/cloud");
    assert_eq!(status, 200);
    assert_eq!(body.len(), 12 * n);
    drop(v);
    let bad = root.join("bad.ply");
    std::fs::write(&bad, "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n").unwrap();
    let (code, _, err) = crate::pose::fkin(&["view", "--cloud", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad.ply") && err.contains("cut short"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&root);
}

/// Reads one HTTP response (head and Content-Length body) from `s`.
fn read_response(s: &mut BufReader<TcpStream>) -> (String, Vec<u8>) {
    let mut head = String::new();
    loop {
        let mut line = String::new();
        s.read_line(&mut line).unwrap();
        if line == "\r\n" || line.is_empty() {
            break;
        }
        head.push_str(&line);
    }
    let len: usize = head
        .lines()
        .find_map(|l| l.strip_prefix("Content-Length: "))
        .expect("Content-Length")
        .trim()
        .parse()
        .unwrap();
    let mut body = vec![0; len];
    s.read_exact(&mut body).unwrap();
    (head, body)
}

#[test]
fn fk_replies_keep_the_connection_and_others_close_it() {
    // Regression: browsers left mesh loads waiting behind idle kept-alive
    // connections; only the page's one-at-a-time FK requests keep theirs
    // (browsers close the others on `Connection: close`).
    let v = Viewer::start(&["--robot", "puma560"]);
    let s = TcpStream::connect(("127.0.0.1", v.port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    let mut w = s.try_clone().unwrap();
    let mut r = BufReader::new(s);
    let host = format!("Host: 127.0.0.1:{}\r\n", v.port);
    for q in ["0,0,0,0,0,0", "0.1,0.2,0.3,0.4,0.5,0.6"] {
        write!(w, "GET /api/fk?q={q} HTTP/1.1\r\n{host}\r\n").unwrap();
        let (head, body) = read_response(&mut r);
        assert!(head.starts_with("HTTP/1.1 200"), "{head}");
        assert!(!head.contains("Connection: close"), "{head}");
        let fk: Value = serde_json::from_slice(&body).unwrap();
        assert_eq!(
            fk["q"][5].as_f64().unwrap(),
            q.rsplit(',').next().unwrap().parse::<f64>().unwrap()
        );
    }
    write!(w, "GET /api/model HTTP/1.1\r\n{host}\r\n").unwrap();
    let (head, _) = read_response(&mut r);
    assert!(head.contains("Connection: close"), "{head}");
}

#[test]
fn limit_warnings_name_the_unit_and_the_way_back() {
    // Panda joint 4 is limited to [-3.0718, -0.0698] rad; 0 is beyond it.
    let v = Viewer::start(&["--robot", "panda"]);
    let (status, fk) = v.json("/api/fk?q=0,0,0,0,0,0,0");
    assert_eq!(status, 200, "{fk}");
    let w = fk["warnings"].to_string();
    assert!(w.contains("joint 'q4' = 0 rad (0°)"), "{w}");
    assert!(
        w.contains("[-3.0718, -0.0698] rad ([-176.0012°, -3.9992°])"),
        "{w}"
    );
    assert!(w.contains("move its slider back inside the range"), "{w}");
    let (status, fk) = v.json("/api/fk?q=0,0,0,-1,0,1,0");
    assert_eq!(status, 200, "{fk}");
    assert_eq!(fk["warnings"].as_array().map(Vec::len), Some(0), "{fk}");
}

#[test]
fn a_quaternion_is_not_limit_checked_huge_angles_stay_finite_and_a_long_path_is_not_echoed() {
    // A floating joint's qw = 2 was "2 m is outside its limits [-1, 1] m":
    // the URDF sets no limit, and `fkin pose` says nothing.
    let v = Viewer::start(&["--urdf", &data("all_joint_types.urdf")]);
    let (status, fk) = v.json("/api/fk?q=0,0,0,0,0,0,2,0,0,0,0,0,0,0,0");
    assert_eq!(status, 200, "{fk}");
    let w = fk["warnings"].to_string();
    assert!(!w.contains("outside its limits [-1, 1] m"), "{w}");
    // What `fkin pose` says of it, the API says too: its norm is not 1.
    let (_, _, pose_err) = crate::pose::fkin(&[
        "pose",
        "--urdf",
        &data("all_joint_types.urdf"),
        "--q",
        "0,0,0,0,0,0,2,0,0,0,0,0,0,0,0",
    ]);
    assert!(pose_err.contains("has norm 2"), "{pose_err}");
    assert!(w.contains("has norm 2; it is normalized"), "{w}");
    drop(v);
    // 1e308 rad has no value in degrees: not "inf°".
    let v = Viewer::start(&["--robot", "ur5"]);
    let (status, fk) = v.json("/api/fk?q=1e308,0,0,0,0,0");
    assert_eq!(status, 200, "{fk}");
    let w = fk["warnings"].to_string();
    assert!(w.contains("1.000000e308 rad") && !w.contains("inf"), "{w}");
    // A path of 100 kB is answered 404 with a short body.
    let (status, body) = v.get(&format!("/{}", "a".repeat(100_000)));
    assert_eq!(status, 404);
    assert!(body.len() < 1000, "{} bytes", body.len());
}

#[test]
fn an_mjcf_robot_starts_where_fkin_pose_puts_it() {
    // Without q, `fkin pose --mjcf` uses MuJoCo's qpos0 (the humanoid's free
    // body 1 m up, head_z at its ref): the page and the API start there.
    let humanoid = format!(
        "{}/../fkin/tests/data/mjcf/humanoid.xml",
        env!("CARGO_MANIFEST_DIR")
    );
    let v = Viewer::start(&["--mjcf", &humanoid]);
    let (status, model) = v.json("/api/model");
    assert_eq!(status, 200);
    assert_eq!(model["source"], "mjcf");
    let (status, fk) = v.json("/api/fk?frame=torso");
    assert_eq!(status, 200, "{fk}");
    let expected = pose_matrix(&[
        "pose", "--mjcf", &humanoid, "--frame", "torso", "--format", "json",
    ]);
    assert_eq!(fk["selected"]["matrix"], expected);
    assert_eq!(model["neutral"], fk["q"], "{}", model["neutral"]);
    // A parameter given twice is refused, not read as its last value.
    let (status, body) = v.get("/api/fk?frame=torso&frame=head");
    assert_eq!(status, 400, "{}", String::from_utf8_lossy(&body));
    assert!(String::from_utf8_lossy(&body).contains("given twice"));
}
