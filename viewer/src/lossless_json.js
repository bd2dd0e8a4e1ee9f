// A JSON parser that keeps 64-bit integers exact. Spark-DSG node ids put the symbol's prefix
// character in the top 8 bits (p123 = 0x70 << 56 | 123), so they exceed 2^53 and JSON.parse
// rounds them: distinct ids collapse. Here an integer literal outside the safe range becomes a
// BigInt; every other value is what JSON.parse would give. Errors name the line and column.

export class JsonSyntaxError extends Error {
  constructor(message, offset, line, column) {
    super(`${message} at line ${line}, column ${column}`);
    this.name = 'JsonSyntaxError';
    this.offset = offset;
    this.line = line;
    this.column = column;
  }
}

const kEscapes = { '"': '"', '\\': '\\', '/': '/', b: '\b', f: '\f', n: '\n', r: '\r', t: '\t' };
const kNumber = /-?(?:0|[1-9]\d*)(\.\d+)?([eE][+-]?\d+)?/y;

// Parses `text` (a string) into plain objects, arrays, strings, numbers, booleans, null and,
// for integers beyond Number.MAX_SAFE_INTEGER in magnitude, BigInt.
export function parseLossless(text) {
  let pos = 0;

  const fail = (message, at = pos) => {
    let line = 1;
    let lineStart = 0;
    for (let i = 0; i < at && i < text.length; ++i) {
      if (text.charCodeAt(i) === 10) {
        ++line;
        lineStart = i + 1;
      }
    }
    throw new JsonSyntaxError(message, at, line, at - lineStart + 1);
  };
  const describe = () => (pos >= text.length ? 'end of input' : `'${text[pos]}'`);

  const skipSpace = () => {
    for (;;) {
      const c = text.charCodeAt(pos);
      if (c === 32 || c === 10 || c === 13 || c === 9) ++pos;
      else return;
    }
  };

  const expectWord = (word, value) => {
    if (text.startsWith(word, pos)) {
      pos += word.length;
      return value;
    }
    return fail(`unexpected ${describe()}`);
  };

  const parseNumber = () => {
    kNumber.lastIndex = pos;
    const m = kNumber.exec(text);
    if (!m) fail(`unexpected ${describe()}`);
    const literal = m[0];
    pos += literal.length;
    const value = Number(literal);
    if (m[1] === undefined && m[2] === undefined && !Number.isSafeInteger(value)) {
      return BigInt(literal);
    }
    return value;
  };

  const parseString = () => {
    const start = pos;
    ++pos;  // opening quote
    let out = '';
    let chunk = pos;
    for (;;) {
      if (pos >= text.length) fail('unterminated string', start);
      const c = text.charCodeAt(pos);
      if (c === 34) {
        out += text.slice(chunk, pos);
        ++pos;
        return out;
      }
      if (c < 32) fail('control character in string');
      if (c !== 92) {
        ++pos;
        continue;
      }
      out += text.slice(chunk, pos);
      const e = text[pos + 1];
      if (e === 'u') {
        const hex = text.slice(pos + 2, pos + 6);
        if (!/^[0-9a-fA-F]{4}$/.test(hex)) fail('bad \\u escape');
        out += String.fromCharCode(parseInt(hex, 16));
        pos += 6;
      } else if (e !== undefined && e in kEscapes) {
        out += kEscapes[e];
        pos += 2;
      } else {
        fail('bad escape');
      }
      chunk = pos;
    }
  };

  const parseValue = () => {
    skipSpace();
    const c = text[pos];
    if (c === '{') return parseObject();
    if (c === '[') return parseArray();
    if (c === '"') return parseString();
    if (c === 't') return expectWord('true', true);
    if (c === 'f') return expectWord('false', false);
    if (c === 'n') return expectWord('null', null);
    return parseNumber();
  };

  const parseArray = () => {
    ++pos;
    const out = [];
    skipSpace();
    if (text[pos] === ']') {
      ++pos;
      return out;
    }
    for (;;) {
      out.push(parseValue());
      skipSpace();
      if (text[pos] === ',') ++pos;
      else if (text[pos] === ']') {
        ++pos;
        return out;
      } else fail(`expected ',' or ']' but found ${describe()}`);
    }
  };

  const parseObject = () => {
    ++pos;
    const out = {};
    skipSpace();
    if (text[pos] === '}') {
      ++pos;
      return out;
    }
    for (;;) {
      skipSpace();
      if (text[pos] !== '"') fail(`expected a key string but found ${describe()}`);
      const key = parseString();
      skipSpace();
      if (text[pos] !== ':') fail(`expected ':' but found ${describe()}`);
      ++pos;
      // defineProperty: a key "__proto__" must stay a plain own property.
      Object.defineProperty(out, key, { value: parseValue(), enumerable: true, writable: true, configurable: true });
      skipSpace();
      if (text[pos] === ',') ++pos;
      else if (text[pos] === '}') {
        ++pos;
        return out;
      } else fail(`expected ',' or '}' but found ${describe()}`);
    }
  };

  if (typeof text !== 'string') throw new TypeError('parseLossless expects a string');
  const value = parseValue();
  skipSpace();
  if (pos < text.length) fail(`unexpected ${describe()} after the JSON value`);
  return value;
}

// JSON text of a value that may hold BigInts (written as bare integers), indented by `indent`.
export function stringifyLossless(value, indent = 1) {
  return JSON.stringify(value, (_, v) => (typeof v === 'bigint' ? `\u0000${v}\u0000` : v), indent)
    .replace(/"\\u0000(-?\d+)\\u0000"/g, '$1');
}
