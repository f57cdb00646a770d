import { describe, expect, it, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { initCore, mirrorMap } from '../../web/core';

const ROOT = join(import.meta.dirname, '../..');

beforeAll(async () => { await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm'))); });

describe('mirrorMap (the core, in Node)', () => {
  it('maps the built-in face onto itself exactly: every vertex of every part has its twin', async () => {
    const doc = await new NodeIO().read(join(ROOT, 'public/generated/canonical-face.glb'));
    const parts = doc.getRoot().listMeshes().flatMap((m) => m.listPrimitives()).map((p) => p.getAttribute('POSITION')!.getArray() as Float32Array);
    const positions = new Float32Array(parts.reduce((n, p) => n + p.length, 0));
    parts.reduce((o, p) => { positions.set(p, o); return o + p.length; }, 0);
    const m = mirrorMap(positions, 1e-6);
    expect(m.twin.length).toBe(positions.length / 3);
    expect(m.unmatched).toBe(0);
    // exact for any purpose: every twin is the mirror image to 1e-12 (the face is 0.15 units wide;
    // vertices on the mid-plane sit within 1e-15 of it, seams duplicate vertices)
    expect(m.worst).toBeLessThan(1e-12);
    let pairs = 0;
    const at = (v: number) => Array.from(positions.subarray(v * 3, v * 3 + 3));
    for (let i = 0; i < m.twin.length; i++) {
      const t = m.twin[i], [x, y, z] = at(i), [tx, ty, tz] = at(t);
      expect(Math.max(Math.abs(tx + x), Math.abs(ty - y), Math.abs(tz - z))).toBeLessThan(1e-12);
      const [bx, by, bz] = at(m.twin[t]);
      expect(Math.max(Math.abs(bx - x), Math.abs(by - y), Math.abs(bz - z))).toBeLessThan(1e-12);
      if (Math.abs(x) > 1e-9) pairs++;
    }
    expect(pairs).toBeGreaterThan(0.8 * m.twin.length);
  });

  it('reports vertices with no twin within the tolerance', () => {
    const m = mirrorMap(Float32Array.of(1, 0, 0, -1, 0, 0, 0.5, 1, 0), 1e-3);
    expect(Array.from(m.twin)).toEqual([1, 0, -1]);
    expect(m.unmatched).toBe(1);
    expect(() => mirrorMap(Float32Array.of(1, 2), 1e-3)).toThrow(/3 values per vertex/);
  });
});
