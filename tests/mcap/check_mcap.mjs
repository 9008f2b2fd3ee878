// Independent check of slung's MCAP output (docs/mcap.md) with well-kept readers from npm
// (@mcap/core, @foxglove/rosmsg2-serialization, @foxglove/schemas + ajv), against the run
// folder's own log.csv, summary.json and scenario.yaml. Shares no code with the C++ writer.
//
//   node tests/mcap/check_mcap.mjs SLUNG_BIN WORKDIR       runs the scenarios, checks their files
//   node tests/mcap/check_mcap.mjs --file RUN_DIR [MCAP] [--compression zstd|lz4|none]
//                                                           checks one existing file (default
//                                                           RUN_DIR/run.mcap, zstd)
//
// Exit 0 when every check passed, 1 when one failed, 77 (skip) when the npm packages are not
// installed in web/node_modules, unless CI is set (then missing packages fail).
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const argv = process.argv.slice(2);
const usage =
  'usage: node check_mcap.mjs SLUNG_BIN WORKDIR\n' +
  '       node check_mcap.mjs --file RUN_DIR [MCAP] [--compression zstd|lz4|none]';
if (argv.length < 2 && !(argv[0] === '--file' && argv.length >= 2)) {
  console.error(usage);
  process.exit(2);
}

// Every ending prints one summary line; a crash counts as one more failure.
let passed = 0;
let failed = 0;
let summarized = false;
process.on('exit', () => {
  if (!summarized) console.log(`mcap: ${passed} passed, ${failed + 1} failed`);
});

function skip(why) {
  summarized = true;
  if (process.env.CI) {
    console.error(`mcap: cannot run: ${why}`);
    console.log('mcap: 0 passed, 1 failed');
    process.exit(1);
  }
  console.log(`mcap: skipped: ${why}`);
  process.exit(77);
}

let core, fzstd, lz4, rosmsg, ros2ser, fxSchemas, Ajv, Ajv2020, crc;
try {
  const req = createRequire(path.join(root, 'web/package.json'));
  core = req('@mcap/core');
  fzstd = req('fzstd');
  lz4 = req('lz4js');
  rosmsg = req('@foxglove/rosmsg');
  ros2ser = req('@foxglove/rosmsg2-serialization');
  fxSchemas = req('@foxglove/schemas/jsonschema');
  Ajv = req('ajv');
  Ajv = Ajv.default || Ajv;
  Ajv2020 = req('ajv/dist/2020');
  Ajv2020 = Ajv2020.default || Ajv2020;
  crc = req('@foxglove/crc');
} catch (e) {
  skip(`npm packages missing in web/node_modules (run scripts/web.sh): ${e.message.split('\n')[0]}`);
}

// ---------------------------------------------------------------------------------------------
// Reporting

// Differences are grouped by kind (the message with its numbers blanked), so that one defect
// repeated on every row does not hide another: a few examples of each kind are printed.
const MAX_DIFFS = 40;
const PER_KIND = 3;
class Diffs {
  constructor() {
    this.kinds = new Map();
    this.n = 0;
  }
  add(msg) {
    this.n++;
    const k = msg.replace(/-?\d[\d.e+-]*/g, '#').replace(/"[^"]*"/g, '"#"');
    if (!this.kinds.has(k)) this.kinds.set(k, { n: 0, ex: [] });
    const g = this.kinds.get(k);
    g.n++;
    if (g.ex.length < PER_KIND) g.ex.push(msg);
  }
  lines() {
    const out = [];
    for (const g of this.kinds.values()) {
      for (const m of g.ex) out.push(m);
      if (g.n > g.ex.length) out.push(`  (${g.n - g.ex.length} more like this, ${g.n} in all)`);
    }
    if (out.length > MAX_DIFFS)
      return [...out.slice(0, MAX_DIFFS), `  ... ${out.length - MAX_DIFFS} more lines`];
    return out;
  }
}

// fn(diffs) returns a one-line description with counts; it fails when it throws or when it
// recorded a difference.
async function check(name, fn) {
  const d = new Diffs();
  let info = '';
  let err = null;
  try {
    info = (await fn(d)) || '';
  } catch (e) {
    err = e;
  }
  if (!err && d.n === 0) {
    passed++;
    console.log(`ok   ${name}${info ? `: ${info}` : ''}`);
    return true;
  }
  failed++;
  const why = err
    ? err.stack && process.env.MCAP_CHECK_STACK
      ? err.stack
      : err.message || String(err)
    : `${d.n} difference${d.n > 1 ? 's' : ''}`;
  console.log(`FAIL ${name}: ${why}${info ? ` (${info})` : ''}`);
  for (const m of d.lines()) console.log(`       ${m}`);
  return false;
}

function fmt(v) {
  if (typeof v === 'bigint') return `${v}n`;
  if (v instanceof Uint8Array) return `<${v.length} bytes>`;
  if (v instanceof Map) return JSON.stringify(Object.fromEntries(v), bigintJson);
  if (typeof v === 'number') return Object.is(v, -0) ? '-0' : String(v);
  return JSON.stringify(v, bigintJson);
}
function bigintJson(_k, v) {
  return typeof v === 'bigint' ? `${v}n` : v;
}

// ---------------------------------------------------------------------------------------------
// Run folder: log.csv (parsed here, column-major doubles) and summary.json.

function readRun(dir) {
  const text = fs.readFileSync(path.join(dir, 'log.csv'), 'utf8');
  const lines = text.split('\n').filter((l) => l.length);
  const cols = lines[0].split(',');
  const n = lines.length - 1;
  const data = cols.map(() => new Float64Array(n));
  for (let r = 0; r < n; r++) {
    const f = lines[r + 1].split(',');
    if (f.length !== cols.length)
      throw new Error(`log.csv row ${r + 1}: ${f.length} fields, header has ${cols.length}`);
    for (let c = 0; c < cols.length; c++) data[c][r] = Number(f[c]);
  }
  const col = Object.fromEntries(cols.map((c, i) => [c, data[i]]));
  const summary = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8'));
  const ns = Array.from(col.t, (t) => BigInt(Math.round(t * 1e9)));
  // Entities, as docs/mcap.md groups them: the first name of `ENTITY.FIELD`; no dot: `run`.
  const entities = new Map();
  for (const c of cols) {
    if (c === 't') continue;
    const dot = c.indexOf('.');
    const e = dot < 0 ? 'run' : c.slice(0, dot);
    const field = dot < 0 ? c : c.slice(dot + 1);
    if (!entities.has(e)) entities.set(e, []);
    entities.get(e).push({ field, col: c });
  }
  const has = (c) => c in col;
  const byNum = (a, b) => Number(a.match(/\d+$/)[0]) - Number(b.match(/\d+$/)[0]);
  const uavs = [...entities.keys()].filter((e) => /^uav\d+$/.test(e) && has(`${e}.p.x`)).sort(byNum);
  const cables = [...entities.keys()]
    .filter((e) => /^cable\d+$/.test(e) && has(`${e}.tension`))
    .sort(byNum);
  const bodies = [...uavs, ...['load', 'fw', 'net'].filter((b) => has(`${b}.p.x`))];
  return { dir, cols, col, n, ns, summary, entities, uavs, cables, bodies, has };
}

// ---------------------------------------------------------------------------------------------
// NED/FRD -> ENU/FLU, written here from REP 103 and docs/mcap.md, with quaternions (w, x, y, z).

const enu = (n, e, d) => [e, n, -d];
function qmul(a, b) {
  return [
    a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
    a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
    a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
    a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
  ];
}
const qconj = (q) => [q[0], -q[1], -q[2], -q[3]];
function qrot(q, v) {
  // R(q) v
  const r = qmul(qmul(q, [0, v[0], v[1], v[2]]), qconj(q));
  return [r[1], r[2], r[3]];
}
// R_ned_frd = Rz(yaw) Ry(pitch) Rx(roll); T (NED -> ENU) is the half turn about (1, 1, 0)/sqrt 2,
// B = diag(1, -1, -1) (FLU -> FRD) the half turn about x; R_enu_flu = T R_ned_frd B.
const Q_T = [0, Math.SQRT1_2, Math.SQRT1_2, 0];
const Q_B = [0, 1, 0, 0];
function qEnuFlu(roll, pitch, yaw) {
  const qz = [Math.cos(yaw / 2), 0, 0, Math.sin(yaw / 2)];
  const qy = [Math.cos(pitch / 2), 0, Math.sin(pitch / 2), 0];
  const qx = [Math.cos(roll / 2), Math.sin(roll / 2), 0, 0];
  let q = qmul(qmul(Q_T, qmul(qmul(qz, qy), qx)), Q_B);
  if (q[0] < 0) q = q.map((v) => -v);
  return q;
}

function posOf(run, b, r) {
  const c = run.col;
  return enu(c[`${b}.p.x`][r], c[`${b}.p.y`][r], c[`${b}.p.z`][r]);
}
// A body without logged attitude (the point-mass load): docs/mcap.md says the identity
// quaternion is written (not a NED identity attitude, which in ENU is a quarter turn about z).
const NO_ATTITUDE_Q = [1, 0, 0, 0];
function attOf(run, b, r) {
  if (!run.has(`${b}.att.roll`)) return NO_ATTITUDE_Q;
  const c = run.col;
  return qEnuFlu(c[`${b}.att.roll`][r], c[`${b}.att.pitch`][r], c[`${b}.att.yaw`][r]);
}
function vecOf(run, name, r) {
  const c = run.col;
  return [c[`${name}.x`][r], c[`${name}.y`][r], c[`${name}.z`][r]];
}
const norm = (v) => Math.hypot(...v);
// A JSON message's value, or undefined (and the difference recorded) when it is not JSON.
function jsonOf(d, at, data) {
  try {
    return JSON.parse(Buffer.from(data).toString('utf8'));
  } catch (e) {
    d.add(`${at}: not JSON: ${e.message}`);
    return undefined;
  }
}

// Comparisons: each records where it differed, the value expected and the value found.
const XYZ = ['x', 'y', 'z'];
function cmpExact(d, where, want, got) {
  if (!(want === got)) d.add(`${where}: expected ${fmt(want)}, got ${fmt(got)}`);
}
function cmpVecExact(d, where, want, got) {
  if (!got || typeof got !== 'object') return d.add(`${where}: missing (got ${fmt(got)})`);
  XYZ.forEach((k, i) => cmpExact(d, `${where}.${k}`, want[i], got[k]));
}
function cmpVecRel(d, where, want, got, rel) {
  if (!got || typeof got !== 'object') return d.add(`${where}: missing (got ${fmt(got)})`);
  const tol = rel * norm(want);
  XYZ.forEach((k, i) => {
    if (!(Math.abs(got[k] - want[i]) <= tol)) {
      d.add(`${where}.${k}: expected ${want[i]} (within ${tol.toExponential(1)}), got ${fmt(got[k])}`);
    }
  });
}
function cmpQuat(d, where, want, got, tol = 1e-12) {
  if (!got || typeof got !== 'object') return d.add(`${where}: missing (got ${fmt(got)})`);
  const g = [got.w, got.x, got.y, got.z];
  const off = (w) => Math.max(...w.map((v, i) => Math.abs(g[i] - v)));
  // With w = 0 (a half turn) the sign is free.
  const e = Math.abs(want[0]) < tol ? Math.min(off(want), off(want.map((v) => -v))) : off(want);
  if (!(e <= tol) || !(g[0] >= 0)) {
    d.add(
      `${where}: expected (w,x,y,z) = (${want.join(', ')}), got (${g.join(', ')})` +
        (g[0] < 0 ? ' (w < 0)' : ` (max error ${e.toExponential(2)})`),
    );
  }
}
function cmpStampRos(d, where, ns, stamp) {
  const sec = Number(ns / 1000000000n);
  const nsec = Number(ns % 1000000000n);
  if (!stamp || stamp.sec !== sec || stamp.nanosec !== nsec) {
    d.add(`${where}: expected {sec: ${sec}, nanosec: ${nsec}}, got ${fmt(stamp)}`);
  }
}
function cmpStampFx(d, where, ns, stamp) {
  const sec = Number(ns / 1000000000n);
  const nsec = Number(ns % 1000000000n);
  if (!stamp || stamp.sec !== sec || stamp.nsec !== nsec) {
    d.add(`${where}: expected {sec: ${sec}, nsec: ${nsec}}, got ${fmt(stamp)}`);
  }
}
// Deep equality for JSON values: every differing path (JSON pointer), or none.
function jsonDiffs(a, b, p = '', out = []) {
  if (a === b) return out;
  const short = (v) => ((s) => (s.length > 80 ? `${s.slice(0, 77)}...` : s))(fmt(v));
  if (
    typeof a !== typeof b ||
    a === null ||
    b === null ||
    typeof a !== 'object' ||
    Array.isArray(a) !== Array.isArray(b)
  ) {
    out.push(`${p || '/'}: expected ${short(a)}, got ${short(b)}`);
    return out;
  }
  for (const k of new Set([...Object.keys(a), ...Object.keys(b)])) {
    if (!(k in a)) out.push(`${p}/${k}: unexpected, got ${short(b[k])}`);
    else if (!(k in b)) out.push(`${p}/${k}: missing, expected ${short(a[k])}`);
    else jsonDiffs(a[k], b[k], `${p}/${k}`, out);
  }
  return out;
}
const jsonDiff = (a, b) => jsonDiffs(a, b)[0] || null;
const bytesEq = (a, b) => a.length === b.length && Buffer.from(a).equals(Buffer.from(b));

// ---------------------------------------------------------------------------------------------
// MCAP: framing walked here (opcode u8, length u64 LE), contents parsed with @mcap/core.

const MAGIC = Buffer.from([0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a]);
const OP = core.Opcode;
const OPNAME = Object.fromEntries(
  Object.entries(OP)
    .filter(([k]) => k !== 'MIN' && k !== 'MAX')
    .map(([k, v]) => [v, k]),
);
const MiB = 1024 * 1024;

const decompressHandlers = {
  zstd: (buf) => fzstd.decompress(buf),
  lz4: (buf, size) => lz4.decompress(buf, Number(size)),
};
function decompress(compression, buf, size) {
  if (compression === '') return buf;
  const h = decompressHandlers[compression];
  if (!h) throw new Error(`unknown compression '${compression}'`);
  return h(buf, size);
}

function walk(buf, start, end, where, stopAtFooter = false) {
  const out = [];
  let off = start;
  while (off < end) {
    if (off + 9 > end) throw new Error(`${where}: ${end - off} stray bytes at byte ${off}`);
    const op = buf[off];
    const len = buf.readBigUInt64LE(off + 1);
    if (BigInt(off) + 9n + len > BigInt(end)) {
      throw new Error(
        `${where}: record opcode 0x${op.toString(16)} at byte ${off}, length ${len}, runs past byte ${end}`,
      );
    }
    const total = 9 + Number(len);
    out.push({ op, off, total, name: OPNAME[op] || `opcode 0x${op.toString(16)}` });
    off += total;
    if (stopAtFooter && op === OP.FOOTER) break;
  }
  return out;
}
// One record through a fresh McapStreamReader (CRCs checked where the record has one).
function parseOne(bytes) {
  const r = new core.McapStreamReader({
    noMagicPrefix: true,
    includeChunks: true,
    validateCrcs: true,
    decompressHandlers,
  });
  r.append(bytes[0] === OP.FOOTER ? Buffer.concat([bytes, MAGIC]) : bytes);
  const rec = r.nextRecord();
  if (!rec) throw new Error('record did not parse');
  return rec;
}

// ---------------------------------------------------------------------------------------------
// The contract of docs/mcap.md for one run: topics, schemas, encodings.

function expectedChannels(run) {
  const ch = new Map(); // topic -> { schema, encoding, schemaEncoding, perRow }
  const ros = (topic, schema) =>
    ch.set(topic, { schema, encoding: 'cdr', schemaEncoding: 'ros2msg', perRow: true });
  const fx = (topic, schema, perRow) =>
    ch.set(topic, { schema, encoding: 'json', schemaEncoding: 'jsonschema', perRow });
  for (const u of run.uavs) {
    ros(`/${u}/pose`, 'geometry_msgs/msg/PoseStamped');
    ros(`/${u}/odom`, 'nav_msgs/msg/Odometry');
    ros(`/${u}/setpoint`, 'slung_msgs/msg/Setpoint');
  }
  if (run.bodies.includes('load')) ros('/load/pose', 'geometry_msgs/msg/PoseStamped');
  for (const c of run.cables) ros(`/${c}/wrench`, 'geometry_msgs/msg/WrenchStamped');
  if (run.bodies.includes('fw')) ros('/fixed_wing/pose', 'geometry_msgs/msg/PoseStamped');
  if (run.bodies.includes('net')) ros('/net/pose', 'geometry_msgs/msg/PoseStamped');
  fx('/tf', 'foxglove.FrameTransforms', true);
  fx('/scene', 'foxglove.SceneUpdate', true);
  fx('/scene/static', 'foxglove.SceneUpdate', false);
  fx('/events', 'slung.Event', false);
  fx('/events/log', 'foxglove.Log', false);
  for (const e of run.entities.keys())
    ch.set(`/log/${e}`, { schema: null, encoding: 'json', perRow: true });
  return ch;
}

// ROS 2 definitions (ros2/common_interfaces, rcl_interfaces; Setpoint from docs/mcap.md), as
// field lists "type name" to compare the parsed schemas with.
const ROS_DEFS = {
  'std_msgs/Header': ['time stamp', 'string frame_id'],
  'builtin_interfaces/Time': ['int32 sec', 'uint32 nanosec'],
  'geometry_msgs/Point': ['float64 x', 'float64 y', 'float64 z'],
  'geometry_msgs/Vector3': ['float64 x', 'float64 y', 'float64 z'],
  'geometry_msgs/Quaternion': ['float64 x', 'float64 y', 'float64 z', 'float64 w'],
  'geometry_msgs/Pose': ['geometry_msgs/Point position', 'geometry_msgs/Quaternion orientation'],
  'geometry_msgs/PoseStamped': ['std_msgs/Header header', 'geometry_msgs/Pose pose'],
  'geometry_msgs/Wrench': ['geometry_msgs/Vector3 force', 'geometry_msgs/Vector3 torque'],
  'geometry_msgs/WrenchStamped': ['std_msgs/Header header', 'geometry_msgs/Wrench wrench'],
  'geometry_msgs/Twist': ['geometry_msgs/Vector3 linear', 'geometry_msgs/Vector3 angular'],
  'geometry_msgs/PoseWithCovariance': ['geometry_msgs/Pose pose', 'float64[36] covariance'],
  'geometry_msgs/TwistWithCovariance': ['geometry_msgs/Twist twist', 'float64[36] covariance'],
  'nav_msgs/Odometry': [
    'std_msgs/Header header',
    'string child_frame_id',
    'geometry_msgs/PoseWithCovariance pose',
    'geometry_msgs/TwistWithCovariance twist',
  ],
  'slung_msgs/Setpoint': [
    'std_msgs/Header header',
    'geometry_msgs/Vector3 force',
    'float64 thrust',
    'geometry_msgs/Vector3 applied',
  ],
};
// `slung --version` of the binary that wrote the files (run mode), for Header.library.
let slungVersion = null;
const defFields = (def) =>
  def.definitions
    .filter((f) => !f.isConstant)
    .map((f) => `${f.type}${f.isArray ? `[${f.arrayLength ?? ''}]` : ''} ${f.name}`);

// ---------------------------------------------------------------------------------------------
// All checks of one file against its run folder.

async function checkFile(label, run, file, compression) {
  const buf = fs.readFileSync(file);
  const ctx = { buf };
  const need = (k) => {
    if (!ctx[k]) throw new Error(`not checked: needs the ${k} check to pass first`);
    return ctx[k];
  };
  const where = (off) => `byte ${off}`;

  // 1. Framing: magic, record sequence, sections, data section and summary CRCs.
  await check(`${label}: framing, magic and CRCs (data section, summary)`, (d) => {
    if (!buf.subarray(0, 8).equals(MAGIC))
      d.add(`leading magic: got ${buf.subarray(0, 8).toString('hex')}`);
    if (!buf.subarray(buf.length - 8).equals(MAGIC))
      d.add(`trailing magic: got ${buf.subarray(buf.length - 8).toString('hex')}`);
    const recs = walk(buf, 8, buf.length - 8, 'file', true);
    const last = recs[recs.length - 1];
    if (!last || last.op !== OP.FOOTER) throw new Error('no Footer record');
    if (last.off + last.total !== buf.length - 8)
      d.add(
        `Footer at ${where(last.off)} does not end at the trailing magic (${last.off + last.total} != ${buf.length - 8})`,
      );
    if (recs[0].op !== OP.HEADER) d.add(`first record is ${recs[0].name}, not Header`);
    const de = recs.findIndex((r) => r.op === OP.DATA_END);
    if (de < 0) throw new Error('no DataEnd record');
    if (recs.filter((r) => r.op === OP.DATA_END).length !== 1) d.add('more than one DataEnd record');
    const data = recs.slice(0, de);
    const summary = recs.slice(de + 1, recs.length - 1);
    const dataOps = [
      OP.HEADER,
      OP.SCHEMA,
      OP.CHANNEL,
      OP.CHUNK,
      OP.MESSAGE_INDEX,
      OP.ATTACHMENT,
      OP.METADATA,
    ];
    const sumOps = [
      OP.SCHEMA,
      OP.CHANNEL,
      OP.CHUNK_INDEX,
      OP.ATTACHMENT_INDEX,
      OP.METADATA_INDEX,
      OP.STATISTICS,
      OP.SUMMARY_OFFSET,
    ];
    data.forEach((r, i) => {
      if (!dataOps.includes(r.op) || (r.op === OP.HEADER && i > 0))
        d.add(`data section: ${r.name} at ${where(r.off)} (messages belong in chunks)`);
    });
    summary.forEach((r) => {
      if (!sumOps.includes(r.op)) d.add(`summary: ${r.name} at ${where(r.off)}`);
    });
    for (const r of recs) {
      try {
        r.rec = parseOne(buf.subarray(r.off, r.off + r.total));
      } catch (e) {
        d.add(`${r.name} at ${where(r.off)}: ${e.message}`);
      }
    }
    const dataEnd = recs[de];
    const footer = last.rec;
    const dcrc = crc.crc32(buf.subarray(0, dataEnd.off));
    if (dataEnd.rec) {
      if (dataEnd.rec.dataSectionCrc === 0)
        d.add(`DataEnd at ${where(dataEnd.off)}: data_section_crc is 0 (not written)`);
      else if (dataEnd.rec.dataSectionCrc !== dcrc)
        d.add(
          `DataEnd at ${where(dataEnd.off)}: data_section_crc ${dataEnd.rec.dataSectionCrc}, CRC-32 of bytes 0..${dataEnd.off} is ${dcrc}`,
        );
    }
    let info = '';
    if (footer) {
      const sStart = summary.length ? summary[0].off : 0;
      const so = summary.find((r) => r.op === OP.SUMMARY_OFFSET);
      if (footer.summaryStart !== BigInt(sStart))
        d.add(`Footer.summary_start ${footer.summaryStart}, first summary record at ${sStart}`);
      if (footer.summaryOffsetStart !== BigInt(so ? so.off : 0))
        d.add(
          `Footer.summary_offset_start ${footer.summaryOffsetStart}, first SummaryOffset at ${so ? so.off : 0}`,
        );
      if (!summary.length) d.add('no summary section');
      const scrc = crc.crc32(buf.subarray(sStart, last.off + 9 + 16));
      if (footer.summaryCrc === 0) d.add('Footer.summary_crc is 0 (not written)');
      else if (footer.summaryCrc !== scrc)
        d.add(
          `Footer.summary_crc ${footer.summaryCrc}, CRC-32 of bytes ${sStart}..${last.off + 25} is ${scrc}`,
        );
      info =
        `${recs.length} top-level records (${data.length} data, ${summary.length} summary), ${buf.length} bytes, ` +
        `data CRC ${dcrc.toString(16)}, summary CRC ${scrc.toString(16)}`;
    }
    // Summary offsets: one per group, each group one contiguous run of its opcode.
    const groups = new Map();
    for (const r of summary) {
      if (r.op === OP.SUMMARY_OFFSET) continue;
      const g = groups.get(r.op);
      if (!g) groups.set(r.op, { start: r.off, end: r.off + r.total, n: 1 });
      else if (g.end !== r.off)
        d.add(`summary: ${r.name} at ${where(r.off)} is not contiguous with the other ${r.name} records`);
      else {
        g.end = r.off + r.total;
        g.n++;
      }
    }
    const offs = summary.filter((r) => r.op === OP.SUMMARY_OFFSET && r.rec).map((r) => r.rec);
    for (const [op, g] of groups) {
      const o = offs.filter((x) => x.groupOpcode === op);
      if (o.length !== 1) {
        d.add(`${o.length} SummaryOffset records for group ${OPNAME[op]}`);
        continue;
      }
      if (o[0].groupStart !== BigInt(g.start) || o[0].groupLength !== BigInt(g.end - g.start)) {
        d.add(
          `SummaryOffset ${OPNAME[op]}: start ${o[0].groupStart} length ${o[0].groupLength}, records at ${g.start} length ${g.end - g.start}`,
        );
      }
    }
    for (const o of offs)
      if (!groups.has(o.groupOpcode)) d.add(`SummaryOffset for absent group ${o.groupOpcode}`);
    ctx.framing = { recs, data, summary, footer, dataEnd };
    return info;
  });

  // 2. Chunks and their message indexes, walked and decompressed here.
  await check(`${label}: chunks (${compression}, CRC, sizes, times) and message indexes`, (d) => {
    const { data } = need('framing');
    const chunks = [];
    const messages = [];
    const knownChannels = new Map();
    const knownSchemas = new Map();
    for (let i = 0; i < data.length; i++) {
      const r = data[i];
      if (r.op === OP.SCHEMA && r.rec) knownSchemas.set(r.rec.id, r.rec);
      if (r.op === OP.CHANNEL && r.rec) knownChannels.set(r.rec.id, r.rec);
      if (r.op !== OP.CHUNK || !r.rec) continue;
      const c = r.rec;
      const at = `Chunk at ${where(r.off)}`;
      if (c.compression !== (compression === 'none' ? '' : compression))
        d.add(`${at}: compression '${c.compression}', expected '${compression}'`);
      let raw;
      try {
        raw = decompress(c.compression, c.records, c.uncompressedSize);
      } catch (e) {
        d.add(`${at}: ${c.compression} decompression failed: ${e.message}`);
        continue;
      }
      raw = Buffer.from(raw.buffer, raw.byteOffset, raw.length);
      if (BigInt(raw.length) !== c.uncompressedSize)
        d.add(`${at}: decompressed to ${raw.length} bytes, uncompressed_size says ${c.uncompressedSize}`);
      const ccrc = crc.crc32(raw);
      if (c.uncompressedCrc === 0) d.add(`${at}: uncompressed_crc is 0 (not written)`);
      else if (c.uncompressedCrc !== ccrc)
        d.add(`${at}: uncompressed_crc ${c.uncompressedCrc}, CRC-32 of its records ${ccrc}`);
      const inner = walk(raw, 0, raw.length, `${at} (decompressed)`);
      const mine = [];
      for (const ir of inner) {
        let rec;
        try {
          // A message needs its channel to parse with the stream reader: its fixed fields here.
          rec =
            ir.op === OP.MESSAGE
              ? {
                  type: 'Message',
                  channelId: raw.readUInt16LE(ir.off + 9),
                  sequence: raw.readUInt32LE(ir.off + 11),
                  logTime: raw.readBigUInt64LE(ir.off + 15),
                  publishTime: raw.readBigUInt64LE(ir.off + 23),
                  data: raw.subarray(ir.off + 31, ir.off + ir.total),
                }
              : parseOne(raw.subarray(ir.off, ir.off + ir.total));
          if (ir.op === OP.MESSAGE && ir.total < 9 + 22)
            throw new Error(`Message record of ${ir.total} bytes`);
        } catch (e) {
          d.add(`${at}, record at chunk offset ${ir.off}: ${e.message}`);
          continue;
        }
        if (rec.type === 'Schema') knownSchemas.set(rec.id, rec);
        else if (rec.type === 'Channel') {
          if (rec.schemaId !== 0 && !knownSchemas.has(rec.schemaId))
            d.add(`${at}: Channel ${rec.id} before its Schema ${rec.schemaId}`);
          knownChannels.set(rec.id, rec);
        } else if (rec.type === 'Message') {
          if (!knownChannels.has(rec.channelId))
            d.add(
              `${at}: Message at chunk offset ${ir.off} on channel ${rec.channelId} before its Channel record`,
            );
          mine.push({ ...rec, offset: BigInt(ir.off) });
        } else d.add(`${at}: ${rec.type} record inside a chunk`);
      }
      let lo = null;
      let hi = null;
      for (const m of mine) {
        if (lo === null || m.logTime < lo) lo = m.logTime;
        if (hi === null || m.logTime > hi) hi = m.logTime;
      }
      if (mine.length && (c.messageStartTime !== lo || c.messageEndTime !== hi)) {
        d.add(
          `${at}: message_start/end_time ${c.messageStartTime}..${c.messageEndTime}, its messages ${lo}..${hi}`,
        );
      }
      // The message indexes right after the chunk: one per channel, (log_time, offset) of each message.
      const idx = new Map();
      let j = i + 1;
      for (; j < data.length && data[j].op === OP.MESSAGE_INDEX; j++) {
        const mi = data[j].rec;
        if (!mi) continue;
        if (idx.has(mi.channelId)) d.add(`${at}: two MessageIndex records for channel ${mi.channelId}`);
        idx.set(mi.channelId, { off: data[j].off, rec: mi });
      }
      const byCh = new Map();
      for (const m of mine) {
        if (!byCh.has(m.channelId)) byCh.set(m.channelId, []);
        byCh.get(m.channelId).push(m);
      }
      for (const [id, ms] of byCh) {
        const mi = idx.get(id);
        if (!mi) {
          d.add(`${at}: no MessageIndex for channel ${id} (${ms.length} messages)`);
          continue;
        }
        const want = ms
          .map((m) => `${m.logTime}@${m.offset}`)
          .sort()
          .join();
        const got = mi.rec.records
          .map(([t, o]) => `${t}@${o}`)
          .sort()
          .join();
        if (want !== got)
          d.add(
            `MessageIndex at ${where(mi.off)} (channel ${id}): ${mi.rec.records.length} entries do not match the ${ms.length} messages of the chunk`,
          );
        for (let k = 1; k < mi.rec.records.length; k++) {
          if (mi.rec.records[k][0] < mi.rec.records[k - 1][0]) {
            d.add(`MessageIndex at ${where(mi.off)}: not sorted by log time (entry ${k})`);
            break;
          }
        }
      }
      for (const id of idx.keys())
        if (!byCh.has(id))
          d.add(`${at}: MessageIndex for channel ${id}, which has no message in the chunk`);
      const idxEnd = j < data.length ? data[j].off : data[j - 1].off + data[j - 1].total;
      chunks.push({
        off: r.off,
        total: r.total,
        rec: c,
        raw: raw.length,
        idx,
        idxStart: r.off + r.total,
        idxEnd,
        n: mine.length,
      });
      for (const m of mine) messages.push({ ...m, chunk: r.off });
    }
    if (!chunks.length) d.add('no chunks');
    const sizes = chunks.map((c) => c.raw);
    chunks.slice(0, -1).forEach((c) => {
      if (c.raw < 0.5 * MiB || c.raw > 1.5 * MiB)
        d.add(`Chunk at ${where(c.off)}: ${c.raw} bytes of records, docs/mcap.md says about 1 MiB`);
    });
    if (chunks.length && chunks[chunks.length - 1].raw > 1.5 * MiB)
      d.add(`last chunk: ${chunks[chunks.length - 1].raw} bytes`);
    ctx.chunks = { chunks, messages, channels: knownChannels, schemas: knownSchemas };
    const comp = chunks.reduce((s, c) => s + c.rec.records.length, 0);
    return (
      `${chunks.length} chunks, ${messages.length} messages, ${Math.min(...sizes)}..${Math.max(...sizes)} B uncompressed each, ` +
      `${(comp / sizes.reduce((a, b) => a + b, 0)).toFixed(3)} compressed/raw`
    );
  });

  // 3. Summary indexes point at what they say, and the summary repeats the schemas and channels.
  await check(`${label}: summary (chunk, attachment, metadata indexes; schemas; channels)`, (d) => {
    const { data, summary } = need('framing');
    const { chunks, channels, schemas } = need('chunks');
    const sum = (op) => summary.filter((r) => r.op === op && r.rec).map((r) => r.rec);
    const cis = sum(OP.CHUNK_INDEX);
    if (cis.length !== chunks.length) d.add(`${cis.length} ChunkIndex records for ${chunks.length} chunks`);
    for (const c of chunks) {
      const ci = cis.filter((x) => x.chunkStartOffset === BigInt(c.off));
      if (ci.length !== 1) {
        d.add(`${ci.length} ChunkIndex records for the chunk at ${where(c.off)}`);
        continue;
      }
      const x = ci[0];
      const at = `ChunkIndex of the chunk at ${where(c.off)}`;
      const want = {
        messageStartTime: c.rec.messageStartTime,
        messageEndTime: c.rec.messageEndTime,
        chunkLength: BigInt(c.total),
        messageIndexLength: BigInt(c.idxEnd - c.idxStart),
        compression: c.rec.compression,
        compressedSize: BigInt(c.rec.records.length),
        uncompressedSize: c.rec.uncompressedSize,
      };
      for (const [k, v] of Object.entries(want))
        if (x[k] !== v) d.add(`${at}: ${k} ${fmt(x[k])}, expected ${fmt(v)}`);
      const wantIdx = [...c.idx]
        .map(([id, m]) => `${id}:${m.off}`)
        .sort()
        .join();
      const gotIdx = [...x.messageIndexOffsets]
        .map(([id, o]) => `${id}:${o}`)
        .sort()
        .join();
      if (wantIdx !== gotIdx)
        d.add(`${at}: message_index_offsets {${gotIdx}}, the message indexes are at {${wantIdx}}`);
    }
    for (const [op, iop, keys] of [
      [OP.ATTACHMENT, OP.ATTACHMENT_INDEX, ['logTime', 'createTime', 'name', 'mediaType']],
      [OP.METADATA, OP.METADATA_INDEX, ['name']],
    ]) {
      const recs = data.filter((r) => r.op === op && r.rec);
      const idx = sum(iop);
      if (idx.length !== recs.length)
        d.add(`${idx.length} ${OPNAME[iop]} records for ${recs.length} ${OPNAME[op]} records`);
      for (const r of recs) {
        const x = idx.filter((i) => i.offset === BigInt(r.off));
        if (x.length !== 1) {
          d.add(`${x.length} ${OPNAME[iop]} records for the ${OPNAME[op]} at ${where(r.off)}`);
          continue;
        }
        if (x[0].length !== BigInt(r.total))
          d.add(`${OPNAME[iop]} '${x[0].name}': length ${x[0].length}, record is ${r.total} bytes`);
        for (const k of keys)
          if (x[0][k] !== r.rec[k])
            d.add(`${OPNAME[iop]} at offset ${r.off}: ${k} ${fmt(x[0][k])}, record has ${fmt(r.rec[k])}`);
        if (op === OP.ATTACHMENT && x[0].dataSize !== BigInt(r.rec.data.length))
          d.add(
            `AttachmentIndex '${x[0].name}': data_size ${x[0].dataSize}, data is ${r.rec.data.length} bytes`,
          );
      }
    }
    const sSchemas = sum(OP.SCHEMA);
    const sChannels = sum(OP.CHANNEL);
    if (sSchemas.length !== schemas.size)
      d.add(`summary repeats ${sSchemas.length} of ${schemas.size} schemas`);
    if (sChannels.length !== channels.size)
      d.add(`summary repeats ${sChannels.length} of ${channels.size} channels`);
    for (const s of sSchemas) {
      const o = schemas.get(s.id);
      if (!o || o.name !== s.name || o.encoding !== s.encoding || !bytesEq(o.data, s.data))
        d.add(`summary Schema ${s.id} (${s.name}) differs from the data section's`);
    }
    for (const c of sChannels) {
      const o = channels.get(c.id);
      if (
        !o ||
        o.topic !== c.topic ||
        o.schemaId !== c.schemaId ||
        o.messageEncoding !== c.messageEncoding ||
        fmt(o.metadata) !== fmt(c.metadata)
      )
        d.add(`summary Channel ${c.id} (${c.topic}) differs from the data section's`);
    }
    return (
      `${cis.length} chunk indexes, ${sum(OP.ATTACHMENT_INDEX).length} attachment indexes, ` +
      `${sum(OP.METADATA_INDEX).length} metadata indexes, ${sSchemas.length} schemas, ${sChannels.length} channels`
    );
  });

  // 4. A full pass with McapStreamReader, CRCs validated (chunks, and every record that has one).
  await check(`${label}: McapStreamReader full pass (validateCrcs)`, (d) => {
    const reader = new core.McapStreamReader({ validateCrcs: true, decompressHandlers });
    reader.append(buf);
    const counts = {};
    const messages = [];
    const schemas = new Map();
    const channels = new Map();
    let header = null;
    for (let rec; (rec = reader.nextRecord());) {
      counts[rec.type] = (counts[rec.type] || 0) + 1;
      if (rec.type === 'Message') messages.push(rec);
      else if (rec.type === 'Header') header = rec;
      else if (rec.type === 'Schema') schemas.set(rec.id, rec);
      else if (rec.type === 'Channel') channels.set(rec.id, rec);
      else if (rec.type === 'Unknown') d.add(`unknown record opcode ${rec.opcode}`);
    }
    if (!reader.done())
      d.add(
        `the reader did not reach the footer and trailing magic (${reader.bytesRemaining()} bytes left)`,
      );
    if (!header) d.add('no Header');
    else {
      if (header.profile !== 'ros2') d.add(`Header.profile '${header.profile}', expected 'ros2'`);
      if (!/^slung \S+$/.test(header.library))
        d.add(`Header.library '${header.library}', expected 'slung VERSION'`);
      else if (slungVersion && header.library !== slungVersion)
        d.add(`Header.library '${header.library}', slung --version says '${slungVersion}'`);
    }
    ctx.stream = { messages, schemas, channels, header, counts };
    return (
      `${messages.length} messages, ${Object.entries(counts)
        .map(([k, v]) => `${v} ${k}`)
        .join(', ')}; ` + `library '${header && header.library}', profile '${header && header.profile}'`
    );
  });

  // Without a clean stream pass, the value checks go on with the messages walked from the chunks.
  if (!ctx.stream && ctx.chunks) {
    const hdr = ctx.framing.recs[0].rec;
    ctx.stream = {
      messages: ctx.chunks.messages,
      schemas: ctx.chunks.schemas,
      channels: ctx.chunks.channels,
      header: hdr,
      counts: {},
    };
    console.log(
      `     ${label}: the checks below use the messages walked from the chunks (the stream pass failed)`,
    );
  }

  // 5. McapIndexedReader from the summary; a full indexed read equals the stream pass.
  const readable = {
    size: async () => BigInt(buf.length),
    read: async (offset, size) => {
      if (offset + size > BigInt(buf.length)) throw new Error(`read past the end: ${offset}+${size}`);
      return buf.subarray(Number(offset), Number(offset + size));
    },
  };
  await check(`${label}: McapIndexedReader from the summary; full indexed read`, async (d) => {
    const { messages } = need('stream');
    const ir = await core.McapIndexedReader.Initialize({ readable, decompressHandlers });
    if (!ir.statistics) d.add('no Statistics record');
    if (ir.dataSectionCrc === undefined) d.add('reader found no data section CRC');
    if (ir.chunkIndexes.length === 0) d.add('no chunk indexes');
    let n = 0;
    const seen = new Map();
    let prev = -1n;
    let unordered = 0;
    for await (const m of ir.readMessages({ validateCrcs: true })) {
      n++;
      if (m.logTime < prev) unordered++;
      prev = m.logTime;
      const k = `${m.channelId}@${m.logTime}`;
      seen.set(k, (seen.get(k) || 0) + 1);
    }
    if (unordered) d.add(`${unordered} messages out of log-time order in the indexed read`);
    if (n !== messages.length) d.add(`indexed read: ${n} messages, stream pass ${messages.length}`);
    for (const m of messages) {
      const k = `${m.channelId}@${m.logTime}`;
      const c = seen.get(k);
      if (!c) {
        d.add(`message on channel ${m.channelId} at ${m.logTime} missing from the indexed read`);
        continue;
      }
      seen.set(k, c - 1);
    }
    ctx.indexed = ir;
    return (
      `${ir.chunkIndexes.length} chunk indexes, ${ir.channelsById.size} channels, ${ir.schemasById.size} schemas, ` +
      `${n} messages read in log-time order`
    );
  });

  // 6. Statistics against what a full read counts and the log's first and last rows.
  await check(`${label}: statistics`, (d) => {
    const { messages, channels, schemas } = need('stream');
    const { framing } = ctx;
    const ir = need('indexed');
    const st = ir.statistics;
    if (!st) throw new Error('no Statistics record');
    const per = new Map();
    for (const m of messages) per.set(m.channelId, (per.get(m.channelId) || 0n) + 1n);
    const count = (op) => framing.data.filter((r) => r.op === op).length;
    const want = {
      messageCount: BigInt(messages.length),
      schemaCount: schemas.size,
      channelCount: channels.size,
      attachmentCount: count(OP.ATTACHMENT),
      metadataCount: count(OP.METADATA),
      chunkCount: count(OP.CHUNK),
      messageStartTime: run.ns[0],
      messageEndTime: run.ns[run.n - 1],
    };
    for (const [k, v] of Object.entries(want))
      if (st[k] !== v) d.add(`Statistics.${k}: ${fmt(st[k])}, expected ${fmt(v)}`);
    for (const [id, ch] of channels) {
      const got = st.channelMessageCounts.get(id);
      const w = per.get(id) || 0n;
      if (got !== w && !(got === undefined && w === 0n))
        d.add(`Statistics.channel_message_counts[${id} ${ch.topic}]: ${fmt(got)}, read ${w}`);
    }
    for (const id of st.channelMessageCounts.keys())
      if (!channels.has(id)) d.add(`Statistics.channel_message_counts has unknown channel ${id}`);
    return (
      `${st.messageCount} messages on ${st.channelCount} channels, ${st.chunkCount} chunks, ` +
      `${st.attachmentCount} attachments, ${st.metadataCount} metadata, times ${st.messageStartTime}..${st.messageEndTime} ns`
    );
  });

  // 7. Channels: the topics, schemas and encodings of docs/mcap.md; per-row counts and times.
  await check(`${label}: channels, schemas and message counts/times`, (d) => {
    const { messages, channels, schemas } = need('stream');
    const want = expectedChannels(run);
    const byTopic = new Map();
    for (const [id, ch] of channels) {
      if (byTopic.has(ch.topic)) d.add(`two channels on ${ch.topic}`);
      byTopic.set(ch.topic, { ch, id, msgs: [] });
    }
    for (const m of messages) {
      const t = channels.get(m.channelId);
      if (t) byTopic.get(t.topic).msgs.push(m);
    }
    for (const t of want.keys()) if (!byTopic.has(t)) d.add(`missing channel ${t}`);
    for (const t of byTopic.keys()) if (!want.has(t)) d.add(`unexpected channel ${t}`);
    const events = run.summary.events || [];
    let perRow = 0;
    for (const [topic, w] of want) {
      const got = byTopic.get(topic);
      if (!got) continue;
      const s = schemas.get(got.ch.schemaId);
      if (got.ch.messageEncoding !== w.encoding)
        d.add(`${topic}: message encoding '${got.ch.messageEncoding}', expected '${w.encoding}'`);
      if (w.schema) {
        if (!s) d.add(`${topic}: no schema (schema id ${got.ch.schemaId})`);
        else if (s.name !== w.schema || s.encoding !== w.schemaEncoding)
          d.add(
            `${topic}: schema '${s.name}' (${s.encoding}), expected '${w.schema}' (${w.schemaEncoding})`,
          );
      }
      for (const m of got.msgs)
        if (m.publishTime !== m.logTime) {
          d.add(`${topic}: publish time ${m.publishTime} != log time ${m.logTime}`);
          break;
        }
      let wantTimes;
      if (w.perRow) {
        wantTimes = run.ns;
        perRow++;
      } else if (topic === '/scene/static') wantTimes = [run.ns[0]];
      else wantTimes = events.map((e) => BigInt(Math.round(e.t * 1e9)));
      if (got.msgs.length !== wantTimes.length) {
        d.add(
          `${topic}: ${got.msgs.length} messages, expected ${wantTimes.length} (${w.perRow ? 'log.csv rows' : topic === '/scene/static' ? 'once' : 'summary.json events'})`,
        );
        continue;
      }
      for (let i = 0; i < wantTimes.length; i++) {
        if (got.msgs[i].logTime !== wantTimes[i]) {
          d.add(
            `${topic}: message ${i} at ${got.msgs[i].logTime} ns, expected ${wantTimes[i]} (row/event ${i})`,
          );
          break;
        }
      }
    }
    ctx.topics = byTopic;
    return `${byTopic.size} channels (${perRow} per-row x ${run.n} rows, ${events.length} events), ${schemas.size} schemas`;
  });

  // 8. ROS 2 channels: schemas parse and match the ROS 2 definitions; CDR decodes; values.
  await check(`${label}: ROS 2 schemas (ros2msg) match the ROS 2 message definitions`, (d) => {
    const { schemas } = need('stream');
    let n = 0;
    for (const s of schemas.values()) {
      if (s.encoding !== 'ros2msg') continue;
      n++;
      const text = Buffer.from(s.data).toString('utf8');
      let defs;
      try {
        defs = rosmsg.parse(text, { ros2: true });
      } catch (e) {
        d.add(`schema ${s.name}: does not parse: ${e.message}`);
        continue;
      }
      const top = s.name.replace('/msg/', '/');
      const seps = text.split('\n').filter((l) => /^=+$/.test(l));
      if (seps.some((l) => l.length !== 80)) d.add(`schema ${s.name}: a separator line is not 80 '='`);
      const msgLines = text.split('\n').filter((l) => l.startsWith('MSG: '));
      if (msgLines.length !== seps.length)
        d.add(`schema ${s.name}: ${seps.length} separators, ${msgLines.length} 'MSG:' lines`);
      for (const [i, def] of defs.entries()) {
        const name = i === 0 ? top : def.name;
        const w = ROS_DEFS[name];
        if (!w) {
          d.add(`schema ${s.name}: unexpected type ${name}`);
          continue;
        }
        const got = defFields(def);
        if (got.join(';') !== w.join(';'))
          d.add(`schema ${s.name}, type ${name}: fields [${got.join('; ')}], ROS 2 has [${w.join('; ')}]`);
      }
      // Every type it uses is defined once.
      const defined = new Set([top, ...defs.slice(1).map((x) => x.name)]);
      const used = new Set();
      const visit = (name) => {
        const w = ROS_DEFS[name] || [];
        for (const f of w) {
          const t = f.split(' ')[0].replace(/\[.*\]$/, '');
          if (t.includes('/') && !used.has(t)) {
            used.add(t);
            visit(t);
          }
        }
      };
      visit(top);
      for (const t of used)
        if (!defined.has(t)) d.add(`schema ${s.name}: uses ${t} but does not define it`);
      if (defined.size !== defs.length) d.add(`schema ${s.name}: a type is defined twice`);
      if (top === 'slung_msgs/Setpoint') {
        // Its own text (before the first separator) is docs/mcap.md's.
        const own = text.split('\n' + '='.repeat(80))[0].trimEnd();
        const doc = fs
          .readFileSync(path.join(root, 'docs/mcap.md'), 'utf8')
          .match(/`slung_msgs\/msg\/Setpoint` \(its text[\s\S]*?```\n([\s\S]*?)```/);
        if (!doc) d.add('docs/mcap.md: no Setpoint text found');
        else if (doc[1].trimEnd() !== own)
          d.add(
            `schema slung_msgs/msg/Setpoint: its text differs from docs/mcap.md's: ${JSON.stringify(own)}`,
          );
      }
    }
    return `${n} ros2msg schemas; Setpoint text as docs/mcap.md`;
  });

  await check(`${label}: ROS 2 messages (CDR) decode and equal log.csv`, (d) => {
    const { schemas } = need('stream');
    const byTopic = need('topics');
    const readers = new Map();
    const reader = (ch) => {
      if (!readers.has(ch.schemaId)) {
        const s = schemas.get(ch.schemaId);
        readers.set(
          ch.schemaId,
          new ros2ser.MessageReader(rosmsg.parse(Buffer.from(s.data).toString('utf8'), { ros2: true })),
        );
      }
      return readers.get(ch.schemaId);
    };
    const rowOf = new Map(run.ns.map((t, i) => [t, i]));
    let decoded = 0;
    const noOmega = run.uavs.filter((u) => !run.has(`${u}.omega.x`));
    for (const [topic, { ch, msgs }] of byTopic) {
      if (ch.messageEncoding !== 'cdr') continue;
      let r;
      try {
        r = reader(ch);
      } catch (e) {
        d.add(`${topic}: no reader for its schema: ${e.message}`);
        continue;
      }
      const m1 = topic.match(/^\/(uav\d+|load|fixed_wing|net|cable\d+)\/(pose|odom|setpoint|wrench)$/);
      if (!m1) continue;
      const ent = m1[1] === 'fixed_wing' ? 'fw' : m1[1];
      const kind = m1[2];
      for (const m of msgs) {
        const row = rowOf.get(m.logTime);
        const at = `${topic} @${m.logTime} ns (row ${row})`;
        const data = Buffer.from(m.data);
        if (data.length < 4 || data[0] !== 0 || data[1] !== 1 || data[2] !== 0 || data[3] !== 0) {
          d.add(
            `${at}: encapsulation ${data.subarray(0, 4).toString('hex')}, expected 00010000 (plain CDR, little endian)`,
          );
        }
        let msg;
        try {
          msg = r.readMessage(data);
        } catch (e) {
          d.add(`${at}: CDR decode failed: ${e.message}`);
          continue;
        }
        if (r.lastReadHadTrailingBytes())
          d.add(`${at}: ${data.length - r.lastReadByteLength()} trailing bytes after the message`);
        decoded++;
        if (row === undefined) continue; // the count/time check reports it
        cmpStampRos(d, `${at} header.stamp`, m.logTime, msg.header && msg.header.stamp);
        cmpExact(d, `${at} header.frame_id`, 'map', msg.header && msg.header.frame_id);
        if (kind === 'pose' || kind === 'odom') {
          const pose = kind === 'pose' ? msg.pose : msg.pose && msg.pose.pose;
          const q = attOf(run, ent, row);
          cmpVecExact(d, `${at} pose.position`, posOf(run, ent, row), pose && pose.position);
          cmpQuat(d, `${at} pose.orientation`, q, pose && pose.orientation);
          if (kind === 'odom') {
            cmpExact(d, `${at} child_frame_id`, ent, msg.child_frame_id);
            const vb = qrot(qconj(q), enu(...vecOf(run, `${ent}.v`, row)));
            cmpVecRel(d, `${at} twist.twist.linear (body FLU)`, vb, msg.twist.twist.linear, 1e-9);
            const w = run.has(`${ent}.omega.x`) ? vecOf(run, `${ent}.omega`, row) : [0, 0, 0];
            cmpVecExact(
              d,
              `${at} twist.twist.angular (FLU)`,
              [w[0], -w[1], -w[2]],
              msg.twist.twist.angular,
            );
            for (const [k, cov] of [
              ['pose', msg.pose.covariance],
              ['twist', msg.twist.covariance],
            ]) {
              if (!cov || cov.length !== 36 || Array.from(cov).some((v) => v !== 0))
                d.add(`${at} ${k}.covariance: not 36 zeros`);
            }
          }
        } else if (kind === 'setpoint') {
          const F = vecOf(run, `${ent}.cmd.F`, row);
          cmpVecExact(d, `${at} force`, enu(...F), msg.force);
          if (!(Math.abs(msg.thrust - norm(F)) <= 1e-14 * norm(F)))
            d.add(`${at} thrust: expected |cmd.F| = ${norm(F)}, got ${msg.thrust}`);
          cmpVecExact(d, `${at} applied`, enu(...vecOf(run, `${ent}.thrust`, row)), msg.applied);
        } else if (kind === 'wrench') {
          const a = vecOf(run, `${ent}.a`, row);
          const b = vecOf(run, `${ent}.b`, row);
          const ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
          const T = run.col[`${ent}.tension`][row];
          const L = norm(ab);
          const f = L > 0 ? ab.map((x) => (T * x) / L) : [0, 0, 0];
          cmpVecRel(d, `${at} wrench.force`, enu(...f), msg.wrench && msg.wrench.force, 1e-9);
          cmpVecExact(d, `${at} wrench.torque`, [0, 0, 0], msg.wrench && msg.wrench.torque);
        }
      }
    }
    return (
      `${decoded} CDR messages decoded and compared` +
      (noOmega.length
        ? `; no ${noOmega.map((u) => `${u}.omega`).join(', ')} in log.csv: odom angular rate expected 0`
        : '')
    );
  });

  // 9. Foxglove channels: every field a file's schema names is a field of the schema
  // @foxglove/schemas publishes; every message validates against the published schema; values.
  const ajv = new Ajv({ allErrors: true, strict: false });
  const ajv2020 = new Ajv2020({ allErrors: true, strict: false });
  // A schema that names draft 2020-12 is compiled as one; the others (Foxglove's) as draft-07.
  const compile = (js) => (String(js.$schema || '').includes('2020-12') ? ajv2020 : ajv).compile(js);
  const fxValidators = {};
  for (const k of ['FrameTransforms', 'SceneUpdate', 'Log'])
    fxValidators[`foxglove.${k}`] = ajv.compile(fxSchemas[k]);
  await check(
    `${label}: JSON schemas (foxglove.* name only fields of @foxglove/schemas'; all compile)`,
    (d) => {
      const { schemas } = need('stream');
      let n = 0;
      for (const s of schemas.values()) {
        if (s.encoding !== 'jsonschema') continue;
        n++;
        let js;
        try {
          js = JSON.parse(Buffer.from(s.data).toString('utf8'));
        } catch (e) {
          d.add(`schema ${s.name}: not JSON: ${e.message}`);
          continue;
        }
        if (s.name.startsWith('foxglove.')) {
          const pub = fxSchemas[s.name.slice('foxglove.'.length)];
          if (!pub) {
            d.add(`schema ${s.name}: not in @foxglove/schemas`);
            continue;
          }
          // Walk the file's schema: each property (and array item) must exist in the published one.
          const walk = (ours, theirs, at) => {
            if (!ours || typeof ours !== 'object') return;
            if (ours.properties) {
              for (const [k, v] of Object.entries(ours.properties)) {
                const t = theirs && theirs.properties && theirs.properties[k];
                if (!t) d.add(`schema ${s.name}: ${at}.${k} is not a field of @foxglove/schemas' ${s.name}`);
                else walk(v, t, `${at}.${k}`);
              }
            }
            if (ours.items) walk(ours.items, theirs && theirs.items, `${at}[]`);
          };
          walk(js, pub, s.name);
          try {
            compile(js);
          } catch (e) {
            d.add(`schema ${s.name}: ajv cannot compile it: ${e.message}`);
          }
        } else {
          try {
            compile(js);
          } catch (e) {
            d.add(`schema ${s.name}: ajv cannot compile it: ${e.message}`);
          }
        }
      }
      return `${n} jsonschema schemas`;
    },
  );

  await check(
    `${label}: Foxglove messages (/tf, /scene, /scene/static, /events/log) validate and equal log.csv`,
    (d) => {
      const { schemas } = need('stream');
      const byTopic = need('topics');
      const rowOf = new Map(run.ns.map((t, i) => [t, i]));
      const counts = {};
      const own = new Map();
      const ownValidator = (s) => {
        if (!own.has(s.id)) {
          try {
            own.set(s.id, compile(JSON.parse(Buffer.from(s.data).toString('utf8'))));
          } catch {
            own.set(s.id, null); // reported by the schema check
          }
        }
        return own.get(s.id);
      };
      const decode = (topic, m) => {
        const at = `${topic} @${m.logTime} ns (row ${rowOf.get(m.logTime)})`;
        let msg;
        try {
          msg = JSON.parse(Buffer.from(m.data).toString('utf8'));
        } catch (e) {
          d.add(`${at}: not JSON: ${e.message}`);
          return [at, null];
        }
        const s = schemas.get(byTopic.get(topic).ch.schemaId);
        const v = s && fxValidators[s.name];
        if (v && !v(msg)) d.add(`${at}: fails ${s.name} of @foxglove/schemas: ${ajv.errorsText(v.errors)}`);
        const own = s && ownValidator(s);
        if (own && !own(msg))
          d.add(`${at}: fails the file's own schema ${s.name}: ${ajv.errorsText(own.errors)}`);
        counts[topic] = (counts[topic] || 0) + 1;
        return [at, msg];
      };
      // /tf: one transform map -> body per body.
      for (const m of (byTopic.get('/tf') || { msgs: [] }).msgs) {
        const [at, msg] = decode('/tf', m);
        const row = rowOf.get(m.logTime);
        if (!msg || row === undefined) continue;
        const tf = msg.transforms || [];
        const kids = tf.map((x) => x.child_frame_id);
        if (kids.slice().sort().join() !== run.bodies.slice().sort().join()) {
          d.add(`${at}: child frames [${kids}], bodies [${run.bodies}]`);
          continue;
        }
        for (const x of tf) {
          const b = x.child_frame_id;
          cmpExact(d, `${at} ${b} parent_frame_id`, 'map', x.parent_frame_id);
          cmpStampFx(d, `${at} ${b} timestamp`, m.logTime, x.timestamp);
          cmpVecExact(d, `${at} ${b} translation`, posOf(run, b, row), x.translation);
          cmpQuat(d, `${at} ${b} rotation`, attOf(run, b, row), x.rotation);
        }
      }
      // /scene: entity `cables`, a line a -> b per cable, coloured by tension (docs/mcap.md):
      // blue when slack, green at t_ref = g m / cables (m: summary.json's bodies that are
      // neither multirotors nor the fixed-wing), red at 2 t_ref or more.
      let mSusp = 0;
      for (const b of Object.values(run.summary.bodies || {}))
        if (b.kind !== 'multirotor' && b.kind !== 'fixed_wing') mSusp += Number(b.mass_kg) || 0;
      const tRef = run.cables.length && mSusp > 0 ? (9.81 * mSusp) / run.cables.length : 10;
      const clamp01 = (x) => Math.min(1, Math.max(0, x));
      const expectColour = (T) => {
        const f = clamp01(T / (2 * tRef));
        const r = clamp01(2 * f - 1);
        const b = clamp01(1 - 2 * f);
        return { r, g: 1 - r - b, b, a: 1 };
      };
      const colours = [];
      for (const m of (byTopic.get('/scene') || { msgs: [] }).msgs) {
        const [at, msg] = decode('/scene', m);
        const row = rowOf.get(m.logTime);
        if (!msg || row === undefined) continue;
        const ents = msg.entities || [];
        const e = ents.find((x) => x.id === 'cables');
        if (!e || ents.length !== 1) {
          d.add(`${at}: entities [${ents.map((x) => x.id)}], expected [cables]`);
          continue;
        }
        cmpExact(d, `${at} cables.frame_id`, 'map', e.frame_id);
        cmpStampFx(d, `${at} cables.timestamp`, m.logTime, e.timestamp);
        if ((e.lines || []).length !== run.cables.length) {
          d.add(`${at}: ${(e.lines || []).length} lines for ${run.cables.length} cables`);
          continue;
        }
        run.cables.forEach((c, k) => {
          const ln = e.lines[k];
          if (!ln.points || ln.points.length !== 2) {
            d.add(`${at} line ${k} (${c}): ${ln.points && ln.points.length} points, expected 2`);
            return;
          }
          cmpVecExact(
            d,
            `${at} line ${k} (${c}) points[0] = ${c}.a`,
            enu(...vecOf(run, `${c}.a`, row)),
            ln.points[0],
          );
          cmpVecExact(
            d,
            `${at} line ${k} (${c}) points[1] = ${c}.b`,
            enu(...vecOf(run, `${c}.b`, row)),
            ln.points[1],
          );
          const T = run.col[`${c}.tension`][row];
          colours.push({ T, col: ln.color, at: `${at} line ${k} (${c})` });
          const md = (e.metadata || []).filter((x) => x.key === c || x.key === `${c}.tension`);
          if (!md.length || Math.abs(Number(md[0].value) - T) > 1e-9 * Math.max(1, T)) {
            d.add(`${at}: metadata for ${c}: ${fmt(md[0] || null)}, expected the tension ${T}`);
          }
        });
      }
      colours.sort((a, b) => a.T - b.T);
      for (let i = 1; i < colours.length; i++) {
        if (
          colours[i].col.r < colours[i - 1].col.r - 1e-12 ||
          colours[i].col.b > colours[i - 1].col.b + 1e-12
        ) {
          d.add(
            `${colours[i].at}: colour ${fmt(colours[i].col)} at tension ${colours[i].T} is bluer than ${fmt(colours[i - 1].col)} at ${colours[i - 1].T}`,
          );
          break;
        }
      }
      let wrong = 0;
      for (const c of colours) {
        const e = expectColour(c.T);
        if (['r', 'g', 'b', 'a'].some((k) => Math.abs(c.col[k] - e[k]) > 1e-12)) {
          if (wrong++ < 3) d.add(`${c.at}: colour ${fmt(c.col)} at tension ${c.T} N, expected ${fmt(e)} (t_ref ${tRef} N)`);
        }
      }
      if (wrong > 3) d.add(`... ${wrong} cable colours in all differ from the rule`);
      // /scene/static: once, forever; bodies frame-locked in their frames.
      const frames = [];
      for (const m of (byTopic.get('/scene/static') || { msgs: [] }).msgs) {
        const [at, msg] = decode('/scene/static', m);
        if (!msg) continue;
        for (const e of msg.entities || []) {
          frames.push(`${e.id}@${e.frame_id}`);
          if (!e.lifetime || e.lifetime.sec !== 0 || e.lifetime.nsec !== 0)
            d.add(`${at} entity ${e.id}: lifetime ${fmt(e.lifetime)}, expected forever (0)`);
          cmpStampFx(d, `${at} entity ${e.id} timestamp`, m.logTime, e.timestamp);
        }
        const ents = msg.entities || [];
        const inFrame = (f) => ents.filter((e) => e.frame_id === f);
        for (const b of run.bodies.filter((x) => /^uav\d+$|^fw$/.test(x))) {
          const es = inFrame(b);
          if (!es.length) d.add(`${at}: no entity in frame ${b}`);
          else if (!es.every((e) => e.frame_locked === true))
            d.add(`${at}: entity in frame ${b} not frame_locked`);
        }
        if (run.bodies.includes('load') && !inFrame('load').some((e) => (e.spheres || []).length))
          d.add(`${at}: no sphere in frame load`);
        if (run.bodies.includes('net') && !inFrame('net').length) d.add(`${at}: no entity in frame net`);
        if (run.bodies.includes('fw') && !inFrame('map').length)
          d.add(`${at}: no runway/fence/recovery point entity in frame map`);
      }
      // /events/log: name = kind, message = what, at the event's time.
      const events = run.summary.events || [];
      (byTopic.get('/events/log') || { msgs: [] }).msgs.forEach((m, i) => {
        const [at, msg] = decode('/events/log', m);
        const ev = events[i];
        if (!msg || !ev) return;
        cmpExact(d, `${at} name`, ev.kind, msg.name);
        cmpExact(d, `${at} message`, ev.what, msg.message);
        cmpStampFx(d, `${at} timestamp`, BigInt(Math.round(ev.t * 1e9)), msg.timestamp);
      });
      return `${Object.entries(counts)
        .map(([k, v]) => `${k} ${v}`)
        .join(', ')}; static entities ${frames.join(' ')}`;
    },
  );

  // 10. /events: each event of summary.json as it lists it; /log/ENTITY: every log.csv value.
  await check(`${label}: /events equal summary.json events`, (d) => {
    const { schemas } = need('stream');
    const byTopic = need('topics');
    const t = byTopic.get('/events');
    if (!t) throw new Error('no /events channel');
    const s = schemas.get(t.ch.schemaId);
    let v = null;
    try {
      v = s ? compile(JSON.parse(Buffer.from(s.data).toString('utf8'))) : null;
    } catch {
      /* reported by the schema check */
    }
    const events = run.summary.events || [];
    t.msgs.forEach((m, i) => {
      const at = `/events message ${i} @${m.logTime} ns`;
      const msg = jsonOf(d, at, m.data);
      if (msg === undefined) return;
      if (v && !v(msg)) d.add(`${at}: fails its schema ${s.name}: ${ajv.errorsText(v.errors)}`);
      const diff = events[i] ? jsonDiff(events[i], msg) : 'no such event in summary.json';
      if (diff) d.add(`${at}: ${diff}`);
    });
    return `${t.msgs.length} events (${events.map((e) => e.kind).join(', ') || 'none'})`;
  });

  await check(`${label}: /log/ENTITY messages equal every log.csv value`, (d) => {
    const { schemas } = need('stream');
    const byTopic = need('topics');
    const seen = new Map(run.cols.filter((c) => c !== 't').map((c) => [c, []]));
    let values = 0;
    let nmsg = 0;
    let numbers = 0;
    const sigDigits = (tok) =>
      tok
        .replace(/^-/, '')
        .replace(/[eE].*$/, '')
        .replace('.', '')
        .replace(/^0+/, '')
        .replace(/0+$/, '');
    const rowOf = new Map(run.ns.map((t, i) => [t, i]));
    for (const [topic, { ch, msgs }] of byTopic) {
      if (!topic.startsWith('/log/')) continue;
      const ent = topic.slice(5);
      const s = schemas.get(ch.schemaId);
      let v = null;
      if (s && s.encoding === 'jsonschema') {
        try {
          v = compile(JSON.parse(Buffer.from(s.data).toString('utf8')));
        } catch (e) {
          d.add(`${topic}: schema ${s.name} does not compile: ${e.message}`);
        }
      }
      const fields = run.entities.get(ent) || [];
      msgs.forEach((m, i) => {
        const row = rowOf.get(m.logTime);
        const at = `${topic} @${m.logTime} ns (row ${row})`;
        const msg = jsonOf(d, at, m.data);
        if (msg === undefined) return;
        nmsg++;
        if (v && !v(msg)) d.add(`${at}: fails its schema: ${ajv.errorsText(v.errors)}`);
        // Leaves of the nested message, as dotted paths.
        const leaves = new Map();
        const flat = (o, p) => {
          for (const [k, x] of Object.entries(o)) {
            const q = p ? `${p}.${k}` : k;
            if (x !== null && typeof x === 'object' && !Array.isArray(x)) flat(x, q);
            else leaves.set(q, x);
          }
        };
        flat(msg, '');
        // Shortest round-trip form: as many significant digits as JavaScript's own shortest form.
        const text = Buffer.from(m.data)
          .toString('utf8')
          .replace(/"(?:[^"\\]|\\.)*"/g, '""');
        for (const tok of text.match(/-?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?/g) || []) {
          numbers++;
          if (sigDigits(tok).length > sigDigits(String(Number(tok))).length) {
            d.add(`${at}: number ${tok} is not in its shortest form (${String(Number(tok))})`);
            break;
          }
        }
        if (i === 0) {
          for (const q of leaves.keys()) {
            if (q === 't') continue;
            const c = ent === 'run' ? q : `${ent}.${q}`;
            if (seen.has(c)) seen.get(c).push(topic);
            else d.add(`${topic}: field ${q} is no log.csv column (${c})`);
          }
        }
        if (row === undefined) return;
        cmpExact(d, `${at} t`, run.col.t[row], leaves.get('t'));
        for (const { field, col } of fields) {
          const got = leaves.get(field);
          if (!(got === run.col[col][row]))
            d.add(`${at} ${field}: expected ${fmt(run.col[col][row])} (log.csv ${col}), got ${fmt(got)}`);
          else values++;
        }
        if (leaves.size !== fields.length + 1)
          d.add(`${at}: ${leaves.size} fields, expected ${fields.length} + t`);
      });
    }
    for (const [c, ts] of seen)
      if (ts.length !== 1)
        d.add(
          `log.csv column ${c} appears in ${ts.length} /log channels${ts.length ? ` (${ts.join(', ')})` : ''}`,
        );
    return (
      `${nmsg} messages, ${values} values equal, ${numbers} numbers in shortest form; ` +
      `all ${seen.size} columns (+ t) in exactly one /log channel`
    );
  });

  // 11. A time-indexed read of one second from the middle of the run.
  await check(`${label}: indexed read of one second [start, end] from the middle`, async (d) => {
    const ir = need('indexed');
    const byTopic = need('topics');
    const want = expectedChannels(run);
    const mid = Math.floor(run.n / 2);
    const start = run.ns[mid];
    const end = start + 1000000000n;
    const topicOf = new Map([...ir.channelsById].map(([id, c]) => [id, c.topic]));
    const got = [];
    for await (const m of ir.readMessages({ startTime: start, endTime: end }))
      got.push(`${topicOf.get(m.channelId)}@${m.logTime}`);
    const exp = [];
    for (let r = 0; r < run.n; r++) {
      if (run.ns[r] < start || run.ns[r] > end) continue;
      for (const [t, w] of want) if (w.perRow) exp.push(`${t}@${run.ns[r]}`);
    }
    if (run.ns[0] >= start && run.ns[0] <= end) exp.push(`/scene/static@${run.ns[0]}`);
    for (const e of run.summary.events || []) {
      const t = BigInt(Math.round(e.t * 1e9));
      if (t >= start && t <= end) exp.push(`/events@${t}`, `/events/log@${t}`);
    }
    const g = new Set(got);
    const x = new Set(exp);
    if (g.size !== got.length)
      d.add(`${got.length - g.size} duplicate (topic, log time) pairs in the read`);
    let k = 0;
    for (const p of exp) if (!g.has(p) && k++ < 5) d.add(`missing ${p}`);
    let l = 0;
    for (const p of got) if (!x.has(p) && l++ < 5) d.add(`unexpected ${p}`);
    if (k > 5 || l > 5) d.add(`${k} missing and ${l} unexpected in all`);
    const atEnd = got.filter((p) => p.endsWith(`@${end}`)).length;
    // Topic filter and reverse read on the same window.
    const one = '/tf';
    const rev = [];
    for await (const m of ir.readMessages({ topics: [one], startTime: start, endTime: end, reverse: true }))
      rev.push(m.logTime);
    const fwd = got.filter((p) => p.startsWith(`${one}@`)).map((p) => BigInt(p.split('@')[1]));
    if (rev.length !== fwd.length || rev.some((t, i) => t !== fwd[fwd.length - 1 - i]))
      d.add(`reverse read of ${one}: ${rev.length} messages, forward ${fwd.length}`);
    void byTopic;
    return (
      `[${start}, ${end}] ns: ${got.length} messages = ${exp.length} expected; endTime is inclusive ` +
      `(${atEnd} messages at exactly endTime); reverse ${one} read ${rev.length} messages`
    );
  });

  // 12. Attachments and metadata.
  await check(`${label}: attachments summary.json, scenario.yaml; metadata 'slung'`, async (d) => {
    const ir = need('indexed');
    const atts = [];
    for await (const a of ir.readAttachments({ validateCrcs: true })) atts.push(a);
    const names = atts
      .map((a) => a.name)
      .sort()
      .join();
    if (names !== 'scenario.yaml,summary.json')
      d.add(`attachments [${names}], expected [scenario.yaml, summary.json]`);
    for (const a of atts) {
      const f = path.join(run.dir, a.name);
      if (!fs.existsSync(f)) continue;
      const want = fs.readFileSync(f);
      if (!bytesEq(want, a.data)) {
        const b = Buffer.from(a.data);
        let i = 0;
        while (i < want.length && i < b.length && want[i] === b[i]) i++;
        d.add(
          `attachment ${a.name}: ${b.length} bytes, file ${want.length}; first difference at byte ${i}`,
        );
      }
    }
    const md = [];
    for await (const m of ir.readMetadata({ name: 'slung' })) md.push(m);
    if (md.length !== 1) throw new Error(`${md.length} metadata records 'slung'`);
    const m = md[0].metadata;
    const s = run.summary;
    for (const k of ['scenario', 'family', 'seed', 'status', 'duration_s'])
      if (!m.has(k)) d.add(`metadata slung: no key ${k}`);
    if (m.has('scenario')) cmpExact(d, 'metadata slung.scenario', s.scenario, m.get('scenario'));
    if (m.has('seed')) cmpExact(d, 'metadata slung.seed', String(s.seed), m.get('seed'));
    if (m.has('status')) cmpExact(d, 'metadata slung.status', s.status, m.get('status'));
    if (m.has('duration_s') && Number(m.get('duration_s')) !== s.duration_s)
      d.add(`metadata slung.duration_s '${m.get('duration_s')}', summary.json ${s.duration_s}`);
    if (m.has('family') && !m.get('family')) d.add('metadata slung.family is empty');
    if (s.family !== undefined && m.has('family'))
      cmpExact(d, 'metadata slung.family', String(s.family), m.get('family'));
    return `${atts.map((a) => `${a.name} (${a.mediaType}, ${a.data.length} B)`).join(', ')}; slung ${fmt(m)}`;
  });
  return ctx;
}

// The hand check: uav1 at the first row, NED as logged and ENU as written.
// One pose printed for a check by hand: the logged NED pose of `body` at row `row`, the pose the
// file carries, and the ENU/FLU Euler angles read off its quaternion next to the rule
// (roll, pitch, yaw)_ENU = (roll, -pitch, 90 deg - yaw)_NED.
function handCheck(label, run, ctx, body = 'uav1', topic = '/uav1/pose', row = 0) {
  const t = ctx.topics && ctx.topics.get(topic);
  if (!t || !t.msgs[row]) return;
  const s = ctx.stream.schemas.get(t.ch.schemaId);
  const msg = new ros2ser.MessageReader(
    rosmsg.parse(Buffer.from(s.data).toString('utf8'), { ros2: true }),
  ).readMessage(t.msgs[row].data);
  const c = run.col;
  const deg = (r) => ((r * 180) / Math.PI).toFixed(6);
  const p = msg.pose.position;
  const q = msg.pose.orientation;
  const [roll, pitch, yaw] = ['roll', 'pitch', 'yaw'].map((k) => c[`${body}.att.${k}`][row]);
  console.log(
    `     ${label} hand check, ${body} at t = ${c.t[row]} s: NED p = (${c[`${body}.p.x`][row]}, ${c[`${body}.p.y`][row]}, ${c[`${body}.p.z`][row]}) m, ` +
      `roll/pitch/yaw = ${deg(roll)}/${deg(pitch)}/${deg(yaw)} deg`,
  );
  // ZYX Euler angles of the written quaternion (ENU world, FLU body).
  const [w, x, y, z] = [q.w, q.x, q.y, q.z];
  const eRoll = Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const ePitch = Math.asin(Math.max(-1, Math.min(1, 2 * (w * y - z * x))));
  const eYaw = Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));
  console.log(
    `     ${label}   -> ${topic} ENU p = (${p.x}, ${p.y}, ${p.z}) m, q (x,y,z,w) = (${q.x}, ${q.y}, ${q.z}, ${q.w}); ` +
      `ENU roll/pitch/yaw ${deg(eRoll)}/${deg(ePitch)}/${deg(eYaw)} deg; rule (roll, -pitch, 90 - yaw) = ` +
      `${deg(roll)}/${deg(-pitch)}/${deg(wrap(Math.PI / 2 - yaw))} deg`,
  );
}

// Byte comparison of two files, naming the record of the first difference.
function firstDifference(a, b) {
  const n = Math.min(a.length, b.length);
  let i = 0;
  while (i < n && a[i] === b[i]) i++;
  if (i === n && a.length === b.length) return null;
  let rec = '';
  try {
    const recs = walk(a, 8, a.length - 8, 'file', true);
    const r = recs.find((x) => i >= x.off && i < x.off + x.total);
    if (r) rec = ` in the ${r.name} record at byte ${r.off} (offset ${i - r.off} in it)`;
  } catch {
    /* framing reported elsewhere */
  }
  return `sizes ${a.length} and ${b.length}; first difference at byte ${i}${rec}`;
}

// ---------------------------------------------------------------------------------------------

await check(
  'own NED->ENU conversion: docs/mcap.md example (10, 20, -5), yaw 90 deg -> (20, 10, 5), identity',
  (d) => {
    cmpVecExact(d, 'position', [20, 10, 5], Object.fromEntries(XYZ.map((k, i) => [k, enu(10, 20, -5)[i]])));
    const q = qEnuFlu(0, 0, Math.PI / 2);
    cmpQuat(d, 'orientation', [1, 0, 0, 0], { w: q[0], x: q[1], y: q[2], z: q[3] }, 1e-15);
    // Nose up 10 deg in NED (pitch > 0) is nose up in ENU: body x gets +z.
    const up = qrot(qEnuFlu(0, 0.1745, 0), [1, 0, 0]);
    if (!(up[2] > 0.17 && Math.abs(up[1] - Math.cos(0.1745)) < 1e-12))
      d.add(`pitch up: nose along ENU ${up}`);
    // Roll right wing down in NED: the FLU left wing (+y) goes up.
    const left = qrot(qEnuFlu(0.2, 0, 0), [0, 1, 0]);
    if (!(left[2] > 0.19)) d.add(`roll right: left wing along ENU ${left}`);
    return 'position swap and quaternion T R B checked';
  },
);

if (argv[0] === '--file') {
  const dir = path.resolve(argv[1]);
  const rest = argv.slice(2);
  const ci = rest.indexOf('--compression');
  const compression = ci >= 0 ? rest[ci + 1] : 'zstd';
  const file =
    rest.find((a, i) => !a.startsWith('--') && (ci < 0 || i !== ci + 1)) || path.join(dir, 'run.mcap');
  const run = readRun(dir);
  const ctx = await checkFile(path.basename(dir), run, path.resolve(file), compression);
  handCheck(path.basename(dir), run, ctx);
} else {
  const slung = argv[0].includes(path.sep) ? path.resolve(argv[0]) : argv[0];
  try {
    const bin = slung.includes(path.sep)
      ? slung
      : execFileSync('sh', ['-c', 'command -v "$0"', slung], { encoding: 'utf8' }).trim();
    slungVersion = execFileSync(slung, ['--version'], { encoding: 'utf8' }).trim();
  } catch {
    /* the run check reports a missing binary */
  }
  const work = path.resolve(argv[1]);
  fs.rmSync(work, { recursive: true, force: true });
  fs.mkdirSync(work, { recursive: true });
  const sh = (args) =>
    execFileSync(slung, args, { encoding: 'utf8', cwd: work, stdio: ['ignore', 'pipe', 'pipe'] });
  // Scenario, extra arguments, compression of the file. Durations are each scenario's own (all
  // run in a few seconds of wall time).
  const cases = [
    { name: 'ch3_step', scenario: 'ch3_step', extra: [], compression: 'zstd' },
    { name: 'ch7_design2', scenario: 'ch7_design2', extra: [], compression: 'zstd' },
    { name: 'ch8_recovery', scenario: 'ch8_recovery', extra: [], compression: 'zstd' },
    {
      name: 'ch3_step_lz4',
      scenario: 'ch3_step',
      extra: ['--mcap-compression', 'lz4'],
      compression: 'lz4',
    },
  ];
  const dirs = {};
  for (const c of cases) {
    await check(`slung run ${c.scenario} --mcap ${c.extra.join(' ')}`.trim(), () => {
      const dir = path.join(work, c.name);
      const t0 = process.hrtime.bigint();
      sh(['run', path.join(root, 'scenarios', `${c.scenario}.yaml`), '--mcap', '--out', dir, ...c.extra]);
      const wall = Number(process.hrtime.bigint() - t0) / 1e9;
      for (const f of ['log.csv', 'summary.json', 'scenario.yaml', 'run.mcap']) {
        if (!fs.existsSync(path.join(dir, f))) throw new Error(`no ${f} in ${dir}`);
      }
      if (fs.readdirSync(dir).some((f) => f.endsWith('.tmp'))) throw new Error('temporary file left');
      dirs[c.name] = dir;
      const mb = fs.statSync(path.join(dir, 'run.mcap')).size / 1e6;
      return `${wall.toFixed(2)} s wall, run.mcap ${mb.toFixed(2)} MB, log.csv ${(fs.statSync(path.join(dir, 'log.csv')).size / 1e6).toFixed(2)} MB`;
    });
  }
  for (const [name, comp, args] of [
    ['ch3_step', 'zstd', []],
    ['ch3_step_lz4', 'lz4', ['--compression', 'lz4']],
  ]) {
    if (!dirs[name]) continue;
    await check(
      `slung convert ${name} --to mcap ${args.join(' ')} is byte for byte run.mcap`.replace('  ', ' '),
      () => {
        const conv = path.join(dirs[name], 'conv.mcap');
        const t0 = process.hrtime.bigint();
        sh(['convert', dirs[name], '--to', 'mcap', ...args, '--out', conv]);
        const wall = Number(process.hrtime.bigint() - t0) / 1e9;
        const a = fs.readFileSync(path.join(dirs[name], 'run.mcap'));
        const b = fs.readFileSync(conv);
        const diff = firstDifference(a, b);
        if (diff) throw new Error(`run.mcap and conv.mcap differ: ${diff}`);
        return `${b.length} bytes identical (${comp}), ${wall.toFixed(2)} s`;
      },
    );
  }
  for (const c of cases) {
    if (!dirs[c.name]) continue;
    let run;
    if (
      !(await check(`${c.name}: log.csv and summary.json read`, () => {
        run = readRun(dirs[c.name]);
        return (
          `${run.n} rows x ${run.cols.length} columns; bodies ${run.bodies.join(' ')}; cables ${run.cables.join(' ')}; ` +
          `${(run.summary.events || []).length} events`
        );
      }))
    )
      continue;
    const ctx = await checkFile(c.name, run, path.join(dirs[c.name], 'run.mcap'), c.compression);
    if (c.name === 'ch3_step') handCheck(c.name, run, ctx);
    if (c.name === 'ch8_recovery') {
      const mid = Math.floor(run.ns.length / 2);
      handCheck(c.name, run, ctx, 'fw', '/fixed_wing/pose', mid);
      handCheck(c.name, run, ctx, 'uav2', '/uav2/pose', mid);
    }
  }
}

summarized = true;
console.log(`mcap: ${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
