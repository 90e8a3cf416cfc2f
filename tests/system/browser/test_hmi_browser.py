#!/usr/bin/python3
"""The web HMI in a real browser: Debian's chromium, headless,
driven by Debian's python3-selenium through chromium-driver, against the
real `friend-vision hmi`, real `serve` processes (one a skill, so that one
can be stopped) and a private omniNames, all started here on free loopback
ports and stopped by their pids.

What it does: loads the page; clicks the bottle of the default scene and
reads its colour, interval and height in cm (the click-to-drawn latency of
several clicks measured in the page, performance.now() around each); does
the same by keyboard only; runs the monitor phase and sees each event and
the answer; asks the World Model; stops the DefineROI server and sees the
error in words; reads the scene of the World Model it filled, exported as
glTF, with three.js's GLTFLoader in the page. A screenshot of each state
goes to the artifact folder, and
Deque's axe-core (npm, installed by scripts/setup) checks each state
against WCAG 2.1 A and AA: no violation may remain.

    test_hmi_browser.py --cli build/friend-vision --artifacts build/test-artifacts/hmi
"""
import argparse
import base64
import json
import math
import os
import re
import select
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import Select, WebDriverWait

SKILLS = ["AcquireStereo", "DefineROI", "ClosedLoopSegment", "ExtractFeatures", "Reconstruct"]
AXE = ""  # axe-core's source, read once in main()
CLICKS_TIMED = 10


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Child:
    """A process of this test, stopped by its pid (SIGTERM, then SIGKILL)."""

    def __init__(self, argv, log):
        self.log = open(log, "wb")
        self.process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=self.log)

    def wait_for_line(self, prefix, seconds):
        deadline = time.monotonic() + seconds
        buffer = b""
        while time.monotonic() < deadline:
            ready, _, _ = select.select([self.process.stdout], [], [], max(0.0, deadline - time.monotonic()))
            if not ready:
                break
            chunk = os.read(self.process.stdout.fileno(), 4096)
            if not chunk:
                break
            buffer += chunk
            for line in buffer.decode(errors="replace").splitlines():
                if line.startswith(prefix):
                    return line
        raise RuntimeError(f"{self.process.args[:3]} printed no {prefix} line within {seconds} s")

    def stop(self):
        if self.process.poll() is None:
            os.kill(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(5)
            except subprocess.TimeoutExpired:
                os.kill(self.process.pid, signal.SIGKILL)
                self.process.wait()
        self.log.close()


class System:
    """omniNames, the skills (one process each), the WorldModel and the hmi server."""

    def __init__(self, cli, scratch):
        self.children = {}
        port = free_port()
        names = os.path.join(scratch, "names")
        os.makedirs(names)
        self.naming = f"corbaname::127.0.0.1:{port}"
        self.children["omniNames"] = Child(
            ["omniNames", "-start", str(port), "-datadir", names, "-errlog", os.path.join(names, "err.log"),
             "-ORBendPoint", f"giop:tcp:127.0.0.1:{port}"], os.path.join(scratch, "omniNames.log"))
        self._wait_for_port(port)
        db = self.db = os.path.join(scratch, "world.db")
        serve = [(s, ["--skills", s]) for s in SKILLS] + [("WorldModel", ["--skills", "WorldModel", "--db", db])]
        for name, args in serve:  # started together, waited for together: their warm-ups overlap
            self.children[name] = Child([cli, "serve", "--naming", self.naming] + args,
                                        os.path.join(scratch, name + ".log"))
        for name, _ in serve:
            self.children[name].wait_for_line("READY", 60)
        # A skill that is down is said after a second of healing (the default's 30 s would only slow the test).
        hmi = Child([cli, "hmi", "--naming", self.naming, "--port", "0", "--heal-within", "1", "--db", db],
                    os.path.join(scratch, "hmi.log"))
        self.children["hmi"] = hmi
        self.url = hmi.wait_for_line("READY", 30).split()[1]

    @staticmethod
    def _wait_for_port(port):
        for _ in range(500):
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    return
            time.sleep(0.01)
        raise RuntimeError(f"omniNames did not start on port {port}")

    def stop(self, name):
        self.children[name].stop()

    def stop_all(self):
        for child in reversed(list(self.children.values())):
            child.stop()


def scene_truth(cli, scratch):
    """The default scene's ground truth, as the synthetic camera renders it."""
    out = os.path.join(scratch, "scene")
    subprocess.run([cli, "scene", "render", "fridge", "--out", out], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "truth.json")) as f:
        return json.load(f)


NPM_DIR = os.environ.get("FRIEND_VISION_NPM") or "/var/cache/friend-vision/npm"
AXE_TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]


def axe_source():
    path = os.path.join(NPM_DIR, "node_modules", "axe-core", "axe.min.js")
    if not os.path.exists(path):
        raise RuntimeError(f"no axe-core at {path}: run scripts/setup")
    with open(path) as f:
        return f.read()


def axe_check(driver, check, state, source):
    """axe-core on the page as it is now: each violation by rule, impact and the nodes it found."""
    if not driver.execute_script("return typeof window.axe !== 'undefined'"):
        driver.execute_script(source)
    result = driver.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        "axe.run(document, {runOnly: {type: 'tag', values: arguments[0]}})"
        "  .then(r => done(r.violations.map(v => ({id: v.id, impact: v.impact, nodes: v.nodes.length,"
        "                                         targets: v.nodes.slice(0, 3).map(n => n.target.join(' '))}))))"
        "  .catch(e => done([{id: 'axe failed', impact: String(e), nodes: 0, targets: []}]));", AXE_TAGS)
    described = "; ".join(f"{v['id']} ({v['impact']}, {v['nodes']}x: {', '.join(v['targets'])})" for v in result)
    check(not result, f"axe, {state}: {len(result)} WCAG 2.1 AA violations" + (f": {described}" if result else ""))


def browser():
    options = Options()
    options.binary_location = "/usr/bin/chromium"
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,1500",
              "--disable-dev-shm-usage"]:
        options.add_argument(a)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


class Check:
    def __init__(self):
        self.failures = []

    def __call__(self, ok, what):
        print(("ok    " if ok else "FAIL  ") + what, flush=True)
        if not ok:
            self.failures.append(what)


def text(driver, element_id):
    return driver.find_element(By.ID, element_id).text


def wait_for(driver, condition, what, seconds=20):
    try:
        return WebDriverWait(driver, seconds, poll_frequency=0.02).until(lambda d: condition(d))
    except Exception:
        raise AssertionError(f"timed out waiting for {what}; error shown: {text(driver, 'error')!r}")


def body_data(driver, key):
    return driver.execute_script(f"return document.body.dataset['{key}'] || ''")


def load_page(driver, url):
    driver.get(url)
    wait_for(driver, lambda d: body_data(d, "frame") != "" and
             d.execute_script("return document.getElementById('frame').naturalWidth") > 0, "the first image")


def click_pixel(driver, x, y):
    """A real mouse click on image pixel (x, y) of the displayed image."""
    img = driver.find_element(By.ID, "frame")
    width, height = driver.execute_script("const f = hmi.frame; return [f.width, f.height]")
    shown = img.rect
    dx = (x + 0.5) * shown["width"] / width - shown["width"] / 2
    dy = (y + 0.5) * shown["height"] / height - shown["height"] / 2
    ActionChains(driver).move_to_element_with_offset(img, round(dx), round(dy)).click().perform()


def wait_for_result(driver, latencies_before):
    wait_for(driver, lambda d: d.execute_script("return hmi.latencies.length") > latencies_before, "a drawn result")


def bottle_checks(driver, check, bottle, how):
    answer = text(driver, "answer")
    height_cm = float(text(driver, "d-height").split()[0])
    check(answer.startswith("A green bottle, hue interval ["), f"{how}: the answer names a green bottle: {answer!r}")
    check(text(driver, "d-colour") == "green", f"{how}: colour green")
    lo, hi = [int(v) for v in text(driver, "d-interval").split("]")[0].strip("[").split(",")]
    check(hi - lo == 20 and 40 <= lo <= 70, f"{how}: interval [{lo}, {hi}] is green's, 20 wide")
    truth_cm = 100 * bottle["height"]
    check(abs(height_cm - truth_cm) <= 0.05 * truth_cm, f"{how}: height {height_cm} cm against the truth {truth_cm:.1f} cm")
    outlines = driver.execute_script("return document.querySelectorAll('#overlay-result .outline').length")
    check(outlines > 0 and driver.find_element(By.ID, "plot-figure").is_displayed(),
          f"{how}: outline drawn ({outlines}) and the characteristic plotted")


def test_mouse(driver, check, bottle, artifacts, url):
    load_page(driver, url)
    driver.save_screenshot(os.path.join(artifacts, "hmi-loaded.png"))
    axe_check(driver, check, "loaded", AXE)
    first = int(body_data(driver, "frame"))
    driver.find_element(By.ID, "live").click()
    wait_for(driver, lambda d: int(body_data(d, "frame")) >= first + 5, "five live images")
    driver.find_element(By.ID, "live").click()
    check(True, f"live: images {first} to {body_data(driver, 'frame')} shown one after another")
    x, y, w, h = bottle["bbox_left"]
    at = (x + w // 2, y + h // 2)
    for k in range(CLICKS_TIMED):
        before = driver.execute_script("return hmi.latencies.length")
        click_pixel(driver, at[0] + (k % 3) - 1, at[1] + (k % 5) - 2)
        wait_for_result(driver, before)
    bottle_checks(driver, check, bottle, "mouse")
    driver.save_screenshot(os.path.join(artifacts, "hmi-click.png"))
    axe_check(driver, check, "a click's result", AXE)
    return driver.execute_script("return hmi.latencies")


def test_keyboard(driver, check, bottle, artifacts, url):
    load_page(driver, url)
    driver.execute_script("document.activeElement.blur()")  # from the top of the page, as a keyboard user starts
    tabs = 0
    while driver.execute_script("return document.activeElement.id") != "view" and tabs < 10:
        ActionChains(driver).send_keys(Keys.TAB).perform()
        tabs += 1
    check(driver.execute_script("return document.activeElement.id") == "view", f"keyboard: the image reached by {tabs} Tabs")
    cx, cy = driver.execute_script("return [hmi.cursor.x, hmi.cursor.y]")
    x, y, w, h = bottle["bbox_left"]
    dx, dy = x + w // 2 - cx, y + h // 2 - cy
    keys = []
    for delta, minus, plus in [(dx, Keys.ARROW_LEFT, Keys.ARROW_RIGHT), (dy, Keys.ARROW_UP, Keys.ARROW_DOWN)]:
        key = minus if delta < 0 else plus
        big, small = divmod(abs(delta), 40)
        keys += [(key, True)] * big + [(key, False)] * round(small / 8)
    chain = ActionChains(driver)
    for key, shifted in keys:
        chain = chain.key_down(Keys.SHIFT).send_keys(key).key_up(Keys.SHIFT) if shifted else chain.send_keys(key)
    chain.perform()
    moved = driver.execute_script("return [hmi.cursor.x, hmi.cursor.y]")
    check(abs(moved[0] - (x + w // 2)) <= 4 and abs(moved[1] - (y + h // 2)) <= 4,
          f"keyboard: {len(keys)} arrow keys moved the cursor to {moved}")
    before = driver.execute_script("return hmi.latencies.length")
    ActionChains(driver).send_keys(Keys.ENTER).perform()
    wait_for_result(driver, before)
    bottle_checks(driver, check, bottle, "keyboard")
    driver.save_screenshot(os.path.join(artifacts, "hmi-keyboard.png"))
    axe_check(driver, check, "the keyboard's result", AXE)
    ActionChains(driver).send_keys(Keys.ESCAPE).perform()
    cleared = driver.execute_script("return document.querySelectorAll('#overlay-result .outline').length") == 0
    check(cleared and text(driver, "answer") == "Cancelled.", "keyboard: Escape cancels the selection")


def test_monitor(driver, check, artifacts):
    # When each event reached the page: they must arrive as they happen, not all at the end.
    driver.execute_script("""
      window.eventTimes = [];
      window.answerAtEvent = [];
      new MutationObserver(() => { eventTimes.push(performance.now());
                                   answerAtEvent.push(document.getElementById('run-answer').textContent); })
        .observe(document.getElementById('events'), {childList: true});""")
    driver.find_element(By.CSS_SELECTOR, "button[data-scenario='serve-a-drink'][data-phase='monitor']").click()
    wait_for(driver, lambda d: body_data(d, "run") == "done", "the monitor phase's end", 60)
    events = [li.text for li in driver.find_elements(By.CSS_SELECTOR, "#events li")]
    check(len(events) >= 15, f"monitor: {len(events)} events shown")
    check(events[0] == "serve-a-drink / monitor: is there a bottle in the fridge?", f"monitor: first {events[0]!r}")
    check("acquire started: acquire" in events and any(e.startswith("find-fridge succeeded: container path: fridge")
                                                        for e in events), "monitor: acquire and find-fridge events")
    times = driver.execute_script("return eventTimes")
    first_seen_with = driver.execute_script("return answerAtEvent[0]")
    check(first_seen_with.startswith("Running serve-a-drink: monitor"),
          f"monitor: the first events were shown before the answer came (events over {times[-1] - times[0]:.0f} ms)")
    answer = text(driver, "run-answer")
    check(answer.startswith("A green bottle is in the fridge at (") and "in the robot's frame" in answer
          and not any("reconstruct failed" in e for e in events), f"monitor: the answer in the robot's frame {answer!r}")
    driver.save_screenshot(os.path.join(artifacts, "hmi-monitor.png"))
    axe_check(driver, check, "a monitor run's events", AXE)


def test_world_model(driver, check, artifacts):
    Select(driver.find_element(By.ID, "ask-class")).select_by_value("bottle")
    Select(driver.find_element(By.ID, "ask-container")).select_by_value("fridge")
    driver.find_element(By.ID, "ask").click()
    wait_for(driver, lambda d: text(d, "ask-answer").startswith(("Yes", "No")), "the World Model's answer")
    answer = text(driver, "ask-answer")
    check(answer.startswith("Yes: a green bottle is in the fridge at ("), f"ask: {answer!r}")
    driver.find_element(By.ID, "world-refresh").click()
    wait_for(driver, lambda d: "green bottle" in text(d, "world-view"), "the World Model view")
    check("In the fridge" in text(driver, "world-view"), "world: the fridge's latest objects listed")
    driver.save_screenshot(os.path.join(artifacts, "hmi-world.png"))
    axe_check(driver, check, "the World Model's view", AXE)


THREE_DIR = "/usr/share/javascript/three"  # Debian's libjs-three (r111)
SCAN_PACE_MS = 1500


def bounds(outline):
    xs = [p[0] for line in outline for p in line]
    ys = [p[1] for line in outline for p in line]
    return min(xs), min(ys), max(xs), max(ys)


def hue_of(rgba):
    r, g, b = [v / 255 for v in rgba[:3]]
    hi, lo = max(r, g, b), min(r, g, b)
    if hi - lo < 0.15:
        return None  # grey: no hue
    if hi == r:
        return (60 * (g - b) / (hi - lo)) % 360
    return 60 * ((b - r) / (hi - lo) + 2) if hi == g else 60 * ((r - g) / (hi - lo) + 4)


def element_shot(driver, element_id, path):
    element = driver.find_element(By.ID, element_id)
    driver.execute_script("arguments[0].scrollIntoView()", element)
    element.screenshot(path)


def press_switch(driver):
    ActionChains(driver).send_keys(Keys.SPACE).perform()


def test_scene_view(driver, check, truth, artifacts, url):
    """The scene the World Model holds after the monitor run, as the page
    shows it: the bottle's shape drawn on the camera image where the
    renderer drew the bottle, the 3D view's pixels there in the bottle's
    colour, and one-switch selection with the Space key alone."""
    driver.set_window_size(1400, 2600)  # the whole scene section in one screenshot
    driver.get(f"{url}?scan=on&pace={SCAN_PACE_MS}")
    wait_for(driver, lambda d: body_data(d, "scene").endswith(" objects") and body_data(d, "frame"), "the scene shown")
    objects = driver.execute_script("return hmiScene.data.objects")
    bottles = [o for o in objects if o["class"] == "bottle"]
    check(len(bottles) == 1 and driver.execute_script("return hmiScene.view !== null"),
          f"scene: {len(objects)} objects, {len(bottles)} bottle, a 3D view")
    bottle, others = bottles[0], [o for o in objects if o["class"] != "bottle"]
    truth_bottle = next(o for o in truth["objects"] if o["class"] == "bottle")
    x, y, w, h = truth_bottle["projected_bbox_left"]
    x0, y0, x1, y1 = bounds(bottle["outline"])
    worst = max(abs(x0 - x), abs(y0 - y), abs(x1 - (x + w)), abs(y1 - (y + h)))
    check(worst <= 8, f"overlay: the bottle's shape drawn {worst:.1f} px from where the renderer drew it")
    drawn = driver.execute_script("return document.querySelectorAll('#overlay-scene .scene-shape').length")
    check(drawn == len(objects), f"overlay: {drawn} shapes on the image for {len(objects)} objects")

    centre = truth_bottle["base"]["centre"]
    wait_for(driver, lambda d: body_data(d, "highlighted") == bottle["id"], "the bottle highlighted", 30)
    at_bottle = driver.execute_script("return hmiScene.view.pixelAt(arguments[0])", centre)
    hue = hue_of(at_bottle["rgba"])
    check(hue is not None and 40 <= hue <= 60, f"3D view: the bottle's pixel {at_bottle['rgba'][:3]} at "
          f"({at_bottle['x']}, {at_bottle['y']}) is the highlight's yellow (hue {hue})")
    if others:
        other = next(o for o in truth["objects"] if o["class"] == others[0]["class"])
        plain = hue_of(driver.execute_script("return hmiScene.view.pixelAt(arguments[0])", other["base"]["centre"])["rgba"])
        check(plain is not None and 15 <= plain <= 35, f"3D view: the {others[0]['class']} meanwhile plain orange (hue {plain})")
    element_shot(driver, "scene", os.path.join(artifacts, "hmi-scene-highlighted.png"))
    element_shot(driver, "camera", os.path.join(artifacts, "hmi-scene-overlay.png"))
    axe_check(driver, check, "one-switch stepping", AXE)

    # The switch alone: pressed while the bottle is highlighted it selects
    # it; had the step moved on first, a press steps again and waits.
    for attempt in range(3):
        wait_for(driver, lambda d: body_data(d, "highlighted") == bottle["id"], "the bottle highlighted", 30)
        press_switch(driver)
        last = driver.execute_script("return hmiScene.scan.presses.at(-1)")
        if last["selected"] == bottle["id"]:
            break
        check(last["selected"] == last["highlighted"], f"switch: selected what was highlighted ({last})")
        press_switch(driver)
    presses = driver.execute_script("return hmiScene.scan.presses")
    check(all(p["selected"] == p["highlighted"] for p in presses) and presses[-1]["selected"] == bottle["id"],
          f"switch: Space selected the highlighted bottle ({len(presses)} presses)")
    check(text(driver, "s-class").startswith("bottle, a standing cylinder") and body_data(driver, "scan") == "selected",
          f"switch: the details name the bottle: {text(driver, 'scene-selected')!r}")
    selected = hue_of(driver.execute_script("return hmiScene.view.pixelAt(arguments[0])", centre)["rgba"])
    check(selected is not None and 200 <= selected <= 225, f"3D view: the selected bottle blue (hue {selected})")
    element_shot(driver, "scene", os.path.join(artifacts, "hmi-scene-selected.png"))
    axe_check(driver, check, "an object selected by the switch", AXE)

    # Turned by the keyboard the bottle moves on the canvas; 0 brings the
    # camera's view back, and a click on the bottle there selects it.
    pose = "const c = hmiScene.view.controls; return [c.getAzimuthalAngle(), c.object.position.distanceTo(c.target)]"
    before = driver.execute_script("return hmiScene.view.pixelAt(arguments[0])", centre)
    azimuth, distance = driver.execute_script(pose)
    driver.execute_script("document.getElementById('scene-3d').focus()")
    ActionChains(driver).send_keys(Keys.ARROW_LEFT * 6 + "++").perform()
    turned_azimuth, turned_distance = driver.execute_script(pose)
    turned = math.degrees(azimuth - turned_azimuth)
    check(abs(turned - 30) < 0.1 and abs(turned_distance / distance - 0.81) < 1e-3,
          f"3D view: six left arrows turned it {turned:.1f} degrees, two + brought it to {turned_distance / distance:.3f}")
    ActionChains(driver).send_keys("0").perform()
    driver.execute_script("hmiScene.selected = null")
    back = driver.execute_script("return hmiScene.view.pixelAt(arguments[0])", centre)
    canvas = driver.find_element(By.ID, "scene-canvas")
    shown = canvas.rect
    ActionChains(driver).move_to_element_with_offset(
        canvas, round((back["x"] + 0.5) * shown["width"] / back["width"] - shown["width"] / 2),
        round((back["y"] + 0.5) * shown["height"] / back["height"] - shown["height"] / 2)).click().perform()
    check(back["x"] == before["x"] and body_data(driver, "selected") == bottle["id"],
          f"3D view: back at the camera's view, a click on the bottle selects it ({body_data(driver, 'selected')})")


def test_scene_in_three(driver, check, cli, scratch, db):
    """The scene of the World Model the page has been filling, exported as
    glTF by `scene export` and read by three.js's own GLTFLoader in the
    browser (a reader that did not write it): its part and object nodes
    where the MoveIt export of the same scene puts them."""
    glb, text = os.path.join(scratch, "scene.glb"), os.path.join(scratch, "scene.scene")
    subprocess.run([cli, "scene", "export", "--db", db, "--gltf", glb, "--moveit", text], check=True,
                   stdout=subprocess.DEVNULL)
    # Each object's position in the robot's frame, from the .scene: "* ID" then "x y z".
    lines = open(text).read().splitlines()
    where = {lines[i][2:]: [float(v) for v in lines[i + 1].split()] for i in range(len(lines)) if lines[i].startswith("* ")}
    for source in ("three.min.js", "examples/js/loaders/GLTFLoader.js"):
        with open(os.path.join(THREE_DIR, source)) as f:
            driver.execute_script(f.read())
    with open(glb, "rb") as f:
        payload = base64.b64encode(f.read()).decode()
    read = driver.execute_async_script("""
      const done = arguments[arguments.length - 1];
      const bytes = Uint8Array.from(atob(arguments[0]), c => c.charCodeAt(0));
      new THREE.GLTFLoader().parse(bytes.buffer, '', gltf => {
        gltf.scene.updateMatrixWorld(true);
        const nodes = {};
        // three.js makes node names safe for animation paths ('/' and spaces
        // go); the exporter's extras, in userData, keep the part's own name.
        gltf.scene.traverse(n => {
          const u = n.userData || {};
          const name = u.kind === 'container part' ? u.container + '/' + u.part : u.kind === 'object' ? n.name : '';
          if (!name) return;
          const p = new THREE.Vector3();
          n.getWorldPosition(p);
          nodes[name] = [p.x, p.y, p.z];
        });
        done({revision: THREE.REVISION, nodes: nodes});
      }, error => done({error: String(error)}));""", payload)
    check("error" not in read, f"three.js: GLTFLoader read the scene ({read.get('error', 'no error')})")
    nodes = read.get("nodes", {})
    parts = [n for n in nodes if n.startswith("fridge/")]
    objects = [n for n in nodes if n.startswith(("bottle-", "glass-", "handle-"))]
    check(len(parts) == 7 and objects, f"three.js r{read.get('revision')}: {len(parts)} fridge parts, objects {objects}")
    worst = 0.0
    for name in parts + objects:
        x, y, z = where[name.replace(" ", "_")]
        gx, gy, gz = nodes[name]  # glTF is y-up: x = -y, y = z, z = -x of the robot's frame
        worst = max(worst, abs(gx + y), abs(gy - z), abs(gz + x))
    check(worst < 1e-5, f"three.js: every node where the MoveIt export puts it (worst {worst:.1e} m)")


def test_skill_down(driver, check, system, bottle, artifacts, url):
    load_page(driver, url)
    system.stop("DefineROI")
    x, y, w, h = bottle["bbox_left"]
    click_pixel(driver, x + w // 2, y + h // 2)
    wait_for(driver, lambda d: d.find_element(By.ID, "error").is_displayed(), "the error shown")
    error = text(driver, "error")
    check(re.match(r"The object at \d+, \d+ could not be looked at: DefineROI is unreachable after \d+ attempts in 1\.\d s", error),
          f"skill down: the error in words {error!r}")
    check(driver.find_element(By.ID, "frame").is_displayed() and text(driver, "answer") == "No answer.",
          "skill down: the image stays, the answer says there is none")
    driver.save_screenshot(os.path.join(artifacts, "hmi-error.png"))
    axe_check(driver, check, "an error shown", AXE)


def latency_report(latencies, artifacts):
    report = {"clicks": len(latencies), "p50_ms": statistics.median(latencies), "max_ms": max(latencies),
              "min_ms": min(latencies), "all_ms": latencies}
    with open(os.path.join(artifacts, "latency.json"), "w") as f:
        json.dump(report, f, indent=1)
    print(f"click-to-drawn latency over {len(latencies)} clicks: p50 {report['p50_ms']:.0f} ms, "
          f"min {report['min_ms']:.0f} ms, max {report['max_ms']:.0f} ms", flush=True)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", required=True)
    parser.add_argument("--artifacts", required=True)
    args = parser.parse_args()
    os.makedirs(args.artifacts, exist_ok=True)
    scratch = tempfile.mkdtemp(prefix="fv-hmi-browser-")
    check = Check()
    system = driver = None
    try:
        global AXE
        AXE = axe_source()
        truth = scene_truth(args.cli, scratch)
        bottle = next(o for o in truth["objects"] if o["class"] == "bottle")
        system = System(args.cli, scratch)
        driver = browser()
        latencies = test_mouse(driver, check, bottle, args.artifacts, system.url)
        latency_report(latencies, args.artifacts)
        test_keyboard(driver, check, bottle, args.artifacts, system.url)
        test_monitor(driver, check, args.artifacts)
        test_world_model(driver, check, args.artifacts)
        test_scene_view(driver, check, truth, args.artifacts, system.url)
        test_scene_in_three(driver, check, args.cli, scratch, system.db)
        test_skill_down(driver, check, system, bottle, args.artifacts, system.url)
    except Exception as e:  # a step that could not go on: the test fails with why
        check(False, f"{type(e).__name__}: {e}")
        if driver:
            driver.save_screenshot(os.path.join(args.artifacts, "hmi-failure.png"))
    finally:
        if driver:
            driver.quit()
        if system:
            system.stop_all()
        for log in ("hmi.log", "DefineROI.log"):
            if os.path.exists(os.path.join(scratch, log)):
                shutil.copy(os.path.join(scratch, log), args.artifacts)
        shutil.rmtree(scratch, ignore_errors=True)
    print(f"{len(check.failures)} failure(s); screenshots in {args.artifacts}")
    return 1 if check.failures else 0


if __name__ == "__main__":
    sys.exit(main())
