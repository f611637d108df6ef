#!/usr/bin/env python3
"""fkin's frame Jacobians against Pinocchio's computeFrameJacobian.

For every built-in robot and both DH conventions, the DH table that
`fkin convert ROBOT --to dh|mdh --format json` prints is built into a
Pinocchio model row by row (revolute rows as JointModelRZ, prismatic rows as
JointModelPZ, the constant parts as joint placements, base and tool as
frames), and `fkin jacobian --reference aligned|space|body --format json`
is compared with Pinocchio's LOCAL_WORLD_ALIGNED, WORLD and LOCAL Jacobians
at random configurations. Exit status 1 when any entry differs by more than
1e-9.

Usage: conformance_dh_jacobian.py [PATH_TO_FKIN]   (needs `pip install pin numpy`)
"""

import json
import subprocess
import sys

import numpy as np
import pinocchio as pin

FKIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/fkin"
ROBOTS = ["puma560", "puma560-sdh", "planar2", "stanford", "ur5", "panda"]
REFS = {
    "aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
    "space": pin.ReferenceFrame.WORLD,
    "body": pin.ReferenceFrame.LOCAL,
}


def fkin(*args):
    out = subprocess.run([FKIN, *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def se3(m):
    m = np.array(m, dtype=float)
    return pin.SE3(m[:3, :3], m[:3, 3])


def rz(t):
    return pin.SE3(pin.utils.rotate("z", t), np.zeros(3))


def rx(t):
    return pin.SE3(pin.utils.rotate("x", t), np.zeros(3))


def tz(d):
    return pin.SE3(np.eye(3), np.array([0.0, 0.0, d]))


def tx(a):
    return pin.SE3(np.eye(3), np.array([a, 0.0, 0.0]))


def build(table):
    """A Pinocchio model whose joint i moves exactly as DH row i."""
    model = pin.Model()
    parent = 0
    pending = se3(table["base"])  # constant part before the next joint's motion
    for i, r in enumerate(table["rows"]):
        prismatic = r["type"] == "prismatic"
        if table["convention"] == "standard":
            # Rz(θ + q) Tz(d) Tx(a) Rx(α), or Rz(θ) Tz(d + q) Tx(a) Rx(α)
            if prismatic:
                place = pending * rz(r["theta"]) * tz(r["d"])
                after = tx(r["a"]) * rx(r["alpha"])
            else:
                place = pending * rz(r["theta"])
                after = tz(r["d"]) * tx(r["a"]) * rx(r["alpha"])
        else:
            # Rx(α) Tx(a) Rz(θ + q) Tz(d), or Rx(α) Tx(a) Rz(θ) Tz(d + q)
            place = pending * rx(r["alpha"]) * tx(r["a"]) * rz(r["theta"])
            if prismatic:
                place = place * tz(r["d"])
                after = pin.SE3.Identity()
            else:
                after = tz(r["d"])
        joint = pin.JointModelPZ() if prismatic else pin.JointModelRZ()
        parent = model.addJoint(parent, joint, place, f"j{i + 1}")
        pending = after
    tool = pending * (se3(table["tool"]) if table["tool"] is not None else pin.SE3.Identity())
    fid = model.addFrame(pin.Frame("tip", parent, 0, tool, pin.FrameType.OP_FRAME))
    return model, fid


def main():
    rng = np.random.default_rng(7)
    worst = 0.0
    for robot in ROBOTS:
        for to in ["dh", "mdh"]:
            table = fkin("convert", robot, "--to", to, "--format", "json")
            model, fid = build(table)
            data = model.createData()
            n = model.nq
            for _ in range(10):
                q = rng.uniform(-1.5, 1.5, n)
                if robot == "stanford":
                    q[2] = rng.uniform(0.35, 1.2)  # inside the prismatic stroke
                qs = ",".join(repr(float(v)) for v in q)
                for ref, pref in REFS.items():
                    mine = np.array(fkin("jacobian", "--robot", robot, "--q", qs, "--reference", ref, "--format", "json")["matrix"])
                    theirs = pin.computeFrameJacobian(model, data, q, fid, pref)
                    err = float(np.abs(mine - theirs).max())
                    worst = max(worst, err)
                    if err > 1e-9:
                        print(f"FAIL {robot} ({to} table) {ref}: max |Δ| = {err:.3e} at q = {qs}")
            print(f"{robot:12s} {to:4s} ok so far (worst {worst:.2e})")
    print(f"worst |fkin − Pinocchio| over all Jacobian entries: {worst:.3e}")
    return 0 if worst <= 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
