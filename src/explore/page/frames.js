// src/explore/page/frames.js: which frame to ask for next, and showing it.
//
// While the user drags, frames come at a reduced size that adapts to hold the frame rate;
// when the user stops, the view is rendered at its full size, then with more and more samples.
// A new frame is asked for as soon as the view changes: the server cancels the stale one (the
// same `view` id), so the page never waits for a frame nobody will see.
import * as api from './api.js';

const kTargetMs = 30;      // a dragged frame's budget: 33 frames a second, less the page's own time
const kIdleMs = 200;       // no change for this long and the view refines
const kRefineSteps = [1, 4, 16, 64, 256];

export class Frames {
  // `image`: the <img>; `sceneOf()` the TOML of the view; `onShown(frame)` after each frame;
  // `onError(error)` for a scene the server refused.
  constructor(image, sceneOf, onShown, onError) {
    this.image = image;
    this.sceneOf = sceneOf;
    this.onShown = onShown;
    this.onError = onError;
    this.view = Math.random().toString(36).slice(2, 12);
    this.generation = 0;
    this.scale = 0.5;
    this.refineSamples = 16;
    this.maxPixels = Infinity;
    this.shown = null;        // the frame on screen: {generation, width, height, samples, toml}
    this.framesShown = 0;
    this.inFlight = 0;
    this.dragInFlight = false;
    this.dragDirty = false;
    this.pendingTimer = null;
  }

  // The full size: the window's, at most the server's pixel limit.
  fullSize() {
    let width = Math.max(16, Math.round(this.image.clientWidth));
    let height = Math.max(16, Math.round(this.image.clientHeight));
    const over = (width * height) / this.maxPixels;
    if (over > 1) {
      width = Math.floor(width / Math.sqrt(over));
      height = Math.floor(height / Math.sqrt(over));
    }
    return { width, height };
  }

  // The view changed; `interactive`: while a drag goes on.
  changed(interactive) {
    this.generation += 1;
    clearTimeout(this.pendingTimer);
    if (interactive) this.dragFrame();
    const generation = this.generation;
    this.pendingTimer = setTimeout(() => this.refine(generation, 0), interactive ? kIdleMs : 0);
  }

  // While dragging, one frame at a time: the next goes out when this one is back, with the
  // view as it is then (a refining frame in flight is superseded at once).
  async dragFrame() {
    if (this.dragInFlight) {
      this.dragDirty = true;
      return;
    }
    this.dragInFlight = true;
    const full = this.fullSize();
    await this.request({
      width: Math.max(16, Math.round(full.width * this.scale)),
      height: Math.max(16, Math.round(full.height * this.scale)),
      samples: 1, interactive: true,
    });
    this.dragInFlight = false;
    if (this.dragDirty) {
      this.dragDirty = false;
      this.dragFrame();
    }
  }

  async refine(generation, step) {
    const samples = kRefineSteps[step];
    if (generation !== this.generation || samples === undefined || samples > this.refineSamples)
      return;
    const done = await this.request({ ...this.fullSize(), samples, interactive: false });
    if (done) this.refine(generation, step + 1);
  }

  // One frame; true when it was shown.
  async request({ width, height, samples, interactive }) {
    const generation = this.generation;
    const toml = this.sceneOf();
    this.inFlight += 1;
    const start = performance.now();
    try {
      const reply = await api.render(toml, { width, height, samples, view: this.view });
      // A dragged frame of an older generation is still worth showing: it is close, and the
      // next one is on its way.
      if (reply.superseded || (!interactive && generation !== this.generation)) return false;
      const elapsed = performance.now() - start;
      if (interactive) {  // hold the frame rate: the time goes as the pixels, the square of scale
        this.scale *= Math.min(1.25, Math.max(0.7, Math.sqrt(kTargetMs / Math.max(1, elapsed))));
        this.scale = Math.min(1, Math.max(0.08, this.scale));
      }
      const url = URL.createObjectURL(reply.blob);
      await new Promise((resolve) => {
        this.image.onload = resolve;
        this.image.onerror = resolve;
        this.image.src = url;
      });
      if (this.shownUrl) URL.revokeObjectURL(this.shownUrl);
      this.shownUrl = url;
      this.shown = { generation, width, height, samples, toml, blob: reply.blob,
        refined: !interactive, ms: elapsed, renderMs: reply.renderMs };
      this.framesShown += 1;
      this.onShown(this.shown);
      return true;
    } catch (error) {
      if (generation === this.generation) this.onError(error);
      return false;
    } finally {
      this.inFlight -= 1;
    }
  }
}
