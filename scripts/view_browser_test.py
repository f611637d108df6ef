"""`fkin view` in a real browser (Debian's chromium, driven by Playwright).

usage: view_browser_test.py FKIN OUT_DIR ERD_SHARE

For each robot: start `fkin view`, open the page, wait for every mesh, fail
on any console error or page error, save a screenshot under OUT_DIR. On the
test robots: move a slider with the mouse and type into a number box, then
check that the displayed pose (matrix, xyz, rpy, quaternion) is `fkin pose`
at the displayed q to 1e-9. On talos: drag a slider and report the latency
from each input event to the updated pose and picture (performance.now()
in the page; see docs/VIEW.md).
"""

import json
import math
import os
import shlex
import statistics
import subprocess
import sys

from playwright.sync_api import sync_playwright

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--use-gl=swiftshader",
    "--enable-unsafe-swiftshader",
    "--headless",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
TOL = 1e-9

FKIN, OUT, SHARE = sys.argv[1], sys.argv[2], sys.argv[3]
ROBOTS = os.path.join(SHARE, "example-robot-data", "robots")
os.makedirs(OUT, exist_ok=True)
failures = []


def check(ok, msg):
    if not ok:
        failures.append(msg)
        print("FAIL:", msg, flush=True)


class Viewer:
    def __init__(self, robot_args):
        self.robot_args = robot_args
        env = dict(os.environ)
        env.pop("ROS_PACKAGE_PATH", None)
        env.pop("AMENT_PREFIX_PATH", None)
        self.proc = subprocess.Popen(
            [FKIN, "view", *robot_args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
        )
        line = self.proc.stdout.readline()
        if "http://" not in line:
            raise SystemExit(f"fkin view {robot_args}: no URL: {line!r} {self.proc.stderr.read()}")
        self.url = line.split()[2]

    def close(self):
        self.proc.send_signal(2)
        out, err = self.proc.communicate(timeout=20)
        check(self.proc.returncode == 0, f"fkin view {self.robot_args} exit code {self.proc.returncode}: {err}")
        check("stopped" in out, f"fkin view {self.robot_args} did not say it stopped: {out!r}")
        return err


def fkin_pose(robot_args, q, frame):
    out = subprocess.run(
        [FKIN, "pose", *robot_args, f"--q={q}", "--frame", frame, "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)["frames"][0]["matrix"]


def rot_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]


def rot_quat(x, y, z, w):
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]


def numbers(text):
    return [float(t) for t in text.split() if t.lstrip("-").replace(".", "", 1).isdigit()]


def open_page(browser, viewer, query="", name=""):
    # The page forbids eval (CSP); Playwright's waits need it.
    page = browser.new_page(viewport={"width": 1400, "height": 900}, bypass_csp=True)
    errors = []
    page.on("console", lambda m: errors.append(f"console {m.type}: {m.text}") if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(f"page error: {e}"))
    # Chromium reports some completed mesh fetches as net::ERR_ABORTED;
    # a mesh that really failed shows up in meshErrors and as a console error.
    page.on("requestfailed", lambda r: None if r.failure == "net::ERR_ABORTED" else errors.append(f"request failed: {r.url} {r.failure}"))
    page.goto(viewer.url + query)
    try:
        page.wait_for_function(
            "window.fkinView && window.fkinView.ready && window.fkinView.meshesPending === 0", timeout=40_000, polling=100
        )
    except Exception:
        state = page.evaluate("JSON.stringify(window.fkinView)")
        raise SystemExit(f"{name}: the page did not finish loading: {state}; {page.text_content('#error')}; {errors}")
    page.wait_for_timeout(300)  # the fit after the last mesh, and one paint
    mesh_errors = page.evaluate("window.fkinView.meshErrors")
    check(not mesh_errors, f"{name}: meshes failed: {mesh_errors}")
    return page, errors


def updates(page):
    return page.evaluate("window.fkinView.updates")


def wait_update(page, before):
    page.wait_for_function(f"window.fkinView.updates > {before}", timeout=20_000, polling=20)
    page.wait_for_timeout(50)
    page.wait_for_function("window.fkinView.updates === Number(document.getElementById('pose').dataset.updates)", polling=20)


def displayed_pose(page):
    cells = page.eval_on_selector_all("#matrix td", "tds => tds.map(td => [Number(td.dataset.r), Number(td.dataset.c), td.textContent])")
    m = [[None] * 4 for _ in range(4)]
    for r, c, t in cells:
        m[r][c] = float(t)
    return {
        "matrix": m,
        "xyz": numbers(page.text_content("#xyz")),
        "rpy": numbers(page.text_content("#rpy")),
        "quat": numbers(page.text_content("#quat")),
        "q": page.get_attribute("#q", "data-q"),
        "frame": page.input_value("#frame"),
    }


def check_pose(page, robot_args, name):
    d = displayed_pose(page)
    expected = fkin_pose(robot_args, d["q"], d["frame"])
    worst = max(abs(d["matrix"][r][c] - expected[r][c]) for r in range(4) for c in range(4))
    check(worst <= TOL, f"{name}: displayed matrix differs from fkin pose by {worst:.3g} (q={d['q']}, frame {d['frame']})")
    worst_xyz = max(abs(d["xyz"][k] - expected[k][3]) for k in range(3))
    check(worst_xyz <= TOL, f"{name}: displayed xyz differs from fkin pose by {worst_xyz:.3g}")
    for label, rot in (("rpy", rot_rpy(*d["rpy"])), ("quaternion", rot_quat(*d["quat"]))):
        # Rounding the shown angles to 1e-10 moves the matrix by about as much.
        w = max(abs(rot[r][c] - expected[r][c]) for r in range(3) for c in range(3))
        check(w <= TOL, f"{name}: displayed {label} is {w:.3g} from fkin pose's rotation")
    # The panel's command line, run as a shell would split it, gives the
    # same pose.
    words = shlex.split(page.text_content("#cmd"))
    check(words[:2] == ["fkin", "pose"], f"{name}: the panel's command is {words}")
    out = subprocess.run([FKIN, *words[1:], "--format", "json"], check=True, capture_output=True, text=True).stdout
    pasted = json.loads(out)["frames"][0]["matrix"]
    check(pasted == expected, f"{name}: the panel's command {words} gives another pose")
    print(f"  {name}: frame {d['frame']} at q={d['q']}: matrix within {worst:.1e} of fkin pose (the panel's command too)", flush=True)
    return d


def slider_box(page, index):
    return page.locator("#sliders input[type=range]").nth(index).bounding_box()


def test_interaction(browser, robot_args, name, q_url):
    viewer = Viewer(robot_args)
    page, errors = open_page(browser, viewer, f"?q={q_url}", name)
    d = displayed_pose(page)
    check(d["q"] == q_url, f"{name}: ?q={q_url} shown as q={d['q']}")
    check_pose(page, robot_args, f"{name} from ?q=")
    # Drag-free click on the second slider, at 70 % of its length.
    before = updates(page)
    box = slider_box(page, 1)
    page.mouse.click(box["x"] + 0.7 * box["width"], box["y"] + box["height"] / 2)
    wait_update(page, before)
    moved = check_pose(page, robot_args, f"{name} after a slider click")
    check(moved["q"] != q_url, f"{name}: the slider click did not change q")
    # A value typed into the first number box.
    before = updates(page)
    page.fill("#sliders .row:nth-child(1) input[type=number]", "0.4321")
    page.press("#sliders .row:nth-child(1) input[type=number]", "Enter")
    wait_update(page, before)
    typed = check_pose(page, robot_args, f"{name} after typing 0.4321")
    check(typed["q"].split(",")[0] == "0.4321", f"{name}: typed value not in q: {typed['q']}")
    # Another frame, then degrees: the number box shows degrees, q stays radians.
    frames = page.eval_on_selector_all("#frame option", "os => os.map(o => o.value)")
    before = updates(page)
    page.select_option("#frame", frames[len(frames) // 2])
    wait_update(page, before)
    check_pose(page, robot_args, f"{name} frame {frames[len(frames) // 2]}")
    before = updates(page)
    page.check("#deg")
    wait_update(page, before)
    shown = float(page.input_value("#sliders .row:nth-child(1) input[type=number]"))
    check(abs(shown - math.degrees(0.4321)) < 1e-3, f"{name}: degrees switch shows {shown}")
    page.wait_for_timeout(400)  # the address is updated after a pause
    check(f"q={typed['q'].split(',')[0]}" in page.url, f"{name}: the address does not carry q: {page.url}")
    check(not errors, f"{name}: {errors}")
    page.close()
    viewer.close()


def screenshot(browser, robot_args, name, query="", latency=False):
    viewer = Viewer(robot_args)
    page, errors = open_page(browser, viewer, query, name)
    counts = page.evaluate(
        "fetch('/api/model').then(r => r.json()).then(m => [m.visuals.length, m.visuals.filter(v => v.geometry.type === 'mesh').length, m.frames.length, m.warnings])"
    )
    print(f"  {name}: {counts[0]} visuals ({counts[1]} meshes), {counts[2]} frames, warnings {counts[3]}", flush=True)
    page.screenshot(path=os.path.join(OUT, f"{name}.png"))
    result = None
    if latency:
        page.evaluate("for (const k of ['latencies', 'poseLatencies', 'renderMs', 'framesLatencies']) window.fkinView[k] = []")
        for index in (0, 3):
            box = slider_box(page, index)
            y = box["y"] + box["height"] / 2
            page.mouse.move(box["x"] + 0.5 * box["width"], y)
            page.mouse.down()
            for k in range(40):
                page.mouse.move(box["x"] + (0.5 + 0.45 * math.sin(k / 6)) * box["width"], y)
                page.wait_for_timeout(30)
            page.mouse.up()
        page.wait_for_timeout(500)
        lat = page.evaluate("window.fkinView.latencies")
        painted = page.evaluate("window.fkinView.framesLatencies")
        result = (lat, painted, page.evaluate("window.fkinView.poseLatencies"), page.evaluate("window.fkinView.renderMs"))
        check_pose(page, robot_args, f"{name} after dragging")
        page.screenshot(path=os.path.join(OUT, f"{name}-moved.png"))
    check(not errors, f"{name}: {errors}")
    page.close()
    viewer.close()
    return result


def summary(values):
    values = sorted(values)
    p95 = values[min(len(values) - 1, int(0.95 * len(values)))]
    return f"n={len(values)} median {statistics.median(values):.2f} ms, p95 {p95:.2f} ms, max {values[-1]:.2f} ms"


with sync_playwright() as p:
    browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS, headless=True)
    print(f"chromium {browser.version}", flush=True)
    ur5 = ["--urdf", os.path.join(ROBOTS, "ur_description/urdf/ur5_robot.urdf"), "--package-path", SHARE]
    talos = ["--urdf", os.path.join(ROBOTS, "talos_data/robots/talos_full_v2.urdf"), "--package-path", SHARE]
    test_interaction(browser, ["--robot", "puma560"], "puma560-pose", "0.1,-0.5,0.8,0.2,0.4,-0.3")
    test_interaction(browser, ur5, "ur5-pose", "0.3,-1.2,1.5,-0.4,1.1,0.2")
    screenshot(browser, ["--robot", "puma560"], "puma560", "?q=0.3,-0.6,0.9,0.2,0.5,-0.3")
    screenshot(browser, ur5, "ur5", "?q=0.4,-1.3,1.6,-1.8,-1.57,0.3")
    lat, painted, pose, render = screenshot(browser, talos, "talos", latency=True)
    print(f"talos latency, input event -> pose numbers updated on the page: {summary(pose)}")
    print(f"talos render call (three.js, software GL): {summary(render)}")
    print(f"talos latency, input event -> pose and picture updated (render submitted): {summary(lat)}")
    print(f"talos latency, input event -> next animation frame after the update: {summary(painted)}")
    # A measurement, not a pass/fail check: a loaded CI machine moves it.
    met = "met" if statistics.median(pose) <= 16 else "NOT met on this run"
    print(f"talos: median slider-to-pose latency {statistics.median(pose):.2f} ms; the 16 ms target is {met}")
    browser.close()

if failures:
    print(f"view_browser_test: {len(failures)} failures", file=sys.stderr)
    sys.exit(1)
print(f"view_browser_test: ok; screenshots in {OUT}")
