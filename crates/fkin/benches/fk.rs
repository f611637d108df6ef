//! Forward-kinematics benchmarks of the built-in DH robots.
//!
//! `cargo bench -p fkin --bench fk`: every-frame FK (`forward_kinematics_frames`),
//! joint-only FK (`forward_kinematics`), and the reference evaluator, over
//! 1024 random configurations within the limits, cycled.

use std::hint::black_box;

use fkin::{forward_kinematics, forward_kinematics_frames, random, robots, Data};

fn main() {
    divan::main();
}

const ROBOTS: &[&str] = &["puma560", "ur5", "panda"];

#[divan::bench(args = ROBOTS)]
fn all_frames(bencher: divan::Bencher, name: &str) {
    let model = robots::by_name(name).expect("built-in robot");
    let qs = random::configurations(&model, 1024, 42);
    let mut data = Data::new(&model);
    let mut i = 0usize;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        let r = forward_kinematics_frames(black_box(&model), &mut data, black_box(&qs[i]));
        black_box(&data.world_from_frame());
        r
    });
}

#[divan::bench(args = ROBOTS)]
fn joints_only(bencher: divan::Bencher, name: &str) {
    let model = robots::by_name(name).expect("built-in robot");
    let qs = random::configurations(&model, 1024, 42);
    let mut data = Data::new(&model);
    let mut i = 0usize;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        let r = forward_kinematics(black_box(&model), &mut data, black_box(&qs[i]));
        black_box(&data.world_from_joint());
        r
    });
}

#[divan::bench(args = ROBOTS)]
fn reference_evaluator(bencher: divan::Bencher, name: &str) {
    let model = robots::by_name(name).expect("built-in robot");
    let qs = random::configurations(&model, 1024, 42);
    let mut data = Data::new(&model);
    let mut i = 0usize;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        let r = fkin::model::forward_kinematics_reference(
            black_box(&model),
            &mut data,
            black_box(&qs[i]),
        );
        black_box(&data.world_from_frame());
        r
    });
}

#[divan::bench(args = ROBOTS)]
fn textbook_dh_chain(bencher: divan::Bencher, name: &str) {
    let table = robots::dh(name).expect("built-in robot");
    let model = table.to_model().expect("compiles");
    let qs = random::configurations(&model, 1024, 42);
    let mut i = 0usize;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        table.forward_kinematics(black_box(&qs[i]))
    });
}
