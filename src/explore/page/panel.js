// src/explore/page/panel.js: the controls: sliders with editable numbers for the fractal, the
// slice, the 4D rotation, the colours and the light; undo, redo, save, render and copy --set.

const planes = ['xy', 'xz', 'xw', 'yz', 'yw', 'zw'];

// Each control edits one scene key (an element of it, for arrays). `def` is the key's default
// (docs/scene-format.md), shown while the scene leaves the key out.
const sections = [
  ['Fractal', [
    { key: 'fractal.formula', label: 'formula', choices: ['julia', 'mandelbrot'], def: 'julia' },
    ...['w', 'x', 'y', 'z'].map((axis, index) => ({ key: 'fractal.c', index, label: `c.${axis}`,
      min: -2, max: 2, step: 0.0005, def: [-0.2, 0.8, 0, 0] })),
    { key: 'fractal.power', label: 'power', min: 2, max: 10, step: 0.01, def: 2 },
    { key: 'fractal.max_iterations', label: 'iterations', min: 1, max: 100, step: 1, def: 12 },
    { key: 'fractal.detail', label: 'detail', min: 0.1, max: 4, step: 0.01, def: 1 },
  ]],
  ['Slice and 4D rotation', [
    ...['w', 'x', 'y', 'z'].map((axis, index) => ({ key: 'fractal.slice.origin', index,
      label: `origin.${axis}`, min: -1.5, max: 1.5, step: 0.001, def: [0, 0, 0, 0] })),
    { key: 'fractal.rotation_4d.plane', label: 'rot. plane', choices: ['none', ...planes], def: 'none' },
    { key: 'fractal.rotation_4d.degrees', label: 'rot. angle', min: -180, max: 180, step: 0.1, def: 0 },
  ]],
  ['Colour', [
    { key: 'fractal.material.coloring', label: 'colouring', choices: ['trap', 'iterations', 'flat'], def: 'trap' },
    { key: 'fractal.material.palette', label: 'palette', choices: ['cosine', 'fire', 'ice', 'viridis'], def: 'cosine' },
    ...['r', 'g', 'b'].map((c, index) => ({ key: 'fractal.material.color', index, label: `colour.${c}`,
      min: 0, max: 1, step: 0.005, def: [0.9, 0.55, 0.3] })),
  ]],
  ['Light', [
    ...['x', 'y', 'z'].map((axis, index) => ({ key: 'light.0.direction', index, label: `dir.${axis}`,
      min: -1, max: 1, step: 0.005, def: [-0.5, -1, -0.6] })),
  ]],
];

function element(tag, props = {}, ...children) {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...children);
  return e;
}

export class Panel {
  // `changed(interactive)` after an edit, `committed()` at its end; `actions`: undo, redo,
  // reset, save(name), still(name, format), copySet(), setRefineSamples(n).
  constructor(root, model, changed, committed, actions) {
    Object.assign(this, { root, model, changed, committed, actions });
    this.inputs = [];
    root.innerHTML = '';
    const collapse = element('button', { textContent: '⟩', title: 'hide the panel' });
    collapse.addEventListener('click', () => {
      root.classList.toggle('collapsed');
      document.body.classList.toggle('panel-collapsed', root.classList.contains('collapsed'));
      this.changed(false);  // the view is wider now, or narrower
      collapse.textContent = root.classList.contains('collapsed') ? '⟨' : '⟩';
    });
    root.append(element('div', { className: 'top' }, element('h1', { textContent: 'qjulia explore' }), collapse));
    root.append(this.historyRow());
    for (const [title, controls] of sections) {
      const details = element('details', { open: true }, element('summary', { textContent: title }));
      for (const control of controls) details.append(this.row(control));
      if (title === 'Fractal') {
        this.mapContainer = element('div');
        details.append(this.mapContainer);
      }
      root.append(details);
    }
    root.append(this.outputSection());
    this.refresh();
  }

  historyRow() {
    const row = element('div', { className: 'buttons' });
    for (const [label, id, action] of [['undo', 'undo', this.actions.undo], ['redo', 'redo', this.actions.redo],
      ['reset', 'reset', this.actions.reset]]) {
      const b = element('button', { textContent: label, id });
      b.addEventListener('click', action);
      row.append(b);
    }
    return row;
  }

  value(control) {
    const v = this.model.get(control.key, control.def);
    if (control.key === 'fractal.rotation_4d.plane' && this.model.get('fractal.rotation_4d.left'))
      return 'none';
    return control.index === undefined ? v : (Array.isArray(v) ? v : control.def)[control.index];
  }

  store(control, value) {
    const { key } = control;
    if (key.startsWith('light.') && !Array.isArray(this.model.get('light')))
      this.model.set('light', [{ type: 'directional' }]);  // the default light, now explicit
    if (key === 'fractal.rotation_4d.plane' && value === 'none') {
      // No rotation. Where the opened scene has one, an angle of 0 says so in --set terms too.
      if (this.model.base.fractal?.rotation_4d)
        this.model.set('fractal.rotation_4d', { plane: 'xy', degrees: 0 });
      else this.model.remove('fractal.rotation_4d');
      return;
    }
    if (key.startsWith('fractal.rotation_4d.')) {
      const rotation = this.model.get('fractal.rotation_4d', {});
      if (rotation.left) return;  // a quaternion pair from the file: edit it there
      const next = { plane: rotation.plane || 'xw', degrees: rotation.degrees ?? 0 };
      next[key.split('.').pop()] = value;
      this.model.set('fractal.rotation_4d', next);
      return;
    }
    if (control.index === undefined) {
      this.model.set(key, value);
      return;
    }
    const current = this.model.get(key, control.def);
    const array = [...(Array.isArray(current) ? current : control.def)];
    array[control.index] = value;
    this.model.set(key, array);
  }

  row(control) {
    const id = `c-${control.key.replaceAll('.', '-')}${control.index ?? ''}`;
    const label = element('label', { textContent: control.label, htmlFor: id, title: control.key });
    if (control.choices) {
      const select = element('select', { id });
      for (const c of control.choices) select.add(new Option(c, c));
      select.addEventListener('change', () => {
        this.store(control, select.value);
        this.changed(false);
        this.committed();
      });
      this.inputs.push({ control, sync: () => { select.value = String(this.value(control)); } });
      return element('div', { className: 'row wide' }, label, select);
    }
    const slider = element('input', { type: 'range', min: control.min, max: control.max, step: control.step, id });
    const number = element('input', { type: 'number', step: control.step, id: `${id}-n` });
    const integer = control.step === 1;
    const set = (text, interactive) => {
      let v = Number(text);
      if (!Number.isFinite(v)) return;
      if (integer) v = Math.round(v);
      this.store(control, v);
      slider.value = v;
      number.value = v;
      this.changed(interactive);
    };
    slider.addEventListener('input', () => set(slider.value, true));
    // Keys fire a change per step: steps in quick succession make one step of undo.
    slider.addEventListener('change', () => {
      clearTimeout(this.commitTimer);
      this.commitTimer = setTimeout(() => this.committed(), 400);
    });
    number.addEventListener('change', () => { set(number.value, false); this.committed(); });
    this.inputs.push({ control, sync: () => {
      const v = this.value(control);
      slider.value = v;
      number.value = v;
    } });
    return element('div', { className: 'row' }, label, slider, number);
  }

  outputSection() {
    const details = element('details', { open: true }, element('summary', { textContent: 'Refine, save, render' }));
    const refine = element('select', { id: 'refine-samples' });
    for (const n of [1, 4, 16, 64, 256]) refine.add(new Option(`${n}`, n));
    refine.value = '16';
    refine.addEventListener('change', () => this.actions.setRefineSamples(Number(refine.value)));
    details.append(element('div', { className: 'row wide' },
      element('label', { textContent: 'samples', htmlFor: 'refine-samples', title: 'samples a pixel the still view refines to' }), refine));
    const name = element('input', { type: 'text', id: 'save-name', value: 'julia', title: 'file name in the save folder' });
    details.append(element('div', { className: 'row wide' }, element('label', { textContent: 'name', htmlFor: 'save-name' }), name));
    const format = element('select', { id: 'still-format' });
    format.add(new Option('PNG', 'png'));
    format.add(new Option('EXR', 'exr'));
    // The still's size: empty fields keep the view's.
    const stillSize = ['width', 'height', 'samples'].map((what) => element('input', {
      type: 'number', min: 1, id: `still-${what}`, placeholder: `view's ${what}`, title: `the still's ${what}`,
    }));
    details.append(element('div', { className: 'row wide' }, element('label', { textContent: 'still' }),
      element('div', { className: 'row triple' }, ...stillSize)));
    this.stillSize = () => Object.fromEntries(stillSize.map((input) => [input.id.slice(6), Number(input.value) || undefined]));
    const buttons = element('div', { className: 'buttons' });
    const save = element('button', { textContent: 'save scene', id: 'save' });
    save.addEventListener('click', () => this.actions.save(name.value));
    const still = element('button', { textContent: 'render', id: 'render-still', title: 'a still of the view at its size and samples, into the save folder' });
    still.addEventListener('click', () => this.actions.still(name.value, format.value));
    const copy = element('button', { textContent: 'copy --set', id: 'copy-set' });
    copy.addEventListener('click', () => this.actions.copySet());
    buttons.append(save, still, format, copy);
    details.append(buttons);
    this.progress = element('progress', { max: 1, value: 0, hidden: true, id: 'still-progress' });
    this.note = element('div', { className: 'note', id: 'note' });
    this.setText = element('textarea', { readOnly: true, id: 'set-flags', hidden: true });
    details.append(this.progress, this.note, this.setText);
    return details;
  }

  refresh() {
    for (const { sync } of this.inputs) sync();
  }
}
