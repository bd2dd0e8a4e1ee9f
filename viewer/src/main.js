// The page: loads a dsg.json (?dsg=URL, drag and drop, or the Open button) and optionally a
// mesh (?mesh=URL or a dropped .ply), wires the controls (layers, lift, colouring, search) and
// the attribute panel, and shows every failure as a visible message. window.dsgxViewer is a
// small hook for tests and tooling (state, counts, screen positions of nodes by symbol).
import { DsgError, kLayers, labelOf, parseDsg, parseSymbol, searchNodes, symbolString } from './dsg_model.js';
import { stringifyLossless } from './lossless_json.js';
import { geometryFromDsgMesh, geometryFromPly } from './mesh_load.js';
import { SceneView } from './scene_view.js';

const $ = (id) => document.getElementById(id);
const state = { graph: null, view: null, status: 'empty', error: null };

function showError(message) {
  state.error = message;
  const box = $('error');
  box.textContent = message;
  box.hidden = false;
}

function clearError() {
  state.error = null;
  $('error').hidden = true;
}

function showStats(graph) {
  const counts = Object.fromEntries(kLayers.map((l) => [l.key, 0]));
  for (const n of graph.nodes.values()) counts[n.viewerLayer] += 1;
  const stats = $('stats');
  stats.dataset.nodes = String(graph.nodes.size);
  stats.dataset.edges = String(graph.edges.length);
  const per = kLayers.filter((l) => l.key !== 'mesh').map((l) => `${counts[l.key]} ${l.title}`).join(', ');
  stats.textContent = `${graph.nodes.size} nodes · ${graph.edges.length} edges (${per})`;
}

// One definition row of the attribute panel; `value` is text or a JSON-able value.
function row(list, key, value) {
  const dt = document.createElement('dt');
  dt.textContent = key;
  const dd = document.createElement('dd');
  dd.dataset.key = key;
  if (typeof value === 'string') dd.textContent = value;
  else {
    const pre = document.createElement('pre');
    pre.textContent = stringifyLossless(value, 0);
    dd.appendChild(pre);
  }
  list.append(dt, dd);
}

function showNode(node) {
  const panel = $('panel');
  panel.replaceChildren();
  if (!node) {
    panel.hidden = true;
    return;
  }
  panel.hidden = false;
  const title = document.createElement('h2');
  title.textContent = `${node.symbol} — ${labelOf(node)}`;
  const list = document.createElement('dl');
  row(list, 'symbol', node.symbol);
  row(list, 'id', node.id.toString());
  row(list, 'layer', `${node.viewerLayer} (layer ${node.layer}, partition ${node.partition})`);
  row(list, 'type', String(node.attributes.type ?? ''));
  if (typeof node.attributes.name === 'string') row(list, 'name', node.attributes.name);
  row(list, 'parent', node.parent === null ? '—' : symbolString(node.parent));
  row(list, 'children', node.children.length ? node.children.map(symbolString).join(' ') : '—');
  const metadata = node.attributes.metadata ?? {};
  for (const key of Object.keys(metadata).sort()) row(list, `metadata.${key}`, metadata[key]);
  for (const key of Object.keys(node.attributes).sort()) {
    if (key !== 'metadata' && key !== 'name' && key !== 'type') row(list, key, node.attributes[key]);
  }
  panel.append(title, list);
}

function select(node) {
  state.view.select(node);
  showNode(node);
}

function setGraph(graph) {
  state.graph = graph;
  state.view.setGraph(graph);
  showStats(graph);
  showNode(null);
  const embedded = geometryFromDsgMesh(graph.mesh);
  if (embedded) state.view.setMesh(embedded);
}

async function fetchOk(url) {
  let response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new DsgError(`could not be fetched (${e.message})`);
  }
  if (!response.ok) throw new DsgError(`HTTP ${response.status} ${response.statusText}`.trim());
  return response;
}

async function loadFromUrls(dsgUrl, meshUrl) {
  state.status = 'loading';
  try {
    const text = await (await fetchOk(dsgUrl)).text();
    setGraph(parseDsg(text));
  } catch (e) {
    state.status = 'error';
    showError(`${dsgUrl}: ${e.message}`);
    return;
  }
  if (meshUrl) {
    try {
      const buffer = await (await fetchOk(meshUrl)).arrayBuffer();
      state.view.setMesh(geometryFromPly(buffer));
    } catch (e) {
      showError(`${meshUrl}: ${e.message} (the scene graph is shown without its mesh)`);
    }
  }
  state.status = 'ready';
}

async function loadFiles(files) {
  const list = [...files];
  const dsg = list.find((f) => !f.name.toLowerCase().endsWith('.ply'));
  const ply = list.find((f) => f.name.toLowerCase().endsWith('.ply'));
  clearError();
  let current = null;
  try {
    if (dsg) setGraph(parseDsg(await (current = dsg).text()));
    if (ply) state.view.setMesh(geometryFromPly(await (current = ply).arrayBuffer()));
    state.status = 'ready';
  } catch (e) {
    state.status = 'error';
    showError(`${current.name}: ${e.message}`);
  }
}

function runSearch(query) {
  const out = $('results');
  out.replaceChildren();
  if (!state.graph || !query.trim()) return;
  const hits = searchNodes(state.graph, query);
  if (hits.length === 0) {
    out.textContent = 'no match';
    return;
  }
  for (const n of hits.slice(0, 50)) {
    const b = document.createElement('button');
    b.textContent = `${n.symbol} ${labelOf(n)}`;
    b.addEventListener('click', () => {
      select(n);
      state.view.focus(n);
    });
    out.appendChild(b);
  }
  if (hits.length === 1) {
    select(hits[0]);
    state.view.focus(hits[0]);
  }
}

function wireControls() {
  const layers = $('layers');
  for (const l of kLayers) {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.dataset.layer = l.key;
    box.addEventListener('change', () => state.view.setLayerVisible(l.key, box.checked));
    label.append(box, ` ${l.title}`);
    layers.appendChild(label);
  }
  const lift = $('lift');
  lift.addEventListener('input', () => {
    $('lift-value').textContent = `${Number(lift.value).toFixed(1)} m`;
    state.view.setLift(Number(lift.value));
  });
  $('color-mode').addEventListener('change', (e) => state.view.setColorMode(e.target.value));
  $('search').addEventListener('keydown', (e) => {
    if (e.key === 'Enter') runSearch(e.target.value);
  });
  $('open').addEventListener('change', (e) => loadFiles(e.target.files));

  // Click (not drag) on the canvas picks a node.
  const canvas = state.view.renderer.domElement;
  let down = null;
  canvas.addEventListener('pointerdown', (e) => (down = { x: e.clientX, y: e.clientY }));
  canvas.addEventListener('pointerup', (e) => {
    if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 5) select(state.view.pick(e.clientX, e.clientY));
    down = null;
  });

  document.addEventListener('keydown', (e) => {
    if (e.key === 'Escape') select(null);
  });
  document.addEventListener('dragover', (e) => e.preventDefault());
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    if (e.dataTransfer?.files?.length) loadFiles(e.dataTransfer.files);
  });
}

function nodeBySymbol(symbol) {
  const id = parseSymbol(symbol);
  const node = id === null ? undefined : state.graph?.nodes.get(id);
  if (!node) throw new Error(`no node ${symbol}`);
  return node;
}

function exposeHook() {
  window.dsgxViewer = {
    get status() { return state.status; },
    get error() { return state.error; },
    get nodeCount() { return state.graph ? state.graph.nodes.size : 0; },
    get edgeCount() { return state.graph ? state.graph.edges.length : 0; },
    get hasMesh() { return Boolean(state.view?.meshObject); },
    screenPositionOf: (symbol) => state.view.screenPositionOf(nodeBySymbol(symbol)),
    select: (symbol) => select(nodeBySymbol(symbol)),
    renderNow: () => state.view.renderNow(),
  };
}

function main() {
  window.addEventListener('error', (e) => showError(`viewer error: ${e.message}`));
  window.addEventListener('unhandledrejection', (e) => showError(`viewer error: ${e.reason?.message ?? e.reason}`));
  exposeHook();
  try {
    state.view = new SceneView($('view'));
  } catch (e) {
    state.status = 'error';
    showError(`cannot start WebGL: ${e.message}`);
    return;
  }
  wireControls();
  const params = new URLSearchParams(window.location.search);
  if (params.get('dsg')) loadFromUrls(params.get('dsg'), params.get('mesh'));
  else $('hint').hidden = false;
}

main();
