#!/usr/bin/env node
// The page of `aiw serve`, end to end in a real browser: starts `aiw serve` on an ephemeral loopback
// port with a temporary store, drives Debian's chromium headless (playwright-core, software WebGL),
// uploads a bundled model, waits for the bind, reads back through the page's three.js scene that the
// mesh is skinned with the new weights, switches the colouring, picks a joint on the mesh, plays an
// animation, puts on a test pose, downloads the bound file and compares its bytes with `aiw bind`,
// reloads the job's address, uploads a broken file and checks the error, and looks at a narrow window.
//
// Usage: page_test.js --aiw PATH/aiw --model FILE.glb [--resolution 48] [--screenshots DIR]
// Prints one line per check and "N passed, M failed"; exits 1 when a check failed.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn } = require('child_process');
const { startServer, launchBrowser, readGlbJson } = require('./harness');

const ROOT = path.resolve(__dirname, '..', '..');

const arg = (name, def) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : def; };
const AIW = arg('--aiw');
const MODEL = arg('--model');
const RESOLUTION = Number(arg('--resolution', '48'));
const SHOTS = arg('--screenshots', process.env.AIW_PAGE_SCREENSHOTS || '');
if (!AIW || !MODEL) { console.error('usage: page_test.js --aiw PATH/aiw --model FILE.glb [--resolution N] [--screenshots DIR]'); process.exit(2); }

// `aiw bind ARGS --quiet` in the background: resolves when it has written its output, rejects with its stderr.
function aiwBind(args) {
  return new Promise((resolve, reject) => {
    const p = spawn(AIW, ['bind', ...args, '--quiet'], { stdio: ['ignore', 'ignore', 'pipe'] });
    let err = '';
    p.stderr.on('data', (d) => { err += d; });
    p.on('exit', (code) => (code === 0 ? resolve() : reject(new Error(`aiw bind ${args.join(' ')} failed (${code}): ${err}`))));
  });
}

let passed = 0, failed = 0;
const T0 = Date.now();
function check(name, ok, detail = '') {
  if (ok) ++passed; else ++failed;
  console.log(`${ok ? 'ok  ' : 'FAIL'} [${((Date.now() - T0) / 1000).toFixed(1).padStart(5)} s] ${name}${detail ? ` (${detail})` : ''}`);
  return ok;
}

const state = (page) => page.evaluate(() => window.aiwPage.state());
async function waitFor(page, what, pred, timeoutMs = 60000) {
  const t0 = Date.now();
  for (;;) {
    const s = await state(page);
    if (pred(s)) return s;
    if (Date.now() - t0 > timeoutMs) throw new Error(`timed out waiting for ${what}: ${JSON.stringify({ job: s.job, error: s.error, loading: s.loading })}`);
    await new Promise((r) => setTimeout(r, 150));
  }
}
// A fresh load of the upload page (a new document, not just a hash change).
let loads = 0;
async function fresh(page, base) {
  await page.goto(`${base}/?load=${++loads}#/`);
  await page.waitForFunction(() => window.aiwPage);
}
const loaded = (s) => s.view && s.view.loaded && !s.loading;

async function uploadAndBind(page, base) {
  await page.goto(`${base}/`);
  await page.waitForFunction(() => window.aiwPage);
  await page.fill('#opt-resolution', String(RESOLUTION));
  await page.setInputFiles('#model-file', MODEL);
  await page.click('#start');
  const s = await waitFor(page, 'the bind to finish and load', (x) => loaded(x) || (x.error && x.jobId), 90000);
  check('bind finished and its result loaded', loaded(s), s.error ? s.error.message : '');
  return s;
}

function checkWeights(s, skinJoints) {
  const meshes = s.view.meshes;
  check('the scene has skinned meshes', meshes.length > 0 && meshes.every((m) => m.skinned), `${meshes.length} meshes`);
  for (const m of meshes) {
    const w = m.weights;
    check(`${m.name}: every vertex weighted to 1`, w && w.weighted === m.vertices && w.unweighted === 0,
      w ? `${w.weighted}/${m.vertices}, sums ${w.minSum.toFixed(6)}..${w.maxSum.toFixed(6)}` : 'no weights');
    check(`${m.name}: three.js skins with the file's weights`, m.sceneDifference !== null && m.sceneDifference < 1e-6, `max diff ${m.sceneDifference}`);
    check(`${m.name}: at most ${4} influences`, w && w.maxInfluences >= 1 && w.maxInfluences <= 4, `${w && w.maxInfluences}`);
    check(`${m.name}: skeleton of ${skinJoints} joints`, m.skeletonJoints === skinJoints, `${m.skeletonJoints}`);
    check(`${m.name}: several joints carry weight`, w && w.jointsUsed.length >= 2 && w.jointsUsed.length <= skinJoints, `${w && w.jointsUsed.length}`);
  }
  check('joint list has every skin joint', s.view.joints.length === skinJoints, `${s.view.joints.length}`);
}

async function checkViews(page, s) {
  check('two views: new and original weights', s.view.views.length === 2, s.view.views.join(', '));
  const c = s.view.compare;
  check('aiw compare figures shown', c && Number.isFinite(c.deformation_rms) && c.deformation_rms > 0 && c.dominant_agreement > 0.3,
    c ? `rms ${c.deformation_rms}, agreement ${c.dominant_agreement}` : 'none');
  const shown = await page.$eval('#compare-table', (t) => !t.hidden && t.textContent);
  check('compare table visible', !!shown && shown.includes('deformation RMS'));
}

async function checkRendering(page) {
  const cov = await page.evaluate(() => window.aiwPage.coverage());
  check('WebGL draws the character (read-back pixels)', cov.covered > 0.03, `${(100 * cov.covered).toFixed(1)}% of ${cov.width}x${cov.height}`);
  const shot = await page.locator('#viewer').screenshot();
  const nonBlank = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = Object.assign(document.createElement('canvas'), { width: img.width, height: img.height });
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 16) colours.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3));
    return colours.size;
  }, shot.toString('base64'));
  check('screenshot of the view is not blank', nonBlank > 20, `${nonBlank} distinct colours`);
  return cov;
}

async function pixelDigest(page) {
  return page.evaluate(() => {
    const c = document.getElementById('canvas');
    const g = document.createElement('canvas');
    g.width = 64; g.height = 64;
    const x = g.getContext('2d');
    x.drawImage(c, 0, 0, 64, 64);
    return Array.from(x.getImageData(0, 0, 64, 64).data).reduce((a, v, i) => (a + v * (i % 251 + 1)) % 1000000007, 0);
  });
}

async function checkColouring(page) {
  const before = await pixelDigest(page);
  await page.selectOption('#colour-mode', 'heat');
  const joint = await page.$eval('#joint-select', (s) => s.options[Math.min(3, s.options.length - 1)].value);
  await page.selectOption('#joint-select', joint);
  await page.waitForTimeout(200);
  const s = await state(page);
  check('colouring switched to one joint\'s heat map', s.view.colour.mode === 'heat' && !!s.view.colour.joint, JSON.stringify(s.view.colour));
  check('the picture changed with the colouring', (await pixelDigest(page)) !== before);
  // a click on the middle of the first view picks the joint under it
  const box = await page.locator('#canvas').boundingBox();
  const narrow = box.width < 720;
  await page.mouse.click(box.x + (narrow ? box.width / 2 : box.width / 4), box.y + (narrow ? box.height / 4 : box.height / 2));
  await page.waitForTimeout(200);
  const p = await state(page);
  check('clicking the mesh picks a joint', p.view.colour.mode === 'heat' && !!p.view.colour.joint, p.view.colour.joint || 'none');
  await page.selectOption('#colour-mode', 'dominant');
}

async function checkPosesAndAnimation(page) {
  let s = await state(page);
  const rest = JSON.stringify(s.view.bones);
  const clip = s.view.poses.find((p) => p.startsWith('clip:'));
  check('the file\'s animation is offered', !!clip, s.view.poses.join(', '));
  if (clip) {
    await page.selectOption('#pose-select', clip);
    await page.click('#play');
    await page.waitForTimeout(1200);
    s = await state(page);
    check('animation plays', s.view.animation.playing && s.view.animation.time > 0, `t = ${s.view.animation.time.toFixed(2)} of ${s.view.animation.duration.toFixed(2)}`);
    check('animation moves the skeleton', JSON.stringify(s.view.bones) !== rest);
    const f0 = s.view.frames;
    await page.waitForTimeout(500);
    check('frames are drawn while it plays', (await state(page)).view.frames > f0);
    await page.click('#play');
  }
  for (const pose of ['arm-raise', 'bend']) {
    if (!s.view.poses.includes(pose)) { check(`test pose ${pose} offered`, false, s.view.poses.join(', ')); continue; }
    await page.selectOption('#pose-select', pose);
    const p = await state(page);
    check(`test pose ${pose} moves joints`, JSON.stringify(p.view.bones) !== rest, JSON.stringify(p.view.limbs));
    if (SHOTS && pose === 'arm-raise') {
      // the heat map of the joint the arm turns at, arms raised
      const arm = p.view.limbs.find((l) => l.kind === 'arm');
      await page.selectOption('#colour-mode', 'heat');
      if (arm) await page.selectOption('#joint-select', { label: arm.pivot });
      await page.waitForTimeout(300);
      await page.locator('#step-view').screenshot({ path: path.join(SHOTS, 'page-heat-arm-raise.png') });
      await page.selectOption('#colour-mode', 'dominant');
    }
  }
  await page.selectOption('#pose-select', 'rest');
}

async function checkDownload(page, work, cliGlb, base, id) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#dl-result')]);
  const file = path.join(work, 'downloaded.glb');
  await dl.saveAs(file);
  const a = fs.readFileSync(file), b = fs.readFileSync(cliGlb);
  check('downloaded .glb is byte-identical to `aiw bind`', a.equals(b), `${a.length} vs ${b.length} bytes, name ${dl.suggestedFilename()}`);
  const [rep] = await Promise.all([page.waitForEvent('download'), page.click('#dl-report')]);
  const repFile = path.join(work, 'report.json');
  await rep.saveAs(repFile);
  let report = null;
  try { report = JSON.parse(fs.readFileSync(repFile, 'utf8')); } catch (_) { /* checked below */ }
  const served = Buffer.from(await (await fetch(`${base}/v1/binds/${id}/report`)).arrayBuffer());
  check('report downloads as the server\'s report JSON', report && report.aiw_report === 1 && Array.isArray(report.stages) &&
    fs.readFileSync(repFile).equals(served), rep.suggestedFilename());
}

async function checkReload(page, id) {
  await page.reload();
  await page.waitForFunction(() => window.aiwPage);
  const s = await waitFor(page, 'the reloaded job', loaded, 30000);
  check('the job\'s address works on reload', s.jobId === id && s.route === `#/binds/${id}` && s.view.meshes.length > 0, s.route);
}

async function checkBadUploads(page, base, work) {
  const garbage = path.join(work, 'not-a-model.glb');
  fs.writeFileSync(garbage, 'this is not a glTF file\n'.repeat(20));
  await fresh(page, base);
  await page.setInputFiles('#model-file', garbage);
  await page.click('#start');
  let s = await waitFor(page, 'the error of a garbage upload', (x) => x.error || (x.job && x.job.status === 'failed'), 30000);
  const shown = await page.evaluate(() => {
    const f = document.getElementById('form-error'), b = document.getElementById('job-error');
    return (!f.hidden && f.textContent) || (!b.hidden && b.textContent) || '';
  });
  check('a garbage upload shows the error', !!s.error && s.error.message.length > 0 && shown.includes(s.error.message),
    s.error ? `${s.error.status} ${s.error.code}: ${s.error.message}` : 'no error');
  check('the error says what to do', !!s.error && s.error.todo.length > 0 && shown.includes(s.error.todo), s.error ? s.error.todo : '');
  // a truncated .glb: accepted or refused, the page shows the CLI's message
  const truncated = path.join(work, 'truncated.glb');
  fs.writeFileSync(truncated, fs.readFileSync(MODEL).subarray(0, 2000));
  await fresh(page, base);
  await page.setInputFiles('#model-file', truncated);
  await page.click('#start');
  s = await waitFor(page, 'the error of a truncated upload', (x) => x.error, 30000);
  const visible = await page.evaluate(() => [...document.querySelectorAll('#form-error, #job-error')].some((e) => !e.hidden));
  check('a truncated .glb shows the CLI\'s error', visible && s.error.message.length > 0, `${s.error.status ?? 'job'} ${s.error.code}: ${s.error.message}`);
}

// AIW: the bundled shoulder with its manifest and every OBJ under its folder (the page sends the ones the
// manifest names, under its paths); the result equals `aiw bind --anatomy`. Then anatomy "auto": the
// server fits the template into the humanoid model and binds (its answer is shown either way).
const SHOULDER = path.join(ROOT, 'examples', 'shoulder');
async function checkAnatomy(page, base, work, cliDone) {
  const dir = SHOULDER;
  const objs = [];
  (function list(d) { for (const e of fs.readdirSync(d, { withFileTypes: true })) { const p = path.join(d, e.name); if (e.isDirectory()) list(p); else if (p.endsWith('.obj')) objs.push(p); } })(dir);
  const cliGlb = path.join(work, 'shoulder-cli.glb');
  await fresh(page, base);
  await page.fill('#opt-resolution', String(RESOLUTION));
  await page.setInputFiles('#model-file', path.join(dir, 'shoulder.glb'));
  await page.check('input[name="anatomy"][value="manifest"]');
  await page.setInputFiles('#anatomy-manifest', path.join(dir, 'shoulder.anatomy.json'));
  await page.setInputFiles('#anatomy-meshes', objs);
  await page.click('#start');
  const s = await waitFor(page, 'the anatomy bind', (x) => (loaded(x) && x.job && x.job.anatomy) || x.error, 90000);
  check('anatomy manifest upload binds (AIW)', loaded(s) && s.job.anatomy === true, s.error ? s.error.message : `${objs.length} OBJ files picked`);
  if (loaded(s)) {
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#dl-result')]);
    const file = path.join(work, 'shoulder-page.glb');
    await dl.saveAs(file);
    await cliDone;
    check('AIW result is byte-identical to `aiw bind --anatomy`', fs.readFileSync(file).equals(fs.readFileSync(cliGlb)));
  }
  await fresh(page, base);
  await page.setInputFiles('#model-file', MODEL);
  await page.fill('#opt-resolution', String(RESOLUTION));
  await page.check('input[name="anatomy"][value="auto"]');
  await page.click('#start');
  const a = await waitFor(page, 'the answer to anatomy auto', (x) => x.error || loaded(x), 90000);
  const shown = await page.evaluate(() => [...document.querySelectorAll('#form-error, #job-error')].filter((e) => !e.hidden).map((e) => e.textContent).join(' '));
  check('anatomy auto: the server\'s answer is shown', loaded(a) || (a.error && shown.includes(a.error.message)),
    a.error ? `${a.error.status ?? 'job'} ${a.error.code}: ${a.error.message}` : 'bound');
  check('anatomy auto binds a humanoid with the template fitted by the server',
    loaded(a) && a.job && a.job.options && a.job.options.anatomy === 'auto', a.error ? a.error.message : 'bound');
}

// A server with bearer tokens (as off loopback): the page asks for the token once, keeps it for the tab,
// and then works as on loopback.
async function checkToken(browser, work) {
  const tokenFile = path.join(work, 'tokens');
  fs.writeFileSync(tokenFile, 'page-test-token-0123456789abcdef\n');
  const server = await startServer(AIW, path.join(work, 'store-token'), ['--token-file', tokenFile]);
  const ctx = await browser.newContext({ viewport: { width: 1200, height: 800 } });
  try {
    const page = await ctx.newPage();
    await page.goto(`${server.base}/`);
    await page.waitForSelector('#token-dialog[open]', { timeout: 15000 });
    check('token server: the page asks for the token', true);
    await page.fill('#token-input', 'page-test-token-0123456789abcdef');
    await page.click('#token-form button[type="submit"]');
    await page.fill('#opt-resolution', '16');
    await page.setInputFiles('#model-file', MODEL);
    await page.click('details.more summary');  // More options
    await page.selectOption('#opt-weights', 'eq2');
    await page.fill('#opt-chain-handover', '0.5');
    await page.uncheck('#opt-visibility');
    await page.click('#start');
    let s = await waitFor(page, 'the bind on the token server', (x) => loaded(x) || x.error, 60000);
    check('token server: with the token the bind runs and shows', loaded(s), s.error ? s.error.message : '');
    check('the weights choice (More options) reaches the job: eq2', loaded(s) && s.job.options.weights === 'eq2',
      loaded(s) ? JSON.stringify(s.job.options) : '');
    check('the heat options (More options) reach the job: chain-handover 0.5, visibility off',
      loaded(s) && s.job.options['chain-handover'] === 0.5 && s.job.options.visibility === false,
      loaded(s) ? JSON.stringify(s.job.options) : '');
    await page.reload();
    await page.waitForFunction(() => window.aiwPage);
    s = await waitFor(page, 'the job after a reload', (x) => loaded(x) || x.error, 30000);
    const asked = await page.$('#token-dialog[open]');
    check('token server: kept for the tab (no second ask after a reload)', loaded(s) && !asked);
  } finally {
    await ctx.close();
    await server.stop();
  }
}

async function checkNarrow(browser, url) {
  const ctx = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 1, hasTouch: true, isMobile: true });
  const page = await ctx.newPage();
  await page.goto(url);
  await page.waitForFunction(() => window.aiwPage);
  const s = await waitFor(page, 'the job on a narrow window', loaded, 30000);
  const steps = [...s.layout].sort((a, b) => a.y - b.y);
  check('narrow window: no sideways scrolling', !s.overflowX);
  check('narrow window: every step full width, one under the other',
    steps.length >= 3 && steps.every((r, i) => r.w > 330 && r.x >= 0 && r.x + r.w <= s.viewport.width && (i === 0 || r.y >= steps[i - 1].y + steps[i - 1].h - 1)),
    steps.map((r) => `${r.id} ${Math.round(r.w)}x${Math.round(r.h)}@${Math.round(r.y)}`).join(', '));
  const order = steps.map((r) => r.id);
  check('narrow window: the job and its weights come first', order[0] === 'step-job' && order[1] === 'step-view', order.join(' > '));
  const cov = await page.evaluate(() => window.aiwPage.coverage());
  check('narrow window: WebGL draws', cov.covered > 0.03, `${(100 * cov.covered).toFixed(1)}%`);
  if (SHOTS) {
    await page.evaluate(() => document.getElementById('step-view').scrollIntoView());
    await page.waitForTimeout(300);
    await page.screenshot({ path: path.join(SHOTS, 'page-narrow.png') });
  }
  await ctx.close();
}

async function main() {
  const t0 = Date.now();
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'aiw-page-'));
  const server = await startServer(AIW, path.join(work, 'store'));
  let browser = null;
  try {
    // the CLI's binds of the same inputs, while the browser starts
    const cliGlb = path.join(work, 'cli.glb');
    const cliDone = aiwBind([MODEL, '-o', cliGlb, '--resolution', String(RESOLUTION)]).then(() =>
      aiwBind([path.join(SHOULDER, 'shoulder.glb'), '--anatomy', path.join(SHOULDER, 'shoulder.anatomy.json'),
        '-o', path.join(work, 'shoulder-cli.glb'), '--resolution', String(RESOLUTION)]));
    cliDone.catch(() => {});
    const skinJoints = readGlbJson(MODEL).skins[0].joints.length;

    browser = await launchBrowser();
    const ctx = await browser.newContext({ viewport: { width: 1400, height: 900 }, acceptDownloads: true });
    const page = await ctx.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => { if (m.type() === 'error' && !/status of 4\d\d/.test(m.text())) errors.push(m.text()); });

    let s = await uploadAndBind(page, server.base);
    const id = s.jobId;
    checkWeights(s, skinJoints);
    await checkViews(page, s);
    await checkRendering(page);
    if (SHOTS) await page.screenshot({ path: path.join(SHOTS, 'page-desktop.png'), fullPage: true });
    await checkColouring(page);
    await checkPosesAndAnimation(page);
    await cliDone;
    await checkDownload(page, work, cliGlb, server.base, id);
    await checkReload(page, id);
    await checkNarrow(browser, `${server.base}/#/binds/${id}`);
    await checkBadUploads(page, server.base, work);
    await checkAnatomy(page, server.base, work, cliDone);
    await checkToken(browser, work);
    check('no script errors on the page', errors.length === 0, errors.slice(0, 3).join(' | '));
  } catch (e) {
    check('page test ran to the end', false, e.stack || e.message);
  } finally {
    if (browser) await browser.close();
    await server.stop();
    fs.rmSync(work, { recursive: true, force: true });
  }
  console.log(`page test took ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}

main();
