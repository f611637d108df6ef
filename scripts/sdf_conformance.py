"""fkin's SDFormat reader against libsdformat and Drake.

For every .sdf file in the installed `pybullet_data` and `drake` wheels:

(a) libsdformat (through the small C++ program sdf_libsdformat.cc): the
    accept/reject verdict must be fkin's, and where both accept, every
    link's world pose at q = 0 must agree within 1e-12 (positions in metres,
    rotation matrix entries);
(b) Drake (pydrake's Parser and MultibodyPlant): where both load a model,
    every link's world pose at N random configurations (default 100) must
    agree within 1e-12; and with fkin's --floating-base, where links float,
    at N/5 configurations with random free-body poses (Drake's
    SetFreeBodyPose, fkin's world_to_LINK x y z qx qy qz qw).

How configurations map: fkin's q holds the movable, non-mimic joints in
document order; each fkin variable names an SDFormat joint (`J`, or
`J::axis2` for the second value of a universal joint). Drake's joint of that
name (in the model instance of the joint's scope) gets the same value at
`position_start() (+1 for axis2)`; Drake's UniversalJoint turns about axis
then axis2, as fkin does. Every other Drake position keeps its default: the
floating joints Drake gives links that no joint holds stay at the pose in
the file, which is where fkin fixes such links. Values are drawn uniformly
within Drake's position limits where finite, else in [-pi, pi] (revolute)
or [-1, 1] m (prismatic). A ball joint is Drake's BallRpyJoint (3 values,
roll pitch yaw: R = Rz(yaw) Ry(pitch) Rx(roll)) and fkin's spherical joint
(4 values J.qx J.qy J.qz J.qw): Drake gets random roll, pitch, yaw in
[-pi, pi], fkin the quaternion of that rotation (Drake's RollPitchYaw
ToQuaternion).

Usage: sdf_conformance.py FKIN SDF_LIBSDFORMAT [CONFIGS]
Exit status 1 on any disagreement, with every one listed.
"""

import json
import math
import os
import random
import re
import subprocess
import sys
import sysconfig
import xml.etree.ElementTree as ET

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
import logging

TOL = 1e-12


def sdf_files():
    """The wheels' files (named relative to site-packages), then fkin's own
    test files (crates/fkin/tests/data/sdf: the format's traps, compared
    with both oracles too)."""
    site = sysconfig.get_paths()["purelib"]
    roots = [os.path.join(site, "pybullet_data"), os.path.join(site, "pydrake", "share", "drake")]
    files = []
    for root in roots:
        if not os.path.isdir(root):
            sys.exit(f"sdf_conformance: {root} is missing (pip install pybullet drake)")
        for d, _, names in os.walk(root):
            files += [os.path.join(d, n) for n in names if n.endswith(".sdf")]
    ours = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "crates", "fkin", "tests", "data", "sdf")
    mine = sorted(os.path.join(d, n) for d in (ours, os.path.join(ours, "broken"))
                  for n in os.listdir(d) if n.endswith(".sdf"))
    return site, sorted(files) + [os.path.normpath(p) for p in mine]


def model_names(path):
    """The models fkin can be asked for: top-level and world models."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError:
        return []
    names = []
    for el in list(root) + [m for w in root.findall("world") for m in w]:
        if el.tag == "model" and el.get("name") is not None:
            names.append(el.get("name"))
        elif el.tag == "include" and el.find("name") is not None:
            names.append(el.find("name").text.strip())
    return names


def run(cmd, cwd=None):
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def quat_matrix(w, x, y, z):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def fkin_poses(fkin, path, model, q, floating=False):
    cmd = [fkin, "pose", "--sdf", path, "--sdf-model", model, "--all", "--format", "json"]
    if floating:
        cmd.append("--floating-base")
    if q:
        cmd += ["--q", ",".join(repr(v) for v in q)]
    rc, out, err = run(cmd)
    if rc != 0:
        raise RuntimeError(err.strip())
    return {f["name"]: np.array(f["matrix"]) for f in json.loads(out)["frames"]}


def drake_plant(path):
    """Drake's plant of the file, and a note on what was changed. Drake
    makes libsdformat's warnings about elements outside the spec errors;
    PyBullet's files put friction and colours where the spec has none
    (<contact> in links, <material> in collisions). On that error only, the
    comparison reads a copy without those elements (nothing kinematic),
    written next to the original (relative mesh paths) and removed after."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    def load(p):
        plant = MultibodyPlant(0.0)
        here = os.getcwd()
        os.chdir(os.path.dirname(p))  # relative includes: see main()
        try:
            Parser(plant).AddModels(p)
        finally:
            os.chdir(here)
        plant.Finalize()
        return plant

    removed = []
    tree = None
    copy = path[: -len(".sdf")] + ".fkin-drake-copy.sdf"
    try:
        for _ in range(8):
            try:
                plant = load(copy if removed else path)
                note = f"compared with Drake without {', '.join(removed)}" if removed else None
                return plant, note
            except Exception as e:
                m = re.search(r"XML Element\[(\w+)\], child of element\[(\w+)\], not defined in SDF", str(e))
                if not m or m.group(1) in ("pose", "joint", "link", "axis", "axis2", "frame", "model"):
                    raise
                tree = tree or ET.parse(path)
                for parent in tree.getroot().iter(m.group(2)):
                    for c in parent.findall(m.group(1)):
                        parent.remove(c)
                removed.append(f"<{m.group(2)}><{m.group(1)}>")
                tree.write(copy)
        raise RuntimeError("Drake still rejects the file")
    finally:
        if os.path.exists(copy):
            os.remove(copy)


def drake_joint(plant, model, inst, local):
    """Drake's joint `local` of scope `inst`; Drake files a joint between a
    model's link and a nested model's link under the nested (the child's)
    model instance, so the other instances of `model` are searched next."""
    from pydrake.multibody.tree import ModelInstanceIndex

    first = plant.GetModelInstanceByName(inst)
    if plant.HasJointNamed(local, first):
        return plant.GetJointByName(local, first)
    for i in range(plant.num_model_instances()):
        m = ModelInstanceIndex(i)
        n = plant.GetModelInstanceName(m)
        if (n == model or n.startswith(model + "::")) and plant.HasJointNamed(local, m):
            return plant.GetJointByName(local, m)
    raise RuntimeError(f"Drake has no joint {local} in model {model}")


def split_scope(model, scoped):
    """(Drake model instance name, local name) of a scoped fkin name."""
    if "::" in scoped:
        scope, local = scoped.rsplit("::", 1)
        return f"{model}::{scope}", local
    return model, scoped


def main():
    # Drake's warnings about inertia and unsupported world elements.
    logging.getLogger("drake").setLevel(logging.ERROR)
    fkin, oracle = sys.argv[1], sys.argv[2]
    configs = int(sys.argv[3]) if len(sys.argv) > 3 else 100
    site, files = sdf_files()
    rng = random.Random(14)
    failures = []
    stats = {"files": 0, "agree_accept": 0, "agree_reject": 0, "links_q0": 0,
             "drake_models": 0, "drake_poses": 0, "drake_floating": 0, "drake_skipped": []}
    for path in files:
        rel = os.path.relpath(path, site) if path.startswith(site) else os.path.basename(path)
        stats["files"] += 1
        # libsdformat 12 and Drake resolve a relative <include><uri> against
        # the working directory, fkin against the including file's folder:
        # the oracles run from the file's folder, so that one level of
        # relative includes means the same file to all three.
        folder = os.path.dirname(path)
        rc, out, err = run([oracle, path], cwd=folder)
        if rc != 0:
            failures.append(f"{rel}: libsdformat oracle failed: {err.strip()}")
            continue
        lib = json.loads(out)
        names = list(lib["models"]) if lib["ok"] else model_names(path)
        # fkin's verdict: every model of the file reads.
        verdicts = {}
        for name in names or [None]:
            cmd = [fkin, "check", path, "--format", "json"] + (["--sdf-model", name] if name else [])
            rc, out, err = run(cmd)
            verdicts[name] = (rc == 0, json.loads(out) if rc == 0 else err.strip().splitlines()[0])
        fkin_ok = all(v[0] for v in verdicts.values())
        if fkin_ok != lib["ok"]:
            why = lib.get("errors", [])[:2] if not lib["ok"] else [v[1] for v in verdicts.values() if not v[0]]
            failures.append(f"{rel}: libsdformat {'accepts' if lib['ok'] else 'rejects'}, fkin "
                            f"{'accepts' if fkin_ok else 'rejects'}: {why}")
            continue
        if not lib["ok"]:
            stats["agree_reject"] += 1
            print(f"  both reject {rel}: libsdformat: {lib['errors'][0]} | fkin: "
                  f"{[v[1] for v in verdicts.values()][0]}")
            continue
        stats["agree_accept"] += 1
        # (a) q = 0 link poses against libsdformat.
        for name, links in lib["models"].items():
            # No --q: fkin's neutral configuration (zeros, identity quaternions).
            poses = fkin_poses(fkin, path, name, [])
            for link, p in links.items():
                if link not in poses:
                    failures.append(f"{rel} model {name}: fkin has no frame for link {link}")
                    continue
                m = poses[link]
                dp = np.max(np.abs(m[:3, 3] - np.array(p[:3])))
                dr = np.max(np.abs(m[:3, :3] - quat_matrix(*p[3:])))
                stats["links_q0"] += 1
                if max(dp, dr) > TOL:
                    failures.append(f"{rel} model {name} link {link} at q=0: libsdformat differs "
                                    f"by {dp:.3e} m, {dr:.3e} in rotation")
        # (b) random configurations against Drake.
        try:
            plant, note = drake_plant(path)
            if note:
                print(f"  {rel}: {note}")
        except Exception as e:  # Drake's own limits (e.g. unsupported elements)
            stats["drake_skipped"].append(f"{rel}: Drake: {str(e).splitlines()[0][:160]}")
            continue
        for name in lib["models"]:
            check = verdicts[name][1]
            variables = check["q"]
            links = [t["link"] for t in check["tree"] if t["link"] != "world"]
            context = plant.CreateDefaultContext()
            slots, ranges, balls = [], [], []
            for i, v in enumerate(variables):
                if v.endswith(".qx"):
                    # fkin's ball joint: J.qx J.qy J.qz J.qw; Drake's BallRpyJoint: 3 rpy values.
                    inst, local = split_scope(name, v[: -len(".qx")])
                    joint = drake_joint(plant, name, inst, local)
                    balls.append((i, joint.position_start()))
                    continue
                if v.endswith((".qy", ".qz", ".qw")):
                    continue
                second = v.endswith("::axis2")
                joint_name = v[: -len("::axis2")] if second else v
                inst, local = split_scope(name, joint_name)
                joint = drake_joint(plant, name, inst, local)
                k = 1 if second else 0
                lo, hi = joint.position_lower_limits()[k], joint.position_upper_limits()[k]
                if not (math.isfinite(lo) and math.isfinite(hi)):
                    span = 1.0 if "Prismatic" in joint.type_name() or "prismatic" in joint.type_name() else math.pi
                    lo, hi = -span, span
                slots.append(joint.position_start() + k)
                ranges.append((lo, hi))
            bodies = []
            for link in links:
                inst, local = split_scope(name, link)
                bodies.append((link, plant.GetBodyByName(local, plant.GetModelInstanceByName(inst))))
            stats["drake_models"] += 1
            worst = 0.0
            scalar = [i for i, v in enumerate(variables) if not v.endswith((".qx", ".qy", ".qz", ".qw"))]
            for _ in range(configs if variables else 1):
                values = [float(rng.uniform(float(lo), float(hi))) for lo, hi in ranges]
                full = plant.GetPositions(context).copy()
                for s, v in zip(slots, values):
                    full[s] = v
                q = [0.0] * len(variables)
                for i, v in zip(scalar, values):
                    q[i] = v
                for i, start in balls:
                    rpy = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
                    full[start:start + 3] = rpy
                    quat = RollPitchYaw(rpy).ToQuaternion()
                    q[i:i + 4] = [quat.x(), quat.y(), quat.z(), quat.w()]
                plant.SetPositions(context, full)
                poses = fkin_poses(fkin, path, name, q)
                for link, body in bodies:
                    x = plant.EvalBodyPoseInWorld(context, body).GetAsMatrix4()
                    d = float(np.max(np.abs(x - poses[link])))
                    worst = max(worst, d)
                    stats["drake_poses"] += 1
                    if d > TOL:
                        failures.append(f"{rel} model {name} link {link} at q={q}: Drake differs by {d:.3e}")
                        break
            print(f"  {rel} [{name}]: {len(variables)} joint values, {len(links)} links, "
                  f"worst difference from Drake {worst:.2e}")
            # --floating-base: the links no joint moves float, their 7 values
            # (x y z qx qy qz qw) the pose Drake's SetFreeBodyPose gets.
            roots = [t["link"] for t in check["tree"] if t["depth"] == 1 and t["type"] == "fixed (generated)"]
            if not roots:
                continue
            rc, out, err = run([fkin, "pose", "--sdf", path, "--sdf-model", name, "--floating-base", "--format", "json"])
            if rc != 0:
                failures.append(f"{rel} model {name} --floating-base: {err.strip()}")
                continue
            floating = (len(json.loads(out)["q"]) - len(variables)) // 7
            free = []
            for link in roots:
                inst, local = split_scope(name, link)
                if plant.GetBodyByName(local, plant.GetModelInstanceByName(inst)).is_floating_base_body():
                    free.append(link)
            if len(free) != floating:
                failures.append(f"{rel} model {name}: fkin floats {floating} links, Drake {len(free)} ({free})")
                continue
            if not free:
                continue  # a static model: both weld its links
            stats["drake_floating"] += 1
            worst = 0.0
            for _ in range(max(configs // 5, 1)):
                values = [float(rng.uniform(float(lo), float(hi))) for lo, hi in ranges]
                full = plant.GetPositions(context).copy()
                for s_, v in zip(slots, values):
                    full[s_] = v
                q = [0.0] * len(variables)
                for i, v in zip(scalar, values):
                    q[i] = v
                for i, start in balls:
                    rpy = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
                    full[start:start + 3] = rpy
                    quat = RollPitchYaw(rpy).ToQuaternion()
                    q[i:i + 4] = [quat.x(), quat.y(), quat.z(), quat.w()]
                plant.SetPositions(context, full)
                head = []
                for link in free:
                    inst, local = split_scope(name, link)
                    body = plant.GetBodyByName(local, plant.GetModelInstanceByName(inst))
                    quat = RollPitchYaw([rng.uniform(-math.pi, math.pi) for _ in range(3)]).ToQuaternion()
                    p = [rng.uniform(-1, 1) for _ in range(3)]
                    plant.SetFreeBodyPose(context, body, RigidTransform(quat, p))
                    head += p + [quat.x(), quat.y(), quat.z(), quat.w()]
                poses = fkin_poses(fkin, path, name, head + q, floating=True)
                for link, body in bodies:
                    x = plant.EvalBodyPoseInWorld(context, body).GetAsMatrix4()
                    d = float(np.max(np.abs(x - poses[link])))
                    worst = max(worst, d)
                    stats["drake_poses"] += 1
                    if d > TOL:
                        failures.append(f"{rel} model {name} --floating-base link {link}: Drake differs by {d:.3e}")
                        break
            print(f"  {rel} [{name}] --floating-base: {len(free)} floating links, "
                  f"worst difference from Drake {worst:.2e}")
    print(f"{stats['files']} files: {stats['agree_accept']} accepted and {stats['agree_reject']} rejected "
          f"by both libsdformat and fkin; {stats['links_q0']} link poses at q=0 against libsdformat; "
          f"{stats['drake_models']} models, {stats['drake_poses']} link poses against Drake "
          f"({configs} configurations per model with joints; {stats['drake_floating']} models also "
          f"with --floating-base, {max(configs // 5, 1)} configurations each)")
    for s in stats["drake_skipped"]:
        print(f"  not compared with Drake (Drake cannot load it): {s}")
    if failures:
        print(f"{len(failures)} DISAGREEMENTS:")
        for f in failures:
            print(f"  {f}")
        sys.exit(1)
    print("sdf_conformance: all agree")


if __name__ == "__main__":
    main()
