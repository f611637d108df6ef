//! Workspace sampling throughput: `cargo bench -p fkin --bench workspace`.
//!
//! The target: 10⁷ samples of the Puma 560 end effector with the voxel
//! volume (1 cm voxels, no hull, no stored points) in at most 2 s on two cores.

use fkin::workspace::{analyse, WorkspaceSpec};

fn main() {
    divan::main();
}

fn spec(model: &fkin::Model, samples: u64, threads: Option<usize>) -> WorkspaceSpec {
    let mut spec = WorkspaceSpec::new(model).expect("built-in robot has ranges");
    spec.samples = samples;
    spec.voxel = 0.01;
    spec.hull = false;
    spec.keep_points = false;
    spec.threads = threads;
    spec
}

/// 10⁷ Puma 560 samples with the voxel volume, on every core.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn puma560_1e7_voxel_volume(b: divan::Bencher) {
    let model = fkin::robots::by_name("puma560").expect("built-in");
    let spec = spec(&model, 10_000_000, None);
    b.bench(|| {
        analyse(&model, &spec, &|_| {})
            .expect("valid spec")
            .voxel_volume
    });
}

/// 10⁶ Puma 560 samples on one thread (per-core throughput).
#[divan::bench(sample_count = 5, sample_size = 1)]
fn puma560_1e6_one_thread(b: divan::Bencher) {
    let model = fkin::robots::by_name("puma560").expect("built-in");
    let spec = spec(&model, 1_000_000, Some(1));
    b.bench(|| {
        analyse(&model, &spec, &|_| {})
            .expect("valid spec")
            .voxel_volume
    });
}

/// 10⁶ Puma 560 samples with stored points and the convex hull.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn puma560_1e6_with_hull(b: divan::Bencher) {
    let model = fkin::robots::by_name("puma560").expect("built-in");
    let mut spec = spec(&model, 1_000_000, None);
    spec.hull = true;
    b.bench(|| analyse(&model, &spec, &|_| {}).expect("valid spec").hull);
}
