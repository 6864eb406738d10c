// The creature studio page: the current creature (its .glb from /api/build) posed live by the
// server's animator over the pose stream, on the server's terrain; a control per gene from the
// range table; a history strip to pick parents from; breeding, mutation, audit and footfall.

import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const $ = (id) => document.getElementById(id);

// What the browser test reads.
const studio = (window.__studio = {
  ready: false,
  frames: 0,
  root: [0, 0, 0],
  builds: 0,
  genome: null,
  glbBytes: 0,
  children: [],
  errors: [],
});

// ---------------------------------------------------------------- errors

function showError(msg) {
  const box = $('error');
  box.textContent = msg;
  box.hidden = false;
  studio.errors.push(msg);
}

function clearError() {
  $('error').hidden = true;
}

async function api(path, options = {}) {
  const res = await fetch(path, options);
  if (!res.ok) {
    const text = (await res.text()).trim();
    throw new Error(text || `${path}: HTTP ${res.status}`);
  }
  return res;
}

const post = (path, body) =>
  api(path, { method: 'POST', headers: { 'content-type': 'application/json' }, body: typeof body === 'string' ? body : JSON.stringify(body) });

// ---------------------------------------------------------------- scene

const canvas = $('canvas');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x9fb8cc);
scene.fog = new THREE.Fog(0x9fb8cc, 25, 60);
const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 200);
camera.position.set(3, 2, 4);
const orbit = new OrbitControls(camera, canvas);
orbit.target.set(0, 0.5, 0);
orbit.enableDamping = true;
scene.add(new THREE.HemisphereLight(0xdfefff, 0x4a3f30, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.position.set(5, 10, 4);
scene.add(sun);

function resize() {
  const w = canvas.clientWidth || 640;
  const h = canvas.clientHeight || 480;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);

function terrainMesh(t) {
  const geo = new THREE.BufferGeometry();
  const pos = new Float32Array(t.nx * t.nz * 3);
  for (let j = 0; j < t.nz; j++) {
    for (let i = 0; i < t.nx; i++) {
      const k = j * t.nx + i;
      pos.set([t.origin[0] + i * t.cell, t.heights[k], t.origin[1] + j * t.cell], 3 * k);
    }
  }
  const index = [];
  for (let j = 0; j + 1 < t.nz; j++) {
    for (let i = 0; i + 1 < t.nx; i++) {
      const a = j * t.nx + i;
      index.push(a, a + t.nx, a + 1, a + 1, a + t.nx, a + t.nx + 1);
    }
  }
  geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  geo.setIndex(index);
  geo.computeVertexNormals();
  const mesh = new THREE.Mesh(geo, new THREE.MeshStandardMaterial({ color: 0x6f8f5a, roughness: 0.95, flatShading: true }));
  const grid = new THREE.LineSegments(new THREE.WireframeGeometry(geo), new THREE.LineBasicMaterial({ color: 0x5a7548, transparent: true, opacity: 0.25 }));
  mesh.add(grid);
  return mesh;
}

// ---------------------------------------------------------------- the creature

const loader = new GLTFLoader();
let model = null; // the loaded glTF scene
let bones = []; // bones in the stream's joint order
let glbBuffer = null;
let genome = null;
let speeds = { speed: 1, top: 2 };

function parseGlb(buffer) {
  return new Promise((resolve, reject) => loader.parse(buffer, '', resolve, reject));
}

function bindBones(names) {
  bones = [];
  if (!model) return;
  const byName = new Map();
  model.traverse((o) => {
    if (o.isBone || o.name) byName.set(o.name, o);
  });
  bones = names.map((n) => byName.get(n) || null);
}

let jointNames = [];

async function build(g) {
  const res = await post('/api/build', g);
  const buffer = await res.arrayBuffer();
  const gltf = await parseGlb(buffer.slice(0));
  if (model) scene.remove(model);
  model = gltf.scene;
  model.traverse((o) => {
    if (o.isMesh) o.frustumCulled = false;
  });
  scene.add(model);
  glbBuffer = buffer;
  studio.glbBytes = buffer.byteLength;
  studio.builds += 1;
  bindBones(jointNames);
}

// ---------------------------------------------------------------- the pose stream

let socket = null;
let pendingGenome = null;
let editing = false; // the last genome sent was an edit: the creature keeps walking
let control = { forward: 0, turn: 0 };
let lastRoot = new THREE.Vector3();

function connect() {
  const url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/api/stream`;
  socket = new WebSocket(url);
  socket.binaryType = 'arraybuffer';
  socket.onopen = () => {
    if (pendingGenome) socket.send(JSON.stringify({ genome: pendingGenome }));
  };
  socket.onmessage = (ev) => {
    if (typeof ev.data === 'string') {
      const msg = JSON.parse(ev.data);
      if (msg.error) showError(msg.error);
      if (msg.ready) {
        jointNames = msg.ready.joints;
        speeds = { speed: msg.ready.speed, top: msg.ready.top_speed };
        bindBones(jointNames);
        if (!editing) control.forward = 0;
        sendControl();
      }
      return;
    }
    applyFrame(ev.data);
  };
  socket.onclose = () => setTimeout(connect, 1000);
}

function streamGenome(g, keep) {
  pendingGenome = g;
  editing = Boolean(keep);
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify({ genome: g, keep }));
}

let frozen = false;

function applyFrame(buf) {
  if (frozen) return;
  const dv = new DataView(buf);
  const n = dv.getUint32(4, true);
  if (buf.byteLength < 32 + 28 * n) return;
  const root = [dv.getFloat32(16, true), dv.getFloat32(20, true), dv.getFloat32(24, true)];
  for (let i = 0; i < n && i < bones.length; i++) {
    const b = bones[i];
    if (!b) continue;
    const o = 32 + 28 * i;
    b.position.set(dv.getFloat32(o, true), dv.getFloat32(o + 4, true), dv.getFloat32(o + 8, true));
    b.quaternion.set(dv.getFloat32(o + 12, true), dv.getFloat32(o + 16, true), dv.getFloat32(o + 20, true), dv.getFloat32(o + 24, true));
  }
  // The camera follows the root.
  const r = new THREE.Vector3(...root);
  const d = r.clone().sub(lastRoot);
  if (d.length() < 5) {
    camera.position.add(d);
    orbit.target.add(d);
  }
  lastRoot = r;
  studio.root = root;
  studio.frames += 1;
}

function sendControl() {
  if (socket && socket.readyState === WebSocket.OPEN) {
    socket.send(JSON.stringify({ forward: control.forward, turn: control.turn, stamp: performance.now() }));
  }
  $('speed-readout').textContent = `speed ${control.forward.toFixed(2)} m/s of ${speeds.top.toFixed(2)}`;
}

const keys = new Set();
window.addEventListener('keydown', (e) => {
  if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
  const k = e.key.toLowerCase();
  if (k === 'w') control.forward = Math.min(speeds.top, control.forward + 0.25 * speeds.speed);
  else if (k === 's') control.forward = Math.max(0, control.forward - 0.25 * speeds.speed);
  else if (k === 'a' || k === 'd') keys.add(k);
  else return;
  control.turn = (keys.has('a') ? 1.2 : 0) - (keys.has('d') ? 1.2 : 0);
  sendControl();
});
window.addEventListener('keyup', (e) => {
  const k = e.key.toLowerCase();
  if (!keys.delete(k)) return;
  control.turn = (keys.has('a') ? 1.2 : 0) - (keys.has('d') ? 1.2 : 0);
  sendControl();
});

// ---------------------------------------------------------------- genes

/** The path `limbs.walking.legs.reach` / `ffd_x[3]` as keys and indices. */
function tokens(path) {
  return path.split('.').flatMap((part) => {
    const m = part.match(/^([^[]+)((?:\[\d+\])*)$/);
    const idx = [...m[2].matchAll(/\[(\d+)\]/g)].map((x) => Number(x[1]));
    return [m[1], ...idx];
  });
}

function getPath(obj, path) {
  return tokens(path).reduce((o, k) => (o == null ? undefined : o[k]), obj);
}

function setPath(obj, path, value) {
  const t = tokens(path);
  const last = t.pop();
  const parent = t.reduce((o, k) => o[k], obj);
  parent[last] = value;
}

const linearToHex = (rgb) => `#${new THREE.Color().setRGB(rgb[0], rgb[1], rgb[2], THREE.LinearSRGBColorSpace).getHexString()}`;
function hexToLinear(hex) {
  const c = new THREE.Color(hex);
  const out = { r: 0, g: 0, b: 0 };
  c.getRGB(out, THREE.LinearSRGBColorSpace);
  return [out.r, out.g, out.b].map((v) => Math.min(1, Math.max(0, v)));
}

let rows = [];
let rowKey = '';

function setWeight(g, i, v) {
  const w = g.weights;
  const others = [0, 1, 2].filter((j) => j !== i);
  const rest = others.reduce((s, j) => s + w[j], 0);
  w[i] = v;
  for (const j of others) w[j] = rest > 1e-6 ? (w[j] / rest) * (1 - v) : (1 - v) / 2;
}

function fins(g, path, n) {
  const list = getPath(g, path);
  const template = path.endsWith('dorsal') ? { style: 'shark', bone: 0.5, scale: [1, 1, 1] } : { style: 'blade', bone: 0.5, scale: [1, 1, 1] };
  while (list.length < n) list.push(structuredClone(list[list.length - 1] || template));
  list.length = n;
}

function geneInput(row) {
  const el = document.createElement('div');
  el.className = 'gene';
  const name = document.createElement('span');
  name.className = 'name';
  name.textContent = row.path.replace(/^limbs\.\w+\./, '');
  name.title = row.path;
  const value = document.createElement('span');
  value.className = 'value';
  let input;
  if (row.kind === 'choice') {
    input = document.createElement('select');
    row.choices.forEach((c) => input.append(new Option(c, c)));
  } else if (row.kind === 'bool') {
    input = document.createElement('input');
    input.type = 'checkbox';
  } else if (row.kind === 'colour') {
    input = document.createElement('input');
    input.type = 'color';
  } else {
    input = document.createElement('input');
    input.type = 'range';
    input.min = row.min;
    input.max = row.max;
    input.step = row.kind === 'number' ? (row.max - row.min) / 400 : 1;
  }
  input.dataset.path = row.path;
  const read = () => {
    if (row.kind === 'choice') return input.value;
    if (row.kind === 'bool') return input.checked;
    if (row.kind === 'colour') return hexToLinear(input.value);
    return Number(input.value);
  };
  const show = (g) => {
    const v = row.kind === 'count' ? getPath(g, row.path).length : getPath(g, row.path);
    if (row.kind === 'choice') input.value = v;
    else if (row.kind === 'bool') input.checked = v;
    else if (row.kind === 'colour') input.value = linearToHex(v);
    else input.value = v;
    value.textContent = row.kind === 'number' ? Number(v).toFixed(3) : row.kind === 'colour' || row.kind === 'choice' ? '' : String(v);
  };
  const apply = (commit) => {
    const g = structuredClone(genome);
    const v = read();
    if (row.kind === 'count') fins(g, row.path, v);
    else if (row.path.startsWith('weights[')) setWeight(g, Number(row.path[8]), v);
    else setPath(g, row.path, v);
    g.seed = null;
    edit(g, commit);
  };
  input.addEventListener('input', () => apply(false));
  input.addEventListener('change', () => apply(true));
  el.append(name, input, value);
  return { el, show };
}

let controls = [];

function renderGenes(ranges) {
  const key = ranges.map((r) => r.path).join(',');
  if (key !== rowKey) {
    rowKey = key;
    rows = ranges;
    const list = $('gene-list');
    list.textContent = '';
    controls = [];
    let group = '';
    for (const r of ranges) {
      const g = r.path.startsWith('limbs.') ? r.path.split('.').slice(0, 3).join('.').replace(/\[\d+\]/, '') : r.path.split(/[.[]/)[0];
      if (g !== group) {
        group = g;
        const h = document.createElement('div');
        h.className = 'group';
        h.textContent = g;
        list.append(h);
      }
      const c = geneInput(r);
      controls.push(c);
      list.append(c.el);
    }
  }
  controls.forEach((c) => c.show(genome));
}

// ---------------------------------------------------------------- loading a genome

let building = false;
let queued = null;

/** Rebuilds for an edited genome; at most one build in flight, the latest edit wins. */
function edit(g, commit) {
  queued = { g, commit };
  if (!building) drain();
}

async function drain() {
  building = true;
  while (queued) {
    const { g, commit } = queued;
    queued = null;
    await load(g, { history: commit, quiet: !commit, edit: true });
  }
  building = false;
}

/** Puts the camera a few body lengths from the model, looking at it. */
function fitCamera() {
  const box = new THREE.Box3().setFromObject(model, true);
  const size = Math.max(0.3, box.getSize(new THREE.Vector3()).length());
  const c = box.getCenter(new THREE.Vector3());
  orbit.target.copy(c);
  camera.position.set(c.x + 1.1 * size, c.y + 0.6 * size, c.z + 1.5 * size);
  lastRoot.copy(c).setY(0);
}

async function load(g, { history = true, label = null, quiet = false, edit = false } = {}) {
  try {
    await build(g);
    if (!edit) fitCamera();
    clearError();
  } catch (e) {
    showError(e.message);
    return false;
  }
  genome = g;
  studio.genome = g;
  streamGenome(g, edit);
  $('kind').value = g.kind;
  if (g.seed != null) $('seed').value = g.seed;
  try {
    renderGenes(await (await post('/api/ranges', g)).json());
  } catch (e) {
    showError(e.message);
  }
  if (!quiet || history) refreshSide(g);
  if (history) addHistory(g, label);
  return true;
}

async function refreshSide(g) {
  try {
    const a = await (await post('/api/audit', g)).json();
    const list = $('audit');
    list.textContent = '';
    for (const c of a.checks) {
      const li = document.createElement('li');
      li.className = c.passed ? 'pass' : 'fail';
      li.innerHTML = `<span>${c.name.replace(/_/g, ' ')}</span><span>${c.margin == null ? 'n/a' : c.margin.toFixed(3)}</span>`;
      list.append(li);
    }
    const f = a.figures;
    $('figures').textContent = `${f.triangles} triangles · ${f.joints} joints · ${f.body_length.toFixed(2)} m long · ${f.speed.toFixed(2)} m/s`;
    studio.audit = a;
  } catch (e) {
    showError(e.message);
  }
  const box = $('footfall');
  if (g.kind !== 'walking') {
    box.textContent = 'Walkers only.';
    return;
  }
  try {
    box.innerHTML = await (await post('/api/footfall', g)).text();
  } catch (e) {
    box.textContent = e.message;
  }
}

// ---------------------------------------------------------------- history and thumbnails

const history = [];
let picked = [];
const thumbTarget = new THREE.WebGLRenderTarget(128, 96);
const thumbCamera = new THREE.PerspectiveCamera(40, 128 / 96, 0.05, 100);

/** A thumbnail of `gltfScene`: rendered off screen, read back into a data URL. */
function thumbnail(gltfScene) {
  const s = new THREE.Scene();
  s.background = new THREE.Color(0x9fb8cc);
  s.add(new THREE.HemisphereLight(0xdfefff, 0x4a3f30, 1.6));
  const l = new THREE.DirectionalLight(0xffffff, 2);
  l.position.set(5, 10, 4);
  s.add(l);
  s.add(gltfScene);
  const box = new THREE.Box3().setFromObject(gltfScene);
  const size = box.getSize(new THREE.Vector3()).length() || 1;
  const c = box.getCenter(new THREE.Vector3());
  thumbCamera.position.set(c.x + size * 0.9, c.y + size * 0.5, c.z + size * 0.9);
  thumbCamera.lookAt(c);
  renderer.setRenderTarget(thumbTarget);
  renderer.render(s, thumbCamera);
  const px = new Uint8Array(128 * 96 * 4);
  renderer.readRenderTargetPixels(thumbTarget, 0, 0, 128, 96, px);
  renderer.setRenderTarget(null);
  const c2 = document.createElement('canvas');
  c2.width = 128;
  c2.height = 96;
  const ctx = c2.getContext('2d');
  const img = ctx.createImageData(128, 96);
  for (let y = 0; y < 96; y++) img.data.set(px.subarray((95 - y) * 512, (96 - y) * 512), y * 512);
  ctx.putImageData(img, 0, 0);
  return c2.toDataURL();
}

async function thumbFor(entry) {
  try {
    const buf = await (await post('/api/build', entry.genome)).arrayBuffer();
    const gltf = await parseGlb(buf);
    entry.el.style.backgroundImage = `url(${thumbnail(gltf.scene)})`;
  } catch (e) {
    entry.el.title = e.message;
  }
}

function addHistory(g, label) {
  const el = document.createElement('div');
  el.className = 'thumb';
  const span = document.createElement('span');
  span.textContent = label || (g.seed != null ? `${g.kind} ${g.seed}` : `${g.kind} (edited)`);
  el.append(span);
  const entry = { genome: structuredClone(g), el };
  history.push(entry);
  el.addEventListener('click', () => {
    picked = [...picked.filter((p) => p !== entry), entry].slice(-2);
    history.forEach((h) => h.el.classList.toggle('picked', picked.includes(h)));
    load(entry.genome, { history: false });
    history.forEach((h) => h.el.classList.toggle('current', h === entry));
  });
  $('history').append(el);
  history.forEach((h) => h.el.classList.toggle('current', h === entry));
  el.scrollIntoView({ inline: 'end' });
  thumbFor(entry);
  return entry;
}

function parents() {
  if (picked.length === 2) return [picked[0].genome, picked[1].genome];
  const n = history.length;
  if (n >= 2) return [history[n - 2].genome, history[n - 1].genome];
  return null;
}

async function breed() {
  const p = parents();
  if (!p) return showError('breed needs two creatures in the history: load another one first');
  const body = { a: p[0], b: p[1], count: Number($('count').value), seed: Number($('breed-seed').value) };
  const rate = Number($('rate').value);
  if (rate > 0) body.rate = rate;
  await children('/api/breed', body, 'child');
}

async function mutate() {
  const body = { genome, count: Number($('count').value), seed: Number($('breed-seed').value), rate: Number($('rate').value) };
  await children('/api/mutate', body, 'mutant');
}

async function children(path, body, name) {
  try {
    const { children } = await (await post(path, body)).json();
    clearError();
    studio.children = children;
    children.forEach((c, i) => addHistory(c, `${name} ${body.seed + i}`));
    $('breed-seed').value = body.seed + children.length;
  } catch (e) {
    showError(e.message);
  }
}

// ---------------------------------------------------------------- files

function download(name, bytes, type) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([bytes], { type }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

const baseName = () => (genome.seed != null ? `${genome.kind}_${genome.seed}` : `${genome.kind}_edited`);

$('download-glb').addEventListener('click', () => glbBuffer && download(`${baseName()}.glb`, glbBuffer, 'model/gltf-binary'));
$('download-json').addEventListener('click', () => genome && download(`${baseName()}.json`, JSON.stringify(genome, null, 2), 'application/json'));
$('upload').addEventListener('change', async (e) => {
  const file = e.target.files[0];
  e.target.value = '';
  if (!file) return;
  const text = await file.text();
  let g;
  try {
    g = JSON.parse(text);
  } catch (err) {
    // The server words the error as the CLI does.
    try {
      await post('/api/ranges', text);
    } catch (e2) {
      return showError(`${file.name}: ${e2.message}`);
    }
    return showError(`${file.name}: ${err.message}`);
  }
  if (!(await load(g, { label: file.name }))) showError(`${file.name}: ${$('error').textContent}`);
});

async function random(seed) {
  const q = seed == null ? '' : `&seed=${encodeURIComponent(seed)}`;
  try {
    const g = await (await api(`/api/random?kind=${$('kind').value}${q}`)).json();
    await load(g);
  } catch (e) {
    showError(e.message);
  }
}

$('new-random').addEventListener('click', () => random(null));
$('load-seed').addEventListener('click', () => random($('seed').value));
$('kind').addEventListener('change', () => random($('seed').value));
$('breed').addEventListener('click', breed);
$('mutate').addEventListener('click', mutate);

// ---------------------------------------------------------------- start

function frame() {
  if (!frozen) {
    orbit.update();
    renderer.render(scene, camera);
  }
  if (model && studio.frames > 0 && !studio.ready) studio.ready = true;
  requestAnimationFrame(frame);
}

// Hooks for the browser test.
Object.assign(studio, {
  freeze: (on) => (frozen = on),
  render: () => renderer.render(scene, camera),
  setModelVisible: (on) => model && (model.visible = on),
  rootBone: () => (bones[0] ? bones[0].getWorldPosition(new THREE.Vector3()).toArray() : null),
  meshSize: () => (model ? new THREE.Box3().setFromObject(model, true).getSize(new THREE.Vector3()).length() : 0),
  busy: () => building || queued !== null,
});

async function start() {
  resize();
  try {
    scene.add(terrainMesh(await (await api('/api/terrain')).json()));
  } catch (e) {
    showError(e.message);
  }
  connect();
  const seed = new URLSearchParams(location.search).get('seed') || '1';
  $('seed').value = seed;
  await random(seed);
  requestAnimationFrame(frame);
}

start();
