// src/explore/page/api.js: the server's HTTP API (docs/explore.md), with the page's token.
const token = new URLSearchParams(location.search).get('token') || '';

function headers(extra = {}) {
  return { Authorization: `Bearer ${token}`, ...extra };
}

async function errorOf(response) {
  try {
    const body = await response.json();
    return Object.assign(new Error(body.text || body.message || response.statusText),
      { status: response.status, body });
  } catch {
    return Object.assign(new Error(response.statusText), { status: response.status, body: {} });
  }
}

function query(params) {
  return new URLSearchParams(Object.entries(params).filter(([, v]) => v !== undefined && v !== ''))
    .toString();
}

export async function getScene() {
  const response = await fetch('/api/scene', { headers: headers() });
  if (!response.ok) throw await errorOf(response);
  return response.json();
}

// A PNG of `toml` at this size; {superseded: true} when a newer frame of the view replaced it.
export async function render(toml, { width, height, samples, view }, signal) {
  const response = await fetch(`/api/render?${query({ width, height, samples, view })}`, {
    method: 'POST', headers: headers({ 'Content-Type': 'application/toml' }), body: toml, signal,
  });
  if (response.status === 409) return { superseded: true };
  if (!response.ok) throw await errorOf(response);
  return {
    blob: await response.blob(),
    renderMs: 1000 * Number(response.headers.get('X-Qjulia-Render-Seconds')),
    encodeMs: 1000 * Number(response.headers.get('X-Qjulia-Encode-Seconds')),
  };
}

export async function cPlane(params) {
  const response = await fetch(`/api/cplane?${query(params)}`, { headers: headers() });
  if (!response.ok) throw await errorOf(response);
  return response.blob();
}

async function postJson(path, params, toml) {
  const response = await fetch(`${path}?${query(params)}`, {
    method: 'POST', headers: headers({ 'Content-Type': 'application/toml' }), body: toml,
  });
  if (!response.ok) throw await errorOf(response);
  return response.json();
}

// `size`: {width, height, samples} of the view, which the saved scene and the still keep.
export const save = (toml, name, size) => postJson('/api/save', { name, ...size }, toml);
export const startStill = (toml, name, format, size) =>
  postJson('/api/still', { name, format, ...size }, toml);
export const cancelStill = (id) => postJson('/api/still/cancel', { id }, '');

export async function stillStatus(id) {
  const response = await fetch(`/api/still?${query({ id })}`, { headers: headers() });
  if (!response.ok) throw await errorOf(response);
  return response.json();
}

export async function stillFile(id) {
  const response = await fetch(`/api/still/file?${query({ id })}`, { headers: headers() });
  if (!response.ok) throw await errorOf(response);
  return response.blob();
}
