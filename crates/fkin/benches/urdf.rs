//! URDF reading and building, and every-link FK of URDF robots.
//!
//! `cargo bench -p fkin --bench urdf`. The real robots come from the
//! example-robot-data package installed by `scripts/conformance` (or the
//! folder named by `FKIN_ROBOTS_DIR`); without it only the generated robots
//! run.

use std::hint::black_box;
use std::path::PathBuf;

use divan::Bencher;
use fkin::urdf::{self, ModelOptions};
use fkin::{forward_kinematics_frames, Data};

fn main() {
    divan::main();
}

fn robots_dir() -> Option<PathBuf> {
    if let Some(d) = std::env::var_os("FKIN_ROBOTS_DIR") {
        return Some(PathBuf::from(d));
    }
    let home = PathBuf::from(std::env::var_os("HOME")?);
    let cache = std::env::var_os("XDG_CACHE_HOME").map_or(home.join(".cache"), PathBuf::from);
    for venv in ["fkin-conformance/venv", "fkin-oracle/venv"] {
        let Ok(dirs) = std::fs::read_dir(cache.join(venv).join("lib")) else {
            continue;
        };
        for py in dirs.flatten() {
            let d = py
                .path()
                .join("site-packages/cmeel.prefix/share/example-robot-data/robots");
            if d.is_dir() {
                return Some(d);
            }
        }
    }
    None
}

fn robot_file(name: &str) -> Option<(String, String)> {
    let rel = match name {
        "panda" => "panda_description/urdf/panda.urdf",
        "talos_reduced" => "talos_data/robots/talos_reduced.urdf",
        "talos_full_v2" => "talos_data/robots/talos_full_v2.urdf",
        "ur5" => "ur_description/urdf/ur5_robot.urdf",
        _ => return None,
    };
    let path = robots_dir()?.join(rel);
    let text = std::fs::read_to_string(&path).ok()?;
    Some((text, path.display().to_string()))
}

/// A serial chain of `n` links with continuous joints.
fn chain(n: usize) -> String {
    let mut s = String::from("<robot name=\"chain\">\n<link name=\"l0\"/>\n");
    for i in 1..n {
        s.push_str(&format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"continuous\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.01\" rpy=\"0 0.01 0\"/><axis xyz=\"0 0 1\"/></joint>\n",
            i - 1
        ));
    }
    s + "</robot>\n"
}

/// A tree of `n` links, each with up to three children.
fn tree(n: usize) -> String {
    let mut s = String::from("<robot name=\"tree\">\n<link name=\"l0\"/>\n");
    for i in 1..n {
        s.push_str(&format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0.01 0 0.01\" rpy=\"0.1 0 0.2\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            (i - 1) / 3
        ));
    }
    s + "</robot>\n"
}

const ROBOTS: &[&str] = &["ur5", "panda", "talos_reduced", "talos_full_v2"];

#[divan::bench(args = ROBOTS)]
fn parse_and_build(bencher: Bencher, name: &str) {
    let Some((text, file)) = robot_file(name) else {
        return;
    };
    bencher.bench(|| urdf::load_model(black_box(&text), &file, &ModelOptions::default()));
}

#[divan::bench(args = ROBOTS)]
fn parse_only(bencher: Bencher, name: &str) {
    let Some((text, file)) = robot_file(name) else {
        return;
    };
    bencher.bench(|| urdf::parse(black_box(&text), &file));
}

#[divan::bench(args = ROBOTS)]
fn roxmltree_only(bencher: Bencher, name: &str) {
    let Some((text, _)) = robot_file(name) else {
        return;
    };
    bencher.bench(|| roxmltree::Document::parse(black_box(&text)).map(|d| d.descendants().count()));
}

/// Every frame (each link and joint) for random q, as Pinocchio's
/// `framesForwardKinematics`; talos with a floating base, like the
/// reference figures.
#[divan::bench(args = ["ur5", "panda", "talos_reduced"])]
fn fk_every_link(bencher: Bencher, name: &str) {
    let Some((text, file)) = robot_file(name) else {
        return;
    };
    let options = if name.starts_with("talos") {
        ModelOptions::floating()
    } else {
        ModelOptions::default()
    };
    let Ok(model) = urdf::load_model(&text, &file, &options) else {
        return;
    };
    let qs = fkin::random::configurations(&model, 1024, 1);
    let mut data = Data::new(&model);
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        let r = forward_kinematics_frames(&model, &mut data, black_box(&qs[i]));
        black_box(&data.world_from_frame());
        r
    });
}

#[divan::bench(args = [1_000, 10_000, 100_000], sample_count = 10)]
fn chain_load(bencher: Bencher, n: usize) {
    let text = chain(n);
    bencher.bench(|| urdf::load_model(black_box(&text), "chain.urdf", &ModelOptions::default()));
}

#[divan::bench(args = [1_000, 10_000, 100_000], sample_count = 10)]
fn tree_load(bencher: Bencher, n: usize) {
    let text = tree(n);
    bencher.bench(|| urdf::load_model(black_box(&text), "tree.urdf", &ModelOptions::default()));
}

#[divan::bench(args = [1_000, 10_000])]
fn chain_fk(bencher: Bencher, n: usize) {
    let Ok(model) = urdf::load_model(&chain(n), "chain.urdf", &ModelOptions::default()) else {
        return;
    };
    let q = fkin::random::configurations(&model, 1, 1).remove(0);
    let mut data = Data::new(&model);
    bencher.bench_local(|| forward_kinematics_frames(&model, &mut data, black_box(&q)));
}

#[divan::bench(args = [1_000, 10_000])]
fn tree_fk(bencher: Bencher, n: usize) {
    let Ok(model) = urdf::load_model(&tree(n), "tree.urdf", &ModelOptions::default()) else {
        return;
    };
    let q = fkin::random::configurations(&model, 1, 1).remove(0);
    let mut data = Data::new(&model);
    bencher.bench_local(|| forward_kinematics_frames(&model, &mut data, black_box(&q)));
}
