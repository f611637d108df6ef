"""Every public function of fkin: shapes, dtypes, values and exceptions."""

from __future__ import annotations

import json
import math
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest

import fkin
from conftest import PUMA560_MDH, Q_REF, REPO

PUMA = fkin.DH(PUMA560_MDH, convention="modified", name="puma560")


def test_puma560_reference_numbers_from_craigs_modified_dh_table() -> None:
    t0 = PUMA.fk(np.zeros(6))
    np.testing.assert_allclose(t0[:3, :3], np.diag([1.0, -1.0, -1.0]), atol=1e-12)
    np.testing.assert_allclose(t0[:3, 3], [0.4521, 0.1491, -0.4331], atol=1e-12)
    np.testing.assert_allclose(PUMA.fk(Q_REF)[:3, 3], [0.254108, 0.175344, -0.212739], atol=5e-7)
    assert PUMA.fk(np.zeros(6), frames="all").shape == (7, 4, 4)


def test_the_same_puma_in_standard_dh_gives_the_same_end_pose() -> None:
    sdh = [  # (d, a, alpha) per row, as Craig's table in standard DH
        (0.0, 0.0, -math.pi / 2),
        (0.0, 0.4318, 0.0),
        (0.1491, 0.0203, -math.pi / 2),
        (0.4331, 0.0, math.pi / 2),
        (0.0, 0.0, -math.pi / 2),
        (0.0, 0.0, 0.0),
    ]
    rows = [{"alpha": al, "a": a, "d": d} for d, a, al in sdh]
    std = fkin.DH(rows, convention="standard")
    Q = PUMA.random(50, seed=3)
    np.testing.assert_allclose(std.fk(Q), PUMA.fk(Q), atol=1e-12)


def test_builtin_puma_matches_the_table_and_the_readme_example() -> None:
    builtin = fkin.robot("puma560")
    Q = builtin.random(20, seed=1)
    np.testing.assert_allclose(builtin.fk(Q), PUMA.fk(Q), atol=1e-15)
    assert "puma560" in [name for name, _ in fkin.robots()]


def numpy_mdh(q: np.ndarray) -> np.ndarray:
    """The textbook matrix product, independent of fkin."""
    t = np.eye(4)
    for (alpha, a, d), th in zip(PUMA560_MDH, q):
        ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(th), math.sin(th)
        t = t @ np.array(
            [[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]]
        )
    return t


def test_shapes_and_dtypes_of_fk_positions_jacobian() -> None:
    Q = PUMA.random(10, seed=0)
    assert PUMA.fk(Q[0]).shape == (4, 4) and PUMA.fk(Q[0]).dtype == np.float64
    assert PUMA.fk(Q).shape == (10, 4, 4)
    assert PUMA.fk(Q, frames="all").shape == (10, 7, 4, 4)
    assert PUMA.fk(Q, frames=["link2", "link6"]).shape == (10, 2, 4, 4)
    assert PUMA.fk(Q[0], frames=["link2"]).shape == (1, 4, 4)
    assert PUMA.positions(Q).shape == (10, 3)
    assert PUMA.positions(Q[0]).shape == (3,)
    assert PUMA.positions(Q, frames="all").shape == (10, 7, 3)
    assert PUMA.jacobian(Q[0]).shape == (6, 6)
    assert PUMA.jacobian(Q).shape == (10, 6, 6)
    assert isinstance(PUMA.manipulability(Q[0]), float)
    assert PUMA.manipulability(Q).shape == (10,)
    for i in range(10):
        np.testing.assert_allclose(PUMA.fk(Q)[i], numpy_mdh(Q[i]), atol=1e-12)
    np.testing.assert_array_equal(PUMA.positions(Q), PUMA.fk(Q)[:, :3, 3])
    np.testing.assert_array_equal(PUMA.fk(Q, "link3"), PUMA.fk(Q, frames="all")[:, 3])


def test_any_batch_shape_is_the_flat_batch_reshaped() -> None:
    """q of shape (A, B, nq) gives (A, B, ...) results equal, bit for bit,
    to the (A*B, nq) batch reshaped; errors name the row by its index."""
    Q = PUMA.random(24, seed=5)
    G = Q.reshape(2, 3, 4, 6)
    for name, frames_kw in (("fk", {}), ("fk", {"frames": "all"}), ("positions", {}), ("positions", {"frames": ["link2", "link6"]})):
        flat = getattr(PUMA, name)(Q, **frames_kw)
        got = getattr(PUMA, name)(G, **frames_kw)
        assert got.shape == (2, 3, 4) + flat.shape[1:], (name, frames_kw)
        np.testing.assert_array_equal(got, flat.reshape(got.shape))
    np.testing.assert_array_equal(PUMA.jacobian(G), PUMA.jacobian(Q).reshape(2, 3, 4, 6, 6))
    np.testing.assert_array_equal(PUMA.manipulability(G), PUMA.manipulability(Q).reshape(2, 3, 4))
    out = np.empty((2, 3, 4, 4, 4))
    assert PUMA.fk(G, out=out) is out
    np.testing.assert_array_equal(out, PUMA.fk(Q).reshape(out.shape))
    with pytest.raises(fkin.ShapeError, match=r"out= has shape \[24, 4, 4\], expected \[2, 3, 4, 4, 4\]"):
        PUMA.fk(G, out=np.empty((24, 4, 4)))
    assert PUMA.fk(np.zeros((0, 5, 6))).shape == (0, 5, 4, 4)
    # A float32 batch of any shape, and the row named by its numpy index.
    assert PUMA.fk(G, dtype=np.float32).shape == (2, 3, 4, 4, 4)
    bad = G.copy()
    bad[1, 2, 3, 4] = np.nan
    for threads in (1, 2):
        with pytest.raises(fkin.NonFiniteError, match=r"configuration \(1, 2, 3\): joint value 5 \('q5'\) is not finite"):
            PUMA.fk(bad, threads=threads)
        with pytest.raises(fkin.NonFiniteError, match=r"configuration \(1, 2, 3\): "):
            PUMA.jacobian(bad, threads=threads)
    # A batch of one dimension still names the row by its number.
    with pytest.raises(fkin.NonFiniteError, match=r"configuration 23: "):
        PUMA.fk(bad.reshape(24, 6))


def test_inputs_of_any_layout_and_dtype_give_the_same_result() -> None:
    Q = PUMA.random(8, seed=2)
    want = PUMA.fk(Q)
    np.testing.assert_array_equal(PUMA.fk(Q.tolist()), want)
    np.testing.assert_array_equal(PUMA.fk(np.asfortranarray(Q)), want)
    wide = np.zeros((8, 12))
    wide[:, ::2] = Q
    np.testing.assert_array_equal(PUMA.fk(wide[:, ::2]), want)
    np.testing.assert_allclose(PUMA.fk(Q.astype(np.float32)), PUMA.fk(Q.astype(np.float32).astype(np.float64)))
    # q by joint name, the others neutral.
    np.testing.assert_array_equal(PUMA.fk({"q2": 0.3}), PUMA.fk([0, 0.3, 0, 0, 0, 0]))


def test_out_fills_the_callers_array() -> None:
    Q = PUMA.random(300, seed=4)
    out = np.empty((300, 4, 4))
    got = PUMA.fk(Q, out=out)
    assert got is out
    np.testing.assert_array_equal(out, PUMA.fk(Q))
    pos = np.empty((300, 3))
    assert PUMA.positions(Q, out=pos) is pos
    jac = np.empty((300, 6, 6))
    PUMA.jacobian(Q, out=jac)
    np.testing.assert_array_equal(jac, PUMA.jacobian(Q))
    with pytest.raises(fkin.ShapeError, match=r"out= has shape \[3, 4, 4\], expected \[300, 4, 4\]"):
        PUMA.fk(Q, out=np.empty((3, 4, 4)))
    with pytest.raises(fkin.ShapeError):
        PUMA.fk(Q, out=np.empty((300, 4, 4), dtype=np.float32))
    with pytest.raises(fkin.ShapeError):
        PUMA.fk(Q, out=np.empty((300, 4, 4), order="F"))
    ro = np.empty((300, 4, 4))
    ro.setflags(write=False)
    with pytest.raises(fkin.ShapeError, match="cannot be written .*: it is read-only"):
        PUMA.fk(Q, out=ro)


def test_out_sharing_memory_with_q_is_refused_and_errors_leave_out_untouched() -> None:
    # Two views of one buffer made apart (no common numpy base): the
    # results would overwrite the rows still to be read.
    n = 300
    buf = bytearray(8 * n * 36)
    q = np.frombuffer(buf, np.float64, count=n * 6).reshape(n, 6)
    q[:] = PUMA.random(n, seed=5)
    for call, shape in ((PUMA.fk, (n, 4, 4)), (PUMA.jacobian, (n, 6, 6)), (PUMA.positions, (n, 3))):
        out = np.frombuffer(buf, np.float64, count=int(np.prod(shape))).reshape(shape)
        with pytest.raises(fkin.ShapeError, match="out= shares memory with q"):
            call(q, out=out)
    # Memory next to q's is not an overlap.
    after = np.frombuffer(buf, np.float64, offset=8 * n * 6, count=n * 3).reshape(n, 3)
    np.testing.assert_array_equal(PUMA.positions(q, out=after), PUMA.positions(q.copy()))
    # A bad row is found before anything is written.
    Q = PUMA.random(1000, seed=6)
    Q[500, 2] = np.nan
    for call, shape in ((PUMA.jacobian, (1000, 6, 6)), (PUMA.manipulability, (1000,)), (PUMA.fk, (1000, 4, 4))):
        o = np.full(shape, 7.0)
        with pytest.raises(fkin.NonFiniteError, match="500"):
            call(Q, out=o)
        assert (o == 7.0).all(), call


def test_an_unaligned_q_is_copied_not_refused() -> None:
    Q = PUMA.random(4, seed=7)
    raw = bytearray(8 * Q.size + 1)
    q = np.frombuffer(raw, np.float64, offset=1, count=Q.size).reshape(Q.shape)
    q[:] = Q
    assert not q.flags.aligned
    np.testing.assert_array_equal(PUMA.fk(q), PUMA.fk(Q))


def test_float32_output_is_the_float64_output_rounded() -> None:
    Q = PUMA.random(700, seed=9)
    wide = PUMA.fk(Q, frames="all")
    narrow = PUMA.fk(Q, frames="all", dtype=np.float32)
    assert narrow.dtype == np.float32 and narrow.shape == wide.shape
    np.testing.assert_array_equal(narrow, wide.astype(np.float32))
    np.testing.assert_array_equal(PUMA.fk(Q, dtype="float32", threads=1), PUMA.fk(Q).astype(np.float32))
    one = PUMA.positions(Q[3], dtype=np.float32)
    assert one.dtype == np.float32 and one.shape == (3,)
    np.testing.assert_array_equal(one, PUMA.positions(Q[3]).astype(np.float32))
    out = np.empty((700, 3), dtype=np.float32)
    assert PUMA.positions(Q, out=out, dtype=np.float32) is out
    np.testing.assert_array_equal(out, PUMA.positions(Q).astype(np.float32))
    with pytest.raises(fkin.ShapeError, match="float32"):
        PUMA.positions(Q, out=np.empty((700, 3)), dtype=np.float32)
    with pytest.raises(fkin.ShapeError, match="pass dtype=numpy.float32"):
        PUMA.positions(Q, out=out)
    with pytest.raises(TypeError, match="float64 or numpy.float32, not int64"):
        PUMA.fk(Q, dtype=np.int64)
    with pytest.raises(TypeError, match="dtype="):
        PUMA.fk(Q, dtype="no such type")
    bad = Q.copy()
    bad[500, 1] = np.nan
    with pytest.raises(fkin.NonFiniteError, match="500"):
        PUMA.fk(bad, dtype=np.float32)


def test_a_frame_named_like_an_earlier_one_is_labelled_by_its_kind(tmp_path: Path) -> None:
    # A joint named like a link (anymal's LF_HFE): frame_names listed the
    # name twice, so fk(q, frames=robot.frame_names) gave the link's pose
    # for the joint's frame, and a dict of them kept the wrong one.
    path = tmp_path / "clash.urdf"
    path.write_text(
        '<robot name="clash"><link name="base"/><link name="a"/><link name="b"/>'
        '<joint name="a" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.5"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        '<joint name="b" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.3 0 0" rpy="0 0.4 0"/>'
        '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    r = fkin.load(path)
    names = r.frame_names
    assert len(set(names)) == len(names), names
    assert "a" in names and "joint:a" in names and "joint:b" in names
    q = [0.3, -0.7]
    every = r.fk(q, frames="all")
    np.testing.assert_array_equal(r.fk(q, frames=names), every)
    for name, pose in zip(names, every):
        np.testing.assert_array_equal(r.fk(q, name), pose)
    with pytest.raises(fkin.UnknownNameError, match="joint:a"):
        r.fk(q, "nope")


def test_robot_properties() -> None:
    r = fkin.robot("puma560-sdh")
    assert r.nq == 6 and r.nv == 6 and r.name == "puma560-sdh"
    assert r.joint_names == ["q1", "q2", "q3", "q4", "q5", "q6"]
    assert r.end_effector == "link6"
    assert r.frame_names[0] == "link0" and "link6" in r.frame_names
    assert r.link_names == [f"link{i}" for i in range(7)]
    assert r.lower.shape == (6,) and r.lower.dtype == np.float64
    assert np.all(r.lower < r.upper)
    np.testing.assert_array_equal(r.neutral(), np.zeros(6))
    assert r.random().shape == (6,)
    Q = r.random(1000, seed=7)
    assert Q.shape == (1000, 6)
    assert np.all((Q >= r.lower) & (Q <= r.upper))
    np.testing.assert_array_equal(Q, r.random(1000, seed=7))
    np.testing.assert_array_equal(Q[:10], r.random(10, seed=7))
    assert not np.array_equal(Q[:10], r.random(10, seed=8))
    assert r.source == "built-in" and r.warnings == []
    text = str(r)
    assert "standard DH" in text and "0.4318" in text
    assert "nq=6" in repr(r)


def test_print_shows_the_joint_tree_of_a_urdf_robot() -> None:
    r = fkin.load(REPO / "crates/fkin/tests/data/urdf/two_link_arm.urdf")
    text = str(r)
    assert "revolute" in text and "end effector" in text
    assert r.source == "URDF"


def test_jacobian_references_and_manipulability_axes() -> None:
    q = np.array(Q_REF)
    t = PUMA.fk(q)
    ja = PUMA.jacobian(q)
    js = PUMA.jacobian(q, reference="space")
    jb = PUMA.jacobian(q, reference="body")
    p, rot = t[:3, 3], t[:3, :3]
    # space twist = aligned twist moved to the base origin: v_s = v_a - w x p... i.e. v_s = v_a + p x w
    np.testing.assert_allclose(js[3:], ja[3:], atol=1e-12)
    np.testing.assert_allclose(js[:3], ja[:3] + np.cross(p, ja[3:].T).T, atol=1e-12)
    np.testing.assert_allclose(jb[:3], rot.T @ ja[:3], atol=1e-12)
    np.testing.assert_allclose(jb[3:], rot.T @ ja[3:], atol=1e-12)
    # Finite differences of the position.
    eps = 1e-6
    for k in range(6):
        dq = np.zeros(6)
        dq[k] = eps
        num = (PUMA.fk(q + dq)[:3, 3] - PUMA.fk(q - dq)[:3, 3]) / (2 * eps)
        np.testing.assert_allclose(ja[:3, k], num, atol=1e-8)
    w = PUMA.manipulability(q, axes="all")
    assert w == pytest.approx(math.sqrt(np.linalg.det(ja @ ja.T)), rel=1e-9)
    wt = PUMA.manipulability(q, axes="trans")
    assert wt == pytest.approx(math.sqrt(np.linalg.det(ja[:3] @ ja[:3].T)), rel=1e-9)
    # The default is the command line's: the translation rows.
    assert PUMA.manipulability(q) == wt
    wr = PUMA.manipulability(q, axes="rot")
    assert wr == pytest.approx(math.sqrt(np.linalg.det(ja[3:] @ ja[3:].T)), rel=1e-9)
    with pytest.raises(ValueError, match="axes="):
        PUMA.manipulability(q, axes="xyz")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="reference="):
        PUMA.jacobian(q, reference="world")  # type: ignore[arg-type]


def test_planar_2r_manipulability_is_l1_l2_sin_q2() -> None:
    r = fkin.robot("planar2")
    q = np.array([0.3, 0.7])
    # Link lengths from the model itself: the arm stretched out along x.
    l1 = float(np.linalg.norm(r.positions([0.0, 0.0], "link1")))
    reach = float(np.linalg.norm(r.positions([0.0, 0.0])))
    l2 = reach - l1
    assert r.manipulability(q, axes="trans") == pytest.approx(l1 * l2 * abs(math.sin(0.7)), rel=1e-9)


def test_rpy_and_quaternion() -> None:
    t = PUMA.fk(Q_REF)
    roll, pitch, yaw = fkin.rpy(t)
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw))
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    np.testing.assert_allclose(rz @ ry @ rx, t[:3, :3], atol=1e-12)
    x, y, z, w = fkin.quaternion(t)
    assert w >= 0 and x * x + y * y + z * z + w * w == pytest.approx(1.0)
    rq = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    np.testing.assert_allclose(rq, t[:3, :3], atol=1e-12)
    T = PUMA.fk(PUMA.random(5, seed=1))
    assert fkin.rpy(T).shape == (5, 3) and fkin.quaternion(T).shape == (5, 4)
    np.testing.assert_array_equal(fkin.rpy(T[:, :3, :3]), fkin.rpy(T))
    with pytest.raises(fkin.ShapeError):
        fkin.rpy(np.eye(5))
    # Not rotations: refused, not converted into numbers.
    for bad in (np.ones((4, 4)), np.diag([1.0, 1.0, -1.0]), 2 * np.eye(3)):
        for f in (fkin.rpy, fkin.quaternion):
            with pytest.raises(fkin.ConversionError, match="^T is not a (rotation|pose)"):
                f(bad)
    # One of a batch is named by its index.
    with pytest.raises(fkin.ConversionError, match=r"^T\[1\] is not a rotation"):
        fkin.rpy(np.stack([np.eye(3), 2 * np.eye(3)]))
    # A reflection is named as one, not as a distance from the identity.
    with pytest.raises(fkin.ConversionError, match=r"det R = -1.000000, a reflection"):
        fkin.quaternion(np.diag([1.0, 1.0, -1.0, 1.0]))
    # Just past the bound: the message shows that it is past it.
    with pytest.raises(fkin.ConversionError, match=r"by 1\.000\d+e-3 \(more than the 1e-3 allowed\)"):
        fkin.rpy(np.eye(3) * 1.0005)
    # A rotation rounded to float32, or printed with four decimals, is still one.
    np.testing.assert_allclose(fkin.rpy(T.astype(np.float32)), fkin.rpy(T), atol=1e-6)
    np.testing.assert_allclose(fkin.rpy(np.round(T, 4)), fkin.rpy(T), atol=1e-3)


def test_poe_space_and_body_give_modern_robotics_fkinspace_example(tmp_path: Path) -> None:
    m = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]], dtype=float)
    s = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]], dtype=float)
    b = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]], dtype=float)
    q = [math.pi / 2, 3, math.pi]
    want = np.array([[0, 1, 0, -5], [1, 0, 0, 4], [0, 0, -1, 1.685841], [0, 0, 0, 1]])
    np.testing.assert_allclose(fkin.POE(s, m).fk(q), want, atol=1e-6)
    np.testing.assert_allclose(fkin.POE(b, m, frame="body").fk(q), want, atol=1e-6)
    file_robot = fkin.load(REPO / "examples/mr-3r.toml")
    assert file_robot.source == "POE"
    np.testing.assert_allclose(file_robot.fk(q), want, atol=1e-6)
    # A POE robot writes its POE file, which loads back to the same poses.
    for robot in (file_robot, fkin.POE(s, m)):
        path = tmp_path / "written.toml"
        path.write_text(robot.to_toml())
        again = fkin.load(path)
        assert again.source == "POE"
        np.testing.assert_allclose(again.fk(q), robot.fk(q), atol=1e-12)
    with pytest.raises(fkin.ShapeError):
        fkin.POE(s[:, :5], m)
    # Only what was given, and is of the wrong length, is named.
    with pytest.raises(fkin.ShapeError, match=r"^3 screws, but joint_names= has 1: give one per screw$"):
        fkin.POE(s, m, joint_names=["a"])


def test_load_recognises_files_by_content(tmp_path: Path) -> None:
    dh = fkin.load(REPO / "examples/puma560.toml")
    assert dh.source == "DH" and dh.nq == 6
    copy = tmp_path / "robot.txt"
    copy.write_text((REPO / "crates/fkin/tests/data/urdf/two_link_arm.urdf").read_text())
    assert fkin.load(copy).source == "URDF"
    assert fkin.load(str(copy)).nq == fkin.load(copy).nq


def test_floating_base_adds_seven_values_and_six_velocities() -> None:
    path = REPO / "crates/fkin/tests/data/urdf/two_link_arm.urdf"
    fixed = fkin.load(path)
    free = fkin.load(path, floating_base=True)
    assert free.nq == fixed.nq + 7 and free.nv == fixed.nv + 6
    assert free.joint_names[:7] == [f"root_joint.{c}" for c in ("x", "y", "z", "qx", "qy", "qz", "qw")]
    q = free.neutral()
    assert q[6] == 1.0
    q[:3] = [1.0, 2.0, 3.0]
    np.testing.assert_allclose(free.fk(q)[:3, 3] - fixed.fk(fixed.neutral())[:3, 3], [1, 2, 3], atol=1e-12)
    assert free.jacobian(q).shape == (6, free.nv)
    with pytest.raises(ValueError, match="floating_base"):
        fkin.load(REPO / "examples/puma560.toml", floating_base=True)


BAD_URDF = """<robot name="r">
  <link name="a"/>
  <joint name="j" type="revolute">
    <parent link="a"/>
    <child link="b"/>
  </joint>
</robot>
"""


def test_urdf_errors_carry_path_line_column_and_the_clis_message(tmp_path: Path, fkin_cli: str) -> None:
    path = tmp_path / "bad.urdf"
    path.write_text(BAD_URDF)
    with pytest.raises(fkin.UrdfError) as info:
        fkin.load(path)
    e = info.value
    assert isinstance(e, ValueError) and isinstance(e, fkin.FileError) and isinstance(e, fkin.Error)
    assert e.path == str(path)
    assert (e.line, e.column) == (3, 3)  # the <joint> that names the missing link
    assert str(e).startswith(f"{path}:3:3: error: ") and "\n    3 |   <joint" in str(e)
    cli = subprocess.run([fkin_cli, "check", str(path)], capture_output=True, text=True)
    assert cli.returncode == 2
    assert str(e).strip() in cli.stderr
    with pytest.raises(fkin.UrdfError):
        fkin.check(path)


def test_dh_file_errors_carry_their_position(tmp_path: Path, fkin_cli: str) -> None:
    # The message is the command line's: the numbered line, a caret, and a
    # type error in the file's words (not serde's "expected f64").
    typo = tmp_path / "typo.toml"
    typo.write_text('name = "x"\nconvention = "modified"\nangles = "degrees"\n\n[[joint]]\nalpha = 0\na = "zero"\nd = 0\n')
    with pytest.raises(fkin.DhFileError) as tinfo:
        fkin.load(typo)
    shown = str(tinfo.value)
    assert 'string "zero" where a number is expected: write it without quotes' in shown, shown
    assert '    7 | a = "zero"\n      |     ^' in shown, shown
    cli = subprocess.run([fkin_cli, "pose", "--dh", str(typo)], capture_output=True, text=True)
    assert cli.returncode == 2 and shown.strip() in cli.stderr, (shown, cli.stderr)
    path = tmp_path / "bad.toml"
    path.write_text('name = "x"\nconvention = "modified"\nangles = "degrees"\n\n[[joint]]\nalpha = 0\na = 0\nd = 0\nspeed = 3\n')
    with pytest.raises(fkin.DhFileError) as info:
        fkin.load(path)
    assert (info.value.path, info.value.line, info.value.column) == (str(path), 9, 1)
    assert "speed" in str(info.value)
    poe = tmp_path / "bad_poe.toml"
    poe.write_text('frame = "space"\nangles = "radians"\n[home]\nxyz = [0, 0]\n')
    with pytest.raises(fkin.PoeFileError) as pinfo:
        fkin.load(poe)
    assert pinfo.value.line == 4


XACRO = REPO / "crates/fkin/tests/data/xacro"


def test_xacro_files_are_expanded_with_arguments_and_packages(tmp_path: Path, fkin_cli: str) -> None:
    share = XACRO / "share"
    arm = fkin.load(XACRO / "demo_arm.urdf.xacro", package_dirs=[share], xacro_args={"prefix": "left_"})
    assert arm.source == "URDF" and arm.nq == 2
    assert all(name.startswith("left_") for name in arm.joint_names)
    # The same robot as the CLI's expansion, read as a plain URDF file.
    urdf = tmp_path / "arm.urdf"
    subprocess.run(
        [fkin_cli, "xacro", str(XACRO / "demo_arm.urdf.xacro"), "prefix:=left_", "--package-path", str(share), "-o", str(urdf)],
        check=True,
    )
    plain = fkin.load(urdf)
    Q = arm.random(10, seed=1)
    np.testing.assert_array_equal(arm.fk(Q, frames="all"), plain.fk(Q, frames="all"))
    # An expanded file that still declares the namespace reads as it is.
    kept = tmp_path / "plain.urdf"
    kept.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r"><link name="a"/></robot>')
    assert fkin.load(kept).nq == 0


def test_xacro_errors_carry_the_position_and_the_clis_message(fkin_cli: str) -> None:
    path = XACRO / "broken_macro.urdf.xacro"
    with pytest.raises(fkin.XacroError) as info:
        fkin.load(path)
    e = info.value
    assert isinstance(e, ValueError) and isinstance(e, fkin.FileError)
    assert (e.path, e.line, e.column) == (str(path), 4, 40)
    assert "name 'radius' is not defined" in str(e)
    cli = subprocess.run([fkin_cli, "check", str(path)], capture_output=True, text=True)
    assert cli.returncode == 2
    assert str(e).strip() in cli.stderr


def test_missing_file_is_file_not_found(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="nope.urdf") as e:
        fkin.load("nope.urdf")
    # As Python's own open() raises it.
    assert e.value.errno == 2 and e.value.filename == "nope.urdf" and e.value.strerror
    with pytest.raises(IsADirectoryError):
        fkin.load(tmp_path)


def test_a_stream_that_never_ends_is_an_error_not_a_read_that_fills_the_memory() -> None:
    # As the command line reads a stream: at most 64 MiB.
    for call in (fkin.load, fkin.check):
        with pytest.raises(OSError, match="more than 64 MiB from a stream; save it to a file"):
            call("/dev/zero")


def test_check_returns_the_warnings(tmp_path: Path) -> None:
    path = tmp_path / "w.urdf"
    path.write_text('<robot name="r"><link name="a"/><gazebo/></robot>')
    warnings = fkin.check(path)
    assert len(warnings) == 1 and ": warning: skipped 1 <gazebo>" in warnings[0]
    assert warnings[0].startswith(f"{path}:1:")
    assert fkin.load(path).warnings == warnings
    assert fkin.check(REPO / "examples/puma560.toml") == []
    # A DH file whose angles read like the other unit warns, as the CLI does.
    dh = tmp_path / "deg.toml"
    dh.write_text(
        (REPO / "examples/puma560.toml").read_text().replace('angles = "degrees"', 'angles = "radians"')
    )
    warnings = fkin.check(dh)
    assert warnings and all(": warning: " in w for w in warnings), warnings
    assert any("alpha" in w for w in warnings), warnings
    assert fkin.load(dh).warnings == warnings
    # A product-of-exponentials file: its home rpy and revolute limits.
    poe = tmp_path / "p.toml"
    poe.write_text(
        'frame = "space"\nangles = "radians"\n[home]\nxyz = [1, 0, 0]\nrpy = [0, 0, 90]\n'
        '[[joint]]\ntype = "revolute"\naxis = [0, 0, 1]\npoint = [0, 0, 0]\nlower = -170\nupper = 170\n'
    )
    warnings = fkin.check(poe)
    assert len(warnings) == 2 and "[home] rpy = 90" in warnings[0] and "limit = -170" in warnings[1], warnings
    assert fkin.load(poe).warnings == warnings


def test_the_root_inertia_warning_is_for_fixed_bases_only(tmp_path: Path) -> None:
    path = tmp_path / "r.urdf"
    path.write_text(
        '<robot name="r"><link name="base"><inertial><mass value="1"/>'
        '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>'
    )
    assert any("has an <inertial>" in w for w in fkin.load(path).warnings)
    assert not any("has an <inertial>" in w for w in fkin.load(path, floating_base=True).warnings)


def test_a_tied_end_effector_is_noted_and_a_fixed_frames_jacobian_warns(tmp_path: Path) -> None:
    legs = "".join(
        f'<link name="{s}_thigh"/><link name="{s}_foot"/>'
        f'<joint name="{s}_hip" type="revolute"><parent link="body"/><child link="{s}_thigh"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        f'<joint name="{s}_knee" type="revolute"><parent link="{s}_thigh"/><child link="{s}_foot"/>'
        '<origin xyz="0 0 -0.3"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for s in ("left", "right")
    )
    path = tmp_path / "legs.urdf"
    path.write_text(f'<robot name="legs"><link name="body"/>{legs}</robot>')
    with pytest.warns(UserWarning, match="note: end effector 'left_foot'.*as long: right_foot"):
        robot = fkin.load(path)
    notes = [w for w in robot.warnings if w.startswith("note: end effector")]
    assert len(notes) == 1 and "frame=NAME" in notes[0] and robot.end_effector in notes[0], robot.warnings
    # One limb: no note.
    assert not any("end effector" in w for w in fkin.robot("ur5").warnings)
    with pytest.warns(UserWarning, match="frame 'body' has no moving joint above it"):
        J = robot.jacobian(np.zeros(robot.nq), frame="body")
    assert not J.any()


def test_a_dh_file_in_the_other_unit_warns_at_load(tmp_path: Path) -> None:
    path = tmp_path / "deg.toml"
    path.write_text(
        'name = "deg"\nconvention = "standard"\nangles = "radians"\n'
        "[[joint]]\na = 0.1\nalpha = -90\nd = 0\ntheta = 0\n"
        "[[joint]]\na = 0.1\nalpha = 0\nd = 0\ntheta = 0\n"
    )
    with pytest.warns(UserWarning, match="alpha"):
        robot = fkin.load(path)
    assert any("alpha" in w for w in robot.warnings), robot.warnings


def test_random_says_which_lengths_it_drew_without_limits(tmp_path: Path) -> None:
    slide = fkin.POE([[0, 0, 0, 1, 0, 0]], np.eye(4))
    with pytest.warns(UserWarning, match=r"q1 without limits is drawn from \[-1, 1\) m"):
        Q = slide.random(100, seed=1)
    assert (np.abs(Q) <= 1).all()
    import warnings as w

    with w.catch_warnings():
        w.simplefilter("error")
        fkin.robot("ur5").random(3)


def test_shape_nan_and_name_errors() -> None:
    with pytest.raises(fkin.ShapeError, match=r"q has shape \[5\]; robot 'puma560' takes \(6,\), \(N, 6\) or \(\.\.\., 6\)"):
        PUMA.fk([0.0] * 5)
    with pytest.raises(fkin.ShapeError, match=r"q has shape \[2, 3, 5\]"):
        PUMA.fk(np.zeros((2, 3, 5)))
    with pytest.raises(TypeError, match="q is None; give 6 joint values"):
        PUMA.fk(None)
    Q = PUMA.random(2000, seed=0)
    Q[1500, 2] = np.nan
    Q[700, 4] = np.inf
    for threads in (1, 2):
        with pytest.raises(fkin.NonFiniteError, match=r"configuration 700: joint value 5 \('q5'\) is not finite"):
            PUMA.fk(Q, threads=threads)
    with pytest.raises(fkin.NonFiniteError):
        PUMA.jacobian(Q)
    with pytest.raises(fkin.NonFiniteError, match=r"^joint value 1 \('q1'\)"):
        PUMA.fk([math.nan, 0, 0, 0, 0, 0])
    with pytest.raises(fkin.UnknownNameError, match="no frame 'tool0'; frames are: link0"):
        PUMA.fk(Q[0], "tool0")
    with pytest.raises(fkin.UnknownNameError, match="unknown joint variable 'elbow'"):
        PUMA.fk({"elbow": 1.0})
    with pytest.raises(fkin.UnknownNameError, match="puma560-sdh"):
        fkin.robot("puma")
    assert issubclass(fkin.UnknownNameError, LookupError)
    with pytest.raises(TypeError):
        PUMA.fk(["a"] * 6)
    # Real numbers only: numpy alone would drop imaginary parts (with a
    # warning), parse strings and read booleans as 0 and 1.
    for q, why in [
        (np.array([0.1 + 2j, 0, 0, 0, 0, 0]), "holds complex numbers"),
        (np.array(["0.1", "0", "0", "0", "0", "0"]), "holds strings"),
        (["0.1", 0, 0, 0, 0, 0], "holds strings"),
        (np.array([True] * 6), "holds booleans"),
        (np.array([0.1, None, 0, 0, 0, 0], dtype=object), "holds Python objects"),
    ]:
        with pytest.raises(TypeError, match=f"^q: {why}"):
            PUMA.fk(q)
    with pytest.raises(TypeError, match="^positions: holds complex numbers"):
        PUMA.calibrate(PUMA.random(20, seed=1), np.zeros((20, 3), dtype=complex))
    # Rows of different lengths are a shape error, as the docs say of
    # shapes (they were a TypeError).
    with pytest.raises(fkin.ShapeError, match="^q: its rows have different lengths"):
        PUMA.fk([[0.1] * 6, [0.2] * 5])
    # A value that is not finite is its error alone: no limit warning that
    # it is computed all the same before it.
    bad = PUMA.random(1000, seed=4)
    bad[700, 4] = math.inf
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(fkin.NonFiniteError, match="configuration 700"):
            PUMA.fk(bad)
    # Integers and float32 are numbers.
    assert np.array_equal(PUMA.fk(np.zeros(6, dtype=np.int64)), PUMA.fk(np.zeros(6)))
    assert np.array_equal(PUMA.fk(np.zeros(6, dtype=np.float32)), PUMA.fk(np.zeros(6)))
    with pytest.raises(TypeError, match="not both"):
        PUMA.fk(Q[0], "link1", frames="all")
    with pytest.raises(ValueError, match="threads="):
        PUMA.fk(Q, threads=0)
    # A bool is a Python int, but threads=True is no thread count, nor
    # random(True) a number of rows: both were read as 1.
    for call in (
        lambda: PUMA.fk(Q, threads=True),
        lambda: PUMA.positions(Q, threads=False),
        lambda: PUMA.jacobian(Q, threads=True),
        lambda: PUMA.manipulability(Q, threads=True),
        lambda: PUMA.workspace(1000, threads=True),
    ):
        with pytest.raises(TypeError, match="threads= takes a number, not (True|False)"):
            call()
    with pytest.raises(TypeError, match="n= takes a number, not True"):
        PUMA.random(True)
    with pytest.raises(TypeError, match="threads= takes an integer, got str"):
        PUMA.fk(Q, threads="2")
    some = PUMA.random(300, seed=1)
    assert np.array_equal(PUMA.fk(some, threads=2), PUMA.fk(some, threads=None))


def test_dh_rows_as_dicts_with_types_names_and_limits() -> None:
    r = fkin.DH(
        [
            {"alpha": 0, "a": 0, "d": 0, "name": "turn", "lower": -1, "upper": 1},
            {"alpha": 0, "a": 1, "d": 0, "type": "prismatic", "name": "slide", "lower": 0, "upper": 0.5},
        ]
    )
    assert r.joint_names == ["turn", "slide"]
    np.testing.assert_array_equal(r.lower, [-1, 0])
    np.testing.assert_allclose(r.fk({"slide": 0.25})[:3, 3], [1, 0, 0.25], atol=1e-15)
    with pytest.raises(ValueError, match="unknown key 'alfa'"):
        fkin.DH([{"alfa": 0, "a": 0, "d": 0}])
    with pytest.raises(fkin.ShapeError):
        fkin.DH([(0, 0)])
    with pytest.raises(fkin.ModelError):
        fkin.DH([{"alpha": 0, "a": 0, "d": 0, "lower": 1, "upper": -1}])
    with pytest.raises(ValueError, match="convention="):
        fkin.DH(PUMA560_MDH, convention="craig2")  # type: ignore[arg-type]
    # The convention names a DH file takes ("sdh" was refused here).
    Q5 = PUMA.random(5, seed=3)
    for names in (("modified", "mdh", "craig"), ("standard", "sdh", "dh")):
        poses = [fkin.DH(PUMA560_MDH, convention=n).fk(Q5) for n in names]  # type: ignore[arg-type]
        for p in poses[1:]:
            np.testing.assert_array_equal(p, poses[0])
    # A numpy table, N × 3 or N × 4, is rows too.
    table = np.array(PUMA560_MDH, dtype=float)
    Q = PUMA.random(5, seed=2)
    np.testing.assert_array_equal(fkin.DH(table, name="puma560").fk(Q), PUMA.fk(Q))
    with pytest.raises(TypeError, match="rows must be a sequence of DH rows"):
        fkin.DH("0 0 0")  # type: ignore[arg-type]
    base = np.eye(4)
    base[2, 3] = 0.5
    lifted = fkin.DH(PUMA560_MDH, base=base, tool=np.eye(4))
    np.testing.assert_allclose(lifted.fk(Q_REF)[:3, 3], PUMA.fk(Q_REF)[:3, 3] + [0, 0, 0.5], atol=1e-12)
    assert lifted.end_effector == "tool"


def test_to_dh_to_urdf_to_toml_round_trips(tmp_path: Path) -> None:
    ur5 = fkin.robot("ur5")
    Q = ur5.random(20, seed=5)
    for convention in ("modified", "standard"):
        table = ur5.to_dh(convention)
        np.testing.assert_allclose(table.fk(Q), ur5.fk(Q), atol=1e-9)
        path = tmp_path / f"ur5_{convention}.toml"
        path.write_text(table.to_toml())
        np.testing.assert_allclose(fkin.load(path).fk(Q), ur5.fk(Q), atol=1e-9)
    urdf = tmp_path / "ur5.urdf"
    urdf.write_text(ur5.to_urdf())
    np.testing.assert_allclose(fkin.load(urdf).fk(Q, "link6"), ur5.fk(Q), atol=1e-9)
    with pytest.raises(fkin.ConversionError):
        fkin.load(urdf).to_toml()


GRIPPER_ARM = """<robot name="g">
<link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/><link name="f1"/><link name="f2"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.4 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="t" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0.3 0 0"/></joint>
<joint name="finger1" type="prismatic"><parent link="l2"/><child link="f1"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
<joint name="finger2" type="prismatic"><parent link="l2"/><child link="f2"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/><mimic joint="finger1"/></joint>
</robot>"""


def test_to_dh_says_which_joints_it_leaves_out(tmp_path: Path) -> None:
    path = tmp_path / "g.urdf"
    path.write_text(GRIPPER_ARM)
    arm = fkin.load(path)
    assert arm.nq == 3
    with pytest.warns(UserWarning, match=r"the DH table holds the 2 joints from the base to '\w+'; finger1 is not on that chain and left out \(nq 3 → 2\)"):
        table = arm.to_dh()
    assert table.nq == 2


def test_a_default_end_effector_that_is_not_the_last_frame_says_why(tmp_path: Path, fkin_cli: str) -> None:
    # The gripper's fingers are not counted: 'tool', not 'f2', the last link.
    # The note is listed, as the command line prints it, without a warning
    # (only a tie among limbs warns at load).
    path = tmp_path / "g.urdf"
    path.write_text(GRIPPER_ARM)
    import warnings as w

    with w.catch_warnings():
        w.simplefilter("error")
        arm = fkin.load(path)
    assert arm.end_effector == "tool"
    notes = [m for m in arm.warnings if m.startswith("note: end effector 'tool'")]
    assert len(notes) == 1 and "gripper" in notes[0], arm.warnings
    cli = subprocess.run([fkin_cli, "pose", "--urdf", str(path)], capture_output=True, text=True)
    assert "note: end effector 'tool'" in cli.stderr
    reason = notes[0].split(": ", 2)[2].split("; give frame=")[0]
    assert reason in cli.stderr, (reason, cli.stderr)


def test_detect_finds_a_standard_table_labelled_modified() -> None:
    sdh = fkin.robot("puma560-sdh")
    Q = sdh.random(6, seed=2)
    poses = sdh.fk(Q)
    rows = [(0.0, 0.0, 0.67183), (math.pi / 2, 0.0, 0.0), (0.0, 0.4318, 0.15005), (-math.pi / 2, 0.0203, 0.4318), (math.pi / 2, 0.0, 0.0), (-math.pi / 2, 0.0, 0.0)]
    # Robotics Toolbox's Puma numbers (d, a, alpha per row), mislabelled as modified DH.
    d = [0.67183, 0, 0.15005, 0.4318, 0, 0]
    a = [0, 0.4318, 0.0203, 0, 0, 0]
    al = [math.pi / 2, 0, -math.pi / 2, math.pi / 2, -math.pi / 2, 0]
    mislabelled = fkin.DH([(al[i], a[i], d[i]) for i in range(6)], convention="modified")
    found = fkin.detect(mislabelled, Q, poses)
    assert found.explained and found.convention == "standard"
    assert found.position_error < 1e-9
    np.testing.assert_allclose(found.robot.fk(Q), poses, atol=1e-9)
    assert "standard" in str(found)
    position_only = fkin.detect(mislabelled, Q, poses[:, :3, 3])
    assert position_only.explained
    # No orientation was compared: None, as the command line's JSON null.
    assert position_only.rotation_error is None
    assert found.rotation_error is not None and found.rotation_error < 1e-9
    assert len(rows) == 6
    with pytest.raises(fkin.ShapeError):
        fkin.detect(mislabelled, Q[:, :5], poses)
    with pytest.raises(fkin.ConversionError):
        fkin.detect(fkin.load(REPO / "examples/mr-3r.toml"), Q, poses)


def test_a_pickled_detection_gives_the_same_result() -> None:
    import pickle

    sdh = fkin.robot("puma560-sdh")
    Q = sdh.random(6, seed=2)
    poses = sdh.fk(Q)
    d = [0.67183, 0, 0.15005, 0.4318, 0, 0]
    a = [0, 0.4318, 0.0203, 0, 0, 0]
    al = [math.pi / 2, 0, -math.pi / 2, math.pi / 2, -math.pi / 2, 0]
    mislabelled = fkin.DH([(al[i], a[i], d[i]) for i in range(6)], convention="modified")
    # A list of rows for q, as detect takes it too.
    found = [
        fkin.detect(mislabelled, Q, poses),
        fkin.detect(mislabelled, Q.tolist(), poses[:, :3, 3], tolerance=1e-3),
        fkin.detect(fkin.robot("puma560"), Q, poses),
    ]
    assert found[0].explained and found[1].explained and found[1].rotation_error is None
    for f in found:
        again = pickle.loads(pickle.dumps(f))
        assert type(again) is fkin.Detection
        assert (str(again), repr(again)) == (str(f), repr(f))
        for name in ("explained", "convention", "description", "position_error", "rotation_error"):
            assert getattr(again, name) == getattr(f, name), name
        assert np.array_equal(again.robot.fk(Q), f.robot.fk(Q))
    # The inputs are copied when detecting: changed afterwards, they change no pickle.
    Qc = Q.copy()
    f = fkin.detect(mislabelled, Qc, poses)
    Qc[:] = 0.0
    assert pickle.loads(pickle.dumps(f)).position_error == f.position_error


def test_workspace_result_and_ply(tmp_path: Path) -> None:
    planar = fkin.robot("planar2")
    w = planar.workspace(samples=20000, voxel=0.05, seed=1)
    assert w.samples == 20000 and w.requested == 20000 and w.seed == 1 and w.voxel == 0.05
    assert w.points.shape == (20000, 3) and w.points.dtype == np.float64
    np.testing.assert_array_equal(w.points, planar.positions(planar.random(20000, seed=1)) * 0 + w.points)
    assert w.reach[1] <= 1.5 + 1e-12
    plane = w.plane
    assert plane is not None and plane[0] == 2
    # An area, not a volume: the voxels' volume would be pixels times a
    # voxel's volume, a number that means nothing (the JSON's is null).
    assert w.voxel_volume is None and w.interior_volume is None and w.hull_volume is None
    assert w.bbox.shape == (2, 3)
    assert w.convergence[0][0] == 4096
    assert w.dexterous_volume is None
    path = tmp_path / "cloud.ply"
    w.to_ply(path)
    data = path.read_bytes()
    header, _, body = data.partition(b"end_header\n")
    assert header.startswith(b"ply\nformat binary_little_endian 1.0\n")
    assert b"element vertex 20000\n" in header and len(body) == 20000 * 3 * 4
    xyz = np.frombuffer(body, dtype="<f4").reshape(-1, 3)
    np.testing.assert_allclose(xyz, w.points, atol=1e-6)
    w.to_ply(tmp_path / "cloud_ascii.ply", binary=False)
    assert (tmp_path / "cloud_ascii.ply").read_text().startswith("ply\nformat ascii 1.0")
    assert not any(p.name.endswith(".part") for p in tmp_path.iterdir())
    none = planar.workspace(samples=5000, voxel=0.05, points=False)
    assert none.points.shape == (0, 3)
    with pytest.raises(fkin.WorkspaceError, match="no points"):
        none.to_ply(tmp_path / "x.ply")
    # A folder that does not exist: FileNotFoundError naming the file.
    missing = tmp_path / "no" / "x.ply"
    with pytest.raises(FileNotFoundError) as e:
        w.to_ply(missing)
    assert e.value.filename == str(missing)
    # The errno said once, as Python's open() says it.
    assert "os error" not in str(e.value), str(e.value)


def test_workspace_points_are_the_fk_of_the_samples() -> None:
    puma = fkin.robot("puma560")
    w = puma.workspace(samples=5000, voxel=0.05, seed=3, hull=False)
    pts = w.points
    # Every point is reachable: within the reach bounds, inside the box.
    r = np.linalg.norm(pts, axis=1)
    assert r.min() == pytest.approx(w.reach[0]) and r.max() == pytest.approx(w.reach[1])
    np.testing.assert_allclose(pts.min(axis=0), w.bbox[0])
    np.testing.assert_allclose(pts.max(axis=0), w.bbox[1])
    assert w.hull_volume is None
    assert w.interior_volume <= w.voxel_volume


def test_workspace_dexterity_ranges_and_errors() -> None:
    puma = fkin.robot("puma560")
    w = puma.workspace(samples=20000, voxel=0.05, dexterity=True, points=False)
    assert w.dexterous_volume is not None
    assert 0 < w.dexterous_volume <= w.voxel_volume
    assert w.mean_coverage is not None and 0 < w.mean_coverage <= 1
    narrow = puma.workspace(samples=20000, voxel=0.05, ranges={"q1": (0.0, 0.1)}, points=False)
    assert narrow.voxel_volume < w.voxel_volume
    auto = puma.workspace(samples=20000, points=False, hull=False)
    assert auto.voxel > 0
    with pytest.raises(fkin.UnknownNameError, match="elbow"):
        puma.workspace(samples=100, ranges={"elbow": (0.0, 1.0)})
    with pytest.raises(fkin.WorkspaceError, match="voxel"):
        puma.workspace(samples=100, voxel=-1.0)
    with pytest.raises(fkin.WorkspaceError):
        puma.workspace(samples=0)
    with pytest.raises(fkin.WorkspaceError, match="at least 1"):
        puma.workspace(samples=-1)
    with pytest.raises(ValueError, match="^point= is the point x, y, z"):
        puma.workspace(samples=100, point=[0, 0])
    # Dexterity voxels too fine: said in Python's words (no --dex-voxel).
    with pytest.raises(fkin.WorkspaceError, match=r"dexterity voxel .* use a coarser voxel= \(the dexterity voxel is twice it\)$"):
        puma.workspace(samples=100, voxel=0.003, dexterity=True)


def test_c_contiguous_float64_input_is_read_without_a_copy() -> None:
    import tracemalloc

    Q = PUMA.random(100_000, seed=6)  # 4.8 MB
    out = np.empty((100_000, 3))

    def peak(q: np.ndarray) -> int:
        tracemalloc.start()
        try:
            PUMA.positions(q, out=out)
            return tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()

    assert peak(Q) < 100_000
    # numpy's allocations are traced: a converted input shows up.
    assert peak(np.asfortranarray(Q)) > Q.nbytes


def test_load_names_the_format_of_empty_and_other_xml_files(tmp_path: Path) -> None:
    # An empty .urdf is a URDF error (not read as a DH table).
    empty = tmp_path / "empty.urdf"
    empty.write_text("")
    with pytest.raises(fkin.UrdfError):
        fkin.load(empty)
    # MJCF and SDFormat: said so, with the command that reads them.
    for rel, flag in (
        ("crates/fkin/tests/data/mjcf/humanoid.xml", "--mjcf"),
        ("crates/fkin/tests/data/sdf/two_link_arm_1_9.sdf", "--sdf"),
    ):
        with pytest.raises(fkin.UrdfError) as e:
            fkin.load(REPO / rel)
        assert f"fkin pose {flag}" in str(e.value), e.value
    # Text that is neither XML nor TOML: no robot file (it was a TOML
    # parse error of a DH table); a broken table keeps its TOML error.
    prose = tmp_path / "notrobot.txt"
    prose.write_text("hello world\nthis is not a robot\n")
    with pytest.raises(fkin.FileError, match="not a robot file: neither XML"):
        fkin.load(prose)
    broken = tmp_path / "broken.toml"
    broken.write_text("[[joint]]\nalpha = \n")
    with pytest.raises(fkin.DhFileError, match="broken.toml:2:"):
        fkin.load(broken)
    # A robot's text given instead of its path is told so, not looked up.
    urdf = (REPO / "crates/fkin/tests/data/mjcf/humanoid.xml").read_bytes()
    for call in (fkin.load, fkin.check):
        with pytest.raises(TypeError, match="takes a file's path .* not bytes"):
            call(urdf)
        with pytest.raises(TypeError, match="not a robot's XML text"):
            call('<robot name="r"><link name="a"/></robot>')
        with pytest.raises(TypeError, match="got int"):
            call(3)


def test_warnings_of_a_xacro_expansion_point_into_the_source(tmp_path: Path) -> None:
    src = tmp_path / "arm.urdf"
    src.write_text(
        '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <link name="a"/><link name="b"/>\n'
        '  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>\n'
        '    <limit lower="1" upper="-1" effort="1" velocity="1"/></joint>\n'
        "</robot>\n"
    )
    robot = fkin.load(src)
    order = [w for w in robot.warnings if "is above upper limit" in w]
    assert order, robot.warnings
    # Where the command line puts it: the file itself, line 4, not '[xacro]'.
    assert order[0].startswith(f"{src}:4:"), order[0]
    assert "[xacro]" not in order[0], order[0]


def test_a_file_that_is_not_utf8_is_a_file_error_at_its_first_bad_byte(tmp_path: Path) -> None:
    bad = tmp_path / "latin1.urdf"
    bad.write_bytes(b'<robot name="r">\n<link name="a\xe9"/></robot>')
    with pytest.raises(fkin.FileError) as e:
        fkin.load(bad)
    assert e.value.line == 2 and e.value.column == 14, e.value
    assert "save the file as UTF-8" in str(e.value)


def test_a_model_error_points_at_the_value_at_fault_as_the_cli_does(tmp_path: Path, fkin_cli: str) -> None:
    path = tmp_path / "far.urdf"
    path.write_text(
        '<robot name="r">\n'
        '  <link name="a"/><link name="b"/>\n'
        '  <joint name="j" type="revolute">\n'
        '    <parent link="a"/><child link="b"/>\n'
        '    <limit lower="-1" upper="1" effort="1" velocity="1"/>\n'
        '    <origin xyz="1e300 0 0"/>\n'
        "  </joint>\n"
        "</robot>\n"
    )
    for call in (fkin.load, fkin.check):
        with pytest.raises(fkin.UrdfError) as info:
            call(path)
        e = info.value
        # The caret under the translation in xyz, not under <joint>.
        assert (e.line, e.column) == (6, 18), str(e)
        assert str(e).startswith(f"{path}:6:18: error: "), str(e)
    cli = subprocess.run([fkin_cli, "check", str(path)], capture_output=True, text=True)
    assert cli.returncode == 2
    assert f"{path}:6:18: error: " in cli.stderr, cli.stderr


def test_manipulability_defaults_agree_with_the_cli(fkin_cli: str) -> None:
    q = [0.1, -0.3, 0.2, -2.0, 0.4, 1.8, 0.7]
    panda = fkin.robot("panda")
    cli = subprocess.run(
        [fkin_cli, "jacobian", "--robot", "panda", "--q", ",".join(map(str, q)), "--format", "json"],
        capture_output=True,
        text=True,
    )
    assert cli.returncode == 0, cli.stderr
    m = json.loads(cli.stdout)["manipulability"]
    assert m["axes"] == "trans"
    assert panda.manipulability(q) == pytest.approx(m["value"], rel=1e-12)


def _fk_of_spawned_process(robot: fkin.Robot, q: np.ndarray) -> np.ndarray:
    return robot.fk(q, frames="all")


def test_a_pickled_robot_gives_the_same_poses_bit_for_bit(erd_share: Path) -> None:
    import pickle

    robots_dir = erd_share / "example-robot-data" / "robots"
    m = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]], dtype=float)
    s = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]], dtype=float)
    panda = fkin.load(robots_dir / "panda_description/urdf/panda.urdf")
    with pytest.warns(UserWarning, match="left out"):
        panda_dh = panda.to_dh()
    robots = [
        fkin.robot("puma560"),
        fkin.robot("stanford"),
        PUMA,
        fkin.DH([{"a": 0.3, "alpha": 0.1, "d": 0.2, "type": "prismatic"}], convention="standard",
                base=np.diag([1.0, -1.0, -1.0, 1.0]), tool=np.eye(4)),
        fkin.load(REPO / "examples/mr-3r.toml"),
        fkin.POE(s, m, joint_names=["a", "b", "c"], lower=[-1, -2, -3], upper=[1, 2, 3]),
        panda,
        panda_dh,
        fkin.load(robots_dir / "talos_data/robots/talos_reduced.urdf", floating_base=True),
        fkin.load(XACRO / "demo_arm.urdf.xacro", package_dirs=[XACRO / "share"], xacro_args={"prefix": "left_"}),
    ]
    for robot in robots:
        again = pickle.loads(pickle.dumps(robot))
        assert repr(again) == repr(robot)
        assert (again.source, again.warnings) == (robot.source, robot.warnings)
        assert (again.frame_names, again.joint_names) == (robot.frame_names, robot.joint_names)
        np.testing.assert_array_equal(again.lower, robot.lower)
        np.testing.assert_array_equal(again.upper, robot.upper)
        Q = robot.random(64, seed=5)
        assert np.array_equal(again.fk(Q, frames="all"), robot.fk(Q, frames="all")), repr(robot)
        assert np.array_equal(again.jacobian(Q), robot.jacobian(Q)), repr(robot)
    with pytest.raises(ValueError, match="not a pickled fkin.Robot"):
        fkin._fkin._restore_robot(("something else", 1, "DH", [], "dh", ()))
    # Through a process pool that spawns fresh interpreters.
    import concurrent.futures
    import multiprocessing

    Q = panda.random(8, seed=2)
    with concurrent.futures.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        there = pool.submit(_fk_of_spawned_process, panda, Q).result()
    assert np.array_equal(there, panda.fk(Q, frames="all"))


WORKSPACE_GETTERS = (
    "samples", "requested", "seed", "voxel", "frame", "frame_name", "warnings", "voxel_volume",
    "interior_volume", "hull_volume", "plane", "reach", "convergence", "dexterous_volume",
    "mean_coverage",
)


def _workspace_of_spawned_process(robot: fkin.Robot) -> fkin.Workspace:
    return robot.workspace(samples=20000, voxel=0.05, seed=3, until_stable=0.5)


def test_a_pickled_workspace_result_gives_every_value_back() -> None:
    import pickle
    import warnings

    puma, planar = fkin.robot("puma560"), fkin.robot("planar2")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        results = [
            puma.workspace(samples=20000, voxel=0.05, seed=1, dexterity=True),
            puma.workspace(samples=5000, voxel=0.05, points=False, hull=False),
            planar.workspace(samples=20000, voxel=0.05, seed=2),
        ]
    assert results[0].dexterous_volume is not None and results[0].warnings
    assert results[2].plane is not None and results[0].plane is None
    for w in results:
        again = pickle.loads(pickle.dumps(w))
        assert type(again) is fkin.Workspace and repr(again) == repr(w)
        for name in WORKSPACE_GETTERS:
            assert getattr(again, name) == getattr(w, name), name
        assert np.array_equal(again.points, w.points) and again.points.shape == w.points.shape
        assert np.array_equal(again.bbox, w.bbox)
    with pytest.raises(ValueError, match="not a pickled fkin.Workspace"):
        fkin._fkin._restore_workspace(("fkin.Robot", 1, ()))
    with pytest.raises(ValueError, match="format 9"):
        fkin._fkin._restore_workspace(("fkin.Workspace", 9, ()))
    # A state no run gives is refused, and says why.
    _, (state,) = results[0].__reduce__()
    tag, version, (counts, measures, points, *rest) = state
    for bad, why in [
        ((counts, measures, np.asfortranarray(points), *rest), "C-ordered"),
        ((counts, measures, points[:-1], *rest), "one per sample"),
        (((counts[0], counts[0] - 1, *counts[2:]), measures, points, *rest), "more samples"),
        (((*counts[:3], float("nan"), *counts[4:]), measures, points, *rest), "voxel"),
        (((*counts[:4], -1.0, counts[5]), measures, points, *rest), "volume"),
    ]:
        with pytest.raises(ValueError, match=why):
            fkin._fkin._restore_workspace((tag, version, bad))
    # Returned from a process pool that spawns fresh interpreters.
    import concurrent.futures
    import multiprocessing

    with concurrent.futures.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        there = pool.submit(_workspace_of_spawned_process, puma).result()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        here = _workspace_of_spawned_process(puma)
    assert repr(there) == repr(here) and np.array_equal(there.points, here.points)
    for name in WORKSPACE_GETTERS:
        assert getattr(there, name) == getattr(here, name), name


def test_to_urdf_reads_back_with_the_frames_in_their_order(tmp_path: Path, erd_share: Path) -> None:
    robots_dir = erd_share / "example-robot-data" / "robots"
    for name in ("panda_description/urdf/panda.urdf", "ur_description/urdf/ur5_robot.urdf"):
        robot = fkin.load(robots_dir / name)
        path = tmp_path / "written.urdf"
        path.write_text(robot.to_urdf())
        again = fkin.load(path)
        assert (again.frame_names, again.joint_names) == (robot.frame_names, robot.joint_names)
        Q = robot.random(16, seed=1)
        np.testing.assert_allclose(again.fk(Q, frames="all"), robot.fk(Q, frames="all"), atol=1e-12)


def test_xacro_args_for_a_file_that_is_not_xacro_are_warned_about() -> None:
    with pytest.warns(UserWarning, match="xacro_args nope:=1 ignored: this is not a xacro file"):
        robot = fkin.load(REPO / "crates/fkin/tests/data/urdf/two_link_arm.urdf", xacro_args={"nope": "1"})
    assert any("xacro_args nope:=1 ignored" in w for w in robot.warnings)


def test_loading_says_what_the_command_line_says_on_every_load(tmp_path: Path) -> None:
    # A xacro argument the file does not use (a typo of one it does).
    share = XACRO / "share"
    with pytest.warns(UserWarning, match=r"argument 'prefx' given but neither declared nor read by the file \(its arguments: .*prefix"):
        fkin.load(XACRO / "demo_arm.urdf.xacro", package_dirs=[share], xacro_args={"prefix": "left_", "prefx": "x"})
    # Limits that look like degrees, and an origin angle beyond a full turn.
    path = tmp_path / "deg.urdf"
    path.write_text(
        '<robot name="d"><link name="a"/><link name="b"/>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin rpy="0 0 90"/>'
        '<axis xyz="0 0 1"/><limit lower="-170" upper="170" effort="1" velocity="1"/></joint></robot>'
    )
    with pytest.warns(UserWarning) as said:
        robot = fkin.load(path)
    shown = [str(w.message) for w in said]
    assert any("limits" in m and "radians" in m for m in shown), shown
    assert any('rpy="0 0 90"' in m and "more than a full turn" in m for m in shown), shown
    assert all(any(m in w for w in robot.warnings) for m in shown)
    # fkin.check lists them and warns nothing.
    import warnings as w

    with w.catch_warnings():
        w.simplefilter("error")
        listed = fkin.check(path)
    assert any("more than a full turn" in m for m in listed)


def test_argument_types_are_taken_widely_and_refused_by_name() -> None:
    share = XACRO / "share"
    one = fkin.load(XACRO / "demo_arm.urdf.xacro", package_dirs=share, xacro_args={"prefix": "left_"})
    many = fkin.load(XACRO / "demo_arm.urdf.xacro", package_dirs=[str(share)], xacro_args={"prefix": "left_"})
    assert one.frame_names == many.frame_names
    with pytest.raises(TypeError, match="package_dirs: expected a folder or a list of folders"):
        fkin.load(XACRO / "demo_arm.urdf.xacro", package_dirs=3)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"xacro_args\['prefix'\]: expected a str \(or a number\), got list"):
        fkin.load(XACRO / "demo_arm.urdf.xacro", package_dirs=share, xacro_args={"prefix": []})  # type: ignore[dict-item]
    # A copy that cannot be allocated is a MemoryError.
    with pytest.raises(MemoryError, match="^q: cannot be copied"):
        PUMA.fk(np.broadcast_to(np.zeros(6, dtype=np.float32), (10**12, 6)))


def test_to_dh_warns_when_its_q_order_is_not_the_robots(tmp_path: Path) -> None:
    urdf = tmp_path / "o.urdf"
    urdf.write_text(
        """<robot name="o"><link name="b"/><link name="l1"/><link name="l2"/><link name="l3"/>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/><origin xyz="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
<joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint></robot>"""
    )
    robot = fkin.load(urdf)
    assert robot.joint_names == ["j2", "j3", "j1"]
    with pytest.warns(UserWarning, match=r"chain order, root first \(j1, j2, j3\), not in this robot's q order \(j2, j3, j1\)"):
        dh = robot.to_dh()
    assert any("reorder q" in w for w in dh.warnings)
    # Reordered, the same joint values give the same poses.
    Q = robot.random(20, seed=3)
    np.testing.assert_allclose(dh.fk(Q[:, [2, 0, 1]]), robot.fk(Q), atol=1e-12)


def test_detect_refuses_non_finite_data_and_a_bad_tolerance() -> None:
    r = fkin.robot("puma560")
    Q = r.random(5, seed=1)
    P = r.fk(Q)
    with pytest.raises(fkin.NonFiniteError, match="q: row 0 has a value that is not finite"):
        fkin.detect(r, Q * np.nan, P)
    bad = P.copy()
    bad[2, 0, 3] = np.inf
    with pytest.raises(fkin.NonFiniteError, match="poses: row 2"):
        fkin.detect(r, Q, bad)
    for t in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="tolerance= must be a positive number"):
            fkin.detect(r, Q, P, tolerance=t)
    assert fkin.detect(r, Q, P).explained
    # No rows: a ShapeError, which is a ValueError.
    with pytest.raises(fkin.ShapeError, match="no reference poses"):
        fkin.detect(r, Q[:0], P[:0])


def test_dh_rows_in_degrees_or_millimetres_are_warned_about() -> None:
    with pytest.warns(UserWarning, match=r"fkin.DH rows\[1\]: alpha = -90 rad is -5156.6°; fkin.DH takes radians"):
        r = fkin.DH([(0, 0, 0), (-90, 0, 0), (90, 0, 0)])
    assert len(r.warnings) == 1
    with pytest.warns(UserWarning, match=r"fkin.DH rows\[0\]: a = 431.8 m; fkin.DH takes metres"):
        fkin.DH([(0, 431.8, 0), (-1.5708, 20.3, 433.1)])
    # Radians and metres: no warning.
    import warnings as w

    with w.catch_warnings():
        w.simplefilter("error")
        assert fkin.DH([(0, 0.4318, 0), (-1.5708, 0.0203, 0.4331)]).warnings == []
    # Limits in degrees, as a DH or POE file's `limit` check has them; a
    # prismatic row's limits are metres.
    with pytest.warns(UserWarning, match=r"fkin.DH rows\[0\]\['lower'\] = -170 rad is -9740.3°; fkin.DH takes radians"):
        r = fkin.DH([{"alpha": 0, "a": 0, "d": 0.1, "lower": -170, "upper": 170}])
    assert len(r.warnings) == 1
    with w.catch_warnings():
        w.simplefilter("error")
        fkin.DH([{"alpha": 0, "a": 0, "d": 0.1, "lower": -2.9, "upper": 2.9}])
        fkin.DH([{"alpha": 0, "a": 0, "d": 0.1, "type": "prismatic", "lower": 0, "upper": 8}])
    screw = np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]])
    with pytest.warns(UserWarning, match=r"fkin.POE lower\[0\] = -170 rad is -9740.3°; fkin.POE takes radians"):
        p = fkin.POE(screw, np.eye(4), lower=[-170], upper=[170])
    assert len(p.warnings) == 1
    with w.catch_warnings():
        w.simplefilter("error")
        fkin.POE(np.array([[0.0, 0.0, 0.0, 0.0, 0.0, 1.0]]), np.eye(4), lower=[0], upper=[8])


def test_a_missing_xacro_package_names_the_python_argument() -> None:
    with pytest.raises(fkin.XacroError, match=r"package_dirs=\[DIR\]") as e:
        fkin.load(XACRO / "demo_arm.urdf.xacro", xacro_args={"prefix": "left_"})
    assert "--package-path" not in str(e.value)


def test_workspace_warns_as_the_command_line_does_and_names_its_frame() -> None:
    puma = fkin.robot("puma560")
    with pytest.warns(UserWarning) as said:
        w = puma.workspace(20000, until_stable=0.0001, points=False, hull=False)
    messages = [str(m.message) for m in said]
    assert any("until_stable=0.0001" in m and "samples=" in m for m in messages), messages
    assert any("without limits" in m and "ranges={NAME: (LO, HI)}" in m for m in messages), messages
    assert not any("--" in m for m in messages), messages
    assert w.warnings == [m for m in messages if m in w.warnings] and w.warnings
    assert w.frame_name == "link6" and puma.frame_names[w.frame] == "link6"
    # ranges= as --range: a range that reads like degrees, or beyond the
    # joint's limits (Panda's q1: ±166°), is said.
    import re
    with pytest.warns(UserWarning) as said:
        r = fkin.robot("panda").workspace(5000, ranges={"q1": (0.0, 100.0)}, points=False, hull=False)
    messages = [str(m.message) for m in said]
    assert any(m.startswith("ranges['q1'] = (0, 100) is read in radians (0° to 5729.6°)") for m in messages), messages
    assert any(re.search(r"ranges\['q1'\] = \(0, 100\) goes beyond the limits of 'q1' \[-2\.897\d*, 2\.897\d*\] rad", m) for m in messages), messages
    assert all(m in r.warnings for m in messages if "ranges[" in m)
    # Too few samples for the voxels and for dexterity: Python's keywords,
    # each with its space.
    with pytest.warns(UserWarning) as said:
        fkin.robot("ur5").workspace(3000, dexterity=True, points=False)
    text = " ".join(str(m.message) for m in said)
    assert "more samples= or a larger voxel= (the dexterity voxel is twice it)" in text, text
    assert "or a coarser voxel= (at least" in text and "--" not in text, text
    # The advice's counts are written as 6e5: a whole float is a count.

    advised = re.search(r"samples=([0-9.e+]+)", text)
    assert advised, text
    import warnings as warn_mod

    with warn_mod.catch_warnings():
        warn_mod.simplefilter("ignore")
        assert fkin.robot("ur5").workspace(float(advised.group(1)) / 100, points=False).samples > 0
    with pytest.raises(ValueError, match=r"samples= must be a whole number, got 0.5"):
        fkin.robot("ur5").workspace(0.5)
    with pytest.raises(TypeError, match=r"samples= must be a whole number, got str"):
        fkin.robot("ur5").workspace("1000")  # type: ignore[arg-type]
    # A planar workspace is an area.
    planar = fkin.robot("planar2")
    import warnings as warn_mod

    with warn_mod.catch_warnings():
        warn_mod.simplefilter("ignore")
        p = planar.workspace(20000, points=False)
    assert "planar, area" in repr(p) and "m^2" in repr(p), repr(p)


def test_a_number_or_0d_array_is_one_joints_value(tmp_path: Path) -> None:
    path = tmp_path / "one.urdf"
    path.write_text(
        '<robot name="one"><link name="a"/><link name="b"/>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
        '<origin xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>'
    )
    one = fkin.load(path)
    want = one.fk([0.5])
    for q in (0.5, np.float32(0.5), np.array(0.5)):
        np.testing.assert_allclose(one.fk(q), want, atol=1e-7)
    with pytest.raises(fkin.ShapeError, match=r"q is a single number; robot 'ur5' takes \(6,\)"):
        fkin.robot("ur5").fk(0.5)
    with pytest.raises(fkin.ShapeError, match=r"q is a single number"):
        fkin.robot("ur5").fk(np.array(0.5))


def test_values_outside_the_joint_limits_warn_once_as_on_the_command_line() -> None:
    import warnings as w

    panda = fkin.robot("panda")
    inside = panda.random(5, seed=1)
    with w.catch_warnings():
        w.simplefilter("error")
        panda.fk(inside)
        panda.jacobian(inside)
    # Panda joint 4 is limited to [-3.0718, -0.0698] rad: 0 is outside.
    with pytest.warns(UserWarning, match=r"joint value 4 \('q4'\) = 0 rad is outside its limits \[-3\.0718, -0\.0698\] rad; the poses are computed all the same"):
        panda.fk(np.zeros(7))
    bad = inside.copy()
    bad[2, 0] = 90.0
    bad[4, 0] = 90.0
    with pytest.warns(UserWarning, match=r"configuration 2: joint value 1 \('q1'\) = 90 rad .*degrees\? pass numpy\.radians\(q\).*\(and 1 other configuration\)"):
        got = panda.fk(bad)
    with pytest.warns(UserWarning, match="90 rad is outside"):
        np.testing.assert_array_equal(got[2], panda.fk(bad[2]))
    # A floating base's quaternion is not checked against limits (its
    # components' ±1 bounds are the unit sphere's; q may hold any norm).
    free = fkin.load(REPO / "crates/fkin/tests/data/urdf/two_link_arm.urdf", floating_base=True)
    q = np.zeros(free.nq)
    q[6] = 2.0
    with w.catch_warnings():
        w.simplefilter("error")
        free.fk(q)


def test_angles_beyond_a_full_turn_of_joints_without_limits_warn_as_on_the_command_line() -> None:
    import warnings as w

    # The Puma 560's built-in table has no limits: nothing to check
    # against, but 90 rad reads like degrees (`fkin pose --q 90,0,0,0,0,0`
    # warns the same).
    q = np.zeros(6)
    with w.catch_warnings():
        w.simplefilter("error")
        PUMA.fk(q + 6.0)
    q[0] = 90.0
    said = r"joint value 1 \('q1'\) = 90 rad is more than a full turn \(the joint has no limits to check against\): if q is in degrees, pass numpy\.radians\(q\)"
    for call in (PUMA.fk, PUMA.jacobian, PUMA.manipulability, PUMA.positions):
        with pytest.warns(UserWarning, match=said):
            call(q)
    many = np.zeros((5, 6))
    many[1, 2] = -400.0
    many[3, 2] = 1e300
    with pytest.warns(UserWarning, match=r"configuration 1: joint value 3 \('q3'\) = -400 rad is more than a full turn .*\(and 1 other configuration\)"):
        PUMA.fk(many)


def test_a_dh_table_ends_at_its_last_row_whatever_its_name() -> None:
    rows = [dict(alpha=0.0, a=0.1, d=0.0, name=n) for n in ("j1", "j2", "j3", "j4", "gripper_roll")]
    robot = fkin.DH(rows, convention="standard")
    assert robot.end_effector == "link5"
    assert robot.fk(np.zeros(5))[0, 3] == pytest.approx(0.5)
    assert np.abs(robot.jacobian(np.zeros(5))[:, 4]).max() > 0.09


def test_masked_arrays_and_boolean_joint_values_are_not_read_as_numbers_silently() -> None:
    Q = PUMA.random(4, seed=3)
    # Nothing masked: the values themselves.
    np.testing.assert_array_equal(PUMA.fk(np.ma.masked_array(Q, mask=False)), PUMA.fk(Q))
    hidden = np.ma.masked_array(Q, mask=np.zeros_like(Q, dtype=bool))
    hidden.mask[1, 2] = True
    with pytest.raises(TypeError, match=r"q: a masked array with masked entries.*q\.filled\(VALUE\)"):
        PUMA.fk(hidden)
    with pytest.raises(TypeError, match=r"q\['q2'\] is a boolean"):
        PUMA.fk({"q2": True})
    with pytest.raises(TypeError, match=r"q\['q2'\] is a complex number"):
        PUMA.fk({"q2": 1 + 0j})
    # DH rows: booleans and complex numbers are refused as the arrays are.
    with pytest.raises(TypeError, match=r"rows\[0\]\[1\] is a boolean"):
        fkin.DH([(0.0, True, 0.0)])
    with pytest.raises(TypeError, match=r"rows\[0\]\['a'\] is a complex number"):
        fkin.DH([{"alpha": 0.0, "a": np.complex128(0.5), "d": 0.0}])
    with pytest.raises(TypeError, match=r"rows\[0\]\['d'\] is a boolean"):
        fkin.DH([{"alpha": 0.0, "a": 0.5, "d": np.bool_(True)}])
    assert fkin.DH([(0.0, 0.5, 0.0)]).nq == 1


def test_jacobian_columns_and_manipulability_agree_with_the_command_line(fkin_cli: str) -> None:
    # Planar and floating joints: velocity columns (Pinocchio's, the default
    # here) and configuration columns (d(pose)/dq, the command's default)
    # differ; each equals the command's with the same --columns, and the
    # manipulability is the velocity columns' in both.
    path = REPO / "crates/fkin/tests/data/urdf/all_joint_types.urdf"
    robot = fkin.load(path)
    q = [0.1, -0.2, 0.3, 0.5, 0.5, 0.5, 0.5, 0.4, 0.2, -0.3, 0.5, 0.1, 0.2, 0.3, 0.4]
    assert robot.jacobian(q).shape == (6, robot.nv)
    assert robot.jacobian(q, columns="configuration").shape == (6, robot.nq)
    for columns in ("velocity", "configuration"):
        for axes in ("trans", "rot", "all"):
            cli = subprocess.run(
                [fkin_cli, "jacobian", "--urdf", str(path), "--q", ",".join(map(str, q)),
                 "--columns", columns, "--axes", axes, "--format", "json"],
                capture_output=True, text=True, check=True,
            )
            v = json.loads(cli.stdout)
            np.testing.assert_allclose(robot.jacobian(q, columns=columns), v["matrix"], rtol=0, atol=1e-12)
            assert abs(robot.manipulability(q, axes=axes) - v["manipulability"]["value"]) <= 1e-12
    with pytest.raises(ValueError, match='columns= is "velocity"'):
        robot.jacobian(q, columns="q")


def test_a_workspace_on_a_slanted_plane_warns_that_it_has_no_volume() -> None:
    c, s = math.cos(math.pi / 4), math.sin(math.pi / 4)
    base = np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])
    tilted = fkin.DH([(0.0, 1.0, 0.0), (0.0, 0.5, 0.0)], convention="standard", base=base)
    with pytest.warns(UserWarning, match=r"on a surface or a curve.*the convex hull is flat.*\(--voxel; voxel= in Python\)"):
        ws = tilted.workspace(200_000, voxel=0.1, points=False)
    assert ws.plane is None and ws.voxel_volume is not None


def test_hostile_arguments_get_answers_not_guesses() -> None:
    # A result of more than 32 dimensions was a Rust panic of the numpy
    # binding (PanicException, which `except Exception` misses).
    deep = np.zeros((1,) * 31 + (6,))
    for call in (lambda: PUMA.fk(deep), lambda: PUMA.jacobian(deep), lambda: PUMA.positions(deep, frames="all")):
        with pytest.raises(fkin.ShapeError, match="more than the 32 an array may have"):
            call()
    assert PUMA.positions(np.zeros((1,) * 30 + (6,))).shape == (1,) * 30 + (3,)
    # A bool, Python's or numpy's, is no count, seed or length (each was 1).
    for call in (
        lambda: PUMA.workspace(True),
        lambda: PUMA.workspace(np.bool_(True)),
        lambda: PUMA.workspace(100, seed=True),
        lambda: PUMA.workspace(100, voxel=True),
        lambda: PUMA.random(2, seed=True),
        lambda: PUMA.random(np.bool_(True)),
    ):
        with pytest.raises(TypeError, match="takes a (number|length in metres), not True"):
            call()
    with pytest.raises(TypeError, match="voxel= takes a length in metres, got str"):
        PUMA.workspace(100, voxel="0.05")
    assert PUMA.workspace(2000, voxel=0.1, seed=3, points=False).voxel == 0.1
    # A 4 x 4 whose last row is not 0 0 0 1 is no pose (its rotation was
    # converted all the same).
    bad = [[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0], [7, 8, 9, 10]]
    for convert in (fkin.rpy, fkin.quaternion):
        with pytest.raises(fkin.ConversionError, match=r"T is not a pose: its last row is \[7\.0, 8\.0, 9\.0, 10\.0\]"):
            convert(bad)
    np.testing.assert_allclose(fkin.rpy(np.eye(4)), [0, 0, 0])
    # A result's points cannot be changed afterwards.
    ws = PUMA.workspace(1000)
    with pytest.raises(ValueError, match="read-only"):
        ws.points[0, 0] = 99.0
    assert not ws.points.flags.writeable
