// src/explore/page/view_controls.js: orbit, pan and zoom the camera with the mouse, the wheel
// and the keys. The camera is kept as position, look_at and up (an `orientation` is turned
// into them first).

const sub = (a, b) => a.map((v, i) => v - b[i]);
const add = (a, b) => a.map((v, i) => v + b[i]);
const scale = (a, s) => a.map((v) => v * s);
const dot = (a, b) => a.reduce((s, v, i) => s + v * b[i], 0);
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const length = (a) => Math.sqrt(dot(a, a));
const normalize = (a) => scale(a, 1 / length(a));

// Rodrigues: v turned by `angle` radians about the unit axis k.
function rotate(v, k, angle) {
  const c = Math.cos(angle), s = Math.sin(angle);
  return add(add(scale(v, c), scale(cross(k, v), s)), scale(k, dot(k, v) * (1 - c)));
}

// v turned by the unit quaternion [w, x, y, z].
function rotateByQuaternion(q, v) {
  const [w, x, y, z] = q;
  const u = [x, y, z];
  const t = scale(cross(u, v), 2);
  return add(add(v, scale(t, w)), cross(u, t));
}

const round = (a) => a.map((v) => Number(v.toPrecision(12)));

export class ViewControls {
  // `model`: the SceneModel; `changed(interactive)` after each change; `committed()` at a
  // gesture's end.
  constructor(stage, model, changed, committed) {
    this.stage = stage;
    this.model = model;
    this.changed = changed;
    this.committed = committed;
    this.drag = null;
    stage.addEventListener('pointerdown', (e) => this.down(e));
    stage.addEventListener('pointermove', (e) => this.move(e));
    stage.addEventListener('pointerup', (e) => this.up(e));
    stage.addEventListener('pointercancel', (e) => this.up(e));
    stage.addEventListener('contextmenu', (e) => e.preventDefault());
    stage.addEventListener('wheel', (e) => this.wheel(e), { passive: false });
    stage.addEventListener('keydown', (e) => this.key(e));
  }

  camera() {
    const cam = this.model.get('camera', {});
    let position = cam.position || [0, 0.4, 3.2];
    let lookAt = cam.look_at || [0, 0, 0];
    let up = cam.up || [0, 1, 0];
    if (cam.orientation) {  // the same view, as look_at and up
      const q = normalize(cam.orientation);
      const distance = cam.focus_distance || 3;
      lookAt = add(position, scale(rotateByQuaternion(q, [0, 0, -1]), distance));
      up = rotateByQuaternion(q, [0, 1, 0]);
      this.model.remove('camera.orientation');
    }
    return { position, lookAt, up: normalize(up), fov: cam.fov || 40 };
  }

  store({ position, lookAt, up }) {
    this.model.set('camera.position', round(position));
    this.model.set('camera.look_at', round(lookAt));
    this.model.set('camera.up', round(up));
  }

  // Turn about the target: `yaw` about the up axis, `pitch` toward it, in radians.
  orbit(yaw, pitch) {
    const cam = this.camera();
    let offset = sub(cam.position, cam.lookAt);
    offset = rotate(offset, cam.up, yaw);
    const right = normalize(cross(cam.up, offset));
    const angle = Math.acos(Math.max(-1, Math.min(1, dot(normalize(offset), cam.up))));
    const limited = Math.max(0.02 - angle, Math.min(Math.PI - 0.02 - angle, pitch));
    offset = rotate(offset, right, -limited);
    this.store({ ...cam, position: add(cam.lookAt, offset) });
  }

  // Slide the camera and its target across the view by (dx, dy) pixels.
  pan(dx, dy) {
    const cam = this.camera();
    const forward = normalize(sub(cam.lookAt, cam.position));
    const right = normalize(cross(forward, cam.up));
    const upOnScreen = cross(right, forward);
    const distance = length(sub(cam.lookAt, cam.position));
    const perPixel = 2 * distance * Math.tan((cam.fov * Math.PI) / 360) / this.stage.clientHeight;
    const shift = add(scale(right, -dx * perPixel), scale(upOnScreen, dy * perPixel));
    this.store({ ...cam, position: add(cam.position, shift), lookAt: add(cam.lookAt, shift) });
  }

  zoom(factor) {
    const cam = this.camera();
    const offset = scale(sub(cam.position, cam.lookAt), factor);
    if (length(offset) < 1e-4 || length(offset) > 1e4) return;
    this.store({ ...cam, position: add(cam.lookAt, offset) });
  }

  down(e) {
    this.stage.focus();
    this.stage.setPointerCapture(e.pointerId);
    this.stage.classList.add('dragging');
    this.drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey || e.button === 1 };
  }

  move(e) {
    if (!this.drag) return;
    const dx = e.clientX - this.drag.x, dy = e.clientY - this.drag.y;
    if (dx === 0 && dy === 0) return;
    this.drag.x = e.clientX;
    this.drag.y = e.clientY;
    if (this.drag.pan) this.pan(dx, dy);
    else this.orbit(-dx * 0.008, dy * 0.008);
    this.changed(true);
  }

  up() {
    if (!this.drag) return;
    this.drag = null;
    this.stage.classList.remove('dragging');
    this.committed();
  }

  wheel(e) {
    e.preventDefault();
    this.zoom(Math.pow(1.0015, e.deltaY));
    this.changed(true);
    clearTimeout(this.wheelTimer);
    this.wheelTimer = setTimeout(() => this.committed(), 300);
  }

  key(e) {
    const step = e.altKey ? 0.01 : 0.08;
    const actions = {
      ArrowLeft: () => (e.shiftKey ? this.pan(-40, 0) : this.orbit(step, 0)),
      ArrowRight: () => (e.shiftKey ? this.pan(40, 0) : this.orbit(-step, 0)),
      ArrowUp: () => (e.shiftKey ? this.pan(0, -40) : this.orbit(0, step)),
      ArrowDown: () => (e.shiftKey ? this.pan(0, 40) : this.orbit(0, -step)),
      '+': () => this.zoom(0.9), '=': () => this.zoom(0.9), PageUp: () => this.zoom(0.9),
      '-': () => this.zoom(1 / 0.9), PageDown: () => this.zoom(1 / 0.9),
    };
    const action = actions[e.key];
    if (!action || e.ctrlKey || e.metaKey) return;
    e.preventDefault();
    action();
    this.changed(false);
    this.committed();
  }
}
