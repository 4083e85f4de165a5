# tests/explore/explore_support.py: a qjulia explore server for a test, and HTTP with raw headers.
import http.client
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


class Explore:
    """`qjulia explore ARGS --port 0` in the background, with the URL it printed."""

    def __init__(self, qjulia, args, cwd=None):
        self.process = subprocess.Popen([qjulia, "explore", *args, "--port", "0"], cwd=cwd,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.process.stdout.readline().strip()
        match = re.match(r"^http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]{32})$", line)
        if not match:
            self.process.kill()
            fail(f"explore printed {line!r}, not its URL; stderr: {self.process.stderr.read()}")
        self.url = line
        self.port = int(match.group(1))
        self.token = match.group(2)
        self.host = f"127.0.0.1:{self.port}"

    def request(self, method, path, body=None, headers=None, token=True, timeout=60):
        """(status, headers, body bytes); `token` True sends the bearer header."""
        connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        all_headers = {"Host": self.host}
        if token is True:
            all_headers["Authorization"] = f"Bearer {self.token}"
        all_headers.update(headers or {})
        if isinstance(body, str):
            body = body.encode()
        connection.putrequest(method, path, skip_host=True, skip_accept_encoding=True)
        for key, value in all_headers.items():
            connection.putheader(key, value)
        if body is not None:
            connection.putheader("Content-Length", str(len(body)))
        connection.endheaders()
        try:
            if body is not None:
                connection.send(body)
            response = connection.getresponse()
            data = response.read()
            return response.status, dict(response.getheaders()), data
        finally:
            connection.close()

    def stop(self, sig=signal.SIGINT, timeout=20):
        """Sends `sig` and returns (exit code, stderr)."""
        if self.process.poll() is None:
            self.process.send_signal(sig)
        try:
            code = self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            fail(f"explore did not stop within {timeout} s of signal {sig}")
        return code, self.process.stderr.read()


def same_pixels(a, b):
    """Whether two images have the same pixels in every channel (idiff, zero tolerance)."""
    result = subprocess.run(["idiff", "-a", "-fail", "0", "-failpercent", "0", "-warn", "0", a, b],
                            capture_output=True, text=True)
    return result.returncode == 0, result.stdout + result.stderr


def workdir(name):
    root = os.environ.get("EXPLORE_TEST_DIR") or tempfile.gettempdir()
    path = os.path.join(root, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return os.path.abspath(path)


class Chromium:
    """Debian's headless Chromium, driven through chromedriver and Selenium, as `driver`.

    The browser is started here with a DevTools port on 127.0.0.1, and chromedriver attaches to
    it there, because both chromedriver and Selenium otherwise reach their peers by the name
    "localhost", which a machine without /etc/hosts (a minimal Debian root) cannot resolve."""

    def __init__(self, window_size, profile):
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
        from selenium.webdriver.common import utils

        class LoopbackService(Service):
            @property
            def service_url(self):
                return f"http://127.0.0.1:{self.port}"

            def is_connectable(self):
                return utils.is_connectable(self.port, "127.0.0.1")

        port = utils.free_port()
        self.browser = subprocess.Popen(
            ["/usr/bin/chromium", "--headless=new", "--no-sandbox", "--disable-gpu",
             "--disable-dev-shm-usage", f"--window-size={window_size}", "--no-first-run",
             f"--user-data-dir={profile}", f"--remote-debugging-port={port}",
             "--remote-debugging-address=127.0.0.1", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(200):
            if utils.is_connectable(port, "127.0.0.1"):
                break
            time.sleep(0.05)
        else:
            self.browser.kill()
            fail("chromium did not open its DevTools port")
        options = webdriver.ChromeOptions()
        options.debugger_address = f"127.0.0.1:{port}"
        self.driver = webdriver.Chrome(service=LoopbackService("/usr/bin/chromedriver"),
                                       options=options)

    def quit(self):
        try:
            self.driver.quit()
        finally:
            self.browser.terminate()
            try:
                self.browser.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.browser.kill()
