#!/usr/bin/env python3
"""Reference manipulability of the Puma 560 from Robotics Toolbox for Python.

Writes crates/fkin/tests/it/data/rtb_puma560_manipulability.csv: for random
configurations (fixed seed) Robotics Toolbox's standard-DH `Puma560` gives
its end position (to check that it is the same robot as fkin's
`puma560-sdh`) and Yoshikawa's measure `manipulability(q, axes=...)` for
axes "all", "trans" and "rot". The test `rtb_manipulability` in crates/fkin
compares fkin's numbers with these.

    python3 -m venv venv && venv/bin/pip install roboticstoolbox-python
    venv/bin/python scripts/rtb_manipulability.py
"""

import os

import numpy as np
import roboticstoolbox as rtb

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "crates", "fkin", "tests", "it", "data", "rtb_puma560_manipulability.csv")


def main():
    robot = rtb.models.DH.Puma560()
    rng = np.random.default_rng(560)
    rows = []
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 6)
        p = robot.fkine(q).t
        m = [robot.manipulability(q, axes=a) for a in ("all", "trans", "rot")]
        rows.append(list(q) + list(p) + m)
    # The wrist singularity q5 = 0 from the toolbox's own nominal pose.
    q = np.array(robot.qn, dtype=float)
    q[4] = 0.0
    rows.append(list(q) + list(robot.fkine(q).t) + [robot.manipulability(q, axes=a) for a in ("all", "trans", "rot")])
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        f.write("# Robotics Toolbox for Python %s, models.DH.Puma560: q1..q6 (rad), end x y z (m),\n" % rtb.__version__)
        f.write("# manipulability(q, axes=) for all, trans, rot. Written by scripts/rtb_manipulability.py.\n")
        f.write("q1,q2,q3,q4,q5,q6,x,y,z,all,trans,rot\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")
    print("wrote", OUT)


if __name__ == "__main__":
    main()
