//! Batched forward kinematics (`fkin::batch`) beside the single-call path.
//!
//! `cargo bench -p fkin --bench batch`: 512 random configurations within
//! the limits per iteration, into a caller-owned output block (for every
//! frame, one block of 64 configurations reused chunk by chunk); divan's
//! item rate is configurations per second on one core. `single_*` runs the
//! single-call loop over the same configurations for comparison.

use std::hint::black_box;

use divan::counter::ItemsCount;
use fkin::batch::{Batch, BatchData, Layout};
use fkin::{forward_kinematics, forward_kinematics_frames, random, robots, Data, Model};

fn main() {
    divan::main();
}

const ROBOTS: &[&str] = &["puma560", "ur5", "panda"];
const N: usize = 512;

fn setup(name: &str) -> (Model, Vec<f64>) {
    let model = robots::by_name(name).expect("built-in robot");
    let qs = random::configurations(&model, N, 42).concat();
    (model, qs)
}

fn batch(bencher: divan::Bencher, name: &str, every_frame: bool, layout: Layout) {
    let (model, qs) = setup(name);
    let b = if every_frame {
        Batch::all_frames(&model, layout)
    } else {
        Batch::new(&model, &[model.end_effector()], layout).expect("frame")
    };
    let mut work = BatchData::new(&b);
    // Every frame is written chunk by chunk into one cache-sized block (at
    // most 25 frames × 96 bytes × 64 configurations = 150 KiB here), as a
    // consumer of millions of poses would; what is timed is the evaluation,
    // not the memory bus.
    let block = if every_frame { BLOCK } else { N };
    let nq = model.nq();
    let mut out = vec![0.0; b.output_len(block)];
    bencher.counter(ItemsCount::new(N)).bench_local(|| {
        for chunk in qs.chunks(block * nq) {
            let rows = chunk.len() / nq;
            b.run(
                &mut work,
                black_box(chunk),
                black_box(&mut out[..b.output_len(rows)]),
            )
            .expect("batch");
        }
    });
}

/// Configurations per output block of the every-frame benches.
const BLOCK: usize = 64;

#[divan::bench(args = ROBOTS)]
fn end_effector_pose(bencher: divan::Bencher, name: &str) {
    batch(bencher, name, false, Layout::Pose34);
}

#[divan::bench(args = ROBOTS)]
fn end_effector_position(bencher: divan::Bencher, name: &str) {
    batch(bencher, name, false, Layout::Position);
}

#[divan::bench(args = ROBOTS)]
fn every_frame_pose(bencher: divan::Bencher, name: &str) {
    batch(bencher, name, true, Layout::Pose34);
}

#[divan::bench(args = ROBOTS)]
fn single_joints(bencher: divan::Bencher, name: &str) {
    let (model, qs) = setup(name);
    let mut data = Data::new(&model);
    let nq = model.nq();
    bencher.counter(ItemsCount::new(N)).bench_local(|| {
        for q in qs.chunks_exact(nq) {
            let _ = forward_kinematics(&model, &mut data, black_box(q));
            black_box(data.world_from_joint());
        }
    });
}

#[divan::bench(args = ROBOTS)]
fn single_every_frame(bencher: divan::Bencher, name: &str) {
    let (model, qs) = setup(name);
    let mut data = Data::new(&model);
    let nq = model.nq();
    bencher.counter(ItemsCount::new(N)).bench_local(|| {
        for q in qs.chunks_exact(nq) {
            let _ = forward_kinematics_frames(&model, &mut data, black_box(q));
            black_box(data.world_from_frame());
        }
    });
}

/// The store floor of the every-frame outputs: filling an output block of
/// this many KiB with `f64` (divan's byte rate), 32 KiB staying in the
/// first-level cache, 256 KiB in the second. No kinematics: what a frame's
/// 96 bytes per configuration cannot go below.
#[divan::bench(args = [32, 256])]
fn store_floor(bencher: divan::Bencher, kib: usize) {
    let mut out = vec![0.0f64; kib * 1024 / 8];
    let mut x = 0.0;
    bencher
        .counter(divan::counter::BytesCount::new(kib * 1024))
        .bench_local(|| {
            x += 1.0;
            // The evaluation's own stores (32 bytes each with AVX2), not
            // `fill`'s, which the generic build makes 16-byte stores.
            fkin::batch::store_only(&mut out, black_box(x));
            black_box(&mut out);
        });
}
