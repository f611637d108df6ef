//! xacro expansion in the process (no process start): the test arm of
//! `tests/data/xacro` (two files, a package lookup) and rtb-data's Panda
//! when the virtualenv of `scripts/xacro_conformance` exists.
//!
//! `cargo bench -p fkin --bench xacro`

use std::path::PathBuf;

use fkin::xacro::{expand, Options};

fn main() {
    divan::main();
}

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/xacro")
}

fn rtb_xacro() -> Option<PathBuf> {
    let home = PathBuf::from(std::env::var_os("HOME")?);
    let cache = std::env::var_os("XDG_CACHE_HOME").map_or(home.join(".cache"), PathBuf::from);
    let lib = cache.join("fkin-xacro/venv/lib");
    for py in std::fs::read_dir(lib).ok()?.flatten() {
        let d = py.path().join("site-packages/rtbdata/xacro");
        if d.is_dir() {
            return Some(d);
        }
    }
    None
}

#[divan::bench]
fn demo_arm(b: divan::Bencher) {
    let options = Options {
        package_paths: vec![data().join("share")],
        ..Options::default()
    };
    let file = data().join("demo_arm.urdf.xacro");
    b.bench(|| {
        expand(&file, [("prefix", "l_")], &options)
            .map(|s| s.len())
            .ok()
    });
}

#[divan::bench]
fn rtb_panda_arm_hand(b: divan::Bencher) {
    let Some(pkgs) = rtb_xacro() else {
        eprintln!("rtb-data not installed (run scripts/xacro_conformance): skipped");
        return;
    };
    let options = Options {
        package_paths: vec![pkgs.clone()],
        ..Options::default()
    };
    let file = pkgs.join("qut_frankie_description/robots/panda_arm_hand.urdf.xacro");
    b.bench(|| {
        expand(&file, Vec::<(String, String)>::new(), &options)
            .map(|s| s.len())
            .ok()
    });
}
