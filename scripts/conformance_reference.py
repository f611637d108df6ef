"""Reference link poses from Pinocchio for every URDF of example-robot-data.

Usage: python conformance_reference.py OUT_DIR [CONFIGS=20] [EXTRA.urdf ...]

Writes OUT_DIR/index.json (a list of cases) and one JSON file per case with
random configurations inside the limits, given by joint name (continuous
joints by angle, not Pinocchio's (cos, sin)), and the world pose of every
link (Pinocchio BODY frame) as a row-major 3x4 matrix. Each URDF is taken
with a fixed base and with a free-flyer root joint named root_joint.
EXTRA files (fkin's own test robots: planar, floating and mimic joints that
example-robot-data lacks) are compared the same way, named extra/FILE.
"""

import json
import math
import os
import sys
import sysconfig
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin


def robots_dir():
    share = os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix", "share")
    return share, os.path.join(share, "example-robot-data", "robots")


def mimic_relations(path):
    """joint -> (master, multiplier, offset) for movable joints with <mimic>."""
    out = {}
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError:
        return out
    for j in root.iter("joint"):
        m = j.find("mimic")
        if m is None or j.get("type") == "fixed":
            continue
        out[j.get("name")] = (
            m.get("joint"),
            float(m.get("multiplier", "1")),
            float(m.get("offset", "0")),
        )
    return out


def load(path, floating, mimic):
    args = [path]
    if floating:
        args += [pin.JointModelFreeFlyer(), "root_joint"]
    return pin.buildModelFromUrdf(*args, mimic=mimic)


def sample(model, rng, mimics, fallback):
    """A random configuration: (pinocchio q, values by joint name)."""
    q = pin.neutral(model)
    named = {}
    values = {}
    for jid in range(1, model.njoints):
        j = model.joints[jid]
        name = model.names[jid]
        if j.nq == 0:
            continue
        iq = j.idx_q
        kind = j.shortname()
        if name in mimics and fallback:
            continue  # set below from its master
        if j.nq == 7:
            pos = rng.uniform(-1.0, 1.0, 3)
            quat = rng.normal(size=4)
            quat /= np.linalg.norm(quat)
            q[iq : iq + 7] = list(pos) + list(quat)  # x y z qx qy qz qw
            for k, c in enumerate(["x", "y", "z", "qx", "qy", "qz", "qw"]):
                named[f"{name}.{c}"] = float(q[iq + k])
            continue
        if j.nq == 4 and j.nv == 3:  # planar: (x, y, cos, sin)
            x, y = rng.uniform(-1.0, 1.0, 2)
            th = rng.uniform(-math.pi, math.pi)
            q[iq : iq + 4] = [x, y, math.cos(th), math.sin(th)]
            named[f"{name}.x"], named[f"{name}.y"], named[f"{name}.theta"] = float(x), float(y), th
            continue
        if j.nq == 2 and j.nv == 1:  # unbounded revolute: (cos, sin)
            th = rng.uniform(-math.pi, math.pi)
            q[iq], q[iq + 1] = math.cos(th), math.sin(th)
            named[name] = th
            values[name] = th
            continue
        if j.nq != 1:
            raise RuntimeError(f"joint {name}: unexpected {kind} with nq={j.nq}")
        prismatic = kind.startswith("JointModelP")
        span = 0.5 if prismatic else math.pi
        lo = max(model.lowerPositionLimit[iq], -span)
        hi = min(model.upperPositionLimit[iq], span)
        if lo > hi:
            lo = hi = 0.5 * (lo + hi)
        v = rng.uniform(lo, hi)
        q[iq] = v
        named[name] = v
        values[name] = v
    if fallback:
        # Pinocchio treated mimic joints as free: give them the mimic value.
        for name, (master, mul, off) in mimics.items():
            chain, cur = [], name
            a, b = 1.0, 0.0
            while cur in mimics:
                m, k, c = mimics[cur]
                b += a * c
                a *= k
                cur = m
                chain.append(cur)
                if len(chain) > len(mimics):
                    raise RuntimeError("mimic cycle")
            v = a * values[cur] + b
            jid = model.getJointId(name)
            j = model.joints[jid]
            if j.nq == 2:
                q[j.idx_q], q[j.idx_q + 1] = math.cos(v), math.sin(v)
            else:
                q[j.idx_q] = v
    return q, named


def main():
    out_dir = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    os.makedirs(out_dir, exist_ok=True)
    share, robots = robots_dir()
    files = []
    for d, _, names in os.walk(robots):
        files += [os.path.join(d, f) for f in names if f.endswith(".urdf")]
    files.sort()
    extra = sys.argv[3:]
    index = []
    for k, path in enumerate(files + extra):
        rel = os.path.relpath(path, robots) if k < len(files) else "extra/" + os.path.basename(path)
        mimics = mimic_relations(path)
        for floating in (False, True):
            case = {
                "file": os.path.abspath(path),
                "name": rel,
                "package_path": share,
                "floating_base": floating,
            }
            try:
                try:
                    model = load(path, floating, bool(mimics))
                    fallback = False
                except Exception as e:  # mimic=True fails on mimic-before-master
                    if not mimics:
                        raise
                    model = load(path, floating, False)
                    fallback = True
                    case["mimic_fallback"] = str(e)
            except Exception as e:
                case["pinocchio_error"] = str(e)
                index.append(case)
                continue
            if fallback and any(m not in mimics and m not in model.names for m, _, _ in mimics.values()):
                case["pinocchio_error"] = "mimic names a missing joint"
                index.append(case)
                continue
            data = model.createData()
            rng = np.random.default_rng(1000 + k)
            links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
            configs = []
            try:
                for _ in range(n):
                    q, named = sample(model, rng, mimics, fallback)
                    pin.framesForwardKinematics(model, data, q)
                    poses = {}
                    for f in model.frames:
                        if f.type == pin.FrameType.BODY:
                            m = data.oMf[model.getFrameId(f.name, pin.FrameType.BODY)]
                            h = m.homogeneous
                            poses[f.name] = [float(h[r, c]) for r in range(3) for c in range(4)]
                    configs.append({"q": named, "poses": poses})
            except (RuntimeError, KeyError) as e:
                case["pinocchio_error"] = f"sampling: {e}"
                index.append(case)
                continue
            fname = rel.replace("/", "__") + (".floating" if floating else "") + ".json"
            with open(os.path.join(out_dir, fname), "w") as f:
                json.dump({"links": links, "configs": configs}, f)
            case["reference"] = fname
            case["mimic_in_pinocchio"] = bool(mimics) and not fallback
            index.append(case)
    with open(os.path.join(out_dir, "index.json"), "w") as f:
        json.dump(index, f, indent=1)
    ok = sum(1 for c in index if "reference" in c)
    print(f"{len(files)} URDF files, {len(index)} cases, {ok} with Pinocchio references in {out_dir}")


if __name__ == "__main__":
    main()
