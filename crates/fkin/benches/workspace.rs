//! Workspace pipeline throughput: `cargo bench -p fkin --bench workspace`.
//!
//! The default run (`fkin workspace --robot puma560 --samples 1e7`: default
//! voxel and the convex hull) beside the same run without the hull, so the
//! hull's share of the run reads off one table; and the per-core rate.

use fkin::workspace::{analyse, WorkspaceSpec};

fn main() {
    divan::main();
}

fn spec(model: &fkin::Model, samples: u64, hull: bool, threads: Option<usize>) -> WorkspaceSpec {
    let mut spec = WorkspaceSpec::new(model).expect("built-in robot has ranges");
    spec.samples = samples;
    spec.hull = hull;
    spec.threads = threads;
    spec
}

/// 10⁷ Puma 560 samples, default voxel and hull, on every core.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn puma560_1e7_default(b: divan::Bencher) {
    let model = fkin::robots::by_name("puma560").expect("built-in");
    let spec = spec(&model, 10_000_000, true, None);
    b.bench(|| analyse(&model, &spec, &|_| {}).expect("valid spec").hull);
}

/// The same without the hull.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn puma560_1e7_no_hull(b: divan::Bencher) {
    let model = fkin::robots::by_name("puma560").expect("built-in");
    let spec = spec(&model, 10_000_000, false, None);
    b.bench(|| {
        analyse(&model, &spec, &|_| {})
            .expect("valid spec")
            .voxel_volume
    });
}

/// 10⁶ Puma 560 samples on one thread, hull on (per-core throughput).
#[divan::bench(sample_count = 3, sample_size = 1)]
fn puma560_1e6_one_thread(b: divan::Bencher) {
    let model = fkin::robots::by_name("puma560").expect("built-in");
    let spec = spec(&model, 1_000_000, true, Some(1));
    b.bench(|| analyse(&model, &spec, &|_| {}).expect("valid spec").hull);
}
