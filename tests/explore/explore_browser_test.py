# tests/explore/explore_browser_test.py: the page in a real browser (Debian's headless Chromium
# through chromedriver): it shows the view, a drag changes it, a slider and the map of c change
# the fractal, undo and redo walk back and forth, the state is in the URL, and the scene saved
# from a refined view renders, with qjulia render, to that view's pixels exactly.
#   python3 explore_browser_test.py QJULIA SOURCE_DIR WORKDIR [SCREENSHOT.png]
import base64
import json
import shlex
import os
import subprocess
import sys
import time

from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import Select

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from explore_support import Chromium, Explore, check, fail, same_pixels  # noqa: E402

qjulia, source, work = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3])
screenshot = sys.argv[4] if len(sys.argv) > 4 else None
os.makedirs(work, exist_ok=True)
saves = os.path.join(work, "saves")
subprocess.run(["rm", "-rf", saves], check=True)
os.makedirs(saves)

server = Explore(qjulia, [os.path.join(source, "scenes/default.toml"), "--save-dir", saves])
subprocess.run(["rm", "-rf", os.path.join(work, "profile")], check=True)
browser = Chromium("1100,620", os.path.join(work, "profile"))
driver = browser.driver
driver.set_script_timeout(30)


def js(script, *args):
    return driver.execute_script(script, *args)


def wait_for(condition, what, timeout=30):
    deadline = time.time() + timeout
    while time.time() < deadline:
        try:
            value = js(f"return {condition};")
            if value:
                return value
        except Exception:  # the page is still loading
            pass
        time.sleep(0.05)
    errors = js("return document.getElementById('error')?.textContent")
    fail(f"waited {timeout} s for {what} ({condition}); page error: {errors!r}")


def refined(samples):
    """Waits for the view at full size with `samples`, of the current state, and returns it."""
    return wait_for(f"(() => {{ const f = window.qjuliaExplore?.frames; const s = f?.shown;"
                    f" return s && s.refined && s.samples === {samples} &&"
                    f" s.generation === f.generation && s.toml === qjuliaExplore.model.toml() &&"
                    f" {{width: s.width, height: s.height, samples: s.samples, frames: f.framesShown}}; }})()",
                    f"the view refined to {samples} spp")


def shown_png():
    return base64.b64decode(driver.execute_async_script("""
        const done = arguments[arguments.length - 1];
        const reader = new FileReader();
        reader.onload = () => done(reader.result.split(',')[1]);
        reader.readAsDataURL(window.qjuliaExplore.frames.shown.blob);"""))


try:
    driver.get(server.url)
    wait_for("window.qjuliaExplore", "the page to start")
    Select(driver.find_element(By.ID, "refine-samples")).select_by_value("4")
    first = refined(4)
    check(first["width"] > 500 and first["height"] > 300, f"the view fills the window: {first}")
    before = shown_png()

    # ---- A drag orbits the camera and shows new frames while it goes on --------------------------
    stage = driver.find_element(By.ID, "stage")
    position = js("return qjuliaExplore.model.get('camera.position')")
    frames_before = js("return qjuliaExplore.frames.framesShown")
    drag_start = time.time()
    actions = ActionChains(driver, duration=16)
    actions.move_to_element_with_offset(stage, -200, 0).click_and_hold()
    for _ in range(60):
        actions.move_by_offset(4, 1).pause(0.016)
    actions.release().perform()
    drag_seconds = time.time() - drag_start
    drag_frames = js("return qjuliaExplore.frames.framesShown") - frames_before
    moved = js("return qjuliaExplore.model.get('camera.position')")
    check(moved != position, f"the drag moved the camera: {position} -> {moved}")
    check(drag_frames >= 2, f"frames shown during the drag: {drag_frames}")
    print(f"drag: {drag_frames} frames in {drag_seconds:.2f} s ({drag_frames / drag_seconds:.1f} frames/s)")
    refined(4)
    after_drag = shown_png()
    check(after_drag != before, "the image changed with the drag")
    check("#view=" in driver.current_url and "camera.position" in
          json.dumps(json.loads(__import__("urllib.parse").parse.unquote(driver.current_url.split("#view=")[1]))),
          f"the view is in the URL: {driver.current_url}")

    # ---- Keys zoom, the URL reopens the view ----------------------------------------------------
    def distance():
        return js("const m = qjuliaExplore.model; const p = m.get('camera.position'), "
                  "t = m.get('camera.look_at'); return Math.hypot(p[0]-t[0], p[1]-t[1], p[2]-t[2]);")
    far = distance()
    stage.send_keys("+")
    check(distance() < far * 0.95, f"'+' zooms in: {far} -> {distance()}")
    stage.send_keys("-")
    check(abs(distance() - far) < 1e-6 * far, f"'-' zooms back out: {far} -> {distance()}")
    view_toml = js("return qjuliaExplore.model.toml()")
    driver.get(driver.current_url)
    wait_for("window.qjuliaExplore", "the page to start again")
    check(js("return qjuliaExplore.model.toml()") == view_toml, "the URL reopens the same view")
    stage = driver.find_element(By.ID, "stage")
    Select(driver.find_element(By.ID, "refine-samples")).select_by_value("4")
    refined(4)

    # ---- A slider changes c ----------------------------------------------------------------------
    cx = js("return qjuliaExplore.model.get('fractal.c')[1]")
    slider = driver.find_element(By.ID, "c-fractal-c1")
    slider.send_keys(Keys.ARROW_RIGHT * 40)
    moved_cx = js("return qjuliaExplore.model.get('fractal.c')[1]")
    check(abs(moved_cx - cx - 0.02) < 1e-9, f"the c.x slider: {cx} -> {moved_cx}")
    check(float(driver.find_element(By.ID, "c-fractal-c1-n").get_attribute("value")) == moved_cx,
          "the number beside the slider follows it")
    refined(4)
    after_slider = shown_png()
    check(after_slider != after_drag, "the image changed with the slider")

    # ---- Undo and redo ---------------------------------------------------------------------------
    driver.find_element(By.ID, "undo").click()
    check(js("return qjuliaExplore.model.get('fractal.c')[1]") == cx, "undo restores c")
    driver.find_element(By.ID, "redo").click()
    check(js("return qjuliaExplore.model.get('fractal.c')[1]") == moved_cx, "redo reapplies c")

    # ---- The map of c: a click picks c in its plane ----------------------------------------------
    wait_for("document.querySelector('#cplane img').complete && document.querySelector('#cplane img').naturalWidth > 0",
             "the map of c")
    c_before = js("return qjuliaExplore.model.get('fractal.c')")
    cplane = driver.find_element(By.ID, "cplane")
    ActionChains(driver).move_to_element_with_offset(cplane, -30, 20).click().perform()
    c_after = js("return qjuliaExplore.model.get('fractal.c')")
    check(c_after[0] != c_before[0] and c_after[1] != c_before[1] and c_after[2:] == c_before[2:],
          f"the map's click sets c.w and c.x: {c_before} -> {c_after}")
    driver.find_element(By.ID, "undo").click()
    check(js("return qjuliaExplore.model.get('fractal.c')") == c_before, "undo takes the pick back")

    # ---- Save the refined view, render it with qjulia render, compare bit for bit ---------------
    view = refined(4)
    png = shown_png()
    driver.find_element(By.ID, "save-name").clear()
    driver.find_element(By.ID, "save-name").send_keys("browser view")
    driver.find_element(By.ID, "save").click()
    saved = wait_for("window.qjuliaExplore.saved", "the saved scene")
    check(os.path.dirname(saved["path"]) == saves and saved["file"] == "browser-view.toml",
          f"saved into the save folder: {saved}")
    check((saved["width"], saved["height"], saved["samples"]) ==
          (view["width"], view["height"], view["samples"]), f"saved at the view's size: {saved}")
    page_png = os.path.join(work, "page-view.png")
    with open(page_png, "wb") as f:
        f.write(png)
    cli_png = os.path.join(work, "cli-view.png")
    subprocess.run([qjulia, "render", saved["path"], "-o", cli_png, "-q"], check=True,
                   stdout=subprocess.DEVNULL)
    same, why = same_pixels(page_png, cli_png)
    check(same, f"qjulia render of the saved scene differs from the page's view: {why}")

    # ---- Copy --set gives the overrides ----------------------------------------------------------
    driver.find_element(By.ID, "copy-set").click()
    flags = driver.find_element(By.ID, "set-flags").get_attribute("value")
    check("--set 'camera.position=" in flags and "--set 'fractal.c=" in flags, f"--set flags: {flags}")
    # The flags, on the opened scene, render the view.
    flags_png = os.path.join(work, "flags-view.png")
    subprocess.run([qjulia, "render", os.path.join(source, "scenes/default.toml"), *shlex.split(flags),
                    "--width", str(view["width"]), "--height", str(view["height"]),
                    "--spp", str(view["samples"]), "-o", flags_png, "-q"], check=True,
                   stdout=subprocess.DEVNULL)
    same, why = same_pixels(page_png, flags_png)
    check(same, f"the opened scene with the --set flags differs from the view: {why}")
    # ---- A still of the view, with its progress, into the save folder ---------------------------
    driver.find_element(By.ID, "render-still").click()
    still = wait_for("window.qjuliaExplore.still", "the still", timeout=120)
    check(still["state"] == "done" and os.path.dirname(still["path"]) == saves,
          f"the still: {still}")
    wait_for("document.getElementById('still-link')", "the still's link")
    same, why = same_pixels(still["path"], cli_png)
    check(same, f"the still differs from the view: {why}")
    # A still of a size of its own.
    js("window.qjuliaExplore.still = null")
    driver.find_element(By.ID, "still-width").send_keys("200")
    driver.find_element(By.ID, "still-height").send_keys("120")
    driver.find_element(By.ID, "still-samples").send_keys("2")
    driver.find_element(By.ID, "render-still").click()
    still = wait_for("window.qjuliaExplore.still", "the second still", timeout=120)
    sized_png = os.path.join(work, "cli-sized.png")
    subprocess.run([qjulia, "render", saved["path"], "--width", "200", "--height", "120",
                    "--spp", "2", "-o", sized_png, "-q"], check=True, stdout=subprocess.DEVNULL)
    same, why = same_pixels(still["path"], sized_png)
    check(same, f"the 200x120 still differs from qjulia render's: {why}")

    if screenshot:  # for the docs: the panel from its top, over a refined view
        js("document.getElementById('panel').scrollTop = 0")
        refined(4)
        driver.save_screenshot(screenshot)
    print("explore browser: all checks passed")
finally:
    browser.quit()
    server.stop()
