"""Reference frame Jacobians from Pinocchio for the URDFs of example-robot-data.

Usage: python conformance_jacobian.py OUT_DIR [CONFIGS=5]

For every file Pinocchio loads with its mimic joints honoured (fixed base
and free-flyer root `root_joint`), writes OUT_DIR/<case>.json with random
configurations (by joint name, as conformance_reference.py draws them) and
computeFrameJacobian in WORLD and LOCAL_WORLD_ALIGNED for three link
frames. Rows are [linear; angular]; each column is named: a one-valued
joint by its name, a planar joint as NAME.x NAME.y NAME.theta, a free flyer
as NAME.v0 … NAME.v5 (its body twist (v, ω)). OUT_DIR/index.json lists the
cases.
"""

import json
import os
import sys

import numpy as np
import pinocchio as pin

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import conformance_reference as cr  # noqa: E402


def column_names(model):
    names = [None] * model.nv
    for jid in range(1, model.njoints):
        j = model.joints[jid]
        if j.nv == 0 or "Mimic" in j.shortname():
            continue
        name = model.names[jid]
        if j.nv == 1:
            names[j.idx_v] = name
        elif j.nv == 3:
            for k, c in enumerate(["x", "y", "theta"]):
                names[j.idx_v + k] = f"{name}.{c}"
        elif j.nv == 6:
            for k in range(6):
                names[j.idx_v + k] = f"{name}.v{k}"
        else:
            raise RuntimeError(f"joint {name}: nv = {j.nv}")
    return names


def main():
    out_dir = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    os.makedirs(out_dir, exist_ok=True)
    share, robots = cr.robots_dir()
    files = []
    for d, _, names in os.walk(robots):
        files += [os.path.join(d, f) for f in names if f.endswith(".urdf")]
    files.sort()
    index = []
    for k, path in enumerate(files):
        rel = os.path.relpath(path, robots)
        mimics = cr.mimic_relations(path)
        for floating in (False, True):
            try:
                model = cr.load(path, floating, bool(mimics))
            except Exception:
                continue  # no reference: the pose conformance says why
            if model.nv == 0:
                continue
            try:
                cols = column_names(model)
            except RuntimeError:
                continue
            if any(c is None for c in cols):
                continue
            data = model.createData()
            bodies = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
            picks = sorted({bodies[-1], bodies[len(bodies) // 2], bodies[min(1, len(bodies) - 1)]})
            rng = np.random.default_rng(5000 + k)
            configs = []
            for _ in range(n):
                q, named = cr.sample(model, rng, mimics, False)
                jac = {}
                for f in picks:
                    fid = model.getFrameId(f, pin.FrameType.BODY)
                    w = pin.computeFrameJacobian(model, data, q, fid, pin.ReferenceFrame.WORLD)
                    a = pin.computeFrameJacobian(
                        model, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
                    )
                    jac[f] = {"world": w.tolist(), "aligned": a.tolist()}
                configs.append({"q": named, "jacobians": jac})
            fname = rel.replace("/", "__") + (".floating" if floating else "") + ".json"
            with open(os.path.join(out_dir, fname), "w") as fh:
                json.dump({"columns": cols, "frames": picks, "configs": configs}, fh)
            index.append(
                {
                    "file": path,
                    "name": rel,
                    "package_path": share,
                    "floating_base": floating,
                    "reference": fname,
                }
            )
    with open(os.path.join(out_dir, "index.json"), "w") as fh:
        json.dump(index, fh, indent=1)
    print(f"{len(index)} cases with Pinocchio frame Jacobians in {out_dir}")


if __name__ == "__main__":
    main()
