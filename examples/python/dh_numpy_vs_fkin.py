"""Forward kinematics of Craig's modified-DH Puma 560, written out in numpy,
next to the same thing with fkin — one configuration, then a batch.

    python examples/python/dh_numpy_vs_fkin.py
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

import fkin

# (alpha_{i-1}, a_{i-1}, d_i) per joint; theta_i = q_i.
PUMA560_MDH = [
    (0.0, 0.0, 0.0),
    (-math.pi / 2, 0.0, 0.0),
    (0.0, 0.4318, 0.1491),
    (-math.pi / 2, 0.0203, 0.4331),
    (math.pi / 2, 0.0, 0.0),
    (-math.pi / 2, 0.0, 0.0),
]


# --- numpy: the textbook matrix product ------------------------------------
def mdh_transform(alpha: float, a: float, d: float, theta: float) -> npt.NDArray[np.float64]:
    """T_{i-1,i} = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    ct, st = math.cos(theta), math.sin(theta)
    return np.array(
        [
            [ct, -st, 0.0, a],
            [st * ca, ct * ca, -sa, -sa * d],
            [st * sa, ct * sa, ca, ca * d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def forward_kinematics(q: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """The end pose T_0^6."""
    t = np.eye(4)
    for (alpha, a, d), theta in zip(PUMA560_MDH, np.asarray(q, dtype=float)):
        t = t @ mdh_transform(alpha, a, d, theta)
    return t


# --- fkin: the same table ----------------------------------------------------
robot = fkin.DH(PUMA560_MDH, convention="modified", name="puma560")


def main() -> None:
    q = np.array([0.1, -0.5, 0.8, 0.2, 0.4, -0.3])
    print(robot)
    print("numpy, q = 0:  ", np.round(forward_kinematics(np.zeros(6))[:3, 3], 4))
    print("fkin,  q = 0:  ", np.round(robot.fk(np.zeros(6))[:3, 3], 4))
    print("numpy, q:      ", np.round(forward_kinematics(q)[:3, 3], 6))
    print("fkin,  q:      ", np.round(robot.fk(q)[:3, 3], 6))

    # A batch: one call, (N, 6) -> (N, 4, 4), no Python loop.
    Q = robot.random(100_000, seed=0)
    T = robot.fk(Q)
    worst = max(float(np.abs(T[i] - forward_kinematics(Q[i])).max()) for i in range(0, len(Q), 1000))
    print(f"batch of {len(Q)}: {T.shape}, largest difference from numpy {worst:.1e}")
    print("rpy (rad):", np.round(fkin.rpy(T[0]), 6), " quaternion (x y z w):", np.round(fkin.quaternion(T[0]), 6))


if __name__ == "__main__":
    main()
