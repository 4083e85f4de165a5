#!/usr/bin/python3
# scripts/explore-bench.py: qjulia explore's two speeds: how long a frame takes from request to
# response, and how many frames a second the page shows while the user drags.
#
#   /usr/bin/python3 scripts/explore-bench.py [QJULIA] [--requests N] [--drags N] [--no-browser]
#
# The first: N requests (after a warm-up) for the default scene at 640x360, 1 sample, over one
# kept-alive connection, as the page makes them; the median, the 10th and 90th percentiles, and
# the server's own split (render, encode) from its timing headers. The second: headless
# Chromium (Debian's chromium, chromedriver and python3-selenium) drags across the view for 3 s,
# a few times; frames shown per second, the median. Timings, so never a test: docs/performance.md
# quotes them.
import argparse
import http.client
import os
import re
import statistics
import subprocess
import sys
import time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
parser = argparse.ArgumentParser()
parser.add_argument("qjulia", nargs="?", default=os.path.join(root, "build/release/qjulia"))
parser.add_argument("--requests", type=int, default=100)
parser.add_argument("--drags", type=int, default=5)
parser.add_argument("--no-browser", action="store_true")
args = parser.parse_args()

server = subprocess.Popen([args.qjulia, "explore", "--port", "0", "--save-dir", "/tmp"],
                          stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=root)
url = server.stdout.readline().strip()
match = re.match(r"^http://127\.0\.0\.1:(\d+)/\?token=(\w+)$", url)
if not match:
    sys.exit(f"explore printed {url!r}")
port, token = int(match.group(1)), match.group(2)
with open(os.path.join(root, "scenes/default.toml"), "rb") as f:
    scene = f.read()


def percentile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


try:
    connection = http.client.HTTPConnection("127.0.0.1", port)
    totals, renders, encodes = [], [], []
    for i in range(args.requests + 10):
        start = time.perf_counter()
        connection.request("POST", "/api/render?width=640&height=360&samples=1&view=bench", scene,
                           {"Authorization": f"Bearer {token}", "Host": f"127.0.0.1:{port}"})
        response = connection.getresponse()
        response.read()
        elapsed = time.perf_counter() - start
        if response.status != 200:
            sys.exit(f"render: HTTP {response.status}")
        if i >= 10:  # the warm-up: the first frames page in the kernels and buffers
            totals.append(elapsed * 1e3)
            renders.append(float(response.getheader("X-Qjulia-Render-Seconds")) * 1e3)
            encodes.append(float(response.getheader("X-Qjulia-Encode-Seconds")) * 1e3)
    print(f"640x360 1 spp, request to response: median {statistics.median(totals):.1f} ms "
          f"(p10 {percentile(totals, 0.1):.1f}, p90 {percentile(totals, 0.9):.1f}; "
          f"render {statistics.median(renders):.1f}, PNG {statistics.median(encodes):.1f}) "
          f"over {args.requests} requests")

    if not args.no_browser:
        from selenium.webdriver.common.action_chains import ActionChains
        from selenium.webdriver.common.by import By

        sys.path.insert(0, os.path.join(root, "tests/explore"))
        from explore_support import Chromium

        browser = Chromium("1240,720", "/tmp/qjulia-explore-bench-profile")
        driver = browser.driver
        try:
            driver.get(url)
            for _ in range(200):
                if driver.execute_script("return window.qjuliaExplore?.frames?.shown?.refined"):
                    break
                time.sleep(0.05)
            stage = driver.find_element(By.ID, "stage")
            rates = []
            for _ in range(args.drags):
                before = driver.execute_script("return qjuliaExplore.frames.framesShown")
                start = time.perf_counter()
                chain = ActionChains(driver, duration=10)
                chain.move_to_element(stage).click_and_hold()
                for _ in range(180):
                    chain.move_by_offset(2, 0).pause(0.0167)
                chain.release().perform()
                seconds = time.perf_counter() - start
                shown = driver.execute_script("return qjuliaExplore.frames.framesShown") - before
                rates.append(shown / seconds)
                time.sleep(1)
            full = driver.execute_script("return qjuliaExplore.frames.fullSize()")
            print(f"page while dragging: median {statistics.median(rates):.1f} frames/s "
                  f"(runs {', '.join(f'{r:.1f}' for r in rates)}) in a {full['width']}x"
                  f"{full['height']} view")
        finally:
            browser.quit()
finally:
    server.terminate()
    server.wait()
