// Browser test of `slung report`: runs real scenarios, writes reports, opens them from disk in
// headless Chromium (Debian's, through playwright-core from web/node_modules) and checks what
// a person would see. Screenshots go to SCRATCH/screenshots.
//
//   node tests/browser/report_test.mjs SLUNG_BIN SCRATCH_DIR
//
// Exit 0 when every check passed, 1 when one failed, 77 (skip) when Chromium, playwright-core
// or the report template is missing, unless CI is set (then missing tools fail).
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { makeCh8Fixture } from './make_ch8_fixture.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const [slung, scratchArg] = process.argv.slice(2);
if (!slung || !scratchArg) {
  console.error('usage: node report_test.mjs SLUNG_BIN SCRATCH_DIR');
  process.exit(2);
}
const scratch = path.resolve(scratchArg);
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
const MAX_ROWS = 5000; // src/report/report.hpp kMaxRows

// Every ending prints one summary line; a crash counts as one more failure.
let passed = 0;
let failed = 0;
let summarized = false;
process.on('exit', () => {
  if (!summarized) console.log(`browser: ${passed} passed, ${failed + 1} failed`);
});

function skip(why) {
  summarized = true;
  if (process.env.CI) {
    console.error(`browser: cannot run: ${why}`);
    console.log('browser: 0 passed, 1 failed');
    process.exit(1);
  }
  console.log(`browser: skipped: ${why}`);
  process.exit(77);
}

let chromium;
try {
  ({ chromium } = createRequire(path.join(root, 'web/package.json'))('playwright-core'));
} catch {
  skip('playwright-core is not installed in web/ (run scripts/web.sh)');
}
if (!fs.existsSync(chromiumPath)) skip(`no Chromium at ${chromiumPath} (run scripts/web.sh)`);
if (!process.env.SLUNG_REPORT_TEMPLATE &&
    !fs.existsSync(path.join(root, 'web/dist/report-template.html'))) {
  skip('web/dist/report-template.html is not built (run scripts/web.sh)');
}

// A hung browser must not hang ctest.
setTimeout(() => {
  console.error('browser: timed out');
  process.exit(1);
}, 420000).unref();

fs.rmSync(scratch, { recursive: true, force: true });
const runsDir = path.join(scratch, 'runs');
const shots = path.join(scratch, 'screenshots');
fs.mkdirSync(runsDir, { recursive: true });
fs.mkdirSync(shots, { recursive: true });

function sh(args, opts = {}) {
  return execFileSync(slung, args, { encoding: 'utf8', cwd: scratch, ...opts });
}

function runScenario(name, out, extra = []) {
  const dir = path.join(runsDir, out);
  sh(['run', path.join(root, 'scenarios', `${name}.yaml`), '--out', dir, ...extra]);
  return dir;
}

// Full-rate log.csv, column-major, read independently of the report writer.
function readLog(dir) {
  const lines = fs.readFileSync(path.join(dir, 'log.csv'), 'utf8').split('\n').filter(Boolean);
  const cols = lines[0].split(',');
  const data = cols.map(() => []);
  for (const line of lines.slice(1)) line.split(',').forEach((v, i) => data[i].push(Number(v)));
  const col = Object.fromEntries(cols.map((c, i) => [c, data[i]]));
  return { cols, col, rows: lines.length - 1 };
}

// Rows the report keeps: every stride-th and the last (the writer's documented rule).
function keptRows(n) {
  const stride = n > MAX_ROWS ? Math.ceil((n - 1) / (MAX_ROWS - 1)) : 1;
  return { stride, rows: Math.floor((n - 1) / stride) + 1 + ((n - 1) % stride ? 1 : 0) };
}

function psdBins(n) {
  const seg = Math.max(8, 2 * Math.floor(n / 4));
  let nfft = 1;
  while (nfft < seg) nfft *= 2;
  return nfft / 2 + 1;
}

function interp(log, name, t) {
  const ts = log.col.t;
  const c = log.col[name];
  let i = 0;
  while (i + 1 < ts.length && ts[i + 1] <= t) i++;
  if (i + 1 >= ts.length) return c[i];
  return c[i] + ((c[i + 1] - c[i]) * (t - ts[i])) / (ts[i + 1] - ts[i]);
}

async function check(name, fn) {
  try {
    await fn();
    passed++;
    console.log(`ok   ${name}`);
  } catch (e) {
    failed++;
    console.log(`FAIL ${name}: ${e && e.message ? e.message : e}`);
  }
}
function expect(cond, msg) {
  if (!cond) throw new Error(msg);
}

// Runs and reports.
const runs = {
  step: runScenario('ch3_step', 'ch3_step'),
  damped: runScenario('ch3_step_damped', 'ch3_step_damped'),
  mb: runScenario('ch7_design2', 'ch7_design2'),
  long: runScenario('ch3_figure8', 'ch3_figure8'),
  // Chapter 8 (net recovery): a synthetic run folder until `model: recovery` scenarios exist.
  ch8: makeCh8Fixture(path.join(runsDir, 'ch8_fixture')).dir,
};
const reports = path.join(scratch, 'reports');
fs.mkdirSync(reports, { recursive: true });
const rep = {
  single: path.join(runs.damped, 'report.html'),
  mb: path.join(reports, 'multibody.html'),
  overlay: path.join(reports, 'overlay.html'),
  long: path.join(reports, 'decimated.html'),
  ch8: path.join(reports, 'recovery.html'),
};
const genTime = {};
function report(args) {
  const t0 = process.hrtime.bigint();
  sh(['report', ...args]);
  return Number(process.hrtime.bigint() - t0) / 1e9;
}

await check('slung report writes the reports (default and --out paths)', () => {
  genTime.single = report([runs.damped]);
  genTime.mb = report([runs.mb, '--out', rep.mb]);
  genTime.overlay = report([runs.step, runs.damped, '--out', rep.overlay]);
  genTime.long = report([runs.long, '--out', rep.long]);
  genTime.ch8 = report([runs.ch8, '--out', rep.ch8]);
  for (const f of Object.values(rep)) expect(fs.statSync(f).size > 100000, `${f} too small`);
  const html = fs.readFileSync(rep.single, 'utf8');
  expect(!/<script[^>]+src=|<link[^>]+href=/i.test(html), 'the report loads an external file');
  expect(!fs.readdirSync(runs.damped).some((f) => f.endsWith('.tmp')), 'temporary file left');
});

await check('slung run --report writes OUT/report.html', () => {
  const dir = runScenario('ch3_step', 'ch3_step_report', ['--report']);
  expect(fs.existsSync(path.join(dir, 'report.html')), 'no report.html after slung run --report');
});

await check('slung report rejects bad input with a clear error', () => {
  const empty = path.join(scratch, 'not_a_run');
  fs.mkdirSync(empty, { recursive: true });
  let r = spawnSync(slung, ['report', empty], { encoding: 'utf8' });
  expect(r.status !== 0 && /log\.csv/.test(r.stderr),
    `folder without log.csv: ${r.status} ${r.stderr}`);
  r = spawnSync(slung, ['report', runs.step, '--out', path.join(scratch, 'x.html')],
    { encoding: 'utf8', env: { ...process.env, SLUNG_REPORT_TEMPLATE: '/nonexistent.html' } });
  expect(r.status !== 0 && /template/.test(r.stderr), `missing template: ${r.status} ${r.stderr}`);
  expect(!fs.existsSync(path.join(scratch, 'x.html')), 'wrote a report without a template');
});

const browser = await chromium.launchPersistentContext(fs.mkdtempSync(path.join(scratch, 'udd-')), {
  executablePath: chromiumPath,
  headless: true,
  viewport: { width: 1400, height: 1000 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});

// Opens a report; records page errors, console errors and any non-file request.
async function open(file) {
  const page = await browser.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('request', (r) => {
    if (!/^(file|data|blob):/.test(r.url())) problems.push(`network request: ${r.url()}`);
  });
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => window.__slung && window.__slung.ready, null,
    { timeout: 60000 });
  return { page, problems };
}
const S = (page, fn, arg) => page.evaluate(fn, arg);

function expectSeries(panels, id, want) {
  const p = panels.find((x) => x.id === id);
  expect(p, `no panel ${id} (have ${panels.map((x) => x.id).join(', ')})`);
  for (const [label, points] of want) {
    const s = p.series.find((x) => x.label === label);
    expect(s, `panel ${id}: no series '${label}' (have ${p.series.map((x) => x.label)})`);
    expect(s.points === points, `panel ${id}, '${label}': ${s.points} points, want ${points}`);
  }
  expect(p.series.length === want.length,
    `panel ${id}: ${p.series.length} series, want ${want.length}`);
}

// Single-lift report.
const logDamped = readLog(runs.damped);
const nDamped = keptRows(logDamped.rows).rows;
{
  const { page, problems } = await open(rep.single);
  await check('single-lift report opens offline without errors', async () => {
    const info = await S(page, () => ({ webgl: window.__slung.webgl, runs: window.__slung.runs }));
    expect(info.webgl, 'WebGL did not start');
    expect(info.runs.length === 1 && info.runs[0].name === 'ch3_step_damped', 'wrong run');
    expect(info.runs[0].rows === nDamped, `rows ${info.runs[0].rows}, want ${nDamped}`);
    expect(!problems.length, problems.join('; '));
  });

  await check('3D canvas has non-blank pixels', async () => {
    const st = await S(page, () => window.__slung.canvasStats());
    expect(st.ok && st.width > 300 && st.height > 200, `canvas ${st.width}x${st.height}`);
    expect(st.nonBackground > 0.05 && st.colors > 20,
      `canvas looks blank: ${(st.nonBackground * 100).toFixed(1)} % drawn, ${st.colors} colours`);
  });

  await check('single-lift default panels have their series and points', async () => {
    const panels = await S(page, () => window.__slung.panels());
    expectSeries(panels, 'distance', [['uav1', nDamped], ['ref', nDamped]]);
    const pos = panels.find((p) => p.id === 'position');
    expect(pos && pos.series.some((s) => s.label.startsWith('uav1.p.x')) &&
      pos.series.some((s) => s.label === 'ref.p.x') &&
      pos.series.every((s) => s.points === nDamped), 'position vs reference');
    expectSeries(panels, 'tracking', [['|uav1.p − ref.p|', nDamped]]);
    expectSeries(panels, 'wind',
      [['|uav1.ctrl.w_hat|', nDamped], ['|uav1.f_ext| (true)', nDamped]]);
    expectSeries(panels, 'angles', [['load.phi_L', nDamped], ['load.theta_L', nDamped]]);
    const bins = psdBins(nDamped);
    expectSeries(panels, 'psd', [['PSD load.phi_L', bins], ['PSD load.theta_L', bins]]);
    expectSeries(panels, 'tension', [['cable1.tension', nDamped]]);
    const drawn = await page.locator('#panels section.panel canvas').count();
    expect(drawn === panels.length, `${drawn} plot canvases for ${panels.length} panels`);
  });

  await check('scrubbing moves the bodies to their logged positions', async () => {
    const box = await page.locator('#scrub').boundingBox();
    const at = async (frac) => {
      await page.mouse.click(box.x + box.width * frac, box.y + box.height / 2);
      await page.waitForTimeout(100);
      return S(page, () => ({ t: window.__slung.time(), uav: window.__slung.bodyPosition('uav1'),
        load: window.__slung.bodyPosition('load') }));
    };
    const a = await at(0.05);
    const b = await at(0.5);
    expect(b.t > a.t + 5, `slider did not move time: ${a.t} -> ${b.t}`);
    for (const s of [a, b]) {
      for (const [body, key] of [['uav', 'uav1'], ['load', 'load']]) {
        for (const c of ['x', 'y', 'z']) {
          const want = interp(logDamped, `${key}.p.${c}`, s.t);
          expect(Math.abs(s[body][c] - want) < 0.01,
            `${key}.p.${c} at t=${s.t.toFixed(3)}: drawn ${s[body][c]}, logged ${want}`);
        }
      }
    }
    expect(Math.abs(b.uav.x - a.uav.x) > 5, `uav1 hardly moved: ${a.uav.x} -> ${b.uav.x}`);
    await page.screenshot({ path: path.join(shots, 'single_lift.png'), fullPage: true });
  });

  await check('play advances the replay and the plot cursor follows', async () => {
    await S(page, () => window.__slung.setTime(2));
    const x0 = (await page.locator('#panels .tcursor').first().boundingBox()).x;
    await page.click('#play');
    await page.waitForTimeout(800);
    await page.click('#play');
    const t = await S(page, () => window.__slung.time());
    expect(t > 2.2 && !(await S(page, () => window.__slung.playing())), `time after play: ${t}`);
    const x1 = (await page.locator('#panels .tcursor').first().boundingBox()).x;
    expect(x1 > x0, `cursor line did not move: ${x0} -> ${x1}`);
  });

  await check('drag-zoom on one time plot zooms all time plots', async () => {
    const canvas = page.locator('#panels section[data-panel="tracking"] .u-over');
    await canvas.scrollIntoViewIfNeeded();
    const box = await canvas.boundingBox();
    await page.mouse.move(box.x + box.width * 0.2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.4, box.y + box.height / 2, { steps: 5 });
    await page.mouse.up();
    await page.waitForTimeout(100);
    const panels = await S(page, () => window.__slung.panels());
    const time = panels.filter((p) => p.kind === 'time');
    const [lo, hi] = time[0].x;
    expect(hi - lo < 20, `not zoomed: ${lo}..${hi}`);
    expect(time.every((p) => Math.abs(p.x[0] - lo) < 1e-6 && Math.abs(p.x[1] - hi) < 1e-6),
      `panels disagree: ${time.map((p) => p.x.join('..')).join(', ')}`);
    expect(panels.find((p) => p.id === 'psd').x[1] < 50, 'the PSD x axis followed the time zoom');
    await page.dblclick('#panels section[data-panel="tracking"] .u-over');
  });

  await check('ticking a signal adds a panel with it', async () => {
    await page.click('details[data-entity="uav1"] > summary');
    await page.check('label[data-col="uav1.v.x"] input');
    await page.check('label[data-col="uav1.v.z"] input');
    const panels = await S(page, () => window.__slung.panels());
    expectSeries(panels, 'sig:uav1.v', [['uav1.v.x', nDamped], ['uav1.v.z', nDamped]]);
    await page.locator('section[data-panel="sig:uav1.v"]').screenshot(
      { path: path.join(shots, 'selected_signal.png') });
    expect(!problems.length, problems.join('; '));
  });
  await page.close();
}

// Multibody report.
{
  const log = readLog(runs.mb);
  const n = keptRows(log.rows).rows;
  const { page, problems } = await open(rep.mb);
  await check('multibody default panels: tensions, link errors, estimates, distances', async () => {
    const panels = await S(page, () => window.__slung.panels());
    const k = [1, 2, 3];
    expectSeries(panels, 'tension', k.map((i) => [`cable${i}.tension`, n]));
    expectSeries(panels, 'link_error', k.map((i) => [`link${i}.error`, n]));
    expectSeries(panels, 'estimates', k.map((i) => [`|uav${i}.ctrl.theta_hat|`, n]));
    expectSeries(panels, 'link_distance', k.map((i) => [`link${i}.distance`, n]));
    await S(page, () => window.__slung.setTime(30));
    const st = await S(page, () => window.__slung.canvasStats());
    expect(st.nonBackground > 0.05, 'blank 3D view');
    for (const u of ['uav1', 'uav2', 'uav3', 'load']) {
      const p = await S(page, (b) => window.__slung.bodyPosition(b), u);
      const want = interp(log, `${u}.p.x`, 30);
      expect(p && Math.abs(p.x - want) < 0.01, `${u} at t=30: ${p && p.x}, logged ${want}`);
    }
    await page.screenshot({ path: path.join(shots, 'multibody.png'), fullPage: true });
    await S(page, () => window.__slung.setCamera('top'));
    await page.locator('.stage').screenshot({ path: path.join(shots, 'multibody_top.png') });
    expect(!problems.length, problems.join('; '));
  });
  await page.close();
}

// Two runs overlaid.
{
  const nStep = keptRows(readLog(runs.step).rows).rows;
  const { page, problems } = await open(rep.overlay);
  await check('overlay of ch3_step and ch3_step_damped shows both runs', async () => {
    const info = await S(page, () => window.__slung.runs);
    expect(info.map((r) => r.name).join(',') === 'ch3_step,ch3_step_damped',
      `runs: ${info.map((r) => r.name)}`);
    const panels = await S(page, () => window.__slung.panels());
    for (const p of panels) {
      for (const [run, n] of [[0, nStep], [1, nDamped]]) {
        const mine = p.series.filter((s) => s.run === run);
        expect(mine.length > 0, `panel ${p.id} has no series of run ${run}`);
        if (p.kind === 'time') {
          expect(mine.every((s) => s.points === n), `panel ${p.id}, run ${run}: points`);
        }
      }
    }
    expectSeries(panels, 'tracking', [['ch3_step: |uav1.p − ref.p|', nStep],
      ['ch3_step_damped: |uav1.p − ref.p|', nDamped]]);
    const heads = await page.locator('#metrics thead th.runcol').allTextContents();
    expect(heads.join('|') === 'ch3_step|ch3_step_damped', `metrics columns: ${heads}`);
    const rms = await page.locator('#metrics tbody tr', { hasText: 'tracking_error_rms_m' })
      .locator('td').allTextContents();
    expect(rms.length === 2 && rms.every((v) => Number(v) > 0), `metric cells: ${rms}`);
    await S(page, () => window.__slung.setTime(5));
    const a = await S(page, () => window.__slung.bodyPosition('uav1', 0));
    const b = await S(page, () => window.__slung.bodyPosition('uav1', 1));
    expect(a && b && Math.abs(a.x - b.x) > 0.1, `both runs drawn at one place: ${a?.x} ${b?.x}`);
    await page.screenshot({ path: path.join(shots, 'overlay.png'), fullPage: true });
    expect(!problems.length, problems.join('; '));
  });
  await page.close();
}

// A log longer than the row cap.
{
  const log = readLog(runs.long);
  const { stride, rows } = keptRows(log.rows);
  const { page, problems } = await open(rep.long);
  await check('a long log is decimated and the report says so', async () => {
    expect(stride > 1, `ch3_figure8 has ${log.rows} rows: expected decimation`);
    const info = await S(page, () => window.__slung.runs[0]);
    expect(info.stride === stride && info.rows === rows && info.rowsTotal === log.rows,
      `stride ${info.stride}/${stride}, rows ${info.rows}/${rows}, total ${info.rowsTotal}`);
    const note = await page.locator('#decimation').textContent();
    expect(note.includes(String(log.rows)) && note.includes(String(rows)), `note: ${note}`);
    const panels = await S(page, () => window.__slung.panels());
    expectSeries(panels, 'tracking', [['|uav1.p − ref.p|', rows]]);
    await S(page, () => window.__slung.setTime(20));
    await page.screenshot({ path: path.join(shots, 'decimated.png') });
    expect(!problems.length, problems.join('; '));
  });
  await page.close();
}

// Chapter 8: net recovery (synthetic fixture, tests/browser/make_ch8_fixture.mjs).
{
  const log = readLog(runs.ch8);
  const summary = JSON.parse(fs.readFileSync(path.join(runs.ch8, 'summary.json'), 'utf8'));
  const n = keptRows(log.rows).rows;
  const rw = summary.runway;
  const hd = (rw.heading_deg * Math.PI) / 180;
  const along = [Math.cos(hd), Math.sin(hd)];
  const tCatch = summary.events.find((e) => e.kind === 'catch').t;
  const { page, problems } = await open(rep.ch8);
  const dist = (a, b) => Math.hypot(a.x - b.x, a.y - b.y, a.z - b.z);
  const near = (a, b, tol, what) => expect(dist(a, b) < tol,
    `${what}: drawn ${JSON.stringify(a)}, want ${JSON.stringify(b)}`);
  const logged = (body, t) => ({ x: interp(log, `${body}.p.x`, t), y: interp(log, `${body}.p.y`, t),
    z: interp(log, `${body}.p.z`, t) });

  await check('Ch. 8 report opens offline, starts in the runway view and draws it', async () => {
    const info = await S(page, () => ({ webgl: window.__slung.webgl, runs: window.__slung.runs,
      cam: window.__slung.camera().mode }));
    expect(info.webgl, 'WebGL did not start');
    expect(info.runs[0].name === 'ch8_fixture' && info.runs[0].rows === n, 'wrong run or rows');
    expect(info.cam === 'runway', `initial camera ${info.cam}, want runway`);
    const cams = await page.locator('button.cam').allTextContents();
    expect(cams.includes('runway') && cams.includes('cross-track'), `camera buttons: ${cams}`);
    await S(page, (t) => window.__slung.setTime(t), tCatch - 3);
    const st = await S(page, () => window.__slung.canvasStats());
    expect(st.nonBackground > 0.05 && st.colors > 20,
      `canvas looks blank: ${(st.nonBackground * 100).toFixed(1)} % drawn, ${st.colors} colours`);
    await page.locator('.stage').screenshot({ path: path.join(shots, 'ch8_runway.png') });
    expect(!problems.length, problems.join('; '));
  });

  await check('Ch. 8 default panels: cross-track, relative, along, modes, tensions', async () => {
    const panels = await S(page, () => window.__slung.panels());
    const ids = panels.map((p) => p.id).join(',');
    expect(ids === 'cross_y,cross_z,relative,along,mode,tension', `panels: ${ids}`);
    for (const c of ['y', 'z']) {
      expectSeries(panels, `cross_${c}`, [[`fw.cross.${c}`, n], [`net.cross.${c}`, n],
        [`ref.cross.${c}`, n]]);
      const half = rw.fence[c === 'y' ? 'width_m' : 'height_m'] / 2;
      const p = panels.find((x) => x.id === `cross_${c}`);
      const ys = p.hlines.filter((l) => l.label === 'fence').map((l) => l.y).sort((a, b) => a - b);
      expect(ys.join() === [-half, half].join(), `cross_${c} fence lines at ${ys}, want ±${half}`);
      expect(p.y[0] < -half && p.y[1] > half, `cross_${c}: the fence is out of view ${p.y}`);
      expect(p.series[1].dash && p.series[2].dash, `cross_${c}: net/ref not dashed`);
    }
    expectSeries(panels, 'relative', [['fw − net, y', n], ['fw − net, z', n],
      ['margin to the net edge', n]]);
    const rel = panels.find((x) => x.id === 'relative');
    expect(rel.hlines.some((l) => l.y === summary.net.width_m / 2) &&
      rel.hlines.some((l) => l.y === -summary.net.height_m / 2), 'net edges from summary.net');
    expectSeries(panels, 'along', [['fw.along', n], ['net.along', n], ['distance net − fw', n]]);
    const rc = panels.find((x) => x.id === 'along').hlines
      .find((l) => l.label === 'recovery point');
    const rcWant = (rw.recovery_point[0] - rw.origin[0]) * along[0] +
      (rw.recovery_point[1] - rw.origin[1]) * along[1];
    expect(rc && Math.abs(rc.y - rcWant) < 1e-6,
      `recovery point line ${rc && rc.y}, want ${rcWant}`);
    expectSeries(panels, 'mode', [['sup.mode', n]]);
    const mode = panels.find((x) => x.id === 'mode');
    expect(mode.series[0].stepped, 'sup.mode is not drawn as steps');
    expect(JSON.stringify(mode.yticks) === JSON.stringify(summary.enums['sup.mode']),
      `mode axis labels ${mode.yticks}`);
    expect(mode.markers.length === summary.events.length &&
      mode.markers.some((m) => m.kind === 'catch' && m.t === tCatch) &&
      mode.markers.some((m) => m.kind === 'fault'),
    `event markers ${JSON.stringify(mode.markers)}`);
    expectSeries(panels, 'tension', [['cable1.tension', n], ['cable2.tension', n]]);
    const ten = panels.find((x) => x.id === 'tension');
    expect(ten.axes.join('|') === 'tension (N)|kgf', `tension axes ${ten.axes}`);
    const drawn = await page.locator('#panels section.panel canvas').count();
    expect(drawn === panels.length, `${drawn} plot canvases for ${panels.length} panels`);
    await page.locator('#panels').screenshot({ path: path.join(shots, 'ch8_panels.png') });
  });

  await check('Ch. 8 scene: net, fixed-wing, runway, fence and recovery point', async () => {
    const rwi = await S(page, () => window.__slung.runwayInfo());
    expect(rwi, 'no runway drawn');
    near(rwi.origin, { x: rw.origin[0], y: rw.origin[1], z: rw.origin[2] }, 1e-3, 'runway origin');
    expect(Math.abs(rwi.heading_deg - rw.heading_deg) < 1e-6, `heading ${rwi.heading_deg}`);
    const L = rw.length_m;
    near(rwi.fence.centre, { x: rw.origin[0] + along[0] * L / 2, y: rw.origin[1] + along[1] * L / 2,
      z: rw.origin[2] }, 1e-3, 'fence centre');
    expect(rwi.fence.length_m === L && rwi.fence.width_m === rw.fence.width_m &&
      rwi.fence.height_m === rw.fence.height_m, `fence ${JSON.stringify(rwi.fence)}`);
    const [rx, ry, rz] = rw.recovery_point;
    near(rwi.recovery, { x: rx, y: ry, z: rz }, 1e-3, 'recovery point');
    const t = 10;
    await S(page, (x) => window.__slung.setTime(x), t);
    const net = await S(page, () => window.__slung.bodyInfo('net'));
    const fw = await S(page, () => window.__slung.bodyInfo('fw'));
    expect(net && net.kind === 'net' && fw && fw.kind === 'fixed-wing',
      `bodies: ${net && net.kind}, ${fw && fw.kind}`);
    near(net.p, logged('net', t), 0.01, 'net centre');
    near(fw.p, logged('fw', t), 0.01, 'fixed-wing');
    // The rectangle: width_m x height_m, centred on net.p, its top edge the cable ends.
    const [c0, c1, c2, c3] = net.corners;
    const { width_m: W, height_m: H } = summary.net;
    expect(Math.abs(dist(c0, c1) - W) < 1e-3 && Math.abs(dist(c1, c2) - H) < 1e-3 &&
      Math.abs(dist(c0, c2) - Math.hypot(W, H)) < 1e-3,
    `net corners ${JSON.stringify(net.corners)}`);
    const mid = { x: (c0.x + c2.x) / 2, y: (c0.y + c2.y) / 2, z: (c0.z + c2.z) / 2 };
    near(mid, net.p, 1e-3, 'net rectangle centre');
    for (const [k, c] of [[1, c0], [2, c1]]) {
      near(c, { x: interp(log, `cable${k}.b.x`, t), y: interp(log, `cable${k}.b.y`, t),
        z: interp(log, `cable${k}.b.z`, t) }, 0.02, `net top corner ${k} vs cable${k}.b`);
    }
    // The fixed-wing's nose along its logged velocity (its attitude comes from the log).
    const v = ['x', 'y', 'z'].map((c) => interp(log, `fw.v.${c}`, t));
    const sp = Math.hypot(...v);
    const cos = (fw.forward.x * v[0] + fw.forward.y * v[1] + fw.forward.z * v[2]) / sp;
    expect(cos > Math.cos((3 * Math.PI) / 180), `fixed-wing nose ${JSON.stringify(fw.forward)} ` +
      `vs velocity ${v}`);
  });

  await check('Ch. 8 scrubbing moves the net and the fixed-wing', async () => {
    await page.locator('#scrub').scrollIntoViewIfNeeded();
    const box = await page.locator('#scrub').boundingBox();
    const at = async (frac) => {
      await page.mouse.click(box.x + box.width * frac, box.y + box.height / 2);
      await page.waitForTimeout(100);
      return S(page, () => ({ t: window.__slung.time(), net: window.__slung.bodyInfo('net'),
        fw: window.__slung.bodyInfo('fw'), hud: document.querySelector('.hud').textContent }));
    };
    const a = await at(0.2);
    const b = await at(0.7);
    expect(a.t < tCatch - 5 && b.t > tCatch - 3 && b.t < tCatch, `times ${a.t} ${b.t}`);
    for (const s of [a, b]) {
      near(s.net.p, logged('net', s.t), 0.01, `net at t=${s.t.toFixed(3)}`);
      near(s.fw.p, logged('fw', s.t), 0.01, `fixed-wing at t=${s.t.toFixed(3)}`);
    }
    expect(dist(a.fw.p, b.fw.p) > 50, `fixed-wing hardly moved: ${dist(a.fw.p, b.fw.p)} m`);
    expect(dist(a.net.p, b.net.p) > 5, `net hardly moved: ${dist(a.net.p, b.net.p)} m`);
    expect(dist(a.net.corners[0], b.net.corners[0]) > 5, 'the net rectangle did not move');
    const c = await at(0.95);
    expect(/return, fixed-wing caught/.test(c.hud), `HUD after the catch: ${c.hud}`);
    expect(dist(c.fw.p, c.net.p) < 1, `caught fixed-wing ${dist(c.fw.p, c.net.p)} m from the net`);
  });

  await check('Ch. 8 cross-track camera: along the runway from behind the net', async () => {
    const t = tCatch - 1;
    await S(page, (x) => window.__slung.setTime(x), t);
    await page.click('button.cam[data-cam="cross"]');
    const cam = await S(page, () => window.__slung.camera());
    expect(cam.mode === 'cross', `mode ${cam.mode}`);
    expect(await page.locator('button.cam[data-cam="cross"].active').count() === 1,
      'cross-track button not active');
    // Looking back along the runway (against the flight direction), nearly level.
    const hz = Math.hypot(cam.direction.x, cam.direction.y);
    const back = -(cam.direction.x * along[0] + cam.direction.y * along[1]) / hz;
    expect(back > 0.999 && Math.abs(cam.direction.z) < 0.2,
      `view direction ${JSON.stringify(cam.direction)}`);
    // Behind the net: further down the runway than the net, on the centre line.
    const net = logged('net', t);
    const rel = [cam.position.x - net.x, cam.position.y - net.y];
    const ahead = rel[0] * along[0] + rel[1] * along[1];
    const side = -rel[0] * along[1] + rel[1] * along[0];
    const crossY = interp(log, 'net.cross.y', t);
    expect(ahead > 5 && Math.abs(side + crossY) < 0.5, `camera ${ahead} m ahead, ${side} m aside`);
    // The net and the incoming fixed-wing are in view, the net near the centre.
    const s = cam.screen;
    expect(s.net.inFront && Math.abs(s.net.x) < 0.5 && Math.abs(s.net.y) < 0.5,
      `net on screen at ${JSON.stringify(s.net)}`);
    expect(s.fw.inFront && Math.abs(s.fw.x) < 1 && Math.abs(s.fw.y) < 1,
      `fixed-wing on screen at ${JSON.stringify(s.fw)}`);
    const st = await S(page, () => window.__slung.canvasStats());
    expect(st.nonBackground > 0.05 && st.colors > 20, 'cross-track view is blank');
    // The camera follows the net down the runway.
    await S(page, (x) => window.__slung.setTime(x), t + 2);
    const cam2 = await S(page, () => window.__slung.camera());
    const moved = (cam2.position.x - cam.position.x) * along[0] +
      (cam2.position.y - cam.position.y) * along[1];
    expect(moved > 2, `cross-track camera did not follow the net: ${moved} m`);
    await S(page, (x) => window.__slung.setTime(x), t);
    await page.locator('.stage').screenshot({ path: path.join(shots, 'ch8_cross_track.png') });
    await page.screenshot({ path: path.join(shots, 'ch8.png'), fullPage: true });
    expect(!problems.length, problems.join('; '));
  });
  await page.close();
}

await browser.close();
const sizes = Object.entries(rep).map(([k, f]) =>
  `${k} ${(fs.statSync(f).size / 1e6).toFixed(2)} MB in ${(genTime[k] ?? 0).toFixed(2)} s`);
console.log(`reports: ${sizes.join('; ')}`);
console.log(`screenshots: ${shots}`);
summarized = true;
console.log(`browser: ${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
