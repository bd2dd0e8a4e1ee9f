// Node colours for the three colouring modes: by class, by room, by utility.
import { Color } from 'three';
import { roomOf, utilityOf } from './dsg_model.js';

const kLayerColors = {
  objects: 0x4f9dde,
  agents: 0xf28c28,
  places: 0x8d99ae,
  rooms: 0xd1495b,
  building: 0x2e4057,
};
const kNoValue = new Color(0x999999);

// A well-spread colour for index i (golden-ratio hue steps).
export function paletteColor(i) {
  const hue = (i * 0.618033988749895) % 1;
  return new Color().setHSL(hue, 0.65, 0.5);
}

// Stable small integer from a string (for class names without a numeric label).
function hashIndex(text) {
  let h = 0;
  for (let i = 0; i < text.length; ++i) h = (h * 31 + text.charCodeAt(i)) >>> 0;
  return h % 97;
}

// Viridis-like ramp for t in [0, 1] (dark blue -> green -> yellow).
export function rampColor(t) {
  const stops = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.546], [0.128, 0.567, 0.551], [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];
  const x = Math.min(1, Math.max(0, t)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(x));
  const f = x - i;
  const [a, b] = [stops[i], stops[i + 1]];
  return new Color(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]));
}

function classColor(node) {
  const a = node.attributes;
  if (node.viewerLayer === 'objects') {
    const label = a.semantic_label;
    if (typeof label === 'number' && label !== 4294967295) return paletteColor(label);
    return paletteColor(hashIndex(String(a.name ?? '')));
  }
  if (node.viewerLayer === 'rooms' && typeof a.name === 'string' && a.name) return paletteColor(hashIndex(a.name));
  return new Color(kLayerColors[node.viewerLayer]);
}

// colorFor(graph, mode) returns node -> Color for mode 'class' | 'room' | 'utility'.
export function makeColorizer(graph, mode) {
  if (mode === 'room') {
    const rooms = [...graph.nodes.values()].filter((n) => n.viewerLayer === 'rooms').sort((a, b) => (a.id < b.id ? -1 : 1));
    const index = new Map(rooms.map((r, i) => [r.id, i]));
    return (node) => {
      const room = roomOf(graph, node);
      return room ? paletteColor(index.get(room.id)) : kNoValue.clone();
    };
  }
  if (mode === 'utility') {
    // log(1 + u) over the largest utility: room/building utilities sum those below them.
    let max = 0;
    for (const n of graph.nodes.values()) max = Math.max(max, Math.log1p(Math.max(0, utilityOf(n) ?? 0)));
    return (node) => {
      const u = utilityOf(node);
      if (u === null) return kNoValue.clone();
      return rampColor(max > 0 ? Math.log1p(Math.max(0, u)) / max : 0);
    };
  }
  return classColor;
}
