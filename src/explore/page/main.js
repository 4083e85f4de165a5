// src/explore/page/main.js: the page's start: the opened scene, the state in the URL, and the
// parts wired together. window.qjuliaExplore lets tests (and the curious) see what is shown.
import * as api from './api.js';
import { CPlaneMap } from './c_plane.js';
import { Frames } from './frames.js';
import { Panel } from './panel.js';
import { SceneModel, applyOverrides, setFlags } from './scene_model.js';
import { ViewControls } from './view_controls.js';

const stage = document.getElementById('stage');
const image = document.getElementById('view');
const status = document.getElementById('status');
const errorBox = document.getElementById('error');

function showError(error) {
  errorBox.hidden = !error;
  if (!error) return;
  const b = error.body || {};
  errorBox.textContent = b.error === 'scene'
    ? `${b.key ? `${b.key}: ` : ''}${b.message} (line ${b.line}, column ${b.column})`
    : error.message;
}

// The changes from the opened scene, in the URL's fragment, so a view can be shared.
function stateFromUrl() {
  const match = location.hash.match(/^#view=(.*)$/);
  if (!match) return [];
  try {
    return JSON.parse(decodeURIComponent(match[1]));
  } catch {
    return [];
  }
}

function stateToUrl(model) {
  const overrides = model.overrides();
  const hash = overrides.length ? `#view=${encodeURIComponent(JSON.stringify(overrides))}` : '';
  history.replaceState(null, '', `${location.pathname}${location.search}${hash}`);
}

const sizeOf = (frame) => ({ width: frame.width, height: frame.height, samples: frame.samples });

async function start() {
  const opened = await api.getScene();
  const model = new SceneModel(opened.scene);
  model.scene = applyOverrides(model.scene, stateFromUrl());
  model.committed = JSON.parse(JSON.stringify(model.scene));
  document.title = `qjulia explore: ${opened.name}`;

  let framesInSecond = [];
  const frames = new Frames(image, () => model.toml(), (frame) => {
    showError(null);
    const now = performance.now();
    framesInSecond = [...framesInSecond.filter((t) => now - t < 1000), now];
    status.textContent = `${frame.width}×${frame.height} · ${frame.samples} spp · ` +
      `${frame.renderMs.toFixed(1)} ms render, ${frame.ms.toFixed(0)} ms frame · ` +
      `${framesInSecond.length} frames/s${frame.refined ? '' : ' · dragging'}`;
  }, showError);
  frames.maxPixels = opened.limits.maxPixels;

  let map;
  const changed = (interactive) => {
    frames.changed(interactive);
    map?.refresh();
  };
  const committed = () => {
    if (model.commit()) stateToUrl(model);
  };
  const afterHistory = () => {
    panel.refresh();
    stateToUrl(model);
    changed(false);
  };
  const note = (text) => { panel.note.textContent = text; };
  const actions = {
    undo: () => { if (model.undo()) afterHistory(); },
    redo: () => { if (model.redo()) afterHistory(); },
    reset: () => { model.scene = JSON.parse(JSON.stringify(model.base)); committed(); afterHistory(); },
    setRefineSamples: (n) => { frames.refineSamples = n; changed(false); },
    save: async (name) => {
      const shown = frames.shown;
      if (!shown) return;
      try {
        const saved = await api.save(shown.toml, name, sizeOf(shown));
        note(`saved ${saved.path}; qjulia render ${saved.file} renders this view ` +
          `(${shown.width}×${shown.height}, ${shown.samples} spp)`);
        window.qjuliaExplore.saved = { ...saved, width: shown.width, height: shown.height, samples: shown.samples };
      } catch (error) {
        note(`not saved: ${error.message}`);
      }
    },
    still: async (name, format) => {
      const shown = frames.shown;
      if (!shown) return;
      try {
        const size = { ...sizeOf(shown) };
        for (const [key, value] of Object.entries(panel.stillSize())) if (value) size[key] = value;
        const job = await api.startStill(shown.toml, name, format, size);
        panel.progress.hidden = false;
        const poll = async () => {
          const s = await api.stillStatus(job.id);
          panel.progress.value = s.tiles ? s.tilesDone / s.tiles : 0;
          note(`${s.state}: ${job.path} (${s.seconds.toFixed(1)} s)${s.error ? ` ${s.error}` : ''}`);
          if (s.state === 'rendering') {
            setTimeout(poll, 250);
            return;
          }
          window.qjuliaExplore.still = { ...s, id: job.id };
          if (s.state !== 'done') return;
          const link = document.createElement('a');
          link.href = URL.createObjectURL(await api.stillFile(job.id));
          link.download = s.path.split('/').pop();
          link.textContent = `download ${link.download}`;
          link.id = 'still-link';
          panel.note.append(' ', link);
        };
        poll();
      } catch (error) {
        note(`no still: ${error.message}`);
      }
    },
    copySet: async () => {
      const flags = setFlags(model.overrides());
      panel.setText.hidden = false;
      panel.setText.value = flags || '(the view is the opened scene: no --set needed)';
      try {
        await navigator.clipboard.writeText(flags);
        note('copied the --set flags');
      } catch {
        note('select the flags below and copy them');
      }
    },
  };
  const panel = new Panel(document.getElementById('panel'), model, changed, committed, actions);
  map = new CPlaneMap(panel.mapContainer, {
    getC: () => model.get('fractal.c', [-0.2, 0.8, 0, 0]),
    setC: (c) => { model.set('fractal.c', c); panel.refresh(); frames.changed(false); },
    getPower: () => model.get('fractal.power', 2),
    committed,
  });
  new ViewControls(stage, model, changed, committed);
  window.addEventListener('keydown', (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.key.toLowerCase() !== 'z') return;
    if (e.target instanceof HTMLInputElement && e.target.type === 'text') return;
    e.preventDefault();
    if (e.shiftKey) actions.redo(); else actions.undo();
  });
  window.addEventListener('resize', () => changed(false));
  window.qjuliaExplore = { model, frames, opened };
  stage.focus();
  changed(false);
  map.refresh();
}

start().catch(showError);
