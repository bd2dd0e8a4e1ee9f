// The scene graph as the viewer sees it: Spark-DSG JSON (dsg/README.md) parsed losslessly and
// checked, with dsgx's layout (dsg/include/dsgx/dsg/dsgx_layout.h): layer 2 holds objects 'O'
// and agents 'a', 3 places 'p', 4 rooms 'R', 5 the building 'B'. Every node id is a BigInt.
import { parseLossless } from './lossless_json.js';

export class DsgError extends Error {
  constructor(message) {
    super(message);
    this.name = 'DsgError';
  }
}

const kIndexMask = (1n << 56n) - 1n;

// "p123" for the 64-bit symbol id 0x70 << 56 | 123 (prefix character in the top 8 bits); the
// decimal number when the prefix is not a printable non-digit character (a digit would read
// as part of the index).
export function symbolString(id) {
  const big = BigInt(id);
  const prefix = Number(big >> 56n);
  const index = big & kIndexMask;
  const printable = prefix >= 33 && prefix < 127 && !(prefix >= 48 && prefix <= 57);
  if (printable) return `${String.fromCharCode(prefix)}${index}`;
  return big.toString();
}

// The id of "p123" (or of a decimal id string); null when `text` is neither.
export function parseSymbol(text) {
  const s = String(text).trim();
  if (/^\d+$/.test(s)) return BigInt(s);
  const m = /^([!-/:-~])(\d+)$/.exec(s);
  if (!m) return null;
  const index = BigInt(m[2]);
  if (index > kIndexMask) return null;
  return (BigInt(m[1].charCodeAt(0)) << 56n) | index;
}

// The viewer's layers, bottom to top, with the Spark-DSG layer id and dsgx's prefix.
export const kLayers = [
  { key: 'mesh', title: 'mesh', level: 0 },
  { key: 'objects', title: 'objects', level: 1, layer: 2, prefix: 'O' },
  { key: 'agents', title: 'agents', level: 1, layer: 2, prefix: 'a' },
  { key: 'places', title: 'places', level: 2, layer: 3, prefix: 'p' },
  { key: 'rooms', title: 'rooms', level: 3, layer: 4, prefix: 'R' },
  { key: 'building', title: 'building', level: 4, layer: 5, prefix: 'B' },
];

const kLayerOfId = new Map([[2, 'objects'], [3, 'places'], [4, 'rooms'], [5, 'building']]);

// Which viewer layer a node of Spark-DSG layer `layer` and id `id` belongs to; layer 2 is split
// by attribute type (agents are AgentNodeAttributes), then by prefix.
function viewerLayer(layer, id, type) {
  if (layer === 2) {
    if (type === 'AgentNodeAttributes') return 'agents';
    if (type === 'ObjectNodeAttributes') return 'objects';
    return symbolString(id).startsWith('a') ? 'agents' : 'objects';
  }
  return kLayerOfId.get(layer) ?? null;
}

const asId = (v, what) => {
  if (typeof v === 'bigint') return v;
  if (typeof v === 'number' && Number.isInteger(v) && v >= 0) return BigInt(v);
  throw new DsgError(`${what}: expected an integer node id, got ${JSON.stringify(v)}`);
};

const asPosition = (v, what) => {
  if (!Array.isArray(v) || v.length !== 3 || !v.every((x) => typeof x === 'number')) {
    throw new DsgError(`${what}: expected a position [x, y, z]`);
  }
  return v;
};

// Parses dsg.json text into { nodes: Map<bigint, Node>, edges: [{source, target, info}], mesh,
// metadata, header }. Node = { id, symbol, layer (Spark-DSG id), partition, viewerLayer,
// attributes, position, parent (bigint|null), children: [] }. Throws DsgError naming the node
// or field for anything the viewer cannot show.
export function parseDsg(text) {
  let doc;
  try {
    doc = parseLossless(text);
  } catch (e) {
    throw new DsgError(`not JSON: ${e.message}`);
  }
  if (doc === null || typeof doc !== 'object' || Array.isArray(doc)) {
    throw new DsgError('not a scene graph: the top level is not a JSON object');
  }
  if (!Array.isArray(doc.nodes)) throw new DsgError("not a scene graph: no 'nodes' list");
  if (!Array.isArray(doc.edges)) throw new DsgError("not a scene graph: no 'edges' list");

  const nodes = new Map();
  doc.nodes.forEach((n, i) => {
    const id = asId(n?.id, `nodes[${i}].id`);
    const symbol = symbolString(id);
    const attributes = n.attributes ?? {};
    const layer = viewerLayer(n.layer, id, attributes.type);
    if (layer === null) throw new DsgError(`node ${symbol}: unknown layer ${JSON.stringify(n.layer)}`);
    if (nodes.has(id)) throw new DsgError(`node ${symbol}: listed twice`);
    nodes.set(id, {
      id,
      symbol,
      layer: n.layer,
      partition: n.partition ?? 0,
      viewerLayer: layer,
      attributes,
      position: asPosition(attributes.position, `node ${symbol}: attributes.position`),
      parent: null,
      children: [],
    });
  });

  const edges = doc.edges.map((e, i) => {
    const source = asId(e?.source, `edges[${i}].source`);
    const target = asId(e?.target, `edges[${i}].target`);
    const a = nodes.get(source);
    const b = nodes.get(target);
    if (!a || !b) {
      const missing = symbolString(a ? target : source);
      throw new DsgError(`edge ${symbolString(source)}-${symbolString(target)}: node ${missing} does not exist`);
    }
    // The node of the higher layer is the parent (dsgx allows one per node).
    if (a.layer !== b.layer) {
      const [parent, child] = a.layer > b.layer ? [a, b] : [b, a];
      child.parent = parent.id;
      parent.children.push(child.id);
    }
    return { source, target, info: e.info ?? {} };
  });

  return { nodes, edges, mesh: doc.mesh ?? null, metadata: doc.metadata ?? {}, header: doc.SPARK_DSG_header ?? null };
}

// The room a node belongs to: itself, or the first room among its ancestors; null if none.
export function roomOf(graph, node) {
  for (let n = node; n; n = n.parent === null ? null : graph.nodes.get(n.parent)) {
    if (n.viewerLayer === 'rooms') return n;
  }
  return null;
}

// A human label for a node: its name when it has one, else its symbol.
export function labelOf(node) {
  const name = node.attributes.name;
  return typeof name === 'string' && name.length > 0 ? name : node.symbol;
}

// Nodes matching a search: an exact symbol/id ("p123", decimal) first, else every node whose
// name contains `query` (case-insensitive), in id order.
export function searchNodes(graph, query) {
  const q = String(query).trim();
  if (!q) return [];
  const id = parseSymbol(q);
  if (id !== null && graph.nodes.has(id)) return [graph.nodes.get(id)];
  const lower = q.toLowerCase();
  return [...graph.nodes.values()]
    .filter((n) => typeof n.attributes.name === 'string' && n.attributes.name.toLowerCase().includes(lower))
    .sort((a, b) => (a.id < b.id ? -1 : a.id > b.id ? 1 : 0));
}

// The node's utility from dsgx's planner (metadata.utility), or null.
export function utilityOf(node) {
  const u = node.attributes.metadata?.utility;
  return typeof u === 'number' && Number.isFinite(u) ? u : null;
}
