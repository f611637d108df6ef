"""MuJoCo's body and site poses at random in-range qpos, for every MJCF
model shipped in the given Python packages, written for fkin's comparison
test (crates/fkin/tests/it/mjcf_mujoco.rs).

Usage: mjcf_conformance.py OUT_DIR CONFIGS (PACKAGE | FILE.xml)...

For each package every *.xml file under its installed folder whose top
element is <mujoco> (and each FILE.xml given) is compiled with mujoco.MjModel.from_xml_path. Models
MuJoCo compiles get CONFIGS random configurations: hinges and slides
uniform in their range when limited (hinges in [-pi, pi), slides in [-1, 1)
otherwise), ball and free quaternions uniform on the unit sphere, free
positions in [-1, 1)^3. mj_kinematics gives xpos, xmat, site_xpos and
site_xmat. OUT_DIR/index.json lists every file with its verdict; each
compiled model gets OUT_DIR/N.json.
"""

import importlib.util
import json
import os
import re
import sys

import mujoco
import numpy as np


def package_dirs(name):
    spec = importlib.util.find_spec(name)
    if spec is None:
        sys.exit(f"mjcf_conformance: package {name} is not installed")
    return list(spec.submodule_search_locations or [os.path.dirname(spec.origin)])


def is_mjcf(path):
    try:
        with open(path, "rb") as f:
            head = f.read(4096).decode("utf-8", "replace")
    except OSError:
        return False
    head = re.sub(r"<!--.*?-->", "", head, flags=re.S)
    head = re.sub(r"<\?.*?\?>", "", head, flags=re.S)
    m = re.search(r"<\s*([A-Za-z_][\w.-]*)", head)
    return bool(m) and m.group(1) == "mujoco"


FREE, BALL, SLIDE, HINGE = (int(mujoco.mjtJoint.mjJNT_FREE), int(mujoco.mjtJoint.mjJNT_BALL),
                            int(mujoco.mjtJoint.mjJNT_SLIDE), int(mujoco.mjtJoint.mjJNT_HINGE))


def sample(model, rng):
    q = np.array(model.qpos0, dtype=float)
    for j in range(model.njnt):
        adr = model.jnt_qposadr[j]
        t = int(model.jnt_type[j])
        if t in (HINGE, SLIDE):
            if model.jnt_limited[j]:
                lo, hi = model.jnt_range[j]
            elif t == HINGE:
                lo, hi = -np.pi, np.pi
            else:
                lo, hi = -1.0, 1.0
            q[adr] = rng.uniform(lo, hi)
        else:
            quat = rng.normal(size=4)
            quat /= np.linalg.norm(quat)
            if t == FREE:
                q[adr:adr + 3] = rng.uniform(-1.0, 1.0, size=3)
                q[adr + 3:adr + 7] = quat
            else:
                q[adr:adr + 4] = quat
    return q


def main():
    out, configs, packages = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    out = os.path.abspath(out)
    os.makedirs(out, exist_ok=True)
    packages = [os.path.abspath(p) if p.endswith(".xml") else p for p in packages]
    # MuJoCo writes MUJOCO_LOG.TXT into the working folder: keep it there.
    os.chdir(out)
    rng = np.random.default_rng(20261215)
    index = []
    files = []
    for package in packages:
        if package.endswith(".xml"):
            files.append(("fkin tests", package))
            continue
        for base in package_dirs(package):
            for folder, dirs, names in sorted(os.walk(base)):
                dirs.sort()
                for n in sorted(names):
                    path = os.path.join(folder, n)
                    if n.endswith(".xml") and is_mjcf(path):
                        files.append((package, path))
    for package, path in files:
        entry = {"package": package, "file": path}
        try:
            model = mujoco.MjModel.from_xml_path(path)
        except Exception as e:  # MuJoCo's own verdict, kept as its reason
            entry["mujoco"] = "rejects"
            entry["reason"] = " ".join(str(e).split())[:300]
            index.append(entry)
            continue
        data = mujoco.MjData(model)
        rows = []
        for _ in range(configs):
            q = sample(model, rng)
            data.qpos[:] = q
            mujoco.mj_kinematics(model, data)
            rows.append({
                "qpos": q.tolist(),
                "xpos": data.xpos.tolist(),
                "xmat": data.xmat.tolist(),
                "site_xpos": data.site_xpos.tolist(),
                "site_xmat": data.site_xmat.tolist(),
            })
        name = f"{len(index)}.json"
        with open(os.path.join(out, name), "w") as f:
            json.dump({
                "file": path,
                "nq": int(model.nq),
                "nbody": int(model.nbody),
                "nsite": int(model.nsite),
                "bodies": [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b)
                           for b in range(model.nbody)],
                "sites": [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SITE, s)
                          for s in range(model.nsite)],
                "rows": rows,
            }, f)
        entry["mujoco"] = "compiles"
        entry["data"] = name
        index.append(entry)
    with open(os.path.join(out, "index.json"), "w") as f:
        json.dump({"mujoco": mujoco.__version__, "models": index}, f, indent=1)
    ok = sum(e["mujoco"] == "compiles" for e in index)
    print(f"mjcf_conformance: {len(index)} MJCF files, MuJoCo {mujoco.__version__} compiles {ok}")


if __name__ == "__main__":
    main()
