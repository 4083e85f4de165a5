// src/explore/page/c_plane.js: the map of c (the Mandelbrot set through the current c in a
// plane of two of its components). A click picks c there; the wheel zooms the map.
import * as api from './api.js';

const axes = 'wxyz';

export class CPlaneMap {
  // `getC()`/`setC(c)`: the fractal's c; `getPower()`; `committed()` after a pick.
  constructor(container, { getC, setC, getPower, committed }) {
    Object.assign(this, { getC, setC, getPower, committed });
    this.plane = 'wx';
    this.span = 3.2;
    this.center = null;  // [a, b]: the map's centre; the origin until centred on c
    container.innerHTML = '';
    const select = document.createElement('select');
    for (const p of ['wx', 'wy', 'wz', 'xy', 'xz', 'yz']) select.add(new Option(`plane ${p}`, p));
    select.id = 'cplane-plane';
    select.addEventListener('change', () => { this.plane = select.value; this.center = null; this.refresh(); });
    const row = document.createElement('div');
    row.className = 'buttons';
    row.append(select);
    for (const [label, action] of [['−', () => this.zoom(1.5)], ['+', () => this.zoom(1 / 1.5)],
      ['centre on c', () => this.centreOnC()]]) {
      const b = document.createElement('button');
      b.textContent = label;
      b.addEventListener('click', action);
      row.append(b);
    }
    this.box = document.createElement('div');
    this.box.className = 'map';
    this.box.id = 'cplane';
    this.image = document.createElement('img');
    this.image.alt = 'the Mandelbrot set through c';
    this.marker = document.createElement('canvas');
    this.box.append(this.image, this.marker);
    this.box.addEventListener('click', (e) => this.pick(e));
    this.box.addEventListener('wheel', (e) => { e.preventDefault(); this.zoom(Math.pow(1.002, e.deltaY)); },
      { passive: false });
    container.append(row, this.box);
    this.key = '';
  }

  centreOnC() {
    const c = this.getC();
    const [a, b] = this.indices();
    this.center = [c[a], c[b]];
    this.refresh();
  }

  indices() { return [axes.indexOf(this.plane[0]), axes.indexOf(this.plane[1])]; }

  zoom(factor) {
    this.span = Math.min(16, Math.max(1e-6, this.span * factor));
    this.refresh();
  }

  // A new map when c leaves the plane, or the power, plane or window change; otherwise only the
  // marker moves.
  async refresh() {
    const c = this.getC();
    const [a, b] = this.indices();
    if (!this.center) this.center = [0, 0];
    const others = c.filter((_, i) => i !== a && i !== b);
    const key = JSON.stringify([this.plane, others, this.getPower(), this.span, this.center]);
    this.drawMarker();
    if (key === this.key) return;
    this.key = key;
    const size = 256;
    try {
      const blob = await api.cPlane({ c: c.join(','), plane: this.plane, center: this.center.join(','),
        span: this.span, size, iterations: 64, power: this.getPower() });
      if (key !== this.key) return;
      if (this.url) URL.revokeObjectURL(this.url);
      this.url = URL.createObjectURL(blob);
      this.image.src = this.url;
    } catch (error) {
      this.box.title = error.message;
    }
  }

  drawMarker() {
    const c = this.getC();
    const [a, b] = this.indices();
    const canvas = this.marker;
    canvas.width = canvas.clientWidth || 256;
    canvas.height = canvas.clientHeight || 256;
    const g = canvas.getContext('2d');
    g.clearRect(0, 0, canvas.width, canvas.height);
    const center = this.center || [0, 0];
    const x = ((c[a] - center[0]) / this.span + 0.5) * canvas.width;
    const y = (0.5 - (c[b] - center[1]) / this.span) * canvas.height;
    g.strokeStyle = '#7fd1ff';
    g.lineWidth = 1.5;
    g.beginPath();
    g.arc(x, y, 5, 0, 2 * Math.PI);
    g.moveTo(x - 9, y); g.lineTo(x - 3, y); g.moveTo(x + 3, y); g.lineTo(x + 9, y);
    g.moveTo(x, y - 9); g.lineTo(x, y - 3); g.moveTo(x, y + 3); g.lineTo(x, y + 9);
    g.stroke();
  }

  pick(e) {
    const rect = this.box.getBoundingClientRect();
    const u = (e.clientX - rect.left) / rect.width, v = (e.clientY - rect.top) / rect.height;
    const [a, b] = this.indices();
    const c = [...this.getC()];
    c[a] = Number((this.center[0] + (u - 0.5) * this.span).toPrecision(8));
    c[b] = Number((this.center[1] + (0.5 - v) * this.span).toPrecision(8));
    this.setC(c);
    this.drawMarker();
    this.committed();
  }
}
