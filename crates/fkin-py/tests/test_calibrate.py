"""robot.calibrate: the true geometry found again from simulated measurements."""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Literal, Union

import numpy as np
import pytest

import fkin

# Universal Robots' UR5 table, standard DH: (d, a, alpha).
UR5 = [
    (0.089159, 0.0, math.pi / 2),
    (0.0, -0.425, 0.0),
    (0.0, -0.39225, 0.0),
    (0.10915, 0.0, math.pi / 2),
    (0.09465, 0.0, -math.pi / 2),
    (0.0823, 0.0, 0.0),
]


def ur5(errors: np.ndarray | None = None) -> fkin.Robot:
    rows = []
    for i, (d, a, alpha) in enumerate(UR5):
        e = np.zeros(4) if errors is None else errors[i]
        rows.append({"d": d + e[0], "a": a + e[1], "alpha": alpha + e[2], "theta": e[3], "lower": -math.pi, "upper": math.pi})
    return fkin.DH(rows, convention="standard", name="ur5")


# Errors of 0.5 mm and 0.1° per parameter, fixed by a seed.
ERRORS = np.random.default_rng(7).normal(size=(6, 4)) * np.array([5e-4, 5e-4, math.radians(0.1), math.radians(0.1)])
NOMINAL = ur5()
TRUTH = ur5(ERRORS)


def test_position_calibration_recovers_the_true_positions() -> None:
    Q = NOMINAL.random(40, seed=1)
    P = TRUTH.fk(Q)[:, :3, 3]
    robot, report = NOMINAL.calibrate(Q, P)
    assert report["before"]["position_rms"] > 1e-4
    assert report["after"]["position_rms"] < 1e-8
    V = NOMINAL.random(200, seed=2)
    np.testing.assert_allclose(robot.fk(V)[:, :3, 3], TRUTH.fk(V)[:, :3, 3], atol=1e-7)
    # The rank report names what position data cannot separate.
    held = [p for p in report["params"] if p["status"] != "identified"]
    assert held and all(p["reason"] for p in held)
    assert report["rank"] == sum(p["status"] == "identified" for p in report["params"])
    assert report["observability"]["condition"] > 1


def test_the_report_has_the_keys_and_types_its_typed_dict_names() -> None:
    Q = NOMINAL.random(40, seed=1)
    _, report = NOMINAL.calibrate(Q, TRUTH.fk(Q)[:, :3, 3])
    checked = [(fkin.CalibrationReport, report)]
    checked += [(fkin.CalibrationStats, report[k]) for k in ("before", "registered", "after")]
    checked += [(fkin.CalibrationObservability, report["observability"]), (fkin.CalibrationPrediction, report["predicted"])]
    checked += [(fkin.CalibrationParam, p) for p in report["params"]]
    for typed, d in checked:
        assert set(d) == set(typed.__annotations__), typed.__name__
        for key, kind in typed.__annotations__.items():
            value = d[key]
            origin = getattr(kind, "__origin__", kind)
            if origin is Union:  # Optional[...]: None or the type
                kinds = tuple(getattr(k, "__origin__", k) for k in kind.__args__)
                assert isinstance(value, kinds), (typed.__name__, key, value)
            elif origin is Literal:
                assert value in kind.__args__, (typed.__name__, key, value)
            elif isinstance(origin, type) and not hasattr(origin, "__annotations__"):
                assert isinstance(value, origin), (typed.__name__, key, value)
            else:  # a nested TypedDict
                assert isinstance(value, dict), (typed.__name__, key, value)
    # No orientation measured: the rotation residuals are None, not 0.
    assert report["after"]["rotation_rms"] is None


def test_full_pose_calibration_recovers_poses_and_hayati_agrees() -> None:
    Q = NOMINAL.random(12, seed=3)
    T = TRUTH.fk(Q)
    V = NOMINAL.random(100, seed=4)
    for model in ("poe", "mdh-hayati"):
        robot, report = NOMINAL.calibrate(Q, T[:, :3, 3], T[:, :3, :3], model=model)
        assert report["model"] == model
        assert report["after"]["position_rms"] < 1e-8, model
        np.testing.assert_allclose(robot.fk(V), TRUTH.fk(V), atol=1e-7)


def test_a_frame_before_the_end_effector_is_calibrated_with_its_own_chain() -> None:
    # link5 of the UR5: the chain of its first five joints. q keeps a column
    # per joint of the robot; the calibrated robot has the five.
    Q = NOMINAL.random(40, seed=8)
    P = TRUTH.fk(Q, frames=["link5"])[:, 0, :3, 3]
    V = NOMINAL.random(100, seed=9)
    want = TRUTH.fk(V, frames=["link5"])[:, 0, :3, 3]
    for model in ("poe", "mdh-hayati"):
        robot, report = NOMINAL.calibrate(Q, P, model=model, frame="link5")
        assert robot.nq == 5 and report["after"]["position_rms"] < 1e-8, model
        np.testing.assert_allclose(robot.fk(V[:, :5])[:, :3, 3], want, atol=1e-7)
    # q may also have one column per joint of the chain, as the command
    # line's files do; any other width names both.
    robot, report = NOMINAL.calibrate(Q[:, :5], P, frame="link5")
    assert report["frame"] == "link5" and report["after"]["position_rms"] < 1e-8
    with pytest.raises(fkin.ShapeError, match=r"\(N, 6\) .* or \(N, 5\) \(one per joint of the chain to 'link5'\)"):
        NOMINAL.calibrate(Q[:, :4], P, frame="link5")
    with pytest.raises(fkin.UnknownNameError, match="no frame 'tip'; frames are: link0"):
        NOMINAL.calibrate(Q, P, frame="tip")
    with pytest.raises(fkin.CalibrationError, match="frame 'link0' has no joint above it"):
        NOMINAL.calibrate(Q, P, frame="link0")


def test_gross_outliers_are_resisted() -> None:
    rng = np.random.default_rng(11)
    Q = NOMINAL.random(40, seed=5)
    P = TRUTH.fk(Q)[:, :3, 3] + rng.normal(scale=20e-6, size=(40, 3))
    P[:2] += 5e-3  # 5 % of the poses off by 5 mm
    robot, report = NOMINAL.calibrate(Q, P)
    assert set(report["outliers"]) >= {0, 1}
    V = NOMINAL.random(200, seed=6)
    err = np.linalg.norm(robot.fk(V)[:, :3, 3] - TRUTH.fk(V)[:, :3, 3], axis=1)
    assert np.sqrt(np.mean(err**2)) < 1e-4
    # Without the Huber loss the two outliers drag the fit far off, which
    # the fit's plausibility check refuses, as the command line does;
    # accept_implausible=True returns the fit with the same words as a
    # warning.
    with pytest.raises(fkin.CalibrationError, match=r"this fit is not plausible: .*far beyond manufacturing errors.*; accept_implausible=True returns it anyway"):
        NOMINAL.calibrate(Q, P, robust=False)
    with pytest.warns(UserWarning, match="calibrate: this fit is not plausible: .*far beyond manufacturing errors"):
        least, _ = NOMINAL.calibrate(Q, P, robust=False, accept_implausible=True)
    err_ls = np.linalg.norm(least.fk(V)[:, :3, 3] - TRUTH.fk(V)[:, :3, 3], axis=1)
    assert np.sqrt(np.mean(err_ls**2)) > 3 * np.sqrt(np.mean(err**2))


def test_bad_calibration_input_is_a_clear_error() -> None:
    Q = NOMINAL.random(10, seed=1)
    P = TRUTH.fk(Q)[:, :3, 3]
    with pytest.raises(fkin.ShapeError, match="positions"):
        NOMINAL.calibrate(Q, P[:, :2])
    with pytest.raises(fkin.ShapeError, match="q"):
        NOMINAL.calibrate(Q[:, :5], P)
    with pytest.raises(ValueError, match="model="):
        NOMINAL.calibrate(Q, P, model="kalman")  # type: ignore[arg-type]
    with pytest.raises(fkin.CalibrationError):
        NOMINAL.calibrate(Q[:2], P[:2])
    # A NaN is named by its row of the arrays, with no file line.
    bad = P.copy()
    bad[5, 1] = np.nan
    # (A NonFiniteError, as fk and detect raise.)
    with pytest.raises(fkin.NonFiniteError, match=r"positions: measurement 6 \(row 5 of the data\) has a value that is not a finite number"):
        NOMINAL.calibrate(Q, bad)
    badq = Q.copy()
    badq[3, 0] = np.inf
    with pytest.raises(fkin.NonFiniteError, match=r"q: measurement 4 \(row 3"):
        NOMINAL.calibrate(badq, P)
    # Lengths far beyond any robot are refused (they once made the SVD panic).
    with pytest.raises(fkin.CalibrationError, match="a position coordinate 1e\\+?200 is beyond"):
        NOMINAL.calibrate(Q[:2], np.full((2, 3), 1e200))
    with pytest.raises(fkin.CalibrationError, match="from 1e-12 to 1e3"):
        NOMINAL.calibrate(Q, P, sigma_position=1e300)
    with pytest.raises(fkin.CalibrationError, match="from 1e-12 to 1e3"):
        NOMINAL.calibrate(Q, P, sigma_position=1e-300)
    # Orientations that are no rotations are refused.
    with pytest.raises(fkin.CalibrationError, match="is not a rotation"):
        NOMINAL.calibrate(Q, P, 2.0 * np.broadcast_to(np.eye(3), (10, 3, 3)))


def test_a_urdf_with_joints_off_the_chain_or_out_of_order_calibrates_as_on_the_command_line(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Joints declared tip first, and a finger off the chain to the tip.
    urdf = tmp_path / "o.urdf"
    urdf.write_text(
        """<robot name="o"><link name="b"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="finger"/>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="f" type="prismatic"><parent link="l1"/><child link="finger"/><origin xyz="0.05 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
<joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint></robot>"""
    )
    robot = fkin.load(urdf)
    assert robot.joint_names == ["j2", "j3", "f", "j1"]
    Q = robot.random(40, seed=2)
    P = robot.fk(Q)[:, :3, 3]
    with pytest.warns(UserWarning) as said:
        calibrated, report = robot.calibrate(Q, P)
    text = " ".join(str(w.message) for w in said)
    assert "chain order, root first (j1, j2, j3)" in text and "left out" not in text, text
    # The finger cannot move the tip: the report says it was left out.
    assert (report["frame"], report["left_out"]) == ("l3", ["f"])
    assert calibrated.joint_names == ["j1", "j2", "j3"]
    # The measurements were exact: the calibrated robot gives them back.
    np.testing.assert_allclose(calibrated.fk(Q[:, [3, 0, 1]])[:, :3, 3], P, atol=1e-9)
    assert report["after"]["position_rms"] < 1e-9


ARM = """<robot name="arm">
  <link name="base_link"/><link name="shoulder_link"/><link name="upper_arm_link"/>
  <link name="forearm_link"/><link name="wrist_link"/><link name="tool0"/>
  <joint name="pan" type="revolute"><parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.09"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="lift" type="revolute"><parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0.13 0" rpy="0 1.5707963267948966 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 -0.12 0.42{e}"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="revolute"><parent link="forearm_link"/><child link="wrist_link"/>
    <origin xyz="0 0 0.39"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="tool_fixed" type="fixed"><parent link="wrist_link"/><child link="tool0"/>
    <origin xyz="0.05 0 0.1"/></joint>
</robot>
"""


def test_a_urdf_robots_report_holds_its_calibrated_urdf_with_its_names(tmp_path: Path) -> None:
    nominal_file, truth_file = tmp_path / "arm.urdf", tmp_path / "truth.urdf"
    nominal_file.write_text(ARM.replace("{e}", ""))
    truth_file.write_text(ARM.replace("{e}", "2"))  # the elbow 2 mm off
    nominal, truth = fkin.load(nominal_file), fkin.load(truth_file)
    Q = nominal.random(40, seed=3)
    robot, report = nominal.calibrate(Q, truth.fk(Q, frame="tool0")[:, :3, 3], frame="tool0")
    assert report["urdf_note"] is None
    written = tmp_path / "calibrated.urdf"
    written.write_text(report["urdf"])
    calibrated = fkin.load(written)
    assert calibrated.link_names == nominal.link_names
    # Its tool0 is the calibrated chain's, up to the base (the measurement
    # frame's pose of the root), which is the truth's.
    V = nominal.random(50, seed=4)
    ours, chain = calibrated.fk(V, frame="tool0"), robot.fk(V)
    base = chain[0] @ np.linalg.inv(ours[0])
    np.testing.assert_allclose(base @ ours, chain, atol=1e-9)
    np.testing.assert_allclose(chain[:, :3, 3], truth.fk(V, frame="tool0")[:, :3, 3], atol=1e-6)
    # A DH robot has no URDF of its own: None, and no note.
    Qd = NOMINAL.random(40, seed=3)
    _, dh = NOMINAL.calibrate(Qd, TRUTH.fk(Qd)[:, :3, 3])
    assert dh["urdf"] is None and dh["urdf_note"] is None


def test_a_calibrated_urdf_whose_default_end_effector_changed_is_warned(tmp_path: Path, erd_share: Path) -> None:
    # UR5's ee_link and tool0 lie equally far after the last joint; the
    # calibration moves tool0, and with it which one is the default.
    path = erd_share / "example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ur5 = fkin.load(path, package_dirs=[erd_share])
    assert ur5.end_effector == "tool0"
    Q = ur5.random(40, seed=1)
    P = ur5.positions(Q) + np.random.default_rng(0).normal(0.0, 2e-5, (40, 3))
    with pytest.warns(UserWarning, match="default end effector is 'ee_link', not the measured 'tool0'.*frame='tool0'"):
        _, report = ur5.calibrate(Q, P)
    written = tmp_path / "ur5_calibrated.urdf"
    written.write_text(report["urdf"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert fkin.load(written, package_dirs=[erd_share]).end_effector == "ee_link"
