//! Frame Jacobians: one `compute_frame_jacobian` (FK of the joints + the
//! Jacobian of one frame), as Pinocchio's `computeFrameJacobian` times it.
//! Run: `cargo bench -p fkin --bench jacobian`.

#![allow(clippy::unwrap_used)]

use divan::black_box;
use fkin::jacobian::{compute_frame_jacobian, Jacobian, Reference};
use fkin::{forward_kinematics, Data};

fn main() {
    divan::main();
}

const ROBOTS: &[&str] = &["ur5", "panda", "puma560"];

#[divan::bench(args = ROBOTS)]
fn fk_joints(bencher: divan::Bencher, name: &str) {
    let model = fkin::robots::by_name(name).unwrap();
    let qs = fkin::random::configurations(&model, 1024, 42);
    let mut data = Data::new(&model);
    let mut i = 0usize;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        forward_kinematics(black_box(&model), &mut data, black_box(&qs[i])).unwrap();
        black_box(&data.world_from_joint());
    });
}

fn jacobian(bencher: divan::Bencher, name: &str, reference: Reference) {
    let model = fkin::robots::by_name(name).unwrap();
    let qs = fkin::random::configurations(&model, 1024, 42);
    let mut data = Data::new(&model);
    let mut jac = Jacobian::new(&model, reference);
    let tip = model.end_effector();
    let mut i = 0usize;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        compute_frame_jacobian(
            black_box(&model),
            &mut data,
            black_box(&qs[i]),
            tip,
            &mut jac,
        )
        .unwrap();
        black_box(jac.as_slice());
    });
}

#[divan::bench(args = ROBOTS)]
fn frame_jacobian_aligned(bencher: divan::Bencher, name: &str) {
    jacobian(bencher, name, Reference::Aligned);
}

#[divan::bench(args = ROBOTS)]
fn frame_jacobian_space(bencher: divan::Bencher, name: &str) {
    jacobian(bencher, name, Reference::Space);
}

#[divan::bench(args = ROBOTS)]
fn frame_jacobian_body(bencher: divan::Bencher, name: &str) {
    jacobian(bencher, name, Reference::Body);
}

/// The Jacobian alone, after FK (what the Jacobian adds to FK).
#[divan::bench(args = ROBOTS)]
fn jacobian_after_fk(bencher: divan::Bencher, name: &str) {
    let model = fkin::robots::by_name(name).unwrap();
    let q = fkin::random::configurations(&model, 1, 42).remove(0);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let mut jac = Jacobian::new(&model, Reference::Aligned);
    let tip = model.end_effector();
    bencher.bench_local(|| {
        fkin::jacobian::frame_jacobian(black_box(&model), black_box(&data), &q, tip, &mut jac)
            .unwrap();
        black_box(jac.as_slice());
    });
}
