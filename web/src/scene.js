// 3D replay with three.js.
// Frames: the log is NED (x north, y east, z down). three.js is y-up, and we map
//   three.x = north, three.y = -down (up), three.z = east,
// a proper rotation (no mirror), so headings and handedness are preserved.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const M = new THREE.Matrix4().set(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
const MT = M.clone().transpose();

export function nedToThree(n, e, d, out = new THREE.Vector3()) {
  return out.set(n, -d, e);
}

export function threeToNed(v) {
  return { x: v.x, y: v.z, z: -v.y };
}

// Body-to-NED rotation from ZYX Euler angles, expressed in the three.js frame.
function attitudeQuaternion(roll, pitch, yaw, out) {
  const R = new THREE.Matrix4().makeRotationFromEuler(new THREE.Euler(roll, pitch, yaw, 'ZYX'));
  const Rt = new THREE.Matrix4().multiplyMatrices(M, R).multiply(MT);
  return out.setFromRotationMatrix(Rt);
}

// Tension colour map (blue -> cyan -> green -> yellow -> red); grey for a slack cable.
const STOPS = [[0, [0.19, 0.33, 0.85]], [0.25, [0.1, 0.7, 0.9]], [0.5, [0.2, 0.75, 0.3]],
  [0.75, [0.95, 0.8, 0.1]], [1, [0.85, 0.15, 0.1]]];
export function tensionColor(frac, out = new THREE.Color()) {
  const f = Math.min(1, Math.max(0, frac));
  for (let k = 1; k < STOPS.length; k++) {
    if (f <= STOPS[k][0]) {
      const [f0, c0] = STOPS[k - 1];
      const [f1, c1] = STOPS[k];
      const a = (f - f0) / (f1 - f0);
      return out.setRGB(c0[0] + (c1[0] - c0[0]) * a, c0[1] + (c1[1] - c0[1]) * a,
        c0[2] + (c1[2] - c0[2]) * a);
    }
  }
  return out.setRGB(...STOPS[STOPS.length - 1][1]);
}
export const TENSION_GRADIENT = STOPS.map(([f, c]) =>
  `rgb(${c.map((v) => Math.round(v * 255)).join(',')}) ${f * 100}%`).join(', ');

const SLACK = new THREE.Color(0x9aa0a6);

function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  const m = x / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

function label(text, color, size) {
  const c = document.createElement('canvas');
  c.width = 64;
  c.height = 64;
  const g = c.getContext('2d');
  g.fillStyle = color;
  g.font = 'bold 44px sans-serif';
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.fillText(text, 32, 34);
  const tex = new THREE.CanvasTexture(c);
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false }));
  s.scale.set(size, size, 1);
  return s;
}

// A quadrotor in X layout, forward = +x (three), with a red heading cone at the front.
function multirotor(color, span) {
  const g = new THREE.Group();
  const bodyMat = new THREE.MeshStandardMaterial({ color, roughness: 0.5, metalness: 0.1 });
  const armMat = new THREE.MeshStandardMaterial({ color: 0x333a44, roughness: 0.7 });
  const rotorMat = new THREE.MeshStandardMaterial({ color: 0x222222, transparent: true,
    opacity: 0.35, roughness: 0.9 });
  const body = new THREE.Mesh(new THREE.BoxGeometry(span * 0.3, span * 0.12, span * 0.3), bodyMat);
  g.add(body);
  const arm = span * 0.5;
  for (const a of [Math.PI / 4, -Math.PI / 4, (3 * Math.PI) / 4, (-3 * Math.PI) / 4]) {
    const x = Math.cos(a) * arm;
    const z = Math.sin(a) * arm;
    const bar = new THREE.Mesh(new THREE.BoxGeometry(arm, span * 0.04, span * 0.05), armMat);
    bar.position.set(x / 2, 0, z / 2);
    bar.rotation.y = -a;
    g.add(bar);
    const rotor = new THREE.Mesh(new THREE.CylinderGeometry(span * 0.22, span * 0.22,
      span * 0.015, 24), rotorMat);
    rotor.position.set(x, span * 0.05, z);
    g.add(rotor);
  }
  const nose = new THREE.Mesh(new THREE.ConeGeometry(span * 0.08, span * 0.3, 12),
    new THREE.MeshStandardMaterial({ color: 0xe02020, roughness: 0.4 }));
  nose.rotation.z = -Math.PI / 2;
  nose.position.set(span * 0.3, 0, 0);
  g.add(nose);
  return g;
}

function lineOf(points, color, opts = {}) {
  const geom = new THREE.BufferGeometry();
  geom.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
  const mat = opts.dashed
    ? new THREE.LineDashedMaterial({ color, dashSize: opts.dash, gapSize: opts.dash * 0.6,
      transparent: true, opacity: opts.opacity ?? 1 })
    : new THREE.LineBasicMaterial({ color, transparent: true, opacity: opts.opacity ?? 1 });
  const line = new THREE.Line(geom, mat);
  if (opts.dashed) line.computeLineDistances();
  return line;
}

function positions(run, base) {
  const [x, y, z] = run.vec(base);
  const out = [];
  for (let i = 0; i < x.length; i++) out.push(x[i] ?? 0, -(z[i] ?? 0), y[i] ?? 0);
  return out;
}

export class Replay {
  constructor(container, runs) {
    this.container = container;
    this.runs = runs;
    this.dirty = true;
    this.mode = 'overview';
    this.time = 0;
    try {
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      this.renderer = null;
      this.error = String(e && e.message ? e.message : e);
    }
    if (!this.renderer) {
      const p = document.createElement('p');
      p.className = 'nogl';
      p.textContent = `3D replay unavailable (WebGL could not start: ${this.error}).`;
      container.appendChild(p);
      return;
    }
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xeef2f6);
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 1000);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(30, 60, 20);
    this.scene.add(sun);
    this.measure();
    this.buildGround();
    this.buildRuns();
    this.resize();
    new ResizeObserver(() => this.resize()).observe(container);
    // A long mission makes the bodies specks in the overview: follow them instead.
    this.setCamera(this.size > 40 ? 'follow' : 'overview');
  }

  // Scene bounds and a body size that stays visible but does not overlap neighbours.
  measure() {
    const box = new THREE.Box3();
    const v = new THREE.Vector3();
    let minCable = Infinity;
    for (const run of this.runs) {
      for (const base of this.positionBases(run)) {
        const [x, y, z] = run.vec(base);
        for (let i = 0; i < x.length; i++) {
          if (Number.isFinite(x[i]) && Number.isFinite(y[i]) && Number.isFinite(z[i])) {
            box.expandByPoint(nedToThree(x[i], y[i], z[i], v));
          }
        }
      }
      for (const c of Object.values(run.summary.cables || {})) {
        if (c.length_m > 0) minCable = Math.min(minCable, c.length_m);
      }
    }
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, 0, -1), new THREE.Vector3(1, 1, 1));
    this.box = box;
    this.center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    this.size = Math.max(size.x, size.y, size.z, 2);
    let span = Math.min(Math.max(0.045 * this.size, 0.5), 2);
    if (Number.isFinite(minCable)) span = Math.min(span, 0.35 * minCable);
    this.span = span;
  }

  positionBases(run) {
    const out = [];
    for (const e of run.entities) if (run.hasVec(`${e}.p`)) out.push(`${e}.p`);
    for (const c of run.entities.filter((e) => /^cable\d+$/.test(e))) {
      if (run.hasVec(`${c}.a`)) out.push(`${c}.a`);
      if (run.hasVec(`${c}.b`)) out.push(`${c}.b`);
    }
    return out;
  }

  buildGround() {
    const groundY = Math.min(0, this.box.min.y - 0.5);
    const extent = Math.max(this.box.max.x - this.box.min.x, this.box.max.z - this.box.min.z,
      this.size, this.box.max.y - groundY) * 1.6 + 4;
    const step = niceStep(extent / 20);
    const n = Math.ceil(extent / step / 2) * 2;
    const grid = new THREE.GridHelper(n * step, n, 0xa8b2bd, 0xd3d9df);
    grid.position.set(Math.round(this.center.x / step) * step, groundY,
      Math.round(this.center.z / step) * step);
    this.scene.add(grid);
    this.gridStep = step;
    // North / east / up arrows on the ground at the NED origin, or at the scene's south-west
    // corner when the origin is far away.
    const near = Math.abs(this.center.x) < extent / 2 && Math.abs(this.center.z) < extent / 2;
    const o = near ? new THREE.Vector3(0, groundY + 0.01, 0)
      : new THREE.Vector3(this.box.min.x, groundY + 0.01, this.box.min.z);
    const len = step * 2;
    const axes = [[new THREE.Vector3(1, 0, 0), 0xd03030, 'N'], [new THREE.Vector3(0, 0, 1),
      0x2a9d4b, 'E'], [new THREE.Vector3(0, 1, 0), 0x3060d0, 'Up']];
    for (const [dir, col, text] of axes) {
      this.scene.add(new THREE.ArrowHelper(dir, o, len, col, len * 0.2, len * 0.1));
      const s = label(text, `#${col.toString(16).padStart(6, '0')}`, len * 0.3);
      s.position.copy(o).addScaledVector(dir, len * 1.25);
      this.scene.add(s);
    }
  }

  buildRuns() {
    const span = this.span;
    this.tensionMax = 0;
    for (const run of this.runs) {
      for (const e of run.entities.filter((x) => /^cable\d+$/.test(x))) {
        const c = run.col(`${e}.tension`) || [];
        for (const v of c) if (v > this.tensionMax) this.tensionMax = v;
      }
    }
    this.views = this.runs.map((run) => {
      const group = new THREE.Group();
      this.scene.add(group);
      const color = new THREE.Color(run.color);
      const view = { run, group, bodies: [], cables: [], trails: [], ref: null };
      if (run.hasVec('ref.p')) {
        const path = lineOf(positions(run, 'ref.p'), 0x555555,
          { dashed: true, dash: span * 0.6, opacity: 0.8 });
        group.add(path);
        const mark = new THREE.Mesh(new THREE.TorusGeometry(span * 0.35, span * 0.04, 8, 32),
          new THREE.MeshBasicMaterial({ color: 0x555555 }));
        mark.rotation.x = Math.PI / 2;
        group.add(mark);
        view.ref = mark;
      }
      for (const e of run.entities) {
        if (!run.hasVec(`${e}.p`)) continue;
        let obj;
        const isUav = /^uav\d+$/.test(e);
        if (isUav) {
          obj = multirotor(color, span);
        } else if (e === 'load') {
          const mat = new THREE.MeshStandardMaterial({ color: color.clone().multiplyScalar(0.6),
            roughness: 0.4 });
          obj = run.has('load.att.roll')
            ? new THREE.Mesh(new THREE.BoxGeometry(span * 0.6, span * 0.35, span * 0.6), mat)
            : new THREE.Mesh(new THREE.SphereGeometry(span * 0.28, 24, 16), mat);
        } else {
          obj = new THREE.Mesh(new THREE.OctahedronGeometry(span * 0.3),
            new THREE.MeshStandardMaterial({ color, roughness: 0.5 }));
        }
        group.add(obj);
        const att = run.has(`${e}.att.roll`) ? e : null;
        view.bodies.push({ name: e, obj, att });
        if (isUav || e === 'load') {
          const trail = lineOf(positions(run, `${e}.p`), isUav ? color : color.clone().lerp(
            new THREE.Color(0xffffff), 0.35), { opacity: 0.9 });
          trail.geometry.setDrawRange(0, 1);
          group.add(trail);
          view.trails.push(trail);
        }
      }
      for (const e of run.entities.filter((x) => /^cable\d+$/.test(x))) {
        if (!run.hasVec(`${e}.a`) || !run.hasVec(`${e}.b`)) continue;
        const mat = new THREE.MeshBasicMaterial({ color: SLACK.clone() });
        const mesh = new THREE.Mesh(new THREE.CylinderGeometry(1, 1, 1, 8, 1), mat);
        mesh.scale.set(span * 0.025, 1, span * 0.025);
        group.add(mesh);
        view.cables.push({ name: e, mesh, taut: run.has(`${e}.taut`) });
      }
      return view;
    });
  }

  setVisible(runIndex, on) {
    if (!this.renderer) return;
    this.views[runIndex].group.visible = on;
    this.dirty = true;
  }

  update(time) {
    this.time = time;
    if (!this.renderer) return;
    const a = new THREE.Vector3();
    const b = new THREE.Vector3();
    const up = new THREE.Vector3(0, 1, 0);
    for (const view of this.views) {
      const run = view.run;
      const loc = run.locate(time);
      for (const body of view.bodies) {
        const e = body.name;
        nedToThree(run.at(`${e}.p.x`, loc), run.at(`${e}.p.y`, loc), run.at(`${e}.p.z`, loc),
          body.obj.position);
        if (body.att) {
          attitudeQuaternion(run.nearest(`${e}.att.roll`, loc), run.nearest(`${e}.att.pitch`, loc),
            run.nearest(`${e}.att.yaw`, loc), body.obj.quaternion);
        }
      }
      for (const trail of view.trails) trail.geometry.setDrawRange(0, loc.i + 1);
      if (view.ref) {
        nedToThree(run.at('ref.p.x', loc), run.at('ref.p.y', loc), run.at('ref.p.z', loc),
          view.ref.position);
      }
      for (const c of view.cables) {
        const e = c.name;
        nedToThree(run.at(`${e}.a.x`, loc), run.at(`${e}.a.y`, loc), run.at(`${e}.a.z`, loc), a);
        nedToThree(run.at(`${e}.b.x`, loc), run.at(`${e}.b.y`, loc), run.at(`${e}.b.z`, loc), b);
        const len = a.distanceTo(b);
        c.mesh.position.copy(a).add(b).multiplyScalar(0.5);
        c.mesh.scale.y = Math.max(len, 1e-6);
        if (len > 1e-9) c.mesh.quaternion.setFromUnitVectors(up, b.clone().sub(a).normalize());
        const tension = run.at(`${e}.tension`, loc);
        const slack = !(tension > 1e-9) || (c.taut && run.nearest(`${e}.taut`, loc) === 0);
        if (slack) c.mesh.material.color.copy(SLACK);
        else tensionColor(this.tensionMax > 0 ? tension / this.tensionMax : 0,
          c.mesh.material.color);
      }
    }
    if (this.mode === 'follow') this.follow();
    this.dirty = true;
  }

  // Centroid of the first visible run's bodies.
  focus() {
    const view = this.views.find((v) => v.group.visible) || this.views[0];
    const p = new THREE.Vector3();
    if (!view || !view.bodies.length) return p.copy(this.center);
    for (const b of view.bodies) p.add(b.obj.position);
    return p.multiplyScalar(1 / view.bodies.length);
  }

  follow() {
    const target = this.focus();
    const delta = target.clone().sub(this.controls.target);
    this.camera.position.add(delta);
    this.controls.target.copy(target);
    this.controls.update();
  }

  fitDistance(size) {
    const fov = THREE.MathUtils.degToRad(this.camera.fov);
    const fit = size / 2 / Math.tan(fov / 2);
    return Math.max(fit / Math.min(1, this.camera.aspect), 3) * 1.15;
  }

  setCamera(mode) {
    if (!this.renderer) return;
    this.mode = mode;
    const c = this.center;
    const ext = this.box.getSize(new THREE.Vector3());
    if (mode === 'top') {
      const d = this.fitDistance(Math.max(ext.x, ext.z, 2) + 2 * this.span);
      this.controls.target.copy(c);
      this.camera.position.set(c.x - d * 1e-3, c.y + d, c.z);
    } else if (mode === 'side') {
      // From the east, looking west: north to the right, up up.
      const d = this.fitDistance(Math.max(ext.x, ext.y, 2) + 2 * this.span);
      this.controls.target.copy(c);
      this.camera.position.set(c.x, c.y, c.z + d);
    } else if (mode === 'follow') {
      const target = this.focus();
      let spread = 0;
      const view = this.views[0];
      for (const b of view.bodies) spread = Math.max(spread, b.obj.position.distanceTo(target));
      const d = Math.max(5 * spread, 12 * this.span, 8);
      this.controls.target.copy(target);
      this.camera.position.set(target.x - 0.7 * d, target.y + 0.45 * d, target.z + 0.55 * d);
    } else {
      // From the south-east, above: north runs left to right.
      const d = this.fitDistance(Math.max(ext.x, ext.y, 0.5 * ext.z, 2)) * 0.7;
      this.controls.target.copy(c);
      this.camera.position.set(c.x - 0.3 * d, c.y + 0.35 * d, c.z + 0.85 * d);
    }
    this.camera.near = Math.max(0.01, this.span * 0.05);
    this.camera.far = this.size * 100 + 100;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.dirty = true;
  }

  resize() {
    if (!this.renderer) return;
    const w = Math.max(this.container.clientWidth, 100);
    const h = Math.max(this.container.clientHeight, 100);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  render(force = false) {
    if (!this.renderer || (!this.dirty && !force)) return;
    this.renderer.render(this.scene, this.camera);
    this.dirty = false;
  }

  // NED position of a body as drawn (for tests).
  bodyPosition(name, runIndex = 0) {
    if (!this.renderer) return null;
    const view = this.views[runIndex];
    const body = view && view.bodies.find((b) => b.name === name);
    return body ? threeToNed(body.obj.position) : null;
  }

  // Pixel statistics of the rendered canvas (for tests): fraction differing from the
  // background and the number of distinct colours.
  canvasStats() {
    if (!this.renderer) return { ok: false };
    this.render(true);
    const src = this.renderer.domElement;
    const c = document.createElement('canvas');
    c.width = 200;
    c.height = Math.max(1, Math.round((200 * src.height) / src.width));
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0, c.width, c.height);
    const px = g.getImageData(0, 0, c.width, c.height).data;
    const bg = this.scene.background;
    const br = Math.round(bg.r * 255);
    const bgG = Math.round(bg.g * 255);
    const bb = Math.round(bg.b * 255);
    let other = 0;
    const colors = new Set();
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - br) + Math.abs(px[i + 1] - bgG) + Math.abs(px[i + 2] - bb) > 24) other++;
      colors.add((px[i] >> 3) * 1024 + (px[i + 1] >> 3) * 32 + (px[i + 2] >> 3));
    }
    return { ok: true, width: src.width, height: src.height, nonBackground: other / (px.length / 4),
      colors: colors.size };
  }
}
