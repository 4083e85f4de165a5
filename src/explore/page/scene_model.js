// src/explore/page/scene_model.js: the scene as the page edits it: a JSON copy of the TOML
// tables, written back as TOML for every request; its changes as --set overrides (for the
// command line and for the URL); undo and redo.

const clone = (value) => JSON.parse(JSON.stringify(value));
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

// A number as TOML reads it back exactly: the shortest text that round-trips (JavaScript's
// own), which is also what toml++ writes.
function tomlNumber(n) {
  if (!Number.isFinite(n)) throw new Error(`not a finite number: ${n}`);
  return String(n);
}

export function tomlValue(value) {
  if (typeof value === 'number') return tomlNumber(value);
  if (typeof value === 'boolean') return value ? 'true' : 'false';
  if (typeof value === 'string') return JSON.stringify(value);  // JSON's escapes are TOML's
  if (Array.isArray(value)) return `[${value.map(tomlValue).join(', ')}]`;
  const entries = Object.entries(value).map(([k, v]) => `${tomlKey(k)} = ${tomlValue(v)}`);
  return `{ ${entries.join(', ')} }`;
}

const tomlKey = (key) => (/^[A-Za-z0-9_-]+$/.test(key) ? key : JSON.stringify(key));
const isTableArray = (v) => Array.isArray(v) && v.length > 0 &&
  v.every((t) => t && typeof t === 'object' && !Array.isArray(t));

// The scene's tables as a TOML document: [table] per top-level table, [[name]] per element of an
// array of tables, nested tables inline.
export function toToml(scene) {
  const lines = [];
  for (const [name, value] of Object.entries(scene)) {
    if (isTableArray(value)) {
      for (const table of value) {
        lines.push(`[[${tomlKey(name)}]]`);
        for (const [k, v] of Object.entries(table)) lines.push(`${tomlKey(k)} = ${tomlValue(v)}`);
        lines.push('');
      }
    } else if (value && typeof value === 'object' && !Array.isArray(value)) {
      lines.push(`[${tomlKey(name)}]`);
      for (const [k, v] of Object.entries(value)) lines.push(`${tomlKey(k)} = ${tomlValue(v)}`);
      lines.push('');
    } else {
      lines.unshift(`${tomlKey(name)} = ${tomlValue(value)}`);
    }
  }
  return `${lines.join('\n')}\n`;
}

// The changes from `base` to `scene` as [key path, value] pairs: a key of both is compared
// inside its tables (and arrays of tables of equal length); anything else that differs is set
// whole.
export function overridesBetween(base, scene, prefix = '') {
  const out = [];
  for (const [key, value] of Object.entries(scene)) {
    const path = prefix + key;
    const old = base ? base[key] : undefined;
    if (same(old, value)) continue;
    const bothTables = old && value && typeof old === 'object' && typeof value === 'object' &&
      !Array.isArray(old) && !Array.isArray(value);
    const bothTableArrays = isTableArray(old) && isTableArray(value) && old.length === value.length;
    if (bothTables) out.push(...overridesBetween(old, value, `${path}.`));
    else if (bothTableArrays)
      value.forEach((t, i) => out.push(...overridesBetween(old[i], t, `${path}.${i}.`)));
    else out.push([path, value]);
  }
  return out;
}

export function applyOverrides(scene, overrides) {
  const out = clone(scene);
  for (const [path, value] of overrides) {
    const parts = path.split('.');
    let table = out;
    for (const part of parts.slice(0, -1)) {
      if (table[part] === undefined) table[part] = {};
      table = table[part];
    }
    table[parts[parts.length - 1]] = clone(value);
  }
  return out;
}

// --set flags for `qjulia render`, quoted for a POSIX shell.
export function setFlags(overrides) {
  return overrides
    .map(([path, value]) => `--set '${`${path}=${tomlValue(value)}`.replaceAll("'", "'\\''")}'`)
    .join(' ');
}

export class SceneModel {
  constructor(base) {
    this.base = clone(base);
    this.scene = clone(base);
    this.undoStack = [];
    this.redoStack = [];
    this.committed = clone(base);
  }
  get(path, fallback) {
    let v = this.scene;
    for (const part of path.split('.')) {
      if (v === undefined || v === null) return fallback;
      v = v[part];
    }
    return v === undefined ? fallback : v;
  }
  set(path, value) {
    this.scene = applyOverrides(this.scene, [[path, value]]);
  }
  remove(path) {
    const parts = path.split('.');
    let table = this.scene;
    for (const part of parts.slice(0, -1)) table = table?.[part];
    if (table) delete table[parts[parts.length - 1]];
  }
  // The end of a gesture: one step for undo.
  commit() {
    if (same(this.committed, this.scene)) return false;
    this.undoStack.push(this.committed);
    this.redoStack = [];
    this.committed = clone(this.scene);
    return true;
  }
  undo() {
    this.commit();
    if (!this.undoStack.length) return false;
    this.redoStack.push(this.committed);
    this.committed = this.undoStack.pop();
    this.scene = clone(this.committed);
    return true;
  }
  redo() {
    if (!this.redoStack.length) return false;
    this.undoStack.push(this.committed);
    this.committed = this.redoStack.pop();
    this.scene = clone(this.committed);
    return true;
  }
  overrides() { return overridesBetween(this.base, this.scene); }
  toml() { return toToml(this.scene); }
}
