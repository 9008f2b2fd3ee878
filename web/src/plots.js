// uPlot panels: default panels per family, user-selected signals, linked time zoom,
// a cursor line at the replay time and event markers.
import uPlot from 'uplot';
import { welch, sampleRate } from './psd.js';
import { fmtNum } from './data.js';

const SERIES_COLORS = ['#1f6fd1', '#e08a00', '#2a9d4b', '#d8432e', '#8e44ad', '#17a2b8',
  '#8c564b', '#e377c2', '#7f7f7f'];
const DASHED = [7, 4];

function range(a) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of a) {
    if (v === null || v === undefined || !Number.isFinite(v)) continue;
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  return hi >= lo ? hi - lo : 0;
}

// Log-axis ticks and grid lines: powers of ten only, at most about six of them.
function decadeSplits(u, splits) {
  const isPow = (v) => v > 0 && Math.abs(Math.log10(v) - Math.round(Math.log10(v))) < 1e-6;
  const step = Math.max(1, Math.ceil(splits.filter(isPow).length / 6));
  return splits.map((v) => (isPow(v) && Math.round(Math.log10(v)) % step === 0 ? v : null));
}

function indexed(run, re) {
  return run.entities.filter((e) => re.test(e));
}

// Default panel specs. build(run) returns [{label, y, ci, dashed}] (time panels) or
// [{label, x, y, ci}] (frequency panels).
const SPECS = {
  distance: {
    title: 'Distance travelled', ylabel: 'distance (m)',
    build: (run) => {
      const out = [];
      if (run.hasVec('uav1.p')) out.push({ label: 'uav1', y: run.pathLength('uav1.p'), ci: 0 });
      if (run.hasVec('ref.p') && out.length) {
        out.push({ label: 'ref', y: run.pathLength('ref.p'), ci: 0, dashed: true });
      }
      return out;
    },
  },
  position: {
    title: 'Position vs reference (NED)', ylabel: 'position (m)',
    build: (run) => {
      if (!run.hasVec('uav1.p')) return [];
      const hasRef = run.hasVec('ref.p');
      const names = { x: 'north', y: 'east', z: 'down' };
      const moving = ['x', 'y', 'z'].filter((c) => range(run.col(`uav1.p.${c}`)) > 0.01 ||
        (hasRef && range(run.col(`ref.p.${c}`)) > 0.01));
      const comps = moving.length ? moving : ['z'];
      const out = [];
      for (const c of comps) {
        const ci = ['x', 'y', 'z'].indexOf(c);
        out.push({ label: `uav1.p.${c} (${names[c]})`, y: run.col(`uav1.p.${c}`), ci });
        if (hasRef) out.push({ label: `ref.p.${c}`, y: run.col(`ref.p.${c}`), ci, dashed: true });
      }
      return out;
    },
  },
  tracking: {
    title: 'Tracking error |uav1.p − ref.p|', ylabel: 'error (m)',
    build: (run) => (run.hasVec('uav1.p') && run.hasVec('ref.p')
      ? [{ label: '|uav1.p − ref.p|', y: run.distance('uav1.p', 'ref.p'), ci: 0 }] : []),
  },
  wind: {
    title: 'Wind estimate |uav1.ctrl.w_hat|', ylabel: 'force (N)',
    build: (run) => {
      if (!run.hasVec('uav1.ctrl.w_hat')) return [];
      const out = [{ label: '|uav1.ctrl.w_hat|', y: run.norm('uav1.ctrl.w_hat'), ci: 0 }];
      if (run.hasVec('uav1.f_ext')) {
        out.push({ label: '|uav1.f_ext| (true)', y: run.norm('uav1.f_ext'), ci: 0, dashed: true });
      }
      return out;
    },
  },
  angles: {
    title: 'Load swing angles', ylabel: 'angle (rad)',
    build: (run) => ['load.phi_L', 'load.theta_L'].filter((c) => run.has(c))
      .map((c, k) => ({ label: c, y: run.col(c), ci: k })),
  },
  psd: {
    title: 'Load swing angle PSD (Welch)', ylabel: 'PSD (rad²/Hz)', kind: 'psd',
    build: (run) => {
      const fs = sampleRate(run.t);
      return ['load.phi_L', 'load.theta_L'].filter((c) => run.has(c)).map((c, k) => {
        const r = welch(run.col(c), fs);
        return { label: `PSD ${c}`, x: r.f, y: r.p.map((v) => (v > 0 ? v : null)), ci: k,
          note: `${r.segments} × ${r.seg} samples, fs ${fmtNum(fs)} Hz` };
      }).filter((s) => s.x.length);
    },
  },
  tension: {
    title: 'Cable tensions', ylabel: 'tension (N)',
    build: (run) => indexed(run, /^cable\d+$/).filter((e) => run.has(`${e}.tension`))
      .map((e, k) => ({ label: `${e}.tension`, y: run.col(`${e}.tension`), ci: k })),
  },
  link_error: {
    title: 'Link errors', ylabel: 'error (m)',
    build: (run) => indexed(run, /^link\d+$/).filter((e) => run.has(`${e}.error`))
      .map((e, k) => ({ label: `${e}.error`, y: run.col(`${e}.error`), ci: k })),
  },
  estimates: {
    title: 'Estimates |uavK.ctrl.theta_hat|, |uavK.ctrl.delta|', ylabel: 'norm (as logged)',
    build: (run) => {
      const out = [];
      let k = 0;
      for (const e of indexed(run, /^uav\d+$/)) {
        for (const s of ['theta_hat', 'delta']) {
          const base = `${e}.ctrl.${s}`;
          if (run.hasVec(base)) out.push({ label: `|${base}|`, y: run.norm(base), ci: k++ });
          else if (run.has(base)) out.push({ label: base, y: run.col(base), ci: k++ });
        }
      }
      return out;
    },
  },
  formation_angles: {
    title: 'Formation angles mu, l (Ch. 5)', ylabel: 'angle (deg)',
    build: (run) => {
      const out = [];
      let k = 0;
      for (const e of indexed(run, /^uav\d+$/)) {
        for (const a of ['mu', 'l']) {
          const c = `${e}.ctrl.${a}`;
          if (run.has(c)) {
            out.push({ label: c, y: run.col(c).map((v) => (v * 180) / Math.PI), ci: k, dashed: a === 'l' });
          }
        }
        k++;
      }
      return out;
    },
  },
  link_distance: {
    title: 'Formation distances', ylabel: 'distance (m)',
    build: (run) => indexed(run, /^link\d+$/).filter((e) => run.has(`${e}.distance`))
      .map((e, k) => ({ label: `${e}.distance`, y: run.col(`${e}.distance`), ci: k })),
  },
};

const SINGLE_LIFT = ['distance', 'position', 'tracking', 'wind', 'angles', 'psd', 'tension'];
const MULTIBODY = ['tension', 'formation_angles', 'link_error', 'estimates', 'link_distance'];

export function defaultPanelIds(runs) {
  const fams = new Set(runs.map((r) => r.family));
  const ids = [];
  const add = (list) => list.forEach((id) => { if (!ids.includes(id)) ids.push(id); });
  if (fams.has('single_lift')) add(SINGLE_LIFT);
  if (fams.has('multibody')) add(MULTIBODY);
  if (!ids.length) add([...SINGLE_LIFT, ...MULTIBODY]);
  return ids;
}

export function defaultSpec(id) {
  return { id, ...SPECS[id] };
}

// A run colour made lighter or darker per series index, for overlays.
function shade(hex, k) {
  if (!k) return hex;
  const f = [0, -0.35, 0.4, -0.55, 0.6, -0.2, 0.25][k % 7];
  const c = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
  const m = c.map((v) => Math.round(f < 0 ? v * (1 + f) : v + (255 - v) * f));
  return `#${m.map((v) => v.toString(16).padStart(2, '0')).join('')}`;
}

export class Plots {
  constructor(runs, clock) {
    this.runs = runs;
    this.clock = clock;
    this.panels = new Map();
    this.xRange = null;
    this.syncing = false;
    this.sync = uPlot.sync('slung-time');
  }

  // Builds a panel into container (before `before` if given); null when no run has data.
  add(spec, container, before = null) {
    const kind = spec.kind || 'time';
    const multi = this.runs.length > 1;
    const tables = [];
    const meta = [];
    const notes = [];
    for (const run of this.runs) {
      const series = spec.build(run);
      if (!series.length) continue;
      if (kind === 'time') tables.push([run.t, ...series.map((s) => s.y)]);
      for (const s of series) {
        if (kind === 'psd') tables.push([s.x, s.y]);
        const note = s.note && (multi ? `${run.label}: ${s.note}` : s.note);
        if (note && !notes.includes(note)) notes.push(note);
        meta.push({ label: multi ? `${run.label}: ${s.label}` : s.label, run: run.index,
          stroke: multi ? shade(run.color, s.ci || 0)
            : SERIES_COLORS[(s.ci || 0) % SERIES_COLORS.length],
          dash: s.dashed ? DASHED : undefined });
      }
    }
    if (!meta.length) return null;
    const data = tables.length === 1 ? tables[0] : uPlot.join(tables);
    meta.forEach((m, k) => {
      m.points = data[k + 1].reduce((n, v) => n + (v === undefined ? 0 : 1), 0);
    });

    const el = document.createElement('section');
    el.className = 'panel';
    el.dataset.panel = spec.id;
    const head = document.createElement('div');
    head.className = 'panel-head';
    const h = document.createElement('h3');
    h.textContent = spec.title;
    head.appendChild(h);
    if (spec.closable) {
      const x = document.createElement('button');
      x.className = 'close';
      x.title = 'Remove this panel';
      x.textContent = '×';
      x.addEventListener('click', () => spec.onClose && spec.onClose());
      head.appendChild(x);
    }
    el.appendChild(head);
    if (notes.length) {
      const n = document.createElement('p');
      n.className = 'panel-note';
      n.textContent = notes.join('; ');
      el.appendChild(n);
    }
    const target = document.createElement('div');
    el.appendChild(target);
    container.insertBefore(el, before);

    const panel = { id: spec.id, title: spec.title, kind, el, meta, data, u: null, line: null };
    const self = this;
    const opts = {
      width: Math.max(target.clientWidth, 300),
      height: 230,
      scales: { x: { time: false }, y: kind === 'psd' ? { distr: 3 } : {} },
      axes: [
        { label: kind === 'psd' ? 'frequency (Hz)' : 't (s)', labelSize: 20, size: 40 },
        { label: spec.ylabel || '', labelSize: 20, size: 62,
          filter: kind === 'psd' ? decadeSplits : undefined,
          grid: kind === 'psd' ? { filter: decadeSplits } : undefined,
          ticks: kind === 'psd' ? { filter: decadeSplits } : undefined,
          values: (u, vals) => vals.map((v) => (v === null ? '' : kind === 'psd'
            ? `1e${Math.round(Math.log10(v))}` : fmtNum(v, 3))) },
      ],
      series: [
        { label: kind === 'psd' ? 'f' : 't', value: (u, v) => (v === null ? '' : fmtNum(v, 5)) },
        ...meta.map((m) => ({ label: m.label, stroke: m.stroke, width: 1.4, dash: m.dash,
          spanGaps: true, points: { show: false },
          value: (u, v) => (v === null || v === undefined ? '—' : fmtNum(v, 4)) })),
      ],
      cursor: kind === 'time'
        ? { sync: { key: this.sync.key, setSeries: false }, drag: { x: true, y: false } }
        : { drag: { x: true, y: false } },
      legend: { live: true },
      hooks: {
        setScale: [(u, key) => {
          if (key !== 'x') return;
          if (kind === 'time' && !self.syncing && !panel.creating) self.shareRange(u);
          self.placeLine(panel);
        }],
        draw: kind === 'time' ? [(u) => self.drawEvents(u)] : [],
        setSize: [() => self.placeLine(panel)],
      },
    };
    panel.creating = true;
    panel.u = new uPlot(opts, data, target);
    panel.creating = false;
    if (kind === 'time') {
      this.sync.sub(panel.u);
      if (this.xRange) {
        this.syncing = true;
        panel.u.setScale('x', this.xRange);
        this.syncing = false;
      }
      const line = document.createElement('div');
      line.className = 'tcursor';
      panel.u.over.appendChild(line);
      panel.line = line;
      this.seekOnClick(panel.u);
    } else if (spec.id === 'psd') {
      this.zoomToPeak(panel);
    }
    new ResizeObserver(() => {
      const w = Math.max(target.clientWidth, 300);
      if (Math.abs(w - panel.u.width) > 2) panel.u.setSize({ width: w, height: 230 });
    }).observe(el);
    this.panels.set(spec.id, panel);
    this.placeLine(panel);
    return panel;
  }

  remove(id) {
    const p = this.panels.get(id);
    if (!p) return;
    if (p.kind === 'time') this.sync.unsub(p.u);
    p.u.destroy();
    p.el.remove();
    this.panels.delete(id);
  }

  // Linked zoom: every time panel follows the x range of the one the user zoomed.
  shareRange(src) {
    const { min, max } = src.scales.x;
    if (min === null || max === null || min === undefined) return;
    this.xRange = { min, max };
    this.syncing = true;
    for (const p of this.panels.values()) {
      if (p.kind === 'time' && p.u !== src) p.u.setScale('x', { min, max });
    }
    this.syncing = false;
  }

  zoomToPeak(panel) {
    const [f, ...ps] = panel.data;
    let best = 0;
    let fpk = 0;
    for (const p of ps) {
      for (let k = 1; k < f.length; k++) if (p[k] > best) { best = p[k]; fpk = f[k]; }
    }
    const fmax = f[f.length - 1];
    const top = Math.min(fmax, Math.max(1, 8 * fpk));
    if (top > 0 && top < fmax) panel.u.setScale('x', { min: 0, max: top });
  }

  // A click (not a drag) on a time panel moves the replay there.
  seekOnClick(u) {
    let down = null;
    u.over.addEventListener('mousedown', (e) => { down = e.clientX; });
    u.over.addEventListener('mouseup', (e) => {
      if (down !== null && Math.abs(e.clientX - down) < 3) {
        this.clock.seek(u.posToVal(e.offsetX, 'x'));
      }
      down = null;
    });
  }

  drawEvents(u) {
    const ctx = u.ctx;
    const { top, height } = u.bbox;
    ctx.save();
    ctx.lineWidth = 1;
    ctx.setLineDash([4, 4]);
    for (const run of this.runs) {
      const evs = run.summary.events || [];
      ctx.strokeStyle = run.color;
      ctx.globalAlpha = 0.6;
      for (const ev of evs) {
        if (typeof ev.t !== 'number') continue;
        const x = Math.round(u.valToPos(ev.t, 'x', true));
        if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) continue;
        ctx.beginPath();
        ctx.moveTo(x, top);
        ctx.lineTo(x, top + height);
        ctx.stroke();
      }
    }
    ctx.restore();
  }

  placeLine(panel) {
    if (!panel.line || !panel.u) return;
    const t = this.clock.time;
    const { min, max } = panel.u.scales.x;
    if (!(t >= min && t <= max)) {
      panel.line.style.display = 'none';
      return;
    }
    panel.line.style.display = 'block';
    panel.line.style.transform = `translateX(${panel.u.valToPos(t, 'x')}px)`;
  }

  setTime() {
    for (const p of this.panels.values()) this.placeLine(p);
  }

  // Panel contents for tests: series labels, their run and point counts.
  info() {
    return [...this.panels.values()].map((p) => ({
      id: p.id, title: p.title, kind: p.kind, x: [p.u.scales.x.min, p.u.scales.x.max],
      series: p.meta.map((m) => ({ label: m.label, run: m.run, points: m.points })),
    }));
  }
}
