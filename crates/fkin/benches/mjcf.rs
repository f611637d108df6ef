//! Forward kinematics of MJCF models, single-threaded and scalar, one
//! configuration per call: every body (MuJoCo's `xpos`/`xmat`), every frame
//! (each body, site, intermediate link and fixed-body frame), the joint
//! poses alone; and reading a model.
//!
//! `cargo bench -p fkin --bench mjcf`; `scripts/mjcf_bench` runs it beside
//! MuJoCo's C `mj_kinematics` on the same files. fkin's own Panda and
//! humanoid always run; dm_control's CMU humanoid and robosuite's Panda run
//! when the wheels installed by `scripts/mjcf_conformance` are found (or
//! the site-packages folder named by `FKIN_MJCF_WHEELS`).

use std::hint::black_box;
use std::path::{Path, PathBuf};

use divan::Bencher;
use fkin::mjcf::{self, Options};
use fkin::{forward_kinematics, forward_kinematics_frames, Data};

fn main() {
    divan::main();
}

fn wheels() -> Option<PathBuf> {
    if let Some(d) = std::env::var_os("FKIN_MJCF_WHEELS") {
        return Some(PathBuf::from(d));
    }
    let home = PathBuf::from(std::env::var_os("HOME")?);
    let cache = std::env::var_os("XDG_CACHE_HOME").map_or(home.join(".cache"), PathBuf::from);
    let lib = cache.join("fkin-mjcf/venv/lib");
    std::fs::read_dir(lib)
        .ok()?
        .flatten()
        .map(|py| py.path().join("site-packages"))
        .find(|p| p.is_dir())
}

fn file(name: &str) -> Option<PathBuf> {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mjcf");
    match name {
        "panda" => Some(data.join("panda.xml")),
        "humanoid" => Some(data.join("humanoid.xml")),
        "humanoid_CMU" => Some(wheels()?.join("dm_control/suite/humanoid_CMU.xml")),
        "robosuite_panda" => Some(wheels()?.join("robosuite/models/assets/robots/panda/robot.xml")),
        _ => None,
    }
    .filter(|p| p.is_file())
}

/// `panda_dh` is fkin's built-in DH Panda (9 frames), timed beside the
/// MJCF ones so that load on the machine shows.
const MODELS: &[&str] = &[
    "panda",
    "panda_dh",
    "humanoid",
    "humanoid_CMU",
    "robosuite_panda",
];

fn setup(name: &str) -> Option<(fkin::Model, Vec<Vec<f64>>)> {
    let model = if name == "panda_dh" {
        fkin::robots::by_name("panda")?
    } else {
        mjcf::load(&file(name)?, &Options::default()).ok()?.model
    };
    let qs = fkin::random::configurations(&model, 1024, 1);
    Some((model, qs))
}

/// Every body and site (every frame of the model).
#[divan::bench(args = MODELS)]
fn every_frame(bencher: Bencher, name: &str) {
    let Some((model, qs)) = setup(name) else {
        return;
    };
    let mut data = Data::new(&model);
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        let r = forward_kinematics_frames(&model, &mut data, black_box(&qs[i]));
        black_box(data.world_from_frame());
        r
    });
}

/// Every MuJoCo body, as `mj_kinematics` gives `xpos`/`xmat`: the joint
/// poses, then each body frame from its joint (a product only for bodies
/// fixed to another, whose placement is not the identity).
#[divan::bench(args = MODELS)]
fn every_body(bencher: Bencher, name: &str) {
    let Some((model, qs)) = setup(name) else {
        return;
    };
    let bodies: Vec<(usize, Option<fkin::Transform>)> = model
        .frames()
        .iter()
        .filter(|f| f.kind == fkin::model::FrameKind::Link && !f.name.contains('/'))
        .map(|f| {
            (
                f.joint.0,
                (!f.placement.is_identity()).then_some(f.placement),
            )
        })
        .collect();
    let mut out = vec![fkin::Transform::IDENTITY; bodies.len()];
    let mut data = Data::new(&model);
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        let r = forward_kinematics(&model, &mut data, black_box(&qs[i]));
        let joints = data.world_from_joint();
        for (o, (j, p)) in out.iter_mut().zip(&bodies) {
            *o = match p {
                Some(p) => joints[*j] * *p,
                None => joints[*j],
            };
        }
        black_box(&out);
        r
    });
}

/// The joint poses alone (each moving body's frame).
#[divan::bench(args = MODELS)]
fn joints_only(bencher: Bencher, name: &str) {
    let Some((model, qs)) = setup(name) else {
        return;
    };
    let mut data = Data::new(&model);
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        let r = forward_kinematics(&model, &mut data, black_box(&qs[i]));
        black_box(data.world_from_joint());
        r
    });
}

/// Reading the file and building the model.
#[divan::bench(args = ["panda", "humanoid", "humanoid_CMU", "robosuite_panda"])]
fn load(bencher: Bencher, name: &str) {
    let Some(path) = file(name) else {
        return;
    };
    bencher.bench(|| mjcf::load(black_box(&path), &Options::default()).map(|m| m.model.nq()));
}
