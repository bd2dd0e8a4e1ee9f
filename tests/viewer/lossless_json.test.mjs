// Unit tests (node --test) of the viewer's lossless JSON parser and node-symbol helpers.
// Oracles: JSON.parse on documents without unsafe integers, BigInt() of the literal text for
// those with them, and Spark-DSG's symbol layout (prefix character << 56 | index).
import assert from 'node:assert/strict';
import { randomBytes } from 'node:crypto';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { JsonSyntaxError, parseLossless, stringifyLossless } from '../../viewer/src/lossless_json.js';
import { DsgError, parseDsg, parseSymbol, roomOf, searchNodes, symbolString } from '../../viewer/src/dsg_model.js';

const here = dirname(fileURLToPath(import.meta.url));
const sharedExample = join(here, '../../../shared/formats/spark_dsg_1.1.3_example.json');

test('agrees with JSON.parse where JSON.parse is exact', () => {
  const docs = [
    '{}', '[]', ' [ ] ', 'null', 'true', 'false', '0', '-0', '12', '-12.5e-3', '1E+2', '3.0', '1e400',
    '"plain"', '"esc \\" \\\\ \\/ \\b \\f \\n \\r \\t"', '"\\u00e9\\u4e2d\\ud83d\\ude00"', '"é中😀"',
    '{"a": [1, 2, {"b": null}], "c": {"d": [[], {}]}, "e": ""}',
    '\n\t{\r\n "k" : [ true , false ] }\n',
    '{"__proto__": 1, "constructor": 2}',
    '[9007199254740991, -9007199254740991, 1.5e300, 123456789012345678901234567890.0]',
    '{"dup": 1, "dup": 2}',
  ];
  for (const text of docs) assert.deepEqual(parseLossless(text), JSON.parse(text), text);
  assert.ok(Object.is(parseLossless('-0'), -0));
  assert.equal(Object.getPrototypeOf(parseLossless('{"__proto__": {"x": 1}}')), Object.prototype);
  assert.deepEqual(Object.keys(parseLossless('{"__proto__": {"x": 1}}')), ['__proto__']);
});

test('integers beyond 2^53 stay exact as BigInt, safe ones stay numbers', () => {
  assert.equal(parseLossless('9007199254740991'), 9007199254740991);
  assert.equal(parseLossless('9007199254740992'), 9007199254740992n);
  assert.equal(parseLossless('-9007199254740993'), -9007199254740993n);
  assert.equal(parseLossless('18446744073709551615'), 18446744073709551615n);
  // A fraction or an exponent is a float by JSON's meaning: rounded like JSON.parse.
  assert.equal(parseLossless('9007199254740993.0'), 9007199254740992);
  assert.equal(parseLossless('9007199254740993e0'), 9007199254740992);
});

test('random 64-bit ids survive, JSON.parse would not keep them', () => {
  const ids = Array.from({ length: 500 }, () => randomBytes(8).readBigUInt64BE() | (1n << 62n));
  const text = JSON.stringify({ nodes: ids.map((id) => ({ id: `@${id}@` })) }).replace(/"@(\d+)@"/g, '$1');
  const parsed = parseLossless(text).nodes.map((n) => n.id);
  assert.deepEqual(parsed, ids);
  const rounded = JSON.parse(text).nodes.map((n) => BigInt(n.id));
  assert.ok(rounded.some((r, i) => r !== ids[i]), 'JSON.parse rounds at least one of them');
  assert.equal(parseLossless(stringifyLossless(parseLossless(text))).nodes.length, ids.length);
  assert.deepEqual(parseLossless(stringifyLossless({ id: ids[0], x: [1.5, 'a'] })), { id: ids[0], x: [1.5, 'a'] });
});

test('syntax errors name line and column', () => {
  const cases = [
    ['{"a": 1,\n "b": }', 2, 7],
    ['[1, 2', 1, 6],
    ['{"a" 1}', 1, 6],
    ['[1,]', 1, 4],
    ['"abc', 1, 1],
    ['{"a": tru}', 1, 7],
    ['[1] x', 1, 5],
    ['', 1, 1],
    ['"bad \\x"', 1, 6],
    ['"tab\there"', 1, 5],
  ];
  for (const [text, line, column] of cases) {
    assert.throws(() => parseLossless(text), (e) => {
      assert.ok(e instanceof JsonSyntaxError, `${text}: ${e}`);
      assert.equal(e.line, line, `${JSON.stringify(text)} line: ${e.message}`);
      assert.equal(e.column, column, `${JSON.stringify(text)} column: ${e.message}`);
      return true;
    });
    assert.throws(() => JSON.parse(text), SyntaxError, `JSON.parse agrees ${JSON.stringify(text)} is bad`);
  }
});

test('node symbols: prefix character in the top 8 bits', () => {
  const p123 = (BigInt('p'.charCodeAt(0)) << 56n) | 123n;
  assert.equal(symbolString(p123), 'p123');
  assert.equal(parseSymbol('p123'), p123);
  assert.equal(parseSymbol(' R0 '), 0x52n << 56n);
  assert.equal(parseSymbol(p123.toString()), p123);
  assert.equal(parseSymbol('chair'), null);
  assert.equal(symbolString(42n), '42');  // no printable prefix: the raw number
  assert.equal(symbolString((0x31n << 56n) | 5n), ((0x31n << 56n) | 5n).toString());  // prefix '1'
  for (let i = 0; i < 300; ++i) {
    const id = (BigInt(i % 256) << 56n) | (randomBytes(8).readBigUInt64BE() >> 8n);
    assert.equal(parseSymbol(symbolString(id)), id, symbolString(id));
  }
});

test('the Spark-DSG example keeps its 12 distinct node ids (JSON.parse: 5)', (t) => {
  if (!existsSync(sharedExample)) {
    t.skip(`${sharedExample} absent (no ../shared)`);
    return;
  }
  const text = readFileSync(sharedExample, 'utf8');
  assert.equal(new Set(JSON.parse(text).nodes.map((n) => n.id)).size, 5);
  const graph = parseDsg(text);
  assert.equal(graph.nodes.size, 12);
  const literal = [...text.matchAll(/"id": (\d+)/g)].map((m) => BigInt(m[1]));
  assert.deepEqual([...graph.nodes.keys()], literal);
  assert.deepEqual([...graph.nodes.values()].map((n) => n.symbol),
    ['O0', 'O1', 'a0', 'a1', 'a2', 'p0', 'p1', 'p2', 'p3', 'R0', 'R1', 'B0']);
  const layers = [...graph.nodes.values()].map((n) => n.viewerLayer);
  assert.deepEqual(layers, ['objects', 'objects', 'agents', 'agents', 'agents', 'places', 'places', 'places', 'places', 'rooms', 'rooms', 'building']);
  assert.equal(graph.edges.length, 14);
  const bed = searchNodes(graph, 'bed');
  assert.deepEqual(bed.map((n) => n.symbol), ['O1', 'R1']);  // "bed" and "bedroom"
  assert.equal(roomOf(graph, graph.nodes.get(parseSymbol('O1'))).symbol, 'R1');
  assert.equal(graph.nodes.get(parseSymbol('p3')).parent, parseSymbol('R1'));
});

test('scene-graph errors name the node or field', () => {
  const id = (c, i) => ((BigInt(c.charCodeAt(0)) << 56n) | BigInt(i)).toString();
  const doc = (nodes, edges = []) => `{"nodes": [${nodes.join(',')}], "edges": [${edges.join(',')}]}`;
  const place = (i, layer = 3) => `{"id": ${id('p', i)}, "layer": ${layer}, "partition": 0, "attributes": {"type": "PlaceNodeAttributes", "position": [0, 0, ${i}]}}`;
  assert.equal(parseDsg(doc([place(1), place(2)], [`{"source": ${id('p', 1)}, "target": ${id('p', 2)}}`])).nodes.size, 2);
  const fails = (text, pattern) => assert.throws(() => parseDsg(text), (e) => e instanceof DsgError && pattern.test(e.message), pattern.toString());
  fails('{"nodes": [', /^not JSON: .*line 1, column 12/);
  fails('[1, 2]', /not a scene graph/);
  fails('{"nodes": []}', /no 'edges'/);
  fails(doc([place(7, 9)]), /node p7: unknown layer 9/);
  fails(doc([place(1), place(1)]), /node p1: listed twice/);
  fails(doc([place(1)], [`{"source": ${id('p', 1)}, "target": ${id('p', 5)}}`]), /edge p1-p5: node p5 does not exist/);
  fails(doc([`{"id": ${id('p', 3)}, "layer": 3, "attributes": {"position": [0, 0]}}`]), /node p3: attributes.position/);
});
