"""fkin xacro against the PyPI xacro on every xacro file of rtb-data and
cookie-description.

usage: xacro_conformance.py FKIN OUTDIR

Each file is expanded by both (the reference with a stand-in
ament_index_python on PYTHONPATH, see scripts/xacro_stub), the outputs
compared as canonical XML (comments dropped, attributes sorted, whitespace
collapsed, numbers parsed) and, when both are URDF robots, by the pose of
every link (fkin pose --all) at the zero configuration. Files the reference
rejects must be rejected by fkin with a FILE:LINE:COL error. Exit 1 on any
difference.
"""
import json
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import cookie_description
import rtbdata

fkin, out = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
os.makedirs(out, exist_ok=True)
root = os.path.dirname(rtbdata.__file__)
here = os.path.dirname(os.path.abspath(__file__))
packages = [os.path.join(root, "xacro"), os.path.join(root, "xacro", "kuka_description"),
            os.path.join(root, "armer_xarm", "data", "xacro")]
# rtb-data renamed some packages (kuka_kr6_support is kuka_description/kuka_kr6,
# abb_irb140 is abb_irb140_description): links under the old names.
alias = os.path.join(out, "packages")
os.makedirs(alias, exist_ok=True)
kuka = os.path.join(root, "xacro", "kuka_description")
links = {"abb_irb140": os.path.join(root, "xacro", "abb_irb140_description")}
for d in sorted(os.listdir(kuka)):
    if d.startswith("kuka_") and d != "kuka_resources":
        links[d + "_support"] = os.path.join(kuka, d)
for name, target in links.items():
    link = os.path.join(alias, name)
    if not os.path.islink(link):
        os.symlink(target, link)
packages.append(alias)
env = dict(os.environ)
env["FKIN_XACRO_PACKAGES"] = os.pathsep.join(packages)
env["PYTHONPATH"] = os.path.join(here, "xacro_stub") + os.pathsep + env.get("PYTHONPATH", "")
env["ROS_PACKAGE_PATH"] = os.pathsep.join(packages)
xacro_cmd = [sys.executable, "-c", "import sys, xacro; sys.argv[0] = 'xacro'; xacro.main()"]

NUM = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def norm_text(t):
    words = (t or "").split()
    out = []
    for w in words:
        if NUM.match(w):
            out.append(repr(round(float(w), 9) + 0.0))
        else:
            out.append(w)
    return " ".join(out)


def canon(e):
    attrs = sorted((k, norm_text(v)) for k, v in e.attrib.items())
    kids = [canon(c) for c in e if isinstance(c.tag, str)]
    return (e.tag, tuple(attrs), norm_text(e.text) + "|" + "|".join(norm_text(c.tail) for c in e), tuple(kids))


def first_diff(a, b, path=""):
    if a[0] != b[0]:
        return f"{path}: element <{a[0]}> vs <{b[0]}>"
    p = f"{path}/{a[0]}"
    if a[1] != b[1]:
        return f"{p}: attributes {dict(a[1])} vs {dict(b[1])}"
    if a[2] != b[2]:
        return f"{p}: text {a[2]!r} vs {b[2]!r}"
    for i, (x, y) in enumerate(zip(a[3], b[3])):
        d = first_diff(x, y, f"{p}[{i}]")
        if d:
            return d
    if len(a[3]) != len(b[3]):
        return f"{p}: {len(a[3])} vs {len(b[3])} children"
    return None


def poses(path):
    r = subprocess.run([fkin, "pose", "--urdf", path, "--all", "--format", "json"],
                       capture_output=True, text=True, env=env)
    if r.returncode != 0:
        return None, r.stderr.strip()
    return {f["name"]: f["matrix"] for f in json.loads(r.stdout)["frames"]}, None


cookie = os.path.dirname(cookie_description.__file__)
packages.append(os.path.dirname(cookie))
env["FKIN_XACRO_PACKAGES"] = os.pathsep.join(packages)
env["ROS_PACKAGE_PATH"] = os.pathsep.join(packages)
files = []
for top in [root, cookie]:
    for d, _, names in os.walk(top):
        files += [os.path.join(d, n) for n in names if n.endswith(".xacro")]
files.sort()
failures, equal, both_rejected = [], 0, 0
for f in files:
    rel = os.path.relpath(f, os.path.dirname(root))
    base = os.path.join(out, rel.replace(os.sep, "__"))
    ref = subprocess.run(xacro_cmd + [f], capture_output=True, text=True, env=env)
    got = subprocess.run([fkin, "xacro", f], capture_output=True, text=True, env=env)
    if ref.returncode != 0:
        msg = ref.stderr.strip().splitlines()
        first = got.stderr.splitlines()[0] if got.stderr else ""
        positioned = re.match(r"^.+:\d+:\d+: error: ", first) is not None
        if got.returncode != 0 and positioned:
            both_rejected += 1
            print(f"both reject {rel}\n    xacro: {msg[0] if msg else ''}\n    fkin:  {first}")
        else:
            failures.append(f"{rel}: the reference rejects it ({msg[0] if msg else ''}) but fkin "
                            + ("accepts it" if got.returncode == 0 else f"gives no position: {first}"))
        continue
    if got.returncode != 0:
        failures.append(f"{rel}: the reference expands it, fkin fails: {got.stderr.strip()}")
        continue
    with open(base + ".ref.urdf", "w") as h:
        h.write(ref.stdout)
    with open(base + ".fkin.urdf", "w") as h:
        h.write(got.stdout)
    a, b = canon(ET.fromstring(ref.stdout)), canon(ET.fromstring(got.stdout))
    d = first_diff(a, b)
    if d:
        failures.append(f"{rel}: XML differs at {d}")
        continue
    if a[0] == "robot" and any(c[0] == "link" for c in a[3]):
        pa, ea = poses(base + ".ref.urdf")
        pb, eb = poses(base + ".fkin.urdf")
        if ea or eb:
            if (ea is None) != (eb is None):
                failures.append(f"{rel}: fkin pose: {ea or eb}")
                continue
        elif pa.keys() != pb.keys() or any(
                abs(x - y) > 1e-12 for k in pa for ra, rb in zip(pa[k], pb[k]) for x, y in zip(ra, rb)):
            failures.append(f"{rel}: link poses differ")
            continue
    equal += 1
print(f"{len(files)} xacro files: {equal} equal, {both_rejected} rejected by both, {len(failures)} differences")
for m in failures:
    print("DIFF", m)
sys.exit(1 if failures else 0)
