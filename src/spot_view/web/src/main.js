// The replay page: the run's data (inlined by spot_view's C++ writer as the JSON element
// #spot-replay-data) shown as a 3-D scene, a timeline and plots linked to its cursor.
// Everything is in this one script: no network, opens from file://.
//
// Page API for tests and the bench (window.spotReplay): ready, duration(), t0, t1, rows,
// setTime(t), time(), play(), pause(), setSpeed(s), pose() (read back from the scene's robot),
// plotSamples(), outcome(), frameStats().

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { mergeGeometries } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import URDFLoader from 'urdf-loader';
import { Log, LEGS, supportSeries } from './log.js';
import { convexHull } from './geometry.js';
import { Plot } from './plots.js';
import { CSS } from './style.js';
import { RigidBatch, TriangleBuffer, shade, COARSE } from './batch.js';

const LEG_COLORS = { front_left: '#d03030', front_right: '#3050d0', rear_left: '#e08a2a', rear_right: '#2a9d8f' };
const FORCE_SCALE = 1 / 400; // m of arrow per N

function el(tag, attrs = {}, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

// Colours are used as written (no sRGB encoding per pixel: one pow() less per fragment on
// SwiftShader); the scene is lit once on the CPU, never per pixel.
THREE.ColorManagement.enabled = false;

/** Vertex-coloured triangles appended to flat arrays (one static mesh). */
class Triangles {
  constructor() { this.p = []; this.c = []; }
  vertex(x, y, z, col) { this.p.push(x, y, z); this.c.push(col.r, col.g, col.b); }
  /** A polygon [[x, y], ...] at height z, facing up (triangulated; convex or not). */
  polygon(pts, z, col) {
    const v = pts.map(([x, y]) => new THREE.Vector2(x, y));
    if (THREE.ShapeUtils.isClockWise(v)) v.reverse();
    for (const [i, j, k] of THREE.ShapeUtils.triangulateShape(v, [])) {
      for (const q of [v[i], v[j], v[k]]) this.vertex(q.x, q.y, z, col);
    }
  }
  /** A flat ring around (x, y) at height z. */
  ring(x, y, z, r0, r1, col, segments = 8) {
    for (let i = 0; i < segments; ++i) {
      const a0 = 2 * Math.PI * i / segments, a1 = 2 * Math.PI * (i + 1) / segments;
      const p = [[r0, a0], [r1, a0], [r1, a1], [r0, a1]].map(([r, a]) => [x + r * Math.cos(a), y + r * Math.sin(a)]);
      for (const q of [p[0], p[1], p[2], p[0], p[2], p[3]]) this.vertex(q[0], q[1], z, col);
    }
  }
  geometry() {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(this.p), 3));
    g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(this.c), 3));
    return g;
  }
}

function buildTerrain(scene, data, opaque, mark = () => {}) {
  const floor = data.pit_floor_z;
  // The stones as prisms from the pit floor up, lit once here (vertex colours from a fixed
  // light). The pit floor is the background (the clear colour): no full-view plane to fill
  // every frame.
  const top = new THREE.Color(0xc8bca6), side = new THREE.Color(0x9c8f7a);
  const tris = new Triangles();
  const bb = new THREE.Box3();
  const c = new THREE.Color();
  for (const st of data.terrain.stones) {
    const z0 = floor, z1 = Math.max(floor + 0.01, st.z);
    const poly = st.polygon.slice();
    if (THREE.ShapeUtils.isClockWise(poly.map(([x, y]) => new THREE.Vector2(x, y)))) poly.reverse();
    tris.polygon(poly, z1, c.copy(top).multiplyScalar(shade(0, 0, 1)));
    for (let i = 0; i < poly.length; ++i) {
      const a = poly[i], b = poly[(i + 1) % poly.length];
      const len = Math.hypot(b[0] - a[0], b[1] - a[1]);
      if (!(len > 0)) continue;
      c.copy(side).multiplyScalar(shade((b[1] - a[1]) / len, -(b[0] - a[0]) / len, 0));  // outward normal of a CCW edge
      for (const [q, z] of [[a, z0], [b, z0], [b, z1], [a, z0], [b, z1], [a, z1]]) tris.vertex(q[0], q[1], z, c);
      bb.expandByPoint(new THREE.Vector3(a[0], a[1], z0)).expandByPoint(new THREE.Vector3(a[0], a[1], z1));
    }
  }
  const zAt = (x, y) => {
    let z = 0, found = false;
    for (const s of data.terrain.stones) {
      const p = s.polygon;
      let inside = true;
      for (let i = 0; i < p.length; ++i) {
        const a = p[i], b = p[(i + 1) % p.length];
        if ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) < 0) { inside = false; break; }
      }
      if (inside && (!found || s.z > z)) { z = s.z; found = true; }
    }
    return z;
  };
  // Rings (the front feet's start, every planned foothold of the four feet) and the goal (its
  // green blended with the stone's top once, here) in the same mesh as the stones.
  const startColor = new THREE.Color(0x1f9e4a);
  for (const p of Object.values(data.terrain.start)) tris.ring(p[0], p[1], zAt(p[0], p[1]) + 0.003, 0.03, 0.045, startColor);
  const legColor = Object.fromEntries(Object.entries(LEG_COLORS).map(([k, v]) => [k, new THREE.Color(v)]));
  for (const f of data.summary.footholds) {
    tris.ring(f.planned[0], f.planned[1], f.planned[2] + 0.002, 0.012, 0.02, legColor[f.leg] || new THREE.Color(0x888888));
  }
  if (data.terrain.goal.length >= 3) {
    const g = data.terrain.goal;
    const cx = g.reduce((a, p) => a + p[0], 0) / g.length, cy = g.reduce((a, p) => a + p[1], 0) / g.length;
    tris.polygon(g, zAt(cx, cy) + 0.004, new THREE.Color(0x2ecc71).lerp(top, 0.6));
  }
  mark('terrain: geometry');
  const ground = new THREE.Mesh(tris.geometry(), opaque);
  ground.name = 'ground';  // stones, start, goal, planned footholds
  ground.matrixAutoUpdate = false;
  scene.add(ground);
  // The plan's footholds (front feet), numbered as in plan.svg (stance 0 both feet, then the
  // foot that moved): opaque discs lying on the stones, one mesh with one texture atlas.
  if (data.plan) {
    const labels = [];
    data.plan.steps.forEach((st, i) => {
      for (const foot of ['left', 'right']) {
        if (i > 0 && st.moved !== foot) continue;
        labels.push({ text: String(i), color: foot === 'left' ? '#d03030' : '#3050d0', p: st[foot], z: st[`${foot}_z`] });
      }
    });
    const cols = 16, cell = 64, rows = Math.ceil(labels.length / cols);
    const atlas = document.createElement('canvas');
    atlas.width = cols * cell; atlas.height = rows * cell;
    const g2 = atlas.getContext('2d');
    const quads = [];
    g2.font = 'bold 38px sans-serif';
    g2.textAlign = 'center'; g2.textBaseline = 'middle';
    labels.forEach((l, k) => {
      const cx = (k % cols) * cell, cy = Math.floor(k / cols) * cell;
      g2.fillStyle = l.color;
      g2.fillRect(cx, cy, cell, cell);
      g2.fillStyle = 'white';
      g2.fillText(l.text, cx + 32, cy + 34);
      const q = new THREE.CircleGeometry(0.05, 8);
      const uv = q.attributes.uv;
      for (let i = 0; i < uv.count; ++i) {
        uv.setXY(i, (cx + uv.getX(i) * cell) / atlas.width, 1 - (cy + (1 - uv.getY(i)) * cell) / atlas.height);
      }
      q.translate(l.p[0], l.p[1], l.z + 0.004);
      q.deleteAttribute('normal');
      quads.push(q);
    });
    mark('terrain: labels');
    const tex = new THREE.CanvasTexture(atlas);
    tex.generateMipmaps = false;
    tex.minFilter = THREE.LinearFilter;
    const m = new THREE.Mesh(mergeGeometries(quads), new THREE.MeshBasicMaterial({ map: tex }));
    m.name = 'labels';  // the plan's numbered footholds
    m.matrixAutoUpdate = false;
    scene.add(m);
  }
  return { bb, zAt };
}

const tupleOf = (s, n) => { const v = (s || '').trim().split(/\s+/).map(Number); return v.length === n && v.every(Number.isFinite) ? v : new Array(n).fill(0); };

/**
 * The robot's link tree from urdf-loader (joints and links only) and its collision shapes (box,
 * cylinder, sphere) added here as urdf-loader would place them (origin xyz, rpy in URDF order;
 * a cylinder along z), with RigidBatch's coarse geometries shared: urdf-loader's own builds a
 * 30 x 30 sphere and a 30-gon cylinder per shape that the batch would throw away (100-370 ms
 * of the page's start for two robots, measured at load 6).
 */
function loadRobot(urdf) {
  const loader = new URDFLoader();
  loader.parseVisual = false;
  loader.parseCollision = false;
  const robot = loader.parse(urdf);
  const xml = new DOMParser().parseFromString(urdf, 'text/xml');
  const material = new THREE.MeshBasicMaterial();
  const euler = new THREE.Euler();
  for (const linkNode of xml.querySelectorAll('robot > link')) {
    const link = robot.links[linkNode.getAttribute('name')];
    if (!link) continue;
    for (const cn of linkNode.children) {
      if (cn.nodeName.toLowerCase() !== 'collision') continue;
      const group = new THREE.Object3D();
      for (const n of cn.children) {
        const type = n.nodeName.toLowerCase();
        if (type === 'origin') {
          const xyz = tupleOf(n.getAttribute('xyz'), 3), rpy = tupleOf(n.getAttribute('rpy'), 3);
          group.position.set(xyz[0], xyz[1], xyz[2]);
          group.quaternion.setFromEuler(euler.set(rpy[0], rpy[1], rpy[2], 'ZYX'));
        } else if (type === 'geometry' && n.children[0]) {
          const g = n.children[0], kind = g.nodeName.toLowerCase();
          const mesh = new THREE.Mesh(COARSE[kind], material);
          if (kind === 'box') {
            const size = tupleOf(g.getAttribute('size'), 3);
            mesh.scale.set(size[0], size[1], size[2]);
          } else if (kind === 'sphere') {
            const r = parseFloat(g.getAttribute('radius')) || 0;
            mesh.scale.set(r, r, r);
          } else if (kind === 'cylinder') {
            const r = parseFloat(g.getAttribute('radius')) || 0, len = parseFloat(g.getAttribute('length')) || 0;
            mesh.scale.set(r, len, r);
            mesh.rotation.set(Math.PI / 2, 0, 0);
          } else {
            continue;  // meshes: this URDF has none (and nothing may be fetched)
          }
          group.add(mesh);
        }
      }
      link.add(group);
    }
  }
  return robot;
}

function makeLayout() {
  const style = document.createElement('style');
  style.textContent = CSS;
  document.head.append(style);
  document.body.innerHTML = '';
  const root = el('div', { id: 'app' });
  const view = el('div', { id: 'view' });
  const side = el('div', { id: 'plots' });
  const bar = el('div', { id: 'timeline' });
  const info = el('div', { id: 'info' });
  view.append(info);
  root.append(view, side);
  document.body.append(root, bar);
  return { root, view, side, bar, info };
}

/** k * a (or k * |a|), a new array: plain loops, no callback per sample. */
function scaled(a, k, abs) {
  const out = new Float32Array(a.length);
  if (abs) for (let i = 0; i < a.length; ++i) out[i] = Math.abs(a[i]) * k;
  else for (let i = 0; i < a.length; ++i) out[i] = a[i] * k;
  return out;
}

function main() {
  const timings = [];
  let tMark = performance.now();
  const mark = (name) => { const n = performance.now(); timings.push([name, Math.round(n - tMark)]); tMark = n; };
  // The page is in two parts. This script comes before the log in the file: while the HTML
  // parser still reads the log's megabytes, the scene (terrain, robots) is built and drawn
  // once into the canvas, not yet in the page (nothing is shown), so that the GPU process
  // compiles the pipelines (SwiftShader: hundreds of ms) beside the parsing; start() then
  // reads the log and shows the first frame once the document is parsed.
  const data = JSON.parse(document.getElementById('spot-replay-data').textContent);
  const columns = new Set(data.log.columns);
  let log = null, ui = null, controls = null;  // set by start()
  mark('parse data');
  const names = data.joint_names;
  const hasRef = columns.has('ref_x') && names.every((n) => columns.has(`ref_${n}`));

  // ---- scene: 3 shader programs, 4 pipelines, 5 draw calls (each costs on SwiftShader)
  const renderer = new THREE.WebGLRenderer({ antialias: false, alpha: false, stencil: false, powerPreference: 'high-performance' });
  renderer.setPixelRatio(1);
  renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
  // No synchronous compile-status query per shader (it stalls the first frame on SwiftShader).
  renderer.debug.checkShaderErrors = false;
  mark('renderer');
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x30343a);  // the pit
  scene.matrixAutoUpdate = false;
  const opaque = new THREE.MeshBasicMaterial({ vertexColors: true });
  const terrain = buildTerrain(scene, data, opaque, mark);
  mark('terrain');
  const camera = new THREE.PerspectiveCamera(45, 1, 0.02, 100);
  camera.up.set(0, 0, 1);

  // The robots: urdf-loader's link trees (posed from the log, read back by pose()), drawn by
  // one batched mesh each.
  const robot = loadRobot(data.urdf);
  robot.name = 'spot';
  mark('robot: urdf');
  const bodyColor = new THREE.Color(0xf2c14e), legColor = new THREE.Color(0x3b3b3b);
  const robotBatch = new RigidBatch(robot, {
    lit: true, material: opaque,
    colorOf: (o) => { let link = o.parent; while (link && !link.isURDFLink) link = link.parent; return link === robot ? bodyColor : legColor; },
  });
  robotBatch.mesh.name = 'spot';
  scene.add(robotBatch.mesh);
  mark('robot: batch');
  const ghost = hasRef ? loadRobot(data.urdf) : null;
  mark('ghost: urdf');
  let ghostBatch = null;
  if (ghost) {
    const ghostColor = new THREE.Color(0x44aaff);
    ghostBatch = new RigidBatch(ghost, {
      lit: false, colorOf: () => ghostColor,
      material: new THREE.MeshBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.25, depthWrite: false }),
    });
    ghostBatch.mesh.name = 'reference';
    ghostBatch.mesh.renderOrder = 2;
    scene.add(ghostBatch.mesh);
  }
  mark('robots');

  // CoM (ground projection and a stick up to it), support polygon and contact forces: one
  // triangle list drawn over everything (no depth test), rebuilt each frame.
  const overlay = new TriangleBuffer(4096, new THREE.MeshBasicMaterial({ vertexColors: true, depthTest: false, depthWrite: false }));
  overlay.mesh.name = 'overlay';  // CoM, support polygon, contact forces
  overlay.mesh.renderOrder = 5;
  scene.add(overlay.mesh);
  // Shaders compiled and linked in the GPU process from now on, while this script builds the
  // rest (no status query until they are first used).
  renderer.compile(scene, camera);
  // One draw of every object (culling off, a placeholder triangle in the overlay) into the
  // canvas outside the page: the pipelines (program x blend/depth state) are compiled at a
  // program's first draw; this starts them now.
  {
    const culled = [];
    scene.traverse((o) => { if (o.frustumCulled) { culled.push(o); o.frustumCulled = false; } });
    overlay.clear();
    overlay.vertex(0, 0, 0); overlay.vertex(0.01, 0, 0); overlay.vertex(0, 0.01, 0);
    overlay.finish();
    renderer.render(scene, camera);
    overlay.clear();
    overlay.finish();
    for (const o of culled) o.frustumCulled = true;
  }
  {
    // A fence (never waited for) makes the GPU process submit those draws now, not at the
    // first frame shown: the compiles then run beside this page's parsing.
    const gl = renderer.getContext();
    const fence = gl.fenceSync ? gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0) : null;
    gl.flush();
    if (fence) gl.deleteSync(fence);
  }
  mark('pipelines issued');
  // The log's element follows this script (spot_view writes it so): start once it is parsed.
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', () => guarded(start), { once: true });
  else guarded(start);

  function start() {
    mark('wait: document parsed');
    Log.decode(data.log, document.getElementById('spot-replay-log').textContent)
      .then((l) => guarded(() => show(l)), (e) => guarded(() => { throw e; }));
  }

  function show(decoded) {
  log = decoded;
  mark('log');
  ui = makeLayout();
  ui.view.append(renderer.domElement);
  controls = new OrbitControls(camera, renderer.domElement);
  mark('layout');
  const COM_COLOR = new THREE.Color(0xd400d4), SUPPORT_COLOR = new THREE.Color(0x00a000);
  const legColors = LEGS.map((l) => new THREE.Color(LEG_COLORS[l]));
  const hasCom = log.has('com_x');
  const col = (name) => log.index.get(name);
  const C = {
    x: col('x'), y: col('y'), z: col('z'), qx: col('qx'), qy: col('qy'), qz: col('qz'), qw: col('qw'),
    joints: names.map(col),
    ref: hasRef ? { x: col('ref_x'), y: col('ref_y'), z: col('ref_z'), qx: col('ref_qx'), qy: col('ref_qy'), qz: col('ref_qz'), qw: col('ref_qw'), joints: names.map((n) => col(`ref_${n}`)) } : null,
    com: hasCom ? [col('com_x'), col('com_y'), col('com_z')] : null,
    legs: LEGS.map((l) => ({
      contact: col(`contact_${l}`),
      foot: [col(`foot_${l}_x`), col(`foot_${l}_y`), col(`foot_${l}_z`)],
      force: [col(`force_${l}_x`), col(`force_${l}_y`), col(`force_${l}_z`)],
    })),
  };

  const startRow = 0;
  const bx = log.value(startRow, 'x'), by = log.value(startRow, 'y'), bz = log.value(startRow, 'z');
  camera.position.set(bx - 1.6, by - 2.2, bz + 1.4);
  controls.target.set(bx, by, bz - 0.2);
  controls.update();

  // ---- state
  const state = { t: log.t0, playing: false, speed: 1, follow: true, row: 0, lastWall: null,
    frames: 0, frameTimes: [], workMs: 0, lastUi: -Infinity, lastBase: new THREE.Vector3(bx, by, bz),
    scale: 1, scaleMin: 1, adaptive: true, intervals: [], good: 0 };
  const dbg = { mode: 'base', empty: new THREE.Scene() };
  const followStep = new THREE.Vector3();

  function poseTree(tree, at, r, cols) {
    tree.position.set(at(r, cols.x), at(r, cols.y), at(r, cols.z));
    tree.quaternion.set(at(r, cols.qx), at(r, cols.qy), at(r, cols.qz), at(r, cols.qw));
    names.forEach((n, k) => tree.setJointValue(n, at(r, cols.joints[k])));
  }
  function poseRobot(r) {
    const at = (row, c) => log.data[c * log.rows + row];
    poseTree(robot, at, r, C);
    robotBatch.update();
    if (ghost) {
      ghostBatch.mesh.visible = Number.isFinite(at(r, C.ref.x));
      if (ghostBatch.mesh.visible) {
        poseTree(ghost, at, r, C.ref);
        ghostBatch.update();
      }
    }
    overlay.clear();
    const pts = [];
    for (const L of C.legs) if (at(r, L.contact) > 0.5) pts.push([at(r, L.foot[0]), at(r, L.foot[1]), at(r, L.foot[2])]);
    const hull = convexHull(pts);
    let zg = Infinity;
    for (const p of hull) zg = Math.min(zg, p[2]);
    if (!Number.isFinite(zg)) zg = terrain.zAt(at(r, C.x), at(r, C.y));
    const m = hull.length;
    overlay.setColor(SUPPORT_COLOR);
    if (m >= 2) {
      for (let i = 0; i < (m === 2 ? 1 : m); ++i) {
        const a = hull[i], b = hull[(i + 1) % m];
        overlay.band([a[0], a[1], a[2] + 0.004], [b[0], b[1], b[2] + 0.004], 0.008);
      }
    }
    if (C.com) {
      const cx = at(r, C.com[0]), cy = at(r, C.com[1]), cz = at(r, C.com[2]);
      overlay.setColor(COM_COLOR);
      overlay.disc(cx, cy, zg + 0.005, 0.02, 20);
      overlay.arrow([cx, cy, zg + 0.005], [cx, cy, cz], 0.004);
    }
    C.legs.forEach((L, i) => {
      const fx = at(r, L.force[0]), fy = at(r, L.force[1]), fz = at(r, L.force[2]);
      const len = Math.hypot(fx, fy, fz);
      if (!(at(r, L.contact) > 0.5 && len > 1)) return;
      const px = at(r, L.foot[0]), py = at(r, L.foot[1]), pz = at(r, L.foot[2]);
      const k = Math.max(0.05, len * FORCE_SCALE) / len;
      overlay.setColor(legColors[i]);
      overlay.arrow([px, py, pz], [px + fx * k, py + fy * k, pz + fz * k], 0.008, 0.04, 0.0125);
    });
    overlay.finish();
  }


  // ---- timeline
  const duration = log.t1 - log.t0;
  const s = data.summary;
  const outcomeTime = s.status === 'arrived' ? log.t1 : (s.fall_time ?? s.failure_time ?? log.t1);
  const outcomeText = s.status === 'arrived' ? 'arrived'
    : s.status === 'fell' ? `fell at t = ${(s.fall_time ?? 0).toFixed(2)} s: ${s.failure_reason || ''}`
      : `did not arrive${s.failure_time != null ? ` (t = ${s.failure_time.toFixed(2)} s)` : ''}: ${s.failure_reason || ''}`;
  const play = el('button', { id: 'play', type: 'button' }, '▶ play');
  const speed = el('select', { id: 'speed' });
  for (const v of [0.25, 0.5, 1, 2, 4, 8]) {
    const o = el('option', { value: String(v) }, `${v}x`);
    if (v === 1) o.selected = true;
    speed.append(o);
  }
  const follow = el('input', { id: 'follow', type: 'checkbox' });
  follow.checked = true;
  const followLabel = el('label', {}, ' follow');
  followLabel.prepend(follow);
  const clock = el('span', { id: 'clock' });
  const track = el('div', { id: 'track' });
  const slider = el('input', { id: 'scrub', type: 'range', min: String(log.t0), max: String(log.t1), step: 'any', value: String(log.t0) });
  const marks = el('div', { id: 'marks' });
  track.append(marks, slider);
  const pct = (t) => `${((t - log.t0) / (duration || 1)) * 100}%`;
  for (const f of s.footholds) {
    const t = f.touchdown_time ?? f.planned_time;
    if (t < log.t0 || t > log.t1) continue;
    const m = el('div', { class: 'step-mark', title: `${f.leg} touchdown t = ${t.toFixed(2)} s, landing error ${(1000 * f.error).toFixed(1)} mm` });
    m.style.left = pct(t);
    m.style.background = LEG_COLORS[f.leg] || '#888';
    marks.append(m);
  }
  const outcome = el('div', { id: 'outcome-marker', class: `outcome ${s.status}`, 'data-status': s.status, 'data-time': String(outcomeTime), title: outcomeText });
  outcome.style.left = pct(outcomeTime);
  marks.append(outcome);
  const outcomeLabel = el('span', { id: 'outcome-text', class: `outcome-text ${s.status}` }, outcomeText);
  ui.bar.append(play, speed, followLabel, clock, track, outcomeLabel);

  const plots = [];
  // ---- time and drawing
  function render() {
    if (dbg.mode === 'norender') return;
    if (state.follow) {
      const p = robot.position;
      const d = followStep.subVectors(p, state.lastBase);
      camera.position.add(d);
      controls.target.add(d);
      state.lastBase.copy(p);
    }
    controls.update();
    renderer.render(dbg.mode === 'empty' ? dbg.empty : scene, camera);
  }
  function setTime(tt) {
    state.t = Math.min(log.t1, Math.max(log.t0, tt));
    state.row = log.rowAt(state.t);
    poseRobot(state.row);
    // the slider and the clock text at most every 100 ms while playing (each repaint costs)
    const now = performance.now();
    if (!state.playing || !(now - state.lastUi < 100)) {
      state.lastUi = now;
      slider.value = String(state.t);
      clock.textContent = `t = ${state.t.toFixed(2)} / ${log.t1.toFixed(2)} s`;
    }
    for (const p of plots) p.drawCursor(state.t);
    render();
    return state.row;
  }
  function sizeView() {
    const w = ui.view.clientWidth, h = ui.view.clientHeight;
    renderer.setSize(w, h, true);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  function resize() {
    sizeView();
    for (const p of plots) p.resize();
    render();
  }
  // Dynamic resolution while playing (on by default; setAdaptiveResolution(false) turns it off;
  // measured on this machine's SwiftShader at load 3-7: faster than full resolution in 7 of 9
  // bench runs (+0.9 to +11.8 fps), slower in 2 (-0.8, -1.7); at load 2 it never starts;
  // docs/benchmarks_spot_view.md):
  // when the last 30 frames came slower than 50 per second, the 3-D view renders fewer pixels
  // (down to half its size in each direction, the browser scales it up); it goes back up
  // after two windows at 60 Hz, and a paused or scrubbed view is always drawn at full
  // resolution.
  function setScale(r) {
    if (r === state.scale) return;
    state.scale = r;
    state.scaleMin = Math.min(state.scaleMin, r);
    renderer.setPixelRatio(r);
  }
  function adaptResolution(interval) {
    const w = state.intervals;
    w.push(interval);
    if (w.length < 30) return;
    const mean = w.reduce((p, q) => p + q, 0) / w.length;
    state.intervals = [];
    if (!state.adaptive) return;
    if (mean > 20 && state.scale > 0.5) { setScale(state.scale - 0.125); state.good = 0; }
    else if (mean < 17.5 && state.scale < 1 && ++state.good >= 2) { setScale(state.scale + 0.125); state.good = 0; }
  }
  function setPlaying(on) {
    state.playing = on;
    state.intervals = [];
    // back to full resolution in the next frame, not inside this (input) handler
    if (!on && state.scale !== 1) requestAnimationFrame(() => { if (!state.playing && state.scale !== 1) { setScale(1); render(); } });
    if (!on) { state.lastUi = -Infinity; slider.value = String(state.t); clock.textContent = `t = ${state.t.toFixed(2)} / ${log.t1.toFixed(2)} s`; }
    state.lastWall = null;
    play.textContent = on ? '❚❚ pause' : '▶ play';
    if (on && state.t >= log.t1) setTime(log.t0);
  }
  play.addEventListener('click', () => setPlaying(!state.playing));
  speed.addEventListener('change', () => { state.speed = Number(speed.value); });
  follow.addEventListener('change', () => { state.follow = follow.checked; state.lastBase.copy(robot.position); });
  slider.addEventListener('input', () => { const v = Number(slider.value); setPlaying(false); setTime(v); });
  controls.addEventListener('change', () => { if (!state.playing) renderer.render(scene, camera); });
  window.addEventListener('resize', resize);
  window.addEventListener('keydown', (e) => { if (e.key === ' ' && e.target === document.body) { e.preventDefault(); setPlaying(!state.playing); } });

  function frame(now) {
    if (state.playing) {
      if (state.lastWall !== null) {
        const dt = (now - state.lastWall) / 1000;
        adaptResolution(now - state.lastWall);
        state.frameTimes.push(now);
        if (state.frameTimes.length > 600) state.frameTimes.shift();
        state.frames += 1;
        const w0 = performance.now();
        setTime(state.t + dt * state.speed);
        state.workMs += performance.now() - w0;
        if (state.t >= log.t1) setPlaying(false);
      }
      state.lastWall = now;
    }
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);

  const infoLines = [data.title, `${log.rows} samples at 100 Hz, ${duration.toFixed(1)} s; ${outcomeText}`,
    `yellow: Spot (simulated)${ghost ? ', blue ghost: the reference' : ''}; magenta: CoM ground projection; green: support polygon; arrows: contact forces (${1 / FORCE_SCALE} N per m); numbers: the plan's footholds`];
  ui.info.innerHTML = '';
  for (const l of infoLines) ui.info.append(el('div', {}, l));

  sizeView();
  mark('layout');
  setTime(log.t0);
  mark('first render');
  const shown = { scriptMs: performance.now(), firstFrameMs: null, firstPaintMs: null, readyMs: null };
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) if (e.name === 'first-contentful-paint') shown.firstPaintMs = e.startTime;
      if (window.spotReplay && window.spotReplay.ready) window.spotReplay.firstPaintMs = shown.firstPaintMs;
    }).observe({ type: 'paint', buffered: true });
  } catch { /* no paint timing: firstPaintMs stays null */ }
  // ---- plots: built after the first frame is on screen (the 3-D view shows first)
  function buildPlots() {
  const support = supportSeries(log);
  mark('support');
  const t = log.t;
  const seek = (tt) => setTime(tt);
  // every plot marks the fall (or failure) time
  const failAt = s.status !== 'arrived' && (s.fall_time ?? s.failure_time);
  const vlines = failAt != null && failAt !== false ? [{ x: failAt, color: '#e0301e' }] : [];
  const effort = names.map((n) => {
    const j = robot.joints[n];
    return j && j.limit && j.limit.effort > 0 ? Number(j.limit.effort) : NaN;
  });
  const jointColors = ['#d03030', '#e07070', '#800000', '#3050d0', '#7090f0', '#001870', '#e08a2a', '#f0b070', '#8a4a00', '#2a9d8f', '#70c0b0', '#005a50'];
  plots.push(new Plot(ui.side, {
    id: 'torque', title: '|joint torque| / limit (12 joints)', unit: '', t0: log.t0, t1: log.t1, onSeek: seek, vlines,
    series: names.map((n, i) => {
      const tau = log.column(`tau_${n}`);
      return { name: n, color: jointColors[i], x: t, y: scaled(tau, 1 / effort[i], true), label: false };
    }),
    hlines: [{ y: 1, color: '#c00', label: 'limit' }, { y: s.torque_limit_ratio ?? 0.98, color: '#f80', label: '' }],
  }));
  plots.push(new Plot(ui.side, {
    id: 'height', title: 'base height', unit: 'm', t0: log.t0, t1: log.t1, onSeek: seek, vlines,
    series: [{ name: 'z', color: '#333', x: t, y: log.column('z') }].concat(hasRef ? [{ name: 'z ref', color: '#44aaff', x: t, y: log.column('ref_z') }] : []),
  }));
  const deg = (a) => scaled(a, 180 / Math.PI, false);
  plots.push(new Plot(ui.side, {
    id: 'attitude', title: 'base roll / pitch', unit: 'deg', t0: log.t0, t1: log.t1, onSeek: seek, vlines,
    series: [{ name: 'roll', color: '#d03030', x: t, y: deg(log.column('roll')) }, { name: 'pitch', color: '#3050d0', x: t, y: deg(log.column('pitch')) }],
  }));
  plots.push(new Plot(ui.side, {
    id: 'margin', title: 'CoM margin to the support polygon', unit: 'mm', t0: log.t0, t1: log.t1, onSeek: seek, vlines,
    series: [{ name: 'margin', color: '#d400d4', x: t, y: scaled(support.margin, 1000, false) }],
  }));
  plots.push(new Plot(ui.side, {
    id: 'forces', title: 'contact force |f|', unit: 'N', t0: log.t0, t1: log.t1, onSeek: seek, vlines,
    series: LEGS.map((l) => {
      const fx = log.column(`force_${l}_x`), fy = log.column(`force_${l}_y`), fz = log.column(`force_${l}_z`);
      const f = new Float32Array(log.rows);
      for (let i = 0; i < f.length; ++i) f[i] = Math.sqrt(fx[i] * fx[i] + fy[i] * fy[i] + fz[i] * fz[i]);
      return { name: l, color: LEG_COLORS[l], x: t, y: f };
    }),
  }));
  plots.push(new Plot(ui.side, {
    id: 'landing', title: 'landing error per step', unit: 'mm', t0: log.t0, t1: log.t1, onSeek: seek, vlines,
    series: [],
    stems: s.footholds.map((f) => ({ x: f.measured_time, y: 1000 * f.error, color: LEG_COLORS[f.leg] || '#888' })),
  }));
  mark('plots');
  for (const p of plots) p.resize();
  mark('plots drawn');
  }

  const api = {
    ready: true,
    rows: log.rows,
    t0: log.t0,
    t1: log.t1,
    duration: () => duration,
    setTime: (tt) => setTime(tt),
    time: () => state.t,
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    setSpeed: (v) => { state.speed = v; speed.value = String(v); },
    playing: () => state.playing,
    /** The robot as the scene holds it: base position, quaternion and joint angles. */
    pose: () => {
      robot.updateMatrixWorld(true);
      const joints = {};
      for (const n of names) joints[n] = Number(robot.joints[n].angle);
      const foot = robot.getObjectByName('front_left_foot') || robot.links.front_left_lower_leg;
      const fp = foot ? new THREE.Vector3().setFromMatrixPosition(foot.matrixWorld) : null;
      return { base: robot.position.toArray(), quaternion: robot.quaternion.toArray(), joints, front_left_foot: fp ? fp.toArray() : null };
    },
    plotSamples: () => Object.fromEntries(plots.map((p) => [p.spec.id, p.sampleCounts()])),
    outcome: () => ({ status: s.status, time: outcomeTime, text: outcomeText, marker: outcome.id }),
    frameStats: () => {
      const ft = state.frameTimes;
      const span = ft.length > 1 ? (ft[ft.length - 1] - ft[0]) / 1000 : 0;
      return { frames: state.frames, fps: span > 0 ? (ft.length - 1) / span : 0,
        work_ms_per_frame: state.frames ? state.workMs / state.frames : 0,
        render_scale: state.scale, render_scale_min: state.scaleMin };
    },
    /** The 3-D view's resolution relative to its CSS size (default 1). */
    setRenderScale: (r) => { state.adaptive = false; setScale(r); resize(); },
    resetFrameStats: () => { state.frames = 0; state.frameTimes = []; state.workMs = 0; state.scaleMin = state.scale; },
    /** Dynamic resolution while playing (default on; off: always full resolution). */
    setAdaptiveResolution: (on) => { state.adaptive = !!on; if (!on) setScale(1); },
    /** The 3-D view as 160 x 90 grey levels (for comparing two times). */
    snapshot: () => {
      const c = document.createElement('canvas');
      c.width = 160; c.height = 90;
      const g = c.getContext('2d', { willReadFrequently: true });
      render();  // the drawing buffer is kept only until this task ends (no preserveDrawingBuffer)
      g.drawImage(renderer.domElement, 0, 0, 160, 90);
      const px = g.getImageData(0, 0, 160, 90).data;
      const out = new Array(160 * 90);
      for (let i = 0; i < out.length; ++i) out[i] = Math.round((px[4 * i] + px[4 * i + 1] + px[4 * i + 2]) / 3);
      return out;
    },
    /**
     * ms from the navigation's start: scriptMs, the 3-D view's first frame (robot posed)
     * submitted; firstFrameMs, the next animation frame after it (that frame produced);
     * firstPaintMs, the browser's first-contentful-paint (the presentation of that frame);
     * readyMs, the plots drawn too and this API set.
     */
    ...shown,
    timings,
    /**
     * Profiling (the bench's floor): 'base' (the page), 'empty' (an empty scene cleared and
     * shown each frame: what WebGL costs here at all), 'norender' (no 3-D drawing),
     * 'hide=a+b' / 'only=a+b' (scene objects by name), 'scale=0.5' (render scale); each
     * turns the dynamic resolution off (setAdaptiveResolution turns it back on).
     */
    profileVariant: (v) => {
      dbg.mode = v;
      document.getElementById('plots').style.display = v === 'noplots' ? 'none' : '';
      ui.info.style.display = v === 'noinfo' ? 'none' : '';
      const hide = v.startsWith('hide=') ? v.slice(5).split('+') : [];
      const only = v.startsWith('only=') ? v.slice(5).split('+') : null;
      scene.children.forEach((o, i) => { const n = o.name || `${o.type}${i}`; o.visible = only ? only.includes(n) : !hide.includes(n); });
      state.adaptive = false;
      setScale(v.startsWith('scale=') ? Number(v.slice(6)) : 1); resize();
      return [scene.children.map((o, i) => o.name || `${o.type}${i}`).join(' '), JSON.stringify(renderer.info.render), renderer.info.programs.length];
    },
  };
  // The plots once the first frame is out (two animation frames later), then the page API.
  requestAnimationFrame(() => requestAnimationFrame(() => {
    shown.firstFrameMs = performance.now();
    setTimeout(() => guarded(() => {
      buildPlots();
      for (const p of plots) p.drawCursor(state.t);
      shown.readyMs = performance.now();
      Object.assign(api, shown);
      window.spotReplay = api;
    }), 0);
  }));
  }
}

function guarded(f) {
  try {
    f();
  } catch (e) {
    document.body.textContent = `spot_view: the replay could not be shown: ${e && e.message}`;
    window.spotReplay = { ready: false, error: String(e && e.stack) };
    throw e;
  }
}

guarded(main);
