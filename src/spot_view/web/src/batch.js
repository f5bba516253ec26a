// Few draw calls: on a GPU-less machine (WebGL in SwiftShader) every draw call and every
// distinct pipeline (shader x blend/depth state) costs, the first frame compiles each one.
//  - RigidBatch: a robot (urdf-loader's link tree) drawn as one mesh; every frame its
//    shapes' vertices are put in world space (and lit per vertex) on the CPU, a few thousand
//    vertices.
//  - TriangleBuffer: dynamic overlays (support polygon, CoM, force arrows) rebuilt per frame
//    into one vertex-coloured triangle list.

import * as THREE from 'three';

/**
 * Lower-resolution stand-ins for urdf-loader's primitives (30 x 30 spheres, 30-gon cylinders):
 * SwiftShader pays per triangle (measured: a robot of 1 532 triangles 3.8 ms of GPU-process CPU
 * per frame over an empty scene, of 412 triangles 1.7 ms), and the feet are a few pixels wide.
 */
export const COARSE = {
  box: new THREE.BoxGeometry(1, 1, 1),
  sphere: new THREE.SphereGeometry(1, 6, 4),
  cylinder: new THREE.CylinderGeometry(1, 1, 1, 8),
};
const COARSE_SET = new Set(Object.values(COARSE));
function coarseGeometry(g) {
  if (COARSE_SET.has(g)) return g;
  if (g.type === 'SphereGeometry') return COARSE.sphere;
  if (g.type === 'CylinderGeometry') return COARSE.cylinder;
  return g;
}

const LIGHT = new THREE.Vector3(0.35, -0.55, 0.76).normalize();

/** Per-vertex light of a world normal: hemisphere ambient plus one directional light. */
export function shade(nx, ny, nz) {
  return 0.5 + 0.12 * nz + 0.5 * Math.max(0, nx * LIGHT.x + ny * LIGHT.y + nz * LIGHT.z);
}

export class RigidBatch {
  /**
   * @param root the robot (its meshes are hidden: the batch draws them)
   * @param colorOf (mesh) => THREE.Color of that shape
   * @param lit light per vertex (else the colours are the shapes' own)
   * @param material the batch's material (vertexColors)
   */
  constructor(root, { colorOf, lit, material }) {
    this.root = root;
    this.lit = lit;
    this.parts = [];
    let nv = 0, ni = 0;
    root.traverse((o) => {
      if (!o.isMesh) return;
      const g = coarseGeometry(o.geometry);
      const count = g.attributes.position.count;
      this.parts.push({ mesh: o, geom: g, offset: nv, count, color: colorOf(o) });
      nv += count;
      ni += g.index ? g.index.count : count;
      o.visible = false;
    });
    this.position = new Float32Array(nv * 3);
    this.color = new Float32Array(nv * 3);
    const index = nv < 65536 ? new Uint16Array(ni) : new Uint32Array(ni);
    let k = 0;
    for (const p of this.parts) {
      if (p.geom.index) {
        const src = p.geom.index.array;
        for (let i = 0; i < src.length; ++i) index[k++] = src[i] + p.offset;
      } else {
        for (let i = 0; i < p.count; ++i) index[k++] = i + p.offset;
      }
      for (let i = 0; i < p.count; ++i) {
        this.color[3 * (p.offset + i)] = p.color.r;
        this.color[3 * (p.offset + i) + 1] = p.color.g;
        this.color[3 * (p.offset + i) + 2] = p.color.b;
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(this.position, 3).setUsage(THREE.DynamicDrawUsage));
    geometry.setAttribute('color', new THREE.BufferAttribute(this.color, 3).setUsage(lit ? THREE.DynamicDrawUsage : THREE.StaticDrawUsage));
    geometry.setIndex(new THREE.BufferAttribute(index, 1));
    this.mesh = new THREE.Mesh(geometry, material);
    this.mesh.frustumCulled = false;  // its vertices are in world space already
    this.mesh.matrixAutoUpdate = false;
    this.normalMatrix = new THREE.Matrix3();
  }

  /** The shapes where the link tree has them now (call after posing the robot). */
  update() {
    this.root.updateMatrixWorld(true);
    const P = this.position, C = this.color, nm = this.normalMatrix;
    for (const p of this.parts) {
      const e = p.mesh.matrixWorld.elements;
      const src = p.geom.attributes.position.array;
      const nrm = p.geom.attributes.normal.array;
      nm.getNormalMatrix(p.mesh.matrixWorld);
      const n = nm.elements;
      const { r, g, b } = p.color;
      for (let i = 0, o = 3 * p.offset; i < 3 * p.count; i += 3, o += 3) {
        const x = src[i], y = src[i + 1], z = src[i + 2];
        P[o] = e[0] * x + e[4] * y + e[8] * z + e[12];
        P[o + 1] = e[1] * x + e[5] * y + e[9] * z + e[13];
        P[o + 2] = e[2] * x + e[6] * y + e[10] * z + e[14];
        if (this.lit) {
          const a = nrm[i], bb = nrm[i + 1], c = nrm[i + 2];
          let nx = n[0] * a + n[3] * bb + n[6] * c, ny = n[1] * a + n[4] * bb + n[7] * c, nz = n[2] * a + n[5] * bb + n[8] * c;
          const len = Math.hypot(nx, ny, nz) || 1;
          nx /= len; ny /= len; nz /= len;
          const l = shade(nx, ny, nz);
          C[o] = r * l; C[o + 1] = g * l; C[o + 2] = b * l;
        }
      }
    }
    const geom = this.mesh.geometry;
    geom.attributes.position.needsUpdate = true;
    if (this.lit) geom.attributes.color.needsUpdate = true;
  }
}

/** A vertex-coloured triangle list rebuilt every frame (fixed capacity, one draw call). */
export class TriangleBuffer {
  constructor(maxVertices, material) {
    this.max = maxVertices;
    this.position = new Float32Array(maxVertices * 3);
    this.color = new Float32Array(maxVertices * 3);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(this.position, 3).setUsage(THREE.DynamicDrawUsage));
    geometry.setAttribute('color', new THREE.BufferAttribute(this.color, 3).setUsage(THREE.DynamicDrawUsage));
    this.mesh = new THREE.Mesh(geometry, material);
    this.mesh.frustumCulled = false;
    this.mesh.matrixAutoUpdate = false;
    this.n = 0;
    this.c = [1, 1, 1];
  }

  clear() { this.n = 0; }
  setColor(color) { this.c = [color.r, color.g, color.b]; }
  vertex(x, y, z) {
    if (this.n >= this.max) return;
    const o = 3 * this.n++;
    this.position[o] = x; this.position[o + 1] = y; this.position[o + 2] = z;
    this.color[o] = this.c[0]; this.color[o + 1] = this.c[1]; this.color[o + 2] = this.c[2];
  }
  tri(a, b, c) {
    this.vertex(a[0], a[1], a[2]); this.vertex(b[0], b[1], b[2]); this.vertex(c[0], c[1], c[2]);
  }
  quad(a, b, c, d) { this.tri(a, b, c); this.tri(a, c, d); }

  /** A flat band of width w along a -> b (z kept). */
  band(a, b, w) {
    const dx = b[0] - a[0], dy = b[1] - a[1];
    const len = Math.hypot(dx, dy);
    if (!(len > 0)) return;
    const px = -dy / len * w / 2, py = dx / len * w / 2;
    this.quad([a[0] - px, a[1] - py, a[2]], [b[0] - px, b[1] - py, b[2]], [b[0] + px, b[1] + py, b[2]], [a[0] + px, a[1] + py, a[2]]);
  }

  /** A horizontal disc. */
  disc(x, y, z, r, segments = 16) {
    for (let i = 0; i < segments; ++i) {
      const a0 = 2 * Math.PI * i / segments, a1 = 2 * Math.PI * (i + 1) / segments;
      this.tri([x, y, z], [x + r * Math.cos(a0), y + r * Math.sin(a0), z], [x + r * Math.cos(a1), y + r * Math.sin(a1), z]);
    }
  }

  /**
   * A stick from a to b of width w (two crossed quads, seen from any side) and, if head > 0,
   * a cone of that length and radius at b's end (b is the tip).
   */
  arrow(a, b, w, head = 0, headRadius = 0) {
    const d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    const len = Math.hypot(d[0], d[1], d[2]);
    if (!(len > 0)) return;
    d[0] /= len; d[1] /= len; d[2] /= len;
    // two unit vectors perpendicular to d
    const t = Math.abs(d[2]) < 0.9 ? [0, 0, 1] : [1, 0, 0];
    let u = [d[1] * t[2] - d[2] * t[1], d[2] * t[0] - d[0] * t[2], d[0] * t[1] - d[1] * t[0]];
    const ul = Math.hypot(u[0], u[1], u[2]);
    u = [u[0] / ul, u[1] / ul, u[2] / ul];
    const v = [d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0]];
    const h = Math.min(head, len);
    const s = len - h;  // shaft length
    const e = [a[0] + d[0] * s, a[1] + d[1] * s, a[2] + d[2] * s];
    if (s > 0) {
      for (const q of [u, v]) {
        const ox = q[0] * w / 2, oy = q[1] * w / 2, oz = q[2] * w / 2;
        this.quad([a[0] - ox, a[1] - oy, a[2] - oz], [e[0] - ox, e[1] - oy, e[2] - oz], [e[0] + ox, e[1] + oy, e[2] + oz], [a[0] + ox, a[1] + oy, a[2] + oz]);
      }
    }
    if (h > 0) {
      const segs = 8;
      for (let i = 0; i < segs; ++i) {
        const a0 = 2 * Math.PI * i / segs, a1 = 2 * Math.PI * (i + 1) / segs;
        const p0 = [0, 1, 2].map((k) => e[k] + headRadius * (Math.cos(a0) * u[k] + Math.sin(a0) * v[k]));
        const p1 = [0, 1, 2].map((k) => e[k] + headRadius * (Math.cos(a1) * u[k] + Math.sin(a1) * v[k]));
        this.tri(p0, p1, b);
        this.tri(p1, p0, e);
      }
    }
  }

  finish() {
    const g = this.mesh.geometry;
    g.setDrawRange(0, this.n);
    for (const name of ['position', 'color']) {
      const attr = g.attributes[name];
      attr.clearUpdateRanges();
      attr.addUpdateRange(0, Math.max(3, this.n * 3));
      attr.needsUpdate = true;
    }
  }
}
