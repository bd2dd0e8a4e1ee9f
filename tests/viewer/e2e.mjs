// End-to-end test of `dsgx serve` and the browser viewer in headless Chromium (Debian's
// /usr/bin/chromium driven by playwright-core; no network needed). For each served folder it
// checks what the page shows against the file itself: the node count, the attribute panel of
// a room clicked at its projected screen position, search, layer toggles, the error message
// for a corrupt file; and the CLI's exit code 2 for a bad folder. Screenshots go to --out.
//
// node e2e.mjs --dsgx BIN --fixture DIR --shared FILE --modules VIEWER_DIR --out DIR
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const kChromium = '/usr/bin/chromium';
const kRoomPrefix = 0x52n;  // 'R'

function parseArgs(argv) {
  const out = {};
  for (let i = 0; i < argv.length; i += 2) out[argv[i].replace(/^--/, '')] = argv[i + 1];
  for (const key of ['dsgx', 'fixture', 'shared', 'modules', 'out']) {
    if (!out[key]) throw new Error(`missing --${key}`);
  }
  return out;
}

const args = parseArgs(process.argv.slice(2));
mkdirSync(args.out, { recursive: true });
const { chromium } = createRequire(join(args.modules, 'package.json'))('playwright-core');
if (!existsSync(kChromium)) {
  console.error(`${kChromium} not found: install Debian's chromium (scripts/install-deps)`);
  process.exit(1);
}
const scratch = mkdtempSync(join(tmpdir(), 'dsgx-viewer-e2e-'));
const servers = [];
const t0 = Date.now();
const elapsed = () => `${((Date.now() - t0) / 1000).toFixed(1)} s`;

// Starts `dsgx serve DIR --port 0` and resolves with the URL it prints.
function serve(dir) {
  return new Promise((resolve, reject) => {
    const proc = spawn(args.dsgx, ['serve', dir, '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
    servers.push(proc);
    let stdout = '';
    let stderr = '';
    const timer = setTimeout(() => reject(new Error(`dsgx serve printed no URL: ${stdout} ${stderr}`)), 15000);
    proc.stderr.on('data', (d) => (stderr += d));
    proc.stdout.on('data', (d) => {
      stdout += d;
      const m = /http:\/\/\S+/.exec(stdout);
      if (m) {
        clearTimeout(timer);
        resolve({ url: m[0], proc });
      }
    });
    proc.on('exit', (code) => reject(new Error(`dsgx serve exited ${code}: ${stderr}`)));
  });
}

async function stop(server) {
  const exited = new Promise((resolve) => server.proc.on('exit', (code, signal) => resolve({ code, signal })));
  server.proc.kill('SIGTERM');
  const { code, signal } = await exited;
  assert.equal(code, 0, `dsgx serve stops cleanly on SIGTERM (code ${code}, signal ${signal})`);
}

const roomId = (index) => ((kRoomPrefix << 56n) | BigInt(index)).toString();

// The node whose id literal is `id` in the file's text, through JSON.parse of its own object
// (the attributes hold no large integers).
function nodeInText(text, id) {
  const at = text.indexOf(`"id": ${id}`);
  assert.ok(at >= 0, `node ${id} in the file`);
  const nodes = JSON.parse(text).nodes;
  const ids = [...text.matchAll(/"id": (\d+)/g)].map((m) => m[1]);
  return nodes[ids.indexOf(id)];
}

async function openPage(browser, url) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const problems = [];
  page.on('pageerror', (e) => problems.push(e.message));
  await page.goto(url);
  await page.waitForFunction(() => ['ready', 'error'].includes(window.dsgxViewer?.status), null, { timeout: 30000 });
  return { page, problems };
}

const panelValue = (page, key) => page.locator(`#panel dd[data-key="${key}"]`).innerText();

// Clicks node `symbol` where the page says it is drawn (after checking the canvas is there).
async function clickNode(page, symbol) {
  const p = await page.evaluate((s) => window.dsgxViewer.screenPositionOf(s), symbol);
  const onCanvas = await page.evaluate(({ x, y }) => document.elementFromPoint(x, y)?.tagName, p);
  assert.equal(onCanvas, 'CANVAS', `${symbol} at (${p.x}, ${p.y}) is on the canvas`);
  await page.mouse.click(p.x, p.y);
}

// The viewer against a served folder whose dsg.json is `text`.
async function checkFolder(browser, dir, name, { roomIndex, expectMesh }) {
  const text = readFileSync(join(dir, 'dsg.json'), 'utf8');
  const server = await serve(dir);
  assert.equal(server.url.includes('&mesh=mesh.ply'), expectMesh, `${name}: URL ${server.url}`);
  // The server hands out the folder's files as they are.
  const served = await (await fetch(new URL('dsg.json', server.url))).text();
  assert.equal(served, text, `${name}: served dsg.json`);
  assert.equal((await fetch(new URL('/%2e%2e/%2e%2e/etc/passwd', server.url))).ok, false, 'no path traversal');

  const { page, problems } = await openPage(browser, server.url);
  const status = await page.evaluate(() => ({ status: window.dsgxViewer.status, error: window.dsgxViewer.error }));
  assert.deepEqual(status, { status: 'ready', error: null }, `${name}: loaded without error`);
  const fileNodes = JSON.parse(text).nodes.length;
  assert.equal(await page.locator('#stats').getAttribute('data-nodes'), String(fileNodes), `${name}: node count`);
  assert.match(await page.locator('#stats').innerText(), new RegExp(`^${fileNodes} nodes`));
  assert.equal(await page.evaluate(() => window.dsgxViewer.hasMesh), true, `${name}: a mesh is drawn`);

  // Click the room: its panel shows the symbol, raw id and attributes from the file.
  const symbol = `R${roomIndex}`;
  const room = nodeInText(text, roomId(roomIndex));
  await clickNode(page, symbol);
  await page.locator('#panel').waitFor({ state: 'visible', timeout: 5000 });
  assert.equal(await panelValue(page, 'symbol'), symbol);
  assert.equal(await panelValue(page, 'id'), roomId(roomIndex));
  assert.equal(await panelValue(page, 'name'), room.attributes.name);
  assert.equal(await panelValue(page, 'type'), 'RoomNodeAttributes');
  for (const [key, value] of Object.entries(room.attributes.metadata)) {
    const shown = await panelValue(page, `metadata.${key}`);
    assert.deepEqual(typeof value === 'string' ? shown : JSON.parse(shown), value, `${name}: metadata.${key}`);
  }
  await page.screenshot({ path: join(args.out, `${name}-room.png`) });

  // Escape clears the selection; a hidden layer cannot be clicked; search by symbol selects.
  await page.keyboard.press('Escape');
  assert.equal(await page.locator('#panel').isHidden(), true);
  await page.locator('input[data-layer="rooms"]').uncheck();
  await clickNode(page, symbol);
  const after = (await page.locator('#panel').isVisible()) ? await panelValue(page, 'symbol') : null;
  assert.notEqual(after, symbol, `${name}: hidden rooms are not picked`);
  await page.locator('input[data-layer="rooms"]').check();
  await page.fill('#search', 'p2');
  await page.press('#search', 'Enter');
  assert.equal(await panelValue(page, 'symbol'), 'p2');
  await page.selectOption('#color-mode', 'utility');
  await page.selectOption('#color-mode', 'room');
  assert.deepEqual(problems, [], `${name}: no page errors`);
  await page.screenshot({ path: join(args.out, `${name}.png`) });
  await page.close();
  await stop(server);
  console.log(`ok ${name}: ${fileNodes} nodes shown, ${symbol} "${room.attributes.name}" panel checked (${elapsed()})`);
}

// A folder whose dsg.json is `text` (and no mesh): the page must show `pattern` as an error.
async function checkBadFile(browser, name, text, pattern, query = '') {
  const dir = join(scratch, name);
  mkdirSync(dir);
  writeFileSync(join(dir, 'dsg.json'), text);
  const server = await serve(dir);
  const { page } = await openPage(browser, server.url + query);
  const box = page.locator('#error');
  assert.equal(await box.isVisible(), true, `${name}: error shown`);
  assert.match(await box.innerText(), pattern, `${name}: error text`);
  await page.screenshot({ path: join(args.out, `${name}.png`) });
  await page.close();
  await stop(server);
  console.log(`ok ${name}: /${pattern.source}/ shown (${elapsed()})`);
}

function checkCli() {
  const missing = spawnSync(args.dsgx, ['serve', join(scratch, 'does-not-exist')], { encoding: 'utf8' });
  assert.equal(missing.status, 2, `missing folder: exit ${missing.status} ${missing.stderr}`);
  const empty = join(scratch, 'empty');
  mkdirSync(empty);
  const noDsg = spawnSync(args.dsgx, ['serve', empty], { encoding: 'utf8' });
  assert.equal(noDsg.status, 2, `folder without dsg.json: exit ${noDsg.status}`);
  assert.match(noDsg.stderr + noDsg.stdout, /dsg\.json/);
  console.log('ok cli: missing folder and missing dsg.json exit 2');
}

async function main() {
  checkCli();
  const browser = await chromium.launch({
    executablePath: kChromium,
    headless: true,
    args: ['--no-sandbox', '--headless=new', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--disable-background-networking', '--disable-component-update', '--disable-default-apps', '--disable-sync',
      '--disable-extensions', '--no-first-run', '--no-default-browser-check', '--disable-dev-shm-usage', '--mute-audio'],
  });
  try {
    await checkFolder(browser, args.fixture, 'fixture', { roomIndex: 1, expectMesh: true });
    if (existsSync(args.shared)) {
      const dir = join(scratch, 'spark_dsg_example');
      mkdirSync(dir);
      copyFileSync(args.shared, join(dir, 'dsg.json'));
      const text = readFileSync(args.shared, 'utf8');
      assert.equal(JSON.parse(text).nodes.length, 12);
      assert.equal(new Set(JSON.parse(text).nodes.map((n) => n.id)).size, 5, 'JSON.parse collapses the ids');
      await checkFolder(browser, dir, 'spark_dsg_example', { roomIndex: 1, expectMesh: false });
    } else {
      console.log(`skip spark_dsg_example: ${args.shared} absent (no ../shared)`);
    }
    const good = readFileSync(join(args.fixture, 'dsg.json'), 'utf8');
    await checkBadFile(browser, 'corrupt', good.slice(0, good.length / 2), /not JSON: .+ at line \d+, column \d+/);
    const nodesAt = good.indexOf('"nodes"');
    const badLayer = good.slice(0, nodesAt) + good.slice(nodesAt).replace('"layer": 3,', '"layer": 7,');
    await checkBadFile(browser, 'unknown_layer', badLayer, /node p\d+: unknown layer 7/);
    await checkBadFile(browser, 'missing_mesh', good, /nothere\.ply: HTTP 404/, '&mesh=nothere.ply');
  } finally {
    await browser.close();
    for (const p of servers) if (p.exitCode === null) p.kill('SIGKILL');
    rmSync(scratch, { recursive: true, force: true });
  }
}

await main();
