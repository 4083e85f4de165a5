# tests/explore/explore_api_test.py: qjulia explore's HTTP API with a real HTTP client: the
# guards (token, Host, Origin, body size, limits, mesh paths), renders equal to qjulia render,
# saves, stills, the c-plane map, several clients at once, superseded frames, and SIGINT; and the
# HTTP module it loads (present, and missing).
#   python3 explore_api_test.py QJULIA SOURCE_DIR WORKDIR
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from explore_support import Explore, check, fail, same_pixels  # noqa: E402

qjulia, source, work = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3])
os.makedirs(work, exist_ok=True)
for name in os.listdir(work):
    subprocess.run(["rm", "-rf", os.path.join(work, name)], check=True)

# The opened scene's folder holds a mesh; a secret lies beside the folder, and a link inside
# points at it.
folder = os.path.join(work, "scene")
saves = os.path.join(work, "saves")
os.makedirs(os.path.join(folder, "meshes"))
os.makedirs(saves)
with open(os.path.join(source, "scenes/meshes/torus.obj")) as f:
    torus = f.read()
with open(os.path.join(folder, "meshes/torus.obj"), "w") as f:
    f.write(torus)
secret = os.path.join(work, "secret.obj")
with open(secret, "w") as f:
    f.write("# SECRET-CONTENT-7f3a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
os.symlink(secret, os.path.join(folder, "meshes/link.obj"))
with open(os.path.join(source, "scenes/mesh-beside.toml")) as f:
    mesh_scene = f.read()
scene_path = os.path.join(folder, "mesh-beside.toml")
with open(scene_path, "w") as f:
    f.write(mesh_scene)
with open(os.path.join(source, "scenes/default.toml")) as f:
    default_scene = f.read()

# ---- The HTTP module ---------------------------------------------------------------------------
# The binary does not link cpp-httplib (nor the OpenSSL and Brotli libraries it brings): explore
# loads it as a module. Without the module, explore fails with exit 1 and says where it looked,
# while a render does not need it.
linked = subprocess.run(["ldd", qjulia], capture_output=True, text=True, check=True).stdout
for library in ["httplib", "libssl", "libcrypto", "brotli"]:
    check(library not in linked, f"qjulia links {library}: {linked}")
missing = dict(os.environ, QJULIA_HTTP_MODULE=os.path.join(work, "no-such-module.so"))
result = subprocess.run([qjulia, "explore", "--port", "0"], env=missing, capture_output=True,
                        text=True, timeout=60)
check(result.returncode == 1, f"explore without the module: exit {result.returncode}")
check("HTTP server module" in result.stderr and "QJULIA_HTTP_MODULE" in result.stderr
      and "no-such-module.so" in result.stderr,
      f"explore without the module says why: {result.stderr!r}")
check(result.stdout == "", f"explore without the module printed a URL: {result.stdout!r}")
result = subprocess.run([qjulia, "render", os.path.join(source, "scenes/default.toml"), "-o",
                         os.path.join(work, "no-module.exr"), "--width", "16", "--height", "9",
                         "-q"], env=missing, capture_output=True, text=True, timeout=60)
check(result.returncode == 0, f"a render without the HTTP module: {result.stderr!r}")
info = subprocess.run([qjulia, "info"], env=missing, capture_output=True, text=True,
                      timeout=60).stdout
check("no-such-module.so (missing)" in info, f"info names the missing module: {info!r}")

server = Explore(qjulia, [scene_path, "--save-dir", saves])
print(f"server on port {server.port}")
small = "/api/render?width=64&height=36"

# ---- The token ---------------------------------------------------------------------------------
status, _, body = server.request("GET", "/api/scene", token=False)
check(status == 403, f"no token: {status}")
check(b"token" in body, f"no token: the reply says why: {body!r}")
status, _, _ = server.request("GET", "/api/scene", token=False,
                              headers={"Authorization": "Bearer " + "0" * 32})
check(status == 403, f"wrong bearer token: {status}")
status, _, _ = server.request("GET", "/api/scene?token=" + "1" * 32, token=False)
check(status == 403, f"wrong query token: {status}")
status, _, _ = server.request("GET", f"/api/scene?token={server.token}", token=False)
check(status == 200, f"query token: {status}")
status, _, _ = server.request("POST", small, default_scene, token=False)
check(status == 403, f"a render without the token: {status}")
status, _, _ = server.request("GET", "/", token=False)
check(status == 403, f"the page without the token: {status}")
status, headers, page = server.request("GET", f"/?token={server.token}", token=False)
check(status == 200 and b"<!doctype html>" in page, f"the page: {status}")
check("Content-Security-Policy" in headers, "the page has a content security policy")
check(f"qjulia_explore_{server.port}={server.token}" in headers.get("Set-Cookie", ""),
      "the page sets the cookie its modules are fetched with")
status, _, _ = server.request("GET", "/page/main.js", token=False)
check(status == 403, f"a module without the cookie: {status}")
status, _, module = server.request("GET", "/page/main.js", token=False,
                                   headers={"Cookie": f"qjulia_explore_{server.port}={server.token}"})
check(status == 200 and b"import" in module, f"a module with the cookie: {status}")
status, _, _ = server.request("GET", "/api/scene", token=False,
                              headers={"Cookie": f"qjulia_explore_{server.port}={server.token}"})
check(status == 403, f"the API does not take the cookie: {status}")

# ---- Host and Origin ---------------------------------------------------------------------------
for host in [f"evil.example:{server.port}", "127.0.0.1:1", f"127.0.0.1.evil.example:{server.port}"]:
    status, _, _ = server.request("GET", "/api/scene", headers={"Host": host})
    check(status == 403, f"Host {host}: {status}")
status, _, _ = server.request("GET", "/api/scene", headers={"Host": f"localhost:{server.port}"})
check(status == 200, f"Host localhost: {status}")
status, _, _ = server.request("POST", small, default_scene,
                              headers={"Origin": "http://evil.example"})
check(status == 403, f"a foreign Origin: {status}")
status, _, _ = server.request("POST", small, default_scene, headers={"Origin": "null"})
check(status == 403, f"Origin null: {status}")
status, _, _ = server.request("POST", small, default_scene,
                              headers={"Origin": f"http://127.0.0.1:{server.port}"})
check(status == 200, f"the page's own Origin: {status}")

# ---- Bounded requests --------------------------------------------------------------------------
status, _, _ = server.request("POST", small, b"#" * (1 << 20 | 1))
check(status == 413, f"a body over 1 MiB: {status}")
status, _, body = server.request("POST", "/api/render?width=5000&height=5000", default_scene)
reply = json.loads(body)
check(status == 400 and reply["error"] == "limit" and reply["key"] == "image.width",
      f"too many pixels: {status} {reply}")
status, _, body = server.request("POST", "/api/render?width=8&height=8&samples=5000", default_scene)
check(status == 400, f"too many samples: {status} {body!r}")
status, _, body = server.request("POST", small,
                                 default_scene.replace("max_iterations = 12", "max_iterations = 50000"))
reply = json.loads(body)
check(status == 400 and reply["key"] == "fractal.max_iterations", f"too many iterations: {reply}")
status, _, body = server.request("POST", "/api/render?width=abc", default_scene)
check(status == 400 and b"width" in body, f"a width that is no number: {status} {body!r}")

# ---- Scene errors carry their place ------------------------------------------------------------
status, _, body = server.request("POST", small, "[image]\nwidth = 8\n\n[fractal]\nmax_iteration = 3\n")
reply = json.loads(body)
check(status == 400, f"a bad scene: {status}")
check((reply["line"], reply["column"], reply["key"]) == (5, 1, "fractal.max_iteration"),
      f"the bad key's place: {reply}")
check("did you mean 'max_iterations'" in reply["message"], f"a suggestion: {reply}")
status, _, body = server.request("POST", small, "= not toml [[[")
reply = json.loads(body)
check(status == 400 and reply["line"] == 1 and reply["error"] == "scene", f"not TOML: {reply}")

# ---- Meshes only from the scene's folder -------------------------------------------------------
mesh = '[image]\nwidth = 8\nheight = 8\n[[object]]\ntype = "mesh"\npath = "{}"\n'
for path in [secret, "../secret.obj", "meshes/link.obj", "/etc/passwd", "meshes/../../secret.obj"]:
    status, _, body = server.request("POST", small, mesh.format(path))
    reply = json.loads(body)
    check(status == 400 and reply["key"] == "object.0.path", f"mesh {path}: {status} {reply}")
    check(b"SECRET" not in body and b"root:" not in body, f"mesh {path}: the reply shows the file")
status, _, body = server.request("POST", small, mesh.format("meshes/torus.obj"))
check(status == 200, f"a mesh inside the folder: {status} {body[:200]!r}")
status, _, body = server.request("POST", small, mesh.format(os.path.join(folder, "meshes/torus.obj")))
check(status == 200, f"a mesh inside the folder, by its absolute path: {status}")

# ---- A render is qjulia render's image ---------------------------------------------------------
status, _, opened = server.request("GET", "/api/scene")
opened = json.loads(opened)
check(opened["name"] == scene_path and "[[object]]" in opened["text"], f"the opened scene: {opened['name']}")
status, headers, png = server.request("POST", "/api/render?width=96&height=54&samples=4",
                                      opened["text"])
check(status == 200 and headers.get("Content-Type") == "image/png", f"a render: {status}")
for header in ["X-Qjulia-Render-Seconds", "X-Qjulia-Encode-Seconds", "Server-Timing"]:
    check(header in headers, f"a render's timing: {header}")
served = os.path.join(work, "served.png")
with open(served, "wb") as f:
    f.write(png)
cli = os.path.join(work, "cli.png")
subprocess.run([qjulia, "render", scene_path, "-o", cli, "--width", "96", "--height", "54",
                "--spp", "4", "-q"], check=True, stdout=subprocess.DEVNULL)
same, why = same_pixels(served, cli)
check(same, f"the served PNG differs from qjulia render's: {why}")
# The reply embeds its scene, so render --from reproduces it too.
again = os.path.join(work, "again.png")
subprocess.run([qjulia, "render", "--from", served, "-o", again, "-q"], check=True,
               stdout=subprocess.DEVNULL)
same, why = same_pixels(served, again)
check(same, f"render --from the served PNG: {why}")

# ---- Two clients at once, and one that stalls --------------------------------------------------
stalled = socket.create_connection(("127.0.0.1", server.port))
stalled.sendall(f"POST {small} HTTP/1.1\r\nHost: {server.host}\r\nContent-Length: 100000\r\n\r\n[ima".encode())
results = []


def client(i):
    results.append(server.request("POST", f"/api/render?width=80&height=45&view=client{i}",
                                  default_scene)[0])


threads = [threading.Thread(target=client, args=(i,)) for i in range(4)]
for t in threads:
    t.start()
for t in threads:
    t.join(timeout=60)
check(results == [200] * 4, f"four clients at once: {results}")
stalled.close()

# ---- A newer frame of a view supersedes the one rendering --------------------------------------
slow = []
slow_thread = threading.Thread(target=lambda: slow.append(server.request(
    "POST", "/api/render?width=1280&height=720&samples=256&view=drag", default_scene)))
slow_thread.start()
time.sleep(0.3)
status, _, _ = server.request("POST", "/api/render?width=64&height=36&view=drag", default_scene)
slow_thread.join(timeout=60)
check(status == 200, f"the newer frame: {status}")
check(slow and slow[0][0] == 409, f"the stale frame: {slow[0][0] if slow else 'no reply'}")
check(json.loads(slow[0][2])["error"] == "superseded", "the stale frame says it was superseded")

# ---- Saving, only into --save-dir, never over a file -------------------------------------------
saved = []
for name in ["../../outside name", "../../outside name"]:
    status, _, body = server.request("POST", f"/api/save?name={name.replace(' ', '%20')}"
                                     "&width=64&height=36&samples=2", opened["text"])
    check(status == 200, f"save: {status} {body!r}")
    saved.append(json.loads(body))
check([s["file"] for s in saved] == ["outside-name.toml", "outside-name-2.toml"],
      f"saved names: {[s['file'] for s in saved]}")
check(all(os.path.dirname(s["path"]) == saves for s in saved), f"saved into {saves}: {saved}")
check(sorted(os.listdir(saves)) == ["outside-name-2.toml", "outside-name.toml"],
      f"nothing else in the save folder: {os.listdir(saves)}")
status, _, _ = server.request("POST", "/api/save?name=bad", "[fractal]\nc = 3\n")
check(status == 400 and len(os.listdir(saves)) == 2, "a bad scene is not saved")
saved_png = os.path.join(work, "saved.png")
subprocess.run([qjulia, "render", saved[0]["path"], "-o", saved_png, "-q"], check=True,
               stdout=subprocess.DEVNULL, cwd=work)
status, _, png = server.request("POST", "/api/render?width=64&height=36&samples=2", opened["text"])
with open(served, "wb") as f:
    f.write(png)
same, why = same_pixels(served, saved_png)
check(same, f"the saved scene renders the view: {why}")

# ---- A still, with its progress ----------------------------------------------------------------
status, _, body = server.request("POST", "/api/still?name=still&format=png&width=160&height=90&samples=2",
                                 opened["text"])
check(status == 200, f"a still: {status} {body!r}")
job = json.loads(body)
for _ in range(600):
    status, _, body = server.request("GET", f"/api/still?id={job['id']}")
    state = json.loads(body)
    if state["state"] != "rendering":
        break
    time.sleep(0.05)
check(state["state"] == "done" and state["tiles"] > 0 and state["tilesDone"] == state["tiles"],
      f"the still's state: {state}")
check(os.path.dirname(state["path"]) == saves and os.path.exists(state["path"]), f"the still: {state}")
status, _, png = server.request("GET", f"/api/still/file?id={job['id']}")
check(status == 200 and png[:8] == b"\x89PNG\r\n\x1a\n", f"the still's file: {status}")
status, _, _ = server.request("GET", "/api/still?id=999")
check(status == 404, f"no such still: {status}")

# ---- The c-plane map ---------------------------------------------------------------------------
status, headers, png = server.request("GET", "/api/cplane?c=-0.2,0.8,0,0&plane=wx&size=64")
check(status == 200 and png[:4] == b"\x89PNG", f"the map: {status}")
status, _, body = server.request("GET", "/api/cplane?plane=ww")
check(status == 400 and b"plane" in body, f"a bad plane: {status}")
status, _, body = server.request("GET", "/api/cplane?size=100000")
check(status == 400, f"a map too large: {status}")

# ---- SIGINT stops it, and the port is free again -----------------------------------------------
code, stderr = server.stop(signal.SIGINT)
check(code == 0 and "explore stopped" in stderr, f"SIGINT: exit {code}, {stderr!r}")

# ---- Bad input at start ------------------------------------------------------------------------
bad = os.path.join(work, "bad.toml")
with open(bad, "w") as f:
    f.write("[fractal]\nmax_iteration = 3\n")
result = subprocess.run([qjulia, "explore", bad, "--port", "0"], capture_output=True, text=True,
                        timeout=30)
check(result.returncode == 2 and "bad.toml:2:1" in result.stderr, f"a bad scene: {result}")
result = subprocess.run([qjulia, "explore", "--save-dir", os.path.join(work, "none"), "--port", "0"],
                        capture_output=True, text=True, timeout=30)
check(result.returncode == 2 and "--save-dir" in result.stderr, f"a missing save folder: {result}")
first = Explore(qjulia, [])
result = subprocess.run([qjulia, "explore", "--port", str(first.port)], capture_output=True,
                        text=True, timeout=30)
check(result.returncode == 1 and "in use" in result.stderr, f"a port in use: {result}")
code, _ = first.stop(signal.SIGTERM)
check(code == 0, f"SIGTERM: exit {code}")
print("explore API: all checks passed")
