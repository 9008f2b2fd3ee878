// Run data as injected by `slung report`: column-major arrays, one object per run.
// Coordinates stay NED here; only the 3D scene converts them.

export const RUN_COLORS = ['#1f6fd1', '#d8432e', '#2a9d4b', '#8e44ad', '#e08a00', '#17a2b8',
  '#8c564b', '#e377c2'];

// Reads the JSON the report writer put in <script id="slung-data">; null in the bare template.
export function readInjected() {
  const el = document.getElementById('slung-data');
  const text = el ? el.textContent.trim() : '';
  if (!text || text.startsWith('/*')) return null;
  return JSON.parse(text);
}

export class Run {
  constructor(raw, index) {
    this.index = index;
    this.raw = raw;
    this.summary = raw.summary || {};
    this.name = this.summary.scenario || baseName(raw.dir) || `run${index + 1}`;
    this.label = this.name;
    this.color = RUN_COLORS[index % RUN_COLORS.length];
    this.family = this.summary.family || 'unknown';
    this.rowsTotal = raw.rows_total;
    this.rows = raw.rows;
    this.stride = raw.stride;
    this.cols = new Map();
    raw.columns.forEach((name, i) => this.cols.set(name, decodeColumn(raw.data[i])));
    this.t = this.cols.get('t') || [];
    this.entities = entitiesOf(raw.columns);
  }

  has(name) { return this.cols.has(name); }
  col(name) { return this.cols.get(name); }
  hasVec(base) { return ['x', 'y', 'z'].every((c) => this.cols.has(`${base}.${c}`)); }
  vec(base) { return ['x', 'y', 'z'].map((c) => this.cols.get(`${base}.${c}`)); }

  // Euclidean norm of a logged 3-vector, per row.
  norm(base) {
    const [x, y, z] = this.vec(base);
    return x.map((_, i) => nullable(Math.hypot(x[i], y[i], z[i])));
  }

  // |a - b| per row for two logged 3-vectors.
  distance(a, b) {
    const [ax, ay, az] = this.vec(a);
    const [bx, by, bz] = this.vec(b);
    return ax.map((_, i) => nullable(Math.hypot(ax[i] - bx[i], ay[i] - by[i], az[i] - bz[i])));
  }

  // Cumulative path length of a logged position.
  pathLength(base) {
    const [x, y, z] = this.vec(base);
    const out = new Array(x.length);
    let s = 0;
    for (let i = 0; i < x.length; i++) {
      if (i > 0) {
        const d = Math.hypot(x[i] - x[i - 1], y[i] - y[i - 1], z[i] - z[i - 1]);
        if (Number.isFinite(d)) s += d;
      }
      out[i] = s;
    }
    return out;
  }

  // Index i with t[i] <= time < t[i+1] and the fraction towards i+1 (clamped to the run).
  locate(time) {
    const t = this.t;
    const n = t.length;
    if (n === 0) return { i: 0, f: 0 };
    if (time <= t[0]) return { i: 0, f: 0 };
    if (time >= t[n - 1]) return { i: n - 1, f: 0 };
    let lo = 0;
    let hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (t[mid] <= time) lo = mid;
      else hi = mid;
    }
    const span = t[hi] - t[lo];
    return { i: lo, f: span > 0 ? (time - t[lo]) / span : 0 };
  }

  // A column's value at a located time, linearly interpolated.
  at(name, loc) {
    const c = this.cols.get(name);
    if (!c) return NaN;
    const a = c[loc.i];
    if (loc.f === 0 || loc.i + 1 >= c.length) return num(a);
    return num(a) + (num(c[loc.i + 1]) - num(a)) * loc.f;
  }

  // Nearest sample (for angles and discrete states, which must not be blended).
  nearest(name, loc) {
    const c = this.cols.get(name);
    if (!c) return NaN;
    const i = loc.f > 0.5 && loc.i + 1 < c.length ? loc.i + 1 : loc.i;
    return num(c[i]);
  }
}

// Columns come delta-encoded as {e, d}: value i = (d[0] + ... + d[i]) * 10^e, null = NaN.
export function decodeColumn(c) {
  if (Array.isArray(c)) return c;
  const d = c.d;
  const out = new Array(d.length);
  const div = c.e < 0 ? 10 ** -c.e : 0;
  const mul = c.e >= 0 ? 10 ** c.e : 0;
  let acc = 0;
  for (let i = 0; i < d.length; i++) {
    if (d[i] === null) {
      out[i] = null;
      continue;
    }
    acc += d[i];
    out[i] = div ? acc / div : acc * mul;
  }
  return out;
}

function num(v) { return v === null || v === undefined ? NaN : v; }
function nullable(v) { return Number.isFinite(v) ? v : null; }

function baseName(dir) {
  if (!dir) return '';
  const parts = String(dir).split(/[\\/]/).filter(Boolean);
  return parts.length ? parts[parts.length - 1] : '';
}

// Entity of a column: the part before the first dot ('uav1.p.x' -> 'uav1'; 'energy' -> 'energy').
export function entityOf(column) {
  const k = column.indexOf('.');
  return k < 0 ? column : column.slice(0, k);
}

function entitiesOf(columns) {
  const out = [];
  for (const c of columns) {
    if (c === 't') continue;
    const e = entityOf(c);
    if (!out.includes(e)) out.push(e);
  }
  return out;
}

// Vector and angle components share a panel: 'uav1.p.x' -> 'uav1.p', 'uav1.att.roll' -> 'uav1.att'.
const COMPONENTS = new Set(['x', 'y', 'z', 'roll', 'pitch', 'yaw']);
export function signalGroup(column) {
  const parts = column.split('.');
  if (parts.length > 2 && COMPONENTS.has(parts[parts.length - 1])) {
    return parts.slice(0, -1).join('.');
  }
  return column;
}

// Entity order: multirotors, load, cables, then the rest as logged.
export function entityRank(e) {
  const m = /^([a-z_]+?)(\d*)$/.exec(e);
  const base = m ? m[1] : e;
  const k = m && m[2] ? Number(m[2]) : 0;
  const order = ['uav', 'load', 'fw', 'net', 'cable', 'link', 'ref', 'sup', 'wind'];
  const r = order.indexOf(base);
  return (r < 0 ? order.length : r) * 1000 + k;
}

export function loadRuns(data) {
  const runs = data.runs.map((r, i) => new Run(r, i));
  // Two runs of the same scenario get distinct labels: by seed when their seeds differ
  // (a seed comparison), otherwise numbered.
  const groups = new Map();
  for (const r of runs) groups.set(r.name, [...(groups.get(r.name) || []), r]);
  for (const [name, list] of groups) {
    if (list.length < 2) continue;
    const seeds = list.map((r) => r.summary.seed);
    const bySeed = seeds.every((s) => s !== undefined && s !== null) &&
      new Set(seeds.map(String)).size === list.length;
    list.forEach((r, k) => { r.label = bySeed ? `${name} seed ${r.summary.seed}` : `${name} #${k + 1}`; });
  }
  return runs;
}

export function timeRange(runs) {
  let t0 = Infinity;
  let t1 = -Infinity;
  for (const r of runs) {
    if (!r.t.length) continue;
    t0 = Math.min(t0, r.t[0]);
    t1 = Math.max(t1, r.t[r.t.length - 1]);
  }
  if (!Number.isFinite(t0)) return [0, 0];
  return [t0, t1];
}

export function fmtNum(v, digits = 4) {
  if (typeof v !== 'number') return v === null || v === undefined ? '' : String(v);
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return '0';
  if (Number.isInteger(v) && Math.abs(v) < 1e9) return String(v);
  const a = Math.abs(v);
  if (a >= 1e-3 && a < 1e6) return String(Number(v.toPrecision(digits)));
  return v.toExponential(digits - 1);
}
