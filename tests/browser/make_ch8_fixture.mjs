// Synthetic Chapter 8 run folder (log.csv, summary.json, scenario.yaml) that follows the run
// output contract (/work/shared/design/LOGS.md and the recovery fields of web/README.md):
// two multirotors carry a 5 x 3 m net on two cables, a fixed-wing flies down a virtual runway
// and is caught in the net at t = 15 s. Closed-form kinematics, no physics: it only exercises
// the report viewer until the real `model: recovery` scenarios exist.
//
//   node tests/browser/make_ch8_fixture.mjs OUT_DIR
//
// Deterministic: 20 s at 50 Hz (1001 rows).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const CH8 = {
  rate: 50, duration: 20, tCatch: 15,
  origin: [10, -5, -25], headingDeg: 30, rc: 60, length: 200, fence: [20, 10],
  net: [5, 3], cable: 6, m: { uav: 2.6, net: 0.8, fw: 3.4 }, g: 9.81,
};
const MODES = ['standby', 'approach', 'start', 'catch', 'return', 'retry', 'abort'];

export function makeCh8Fixture(dir) {
  const C = CH8;
  const h = (C.headingDeg * Math.PI) / 180;
  const [ch, sh] = [Math.cos(h), Math.sin(h)];
  const toNed = ([x, y, z]) => [C.origin[0] + ch * x - sh * y, C.origin[1] + sh * x + ch * y,
    C.origin[2] + z];
  const smooth = (u) => (u <= 0 ? 0 : u >= 1 ? 1 : u * u * (3 - 2 * u));
  // Fixed-wing in {p}: 18 m/s down the runway, weaving across it.
  const fwFree = (t) => [C.rc + 18 * (t - C.tCatch), 1.5 * Math.sin(0.35 * t + 0.3),
    -0.5 + 0.6 * Math.sin(0.5 * t)];
  // Net along-track: waits at the runway origin, then accelerates to meet the fixed-wing at r_c
  // (6.7 m/s there), and brakes to a stop with it after the catch.
  const netAlong = (t) => {
    if (t < 6) return 0;
    if (t <= C.tCatch) { const u = (t - 6) / 9; return C.rc * u * u * (2 - u); }
    const v0 = (C.rc / 9) * 1; const T = 4; const s = Math.min(t - C.tCatch, T);
    return C.rc + v0 * (s - (s * s) / (2 * T));
  };
  const track = (t) => smooth((t - 8) / 3);
  const ref = (t) => {
    const f = fwFree(t - 0.4); const w = track(t); return [w * f[1], w * f[2]];
  };
  const netCross = (t) => {
    const tt = Math.min(t, C.tCatch);
    const f = fwFree(tt - 0.8); const w = track(tt); return [w * f[1], w * f[2]];
  };
  const netP = (t) => { const c = netCross(t); return [netAlong(t), c[0], c[1]]; };
  const hitOffset = (() => { const f = fwFree(C.tCatch); const n = netP(C.tCatch);
    return [0.2, f[1] - n[1], f[2] - n[2]]; })();
  const fwP = (t) => (t <= C.tCatch ? fwFree(t)
    : netP(t).map((v, k) => v + hitOffset[k] * (k === 0 ? smooth((t - C.tCatch) / 0.3) : 1)));
  const d = (f, t) => { const e = 1e-4; const a = f(t + e); const b = f(t - e);
    return a.map((v, k) => (v - b[k]) / (2 * e)); };
  const rotP = (v) => [ch * v[0] - sh * v[1], sh * v[0] + ch * v[1], v[2]];
  // Net attitude: yaw along the runway, swinging back a little while it accelerates.
  const netAtt = (t) => { const e = 1e-3;
    const a = (netAlong(t + e) - 2 * netAlong(t) + netAlong(t - e)) / (e * e);
    return [0.04 * Math.sin(0.7 * t), -0.6 * Math.atan(a / C.g), h]; };
  const R = ([r, p, y]) => { // ZYX body -> NED
    const [cr, sr, cp, sp, cy, sy] = [Math.cos(r), Math.sin(r), Math.cos(p), Math.sin(p),
      Math.cos(y), Math.sin(y)];
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
      [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], [-sp, cp * sr, cp * cr]];
  };
  const mul = (M, v) => M.map((row) => row[0] * v[0] + row[1] * v[1] + row[2] * v[2]);
  const add = (a, b) => a.map((v, k) => v + b[k]);
  const [W, H] = C.net;
  const corner = (t, k) => add(toNed(netP(t)), mul(R(netAtt(t)), [0, k === 1 ? -W / 2 : W / 2,
    -H / 2]));
  // Multirotor k above-behind-outside its corner, the cable taut at its length.
  const uavP = (t, k) => { const c = corner(t, k); const off = rotP([-1.5, k === 1 ? -1 : 1, 0]);
    const dz = -Math.sqrt(C.cable ** 2 - 1.5 ** 2 - 1); return [c[0] + off[0], c[1] + off[1],
      c[2] + dz]; };
  const tension = (t) => { const base = 0.5 * C.m.net * C.g * (C.cable / Math.sqrt(C.cable ** 2
    - 3.25)); const caught = t >= C.tCatch ? 0.5 * C.m.fw * C.g * smooth((t - C.tCatch) / 0.5) : 0;
  const spike = t >= C.tCatch ? 25 * Math.exp(-(t - C.tCatch) / 0.25) : 0;
  return base + caught + spike; };
  const mode = (t) => (t < 5 ? 0 : t < 8 ? 1 : t < 13 ? 2 : t < 15.2 ? 3 : 4);

  const cols = ['t'];
  const V = (b) => ['x', 'y', 'z'].map((c) => `${b}.${c}`);
  const A = (b) => ['roll', 'pitch', 'yaw'].map((c) => `${b}.att.${c}`);
  for (const u of ['uav1', 'uav2']) {
    cols.push(...V(`${u}.p`), ...V(`${u}.v`), ...A(u), ...V(`${u}.thrust`), ...V(`${u}.cmd.F`),
      ...V(`${u}.f_ext`));
  }
  cols.push(...V('net.p'), ...V('net.v'), ...A('net'), ...V('net.f_ext'));
  cols.push(...V('fw.p'), ...V('fw.v'), ...A('fw'), 'fw.airspeed', 'fw.caught', ...V('fw.f_ext'));
  for (const c of ['cable1', 'cable2']) cols.push(`${c}.tension`, `${c}.length`, ...V(`${c}.a`),
    ...V(`${c}.b`));
  cols.push('ref.cross.y', 'ref.cross.z', 'fw.cross.y', 'fw.cross.z', 'net.cross.y', 'net.cross.z',
    'fw.along', 'net.along', 'sup.mode');

  const rows = [];
  const n = C.rate * C.duration;
  let fwAttHeld = null;
  for (let i = 0; i <= n; i++) {
    const t = i / C.rate;
    const row = [t];
    for (const k of [1, 2]) {
      const p = uavP(t, k); const v = d((s) => uavP(s, k), t); const a = d((s) => d((q) =>
        uavP(q, k), s), t);
      const b = corner(t, k); const L = Math.hypot(...b.map((x, j) => x - p[j]));
      const fc = b.map((x, j) => (tension(t) * (x - p[j])) / L);
      const thrust = a.map((x, j) => C.m.uav * x - (j === 2 ? C.m.uav * C.g : 0) - fc[j]);
      // Attitude: yaw along the runway, body z against the thrust.
      const tn = Math.hypot(...thrust); const zb = thrust.map((x) => -x / tn);
      const bx = ch * zb[0] + sh * zb[1]; const by = -sh * zb[0] + ch * zb[1];
      const tilt = [Math.asin(-by), Math.atan2(bx, zb[2]), h];
      row.push(...p, ...v, ...tilt, ...thrust, ...thrust, 0, 0, 0);
    }
    const np = toNed(netP(t));
    row.push(...np, ...rotP(d(netP, t)), ...netAtt(t), 0, 0, 0);
    const fp = toNed(fwP(t)); const fv = rotP(d(fwP, t));
    let att;
    if (t <= C.tCatch) {
      const yawRate = (() => { const e = 1e-3; const y = (s) => { const q = rotP(d(fwP, s));
        return Math.atan2(q[1], q[0]); }; return (y(t + e) - y(t - e)) / (2 * e); })();
      const sp = Math.hypot(fv[0], fv[1]);
      att = [Math.atan((sp * yawRate) / C.g), Math.atan2(-fv[2], sp), Math.atan2(fv[1], fv[0])];
      fwAttHeld = att;
    } else {
      att = [0, 0, fwAttHeld[2]];
    }
    row.push(...fp, ...fv, ...att, Math.hypot(...fv), t >= C.tCatch ? 1 : 0, 0, 0, 0);
    for (const k of [1, 2]) {
      const a = uavP(t, k); const b = corner(t, k);
      row.push(tension(t), Math.hypot(...b.map((x, j) => x - a[j])), ...a, ...b);
    }
    const f = fwP(t); const nc = netP(t); const r = ref(t);
    row.push(r[0], r[1], f[1], f[2], nc[1], nc[2], f[0], nc[0], mode(t));
    rows.push(row.map((x) => (Object.is(x, -0) ? 0 : x)).join(','));
  }

  const events = [{ t: 3, kind: 'fault', what: 'telemetry_dropout' }];
  for (const [t, m] of [[5, 1], [8, 2], [13, 3], [15.2, 4]]) {
    events.push({ t, kind: 'mode', what: MODES[m] });
  }
  events.push({ t: C.tCatch, kind: 'catch', what: 'inside the net' });
  events.sort((a, b) => a.t - b.t);
  const rp = toNed([C.rc, 0, 0]);
  const summary = {
    scenario: 'ch8_fixture', description: 'Synthetic net recovery (report viewer test fixture)',
    family: 'recovery', seed: 1, duration_s: C.duration, physics_steps: n * 20, wall_time_s: 0.01,
    status: 'ok',
    enums: { 'sup.mode': MODES },
    bodies: { uav1: { mass_kg: C.m.uav }, uav2: { mass_kg: C.m.uav }, net: { mass_kg: C.m.net },
      fw: { mass_kg: C.m.fw } },
    cables: { cable1: { from: 'uav1', to: 'net', length_m: C.cable, kind: 'rigid' },
      cable2: { from: 'uav2', to: 'net', length_m: C.cable, kind: 'rigid' } },
    net: { width_m: W, height_m: H },
    runway: { origin: C.origin, heading_deg: C.headingDeg, recovery_point: rp,
      length_m: C.length, fence: { width_m: C.fence[0], height_m: C.fence[1] } },
    events,
    metrics: { catch_time_s: C.tCatch, miss_distance_m: Math.hypot(hitOffset[1], hitOffset[2]) },
  };
  fs.mkdirSync(dir, { recursive: true });
  fs.writeFileSync(path.join(dir, 'log.csv'), `${cols.join(',')}\n${rows.join('\n')}\n`);
  fs.writeFileSync(path.join(dir, 'summary.json'), `${JSON.stringify(summary, null, 2)}\n`);
  fs.writeFileSync(path.join(dir, 'scenario.yaml'),
    'name: ch8_fixture\nmodel: recovery  # synthetic: tests/browser/make_ch8_fixture.mjs\n');
  return { dir, rows: n + 1, columns: cols.length, summary };
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const out = process.argv[2];
  if (!out) {
    console.error('usage: node make_ch8_fixture.mjs OUT_DIR');
    process.exit(2);
  }
  const r = makeCh8Fixture(out);
  console.log(`wrote ${r.dir}/ (log.csv ${r.rows} rows x ${r.columns} columns, summary.json)`);
}
