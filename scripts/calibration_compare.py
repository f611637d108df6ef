"""Kinematic calibration side by side: fkin, PyPI pybotics and robotkinecal.

The protocol: a UR5 whose every joint axis is tilted (σ 0.1°) and moved
(σ 0.5 mm), with zero offsets (σ 0.1°), base and tool offsets (σ 1 mm,
0.1°); measured with 20 µm noise per coordinate; validated on 200 fresh
poses. `fkin calibrate simulate` writes the data and the true robot; every
tool then fits the same measurements (positions of the tool origin):

- fkin: `fkin calibrate` (POE, Huber loss; its report's solve time is the
  library call, without process start or file reading);
- robotkinecal 0.1.0: `SerialRobotKineCal.solve()` (POE, Li et al. 2016),
  started from the same nominal UR5 (its URDF, `fkin convert ur5 --to urdf`);
- pybotics 3.1.2: the MDH chain of `fkin convert ur5 --to mdh` with
  pybotics' `OptimizationHandler` (all chain parameters, the tool
  position and the world frame)
  solved with `scipy.optimize.least_squares` (trust region; pybotics
  leaves the solver to the user).

Validation RMS is reported against the true robot (the model error) and
against the noisy validation measurements (which adds the noise floor,
√3 · 20 µm ≈ 0.035 mm). Run through `scripts/calibration_compare`.
"""

import json
import os
import subprocess
import sys
import tempfile
import time
import tomllib

import numpy as np

FKIN = os.environ.get("FKIN", "target/release/fkin")
POSES = [int(x) for x in os.environ.get("POSES", "15,20,30,50").split(",")]
SEEDS = [int(x) for x in os.environ.get("SEEDS", "1,2,3").split(",")]
# pybotics takes minutes per solve: by default one campaign, 15 and 30 poses.
PYBOTICS_POSES = [int(x) for x in os.environ.get("PYBOTICS_POSES", "15,30").split(",") if x]
PYBOTICS_SEEDS = SEEDS[:1]


def run(*args, fatal=True):
    r = subprocess.run([FKIN, *args], capture_output=True, text=True)
    if r.returncode != 0:
        if fatal:
            sys.exit(f"fkin {' '.join(args)}: {r.stderr}")
        raise RuntimeError(r.stderr.strip())
    return r.stdout


def read_csv(path):
    rows = [l for l in open(path) if l.strip() and not l.startswith("#")]
    head = rows[0].strip().split(",")
    data = np.array([[float(v) for v in l.split(",")] for l in rows[1:]])
    qcols = [i for i, h in enumerate(head) if h.startswith("q") and h[1:].isdigit()]
    xyz = [head.index(c) for c in ("x", "y", "z")]
    return data[:, qcols], data[:, xyz]


def exp6(w, v, th):
    """The SE(3) exponential of the screw (w, v) times th (4×4)."""
    w, v = np.asarray(w, float), np.asarray(v, float)
    K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    T = np.eye(4)
    if np.linalg.norm(w) < 1e-12:
        T[:3, 3] = v * th
        return T
    R = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K
    G = np.eye(3) * th + (1 - np.cos(th)) * K + (th - np.sin(th)) * K @ K
    T[:3, :3] = R
    T[:3, 3] = G @ v
    return T


class Poe:
    """A product of exponentials read from a fkin POE file."""

    def __init__(self, path):
        t = tomllib.load(open(path, "rb"))
        assert t["frame"] == "space" and t["angles"] == "radians"
        self.home = np.array(t["home"]["matrix"])
        self.screws = [np.array(j["screw"]) for j in t["joint"]]

    def points(self, qs):
        out = []
        for q in qs:
            T = np.eye(4)
            for s, qi in zip(self.screws, q):
                T = T @ exp6(s[:3], s[3:], qi)
            out.append((T @ self.home)[:3, 3])
        return np.array(out)


def rms(a, b):
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def fit_fkin(d, fit, val):
    out = os.path.join(d, "fkin.toml")
    rep = json.loads(
        run("calibrate", "--robot", "ur5", "--measurements", fit, "--validate", val,
            "--format", "json", "-o", out, fatal=False)
    )
    return Poe(out), rep["solve_seconds"]


def fit_robotkinecal(urdf, qs, xs):
    import warnings

    import roboticstoolbox as rtb
    from robotkinecal import SerialRobotKineCal

    # robotkinecal 0.1.0 indexes roboticstoolbox 1.4's PoERobot past its
    # joints (that robot now has base and tool links); the URDF of the
    # same UR5 (joint axes along z, as robotkinecal assumes) works.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        robot = rtb.ERobot.URDF(urdf)
    cal = SerialRobotKineCal(robot, ee_name=robot.links[-1].name)
    cal.set_observations([np.array(q) for q in qs], [np.array(x) for x in xs])
    t0 = time.perf_counter()
    cal.solve()
    dt = time.perf_counter() - t0

    class Model:
        def points(self, qs):
            return np.array([cal.forward_kinematics(len(q) + 1, q).t for q in qs])

    return Model(), dt


def fit_pybotics(mdh, qs, xs):
    import scipy.optimize
    from pybotics.optimization import OptimizationHandler, optimize_accuracy
    from pybotics.robot import Robot

    robot = Robot.from_parameters(mdh)
    robot.tool.position = mdh_tool
    handler = OptimizationHandler(
        robot=robot,
        kinematic_chain_mask=[True] * robot.kinematic_chain.num_parameters,
        tool_mask=[True, True, True, False, False, False],
        world_mask=True,
    )
    t0 = time.perf_counter()
    res = scipy.optimize.least_squares(
        fun=optimize_accuracy, x0=handler.generate_optimization_vector(),
        args=(handler, qs, xs), method="trf",
    )
    dt = time.perf_counter() - t0
    handler.apply_optimization_vector(res.x)
    r = handler.robot

    class Model:
        def points(self, qs):
            return np.array([r.fk(q)[:3, 3] for q in qs])

    return Model(), dt


def mdh_of_ur5():
    """pybotics rows (alpha, a, theta, d) from `fkin convert ur5 --to mdh`, and the tool offset."""
    t = tomllib.loads(run("convert", "ur5", "--to", "mdh", "--format", "toml"))
    rows = np.array([[j["alpha"], j["a"], j.get("theta", 0.0), j["d"]] for j in t["joint"]])
    tool = np.array(t.get("tool", {}).get("xyz", [0.0, 0.0, 0.0]))
    assert not any(t.get("tool", {}).get("rpy", [0, 0, 0])), "the MDH tool has a rotation"
    assert "base" not in t, "the MDH table has a base transform"
    return rows, tool


mdh, mdh_tool = mdh_of_ur5()
results = {}
with tempfile.TemporaryDirectory() as d:
    urdf = os.path.join(d, "ur5.urdf")
    open(urdf, "w").write(run("convert", "ur5", "--to", "urdf"))
    for seed in SEEDS:
        for n in POSES:
            fit = os.path.join(d, f"fit-{seed}-{n}.csv")
            val = os.path.join(d, f"val-{seed}-{n}.csv")
            run("calibrate", "simulate", "--robot", "ur5", "--poses", str(n), "--seed", str(seed),
                "-o", fit, "--validation", "200", "--validation-out", val)
            truth = Poe(fit[:-4] + ".truth.toml")
            qs, xs = read_csv(fit)
            vq, vx = read_csv(val)
            true_points = truth.points(vq)
            tools = [("fkin", lambda: fit_fkin(d, fit, val)),
                     ("robotkinecal", lambda: fit_robotkinecal(urdf, qs, xs))]
            if n in PYBOTICS_POSES and seed in PYBOTICS_SEEDS:
                tools.append(("pybotics", lambda: fit_pybotics(mdh, qs, xs)))
            for name, f in tools:
                try:
                    model, dt = f()
                    p = model.points(vq)
                    row = (rms(p, true_points), rms(p, vx), dt)
                except Exception as e:  # a tool that fails is reported, not hidden
                    print(f"{name}, {n} poses, seed {seed}: failed: {e}", file=sys.stderr)
                    row = (float("nan"),) * 3
                results.setdefault((name, n), []).append(row)

print(f"UR5, position-only, {len(SEEDS)} campaigns per row (seeds {SEEDS}); mm and seconds (medians)")
print(f"{'tool':14} {'poses':>5}  {'vs truth':>9}  {'vs measured':>11}  {'solve':>9}")
for (name, n), rows in sorted(results.items(), key=lambda kv: (kv[0][1], kv[0][0])):
    a = np.array(rows)
    med = np.nanmedian(a, axis=0)
    print(f"{name:14} {n:>5}  {med[0]*1e3:9.4f}  {med[1]*1e3:11.4f}  {med[2]:9.4f}")
