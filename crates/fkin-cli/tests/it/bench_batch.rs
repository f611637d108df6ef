//! `fkin bench --batch`: single call and batch side by side.

use crate::pose::fkin;

#[test]
fn bench_batch_prints_single_call_and_batch_for_the_end_effector_and_every_frame() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/urdf/all_joint_types.urdf"
    );
    for args in [
        &[
            "bench", "--robot", "ur5", "--runs", "2", "--calls", "10", "--batch", "37",
        ][..],
        &[
            "bench", "--urdf", file, "--runs", "1", "--calls", "10", "--batch",
        ][..],
    ] {
        let (code, out, err) = fkin(args);
        assert_eq!(code, 0, "{err}");
        for (line, end) in [
            ("end-effector pose (", ")"),
            ("end-effector position (", ")"),
            ("every frame, poses (", ")"),
            ("same, into 32 KiB blocks", "blocks"),
            ("same, as f32 (run_f32)", ")"),
        ] {
            let row = out
                .lines()
                .find(|l| l.trim_start().starts_with(line))
                .unwrap_or_else(|| panic!("no '{line}' in\n{out}"));
            // single call, batch, speed-up, rate: all positive numbers.
            let numbers: Vec<f64> = row[row.find(end).unwrap() + end.len()..]
                .split_whitespace()
                .map(|w| w.trim_end_matches('×').parse().unwrap())
                .collect();
            assert_eq!(numbers.len(), 4, "{row}");
            // Times and rate are positive; the speed-up, printed to one
            // decimal, may round to 0.0 when a loaded machine stalls the batch run.
            assert!(numbers.iter().all(|&x| x.is_finite()), "{row}");
            assert!(
                numbers[0] > 0.0 && numbers[1] > 0.0 && numbers[3] > 0.0,
                "{row}"
            );
            assert!(numbers[2] >= 0.0, "{row}");
        }
        assert!(out.contains("configurations ("), "{out}");
        // What limits every frame: its bytes stored alone, a positive time.
        let alone = out
            .lines()
            .find(|l| l.contains("stored alone into the same block"))
            .unwrap_or_else(|| panic!("no stores-alone line in\n{out}"));
        let ns: f64 = alone
            .rsplit(": ")
            .next()
            .and_then(|t| t.trim_end_matches(" ns").parse().ok())
            .unwrap_or_else(|| panic!("{alone}"));
        assert!(ns > 0.0 && ns.is_finite(), "{alone}");
        // 10 calls a run, and one or two runs: said to be noise.
        assert!(err.contains("too short to time well"), "{err}");
        assert!(
            err.contains("cannot show how much the timings vary"),
            "{err}"
        );
    }
    // The frames are counted by kind (`pose --all` lists the links only).
    let (code, out, err) = fkin(&["bench", "--urdf", file, "--runs", "1", "--calls", "10"]);
    assert_eq!(code, 0, "{err}");
    let head = out.lines().next().unwrap();
    assert!(
        head.contains(" links, ") && head.contains("joint frames"),
        "{head}"
    );
    // Fewer configurations than lanes cannot show a batch's gain: said.
    let (code, _, err) = fkin(&[
        "bench", "--robot", "ur5", "--runs", "1", "--calls", "10", "--batch", "1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("--batch 1 is fewer configurations than"),
        "{err}"
    );
    let (code, _, err) = fkin(&["bench", "--robot", "ur5", "--batch", "--frame", "nowhere"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("nowhere"), "{err}");
}

#[test]
fn a_long_bench_says_how_long_it_will_take() {
    use std::io::BufRead;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_fkin"))
        .args([
            "bench", "--robot", "puma560", "--runs", "100000", "--calls", "100000",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = std::io::BufReader::new(stderr).read_line(&mut line);
        let _ = tx.send(line);
    });
    // The note comes after the first timed run (10⁵ calls).
    let line = rx.recv_timeout(std::time::Duration::from_secs(60));
    child.kill().unwrap();
    let _ = child.wait();
    let line = line.unwrap();
    assert!(
        line.contains("joint FK, 100000 calls a run: 100000 timed runs take about"),
        "{line}"
    );
    assert!(line.contains("hours"), "{line}");
    assert!(line.contains("fewer --runs, --calls or --batch"), "{line}");
}
