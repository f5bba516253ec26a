// The support polygon's geometry (web/src/geometry.js), run by node's test runner.
import test from 'node:test';
import assert from 'node:assert/strict';
import { convexHull, signedDistanceToPolygon } from '../src/geometry.js';

const square = [[0, 0], [1, 0], [1, 1], [0, 1]];

test('hull of a square with an inner point and a collinear point is the square, CCW', () => {
  const h = convexHull([[0.5, 0.5], [1, 1], [0, 0], [1, 0], [0, 1], [0.5, 0]]);
  assert.equal(h.length, 4);
  let area = 0;
  for (let i = 0; i < h.length; ++i) {
    const a = h[i], b = h[(i + 1) % h.length];
    area += a[0] * b[1] - b[0] * a[1];
  }
  assert.ok(Math.abs(area / 2 - 1) < 1e-12, `area ${area / 2}`);
});

test('hull keeps extra coordinates (foot z) and handles 0, 1, 2 and duplicate points', () => {
  assert.deepEqual(convexHull([]), []);
  assert.deepEqual(convexHull([[1, 2, 3]]), [[1, 2, 3]]);
  assert.equal(convexHull([[1, 2, 3], [1, 2, 4]]).length, 1);
  assert.equal(convexHull([[0, 0, 0.1], [1, 0, 0.2]]).length, 2);
  const h = convexHull([[0, 0, 0.1], [1, 0, 0.2], [0, 1, 0.3]]);
  assert.deepEqual(h.map((p) => p[2]).sort(), [0.1, 0.2, 0.3]);
});

test('signed distance: inside positive (nearest edge), outside negative, on the edge zero', () => {
  assert.ok(Math.abs(signedDistanceToPolygon([0.5, 0.5], square) - 0.5) < 1e-12);
  assert.ok(Math.abs(signedDistanceToPolygon([0.9, 0.5], square) - 0.1) < 1e-12);
  assert.ok(Math.abs(signedDistanceToPolygon([2, 0.5], square) + 1) < 1e-12);
  assert.ok(Math.abs(signedDistanceToPolygon([2, 2], square) + Math.SQRT2) < 1e-12);
  assert.ok(Math.abs(signedDistanceToPolygon([1, 0.5], square)) < 1e-12);
});

test('two feet: minus the distance to the segment; one foot: minus the distance to it', () => {
  const seg = [[0, 0], [2, 0]];
  assert.ok(Math.abs(signedDistanceToPolygon([1, 0.5], seg) + 0.5) < 1e-12);
  assert.ok(Math.abs(signedDistanceToPolygon([3, 0], seg) + 1) < 1e-12);
  assert.ok(Math.abs(signedDistanceToPolygon([3, 4], [[0, 0]]) + 5) < 1e-12);
  assert.ok(Number.isNaN(signedDistanceToPolygon([0, 0], [])));
});
