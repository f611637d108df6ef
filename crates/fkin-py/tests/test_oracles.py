"""fkin side by side with Pinocchio (example-robot-data URDFs) and Robotics
Toolbox (its standard-DH Puma 560): poses and Jacobians to 1e-9."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import roboticstoolbox as rtb

import fkin


def pin_configuration(model: "pin.Model", robot: fkin.Robot, q: np.ndarray) -> np.ndarray:
    """fkin's q (file order, one value per joint) in Pinocchio's layout (depth-first, cos/sin)."""
    out = pin.neutral(model)
    for name, value in zip(robot.joint_names, q):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:  # continuous: (cos, sin)
            out[joint.idx_q : joint.idx_q + 2] = [np.cos(value), np.sin(value)]
        else:
            out[joint.idx_q] = value
    return out


def test_link_poses_and_jacobians_match_pinocchio_on_example_robot_data(erd_share: Path) -> None:
    compared = 0
    for path in sorted((erd_share / "example-robot-data" / "robots").rglob("*.urdf")):
        text = path.read_text(errors="replace")
        if "<mimic" in text or "<joint" not in text:
            continue  # mimic joints are independent in Pinocchio's default build
        try:
            model = pin.buildModelFromUrdf(str(path))
        except Exception:
            continue  # files Pinocchio itself rejects
        robot = fkin.load(path, package_dirs=[erd_share])
        assert robot.nq == model.nv, path.name
        data = model.createData()
        links = robot.link_names
        Q = robot.random(3, seed=11)
        poses = robot.fk(Q, frames=links)
        for i, q in enumerate(Q):
            qp = pin_configuration(model, robot, q)
            pin.framesForwardKinematics(model, data, qp)
            for k, link in enumerate(links):
                fid = model.getFrameId(link, pin.BODY)
                np.testing.assert_allclose(poses[i, k], data.oMf[fid].homogeneous, atol=1e-9, err_msg=f"{path.name} {link}")
            tip = robot.end_effector
            fid = model.getFrameId(tip, pin.BODY)
            jp = pin.computeFrameJacobian(model, data, qp, fid, pin.LOCAL_WORLD_ALIGNED)
            cols = [model.joints[model.getJointId(n)].idx_v for n in robot.joint_names]
            np.testing.assert_allclose(robot.jacobian(q, tip), jp[:, cols], atol=1e-9, err_msg=path.name)
            jw = pin.computeFrameJacobian(model, data, qp, fid, pin.WORLD)
            np.testing.assert_allclose(robot.jacobian(q, tip, reference="space"), jw[:, cols], atol=1e-9)
            jl = pin.computeFrameJacobian(model, data, qp, fid, pin.LOCAL)
            np.testing.assert_allclose(robot.jacobian(q, tip, reference="body"), jl[:, cols], atol=1e-9)
        compared += 1
    assert compared >= 30, f"only {compared} URDFs compared"


def test_puma560_matches_robotics_toolbox() -> None:
    puma = rtb.models.DH.Puma560()
    rows = [{"alpha": L.alpha, "a": L.a, "d": L.d, "theta": L.offset} for L in puma.links]
    ours = fkin.DH(rows, convention="standard", base=puma.base.A, tool=puma.tool.A)
    builtin = fkin.robot("puma560-sdh")
    Q = builtin.random(20, seed=4)
    for q in Q:
        want = puma.fkine(q).A
        np.testing.assert_allclose(ours.fk(q), want, atol=1e-9)
        np.testing.assert_allclose(builtin.fk(q), want, atol=1e-9)
        np.testing.assert_allclose(ours.jacobian(q), puma.jacob0(q), atol=1e-9)
        np.testing.assert_allclose(builtin.jacobian(q), puma.jacob0(q), atol=1e-9)
        np.testing.assert_allclose(ours.jacobian(q, reference="body"), puma.jacobe(q), atol=1e-9)
        assert abs(ours.manipulability(q, axes="all") - puma.manipulability(q)) < 1e-9
        assert abs(ours.manipulability(q, axes="trans") - puma.manipulability(q, axes="trans")) < 1e-9
    # The batched C path of the toolbox, end pose only.
    np.testing.assert_allclose(builtin.fk(Q), puma.ets().eval(Q), atol=1e-9)
