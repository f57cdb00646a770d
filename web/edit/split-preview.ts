/**
 * Split falloff preview: while on, every morph mesh is drawn with vertex colours showing how much
 * of a vertex goes to the left half (orange) and how much to the right (blue) for the split width
 * set, from the core's own split (`splitLeftRight` on a unit delta), the face keeping its pose.
 * Turned off (the meshes' own geometry and materials back) before any edit.
 *
 * @example
 * const preview = new SplitPreview(() => model);
 * preview.show(0.5);  preview.hide();
 */
import * as THREE from 'three';
import { splitLeftRight } from '../core';
import type { RigModel } from '../rig/rig-model';
import { shallowGeometry } from './write-targets';

const LEFT = new THREE.Color(0xff9a2e), RIGHT = new THREE.Color(0x3aa0ff);

export class SplitPreview {
  private saved: { mesh: THREE.Mesh; geometry: THREE.BufferGeometry; material: THREE.Material | THREE.Material[] }[] = [];
  private material = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.6, metalness: 0 });
  constructor(private model: () => RigModel | null) {}

  get on() { return this.saved.length > 0; }

  /** Shows the falloff of a split `width` wide (rig units) across x = 0. */
  show(width: number) {
    const m = this.model();
    if (!m) return;
    const ones = new Float32Array(m.neutral.length).fill(1);
    const { left } = splitLeftRight(m.neutral, ones, Math.max(0, width) || 0);
    if (!this.on) this.saved = m.bindings.map((b) => ({ mesh: b.mesh, geometry: b.mesh.geometry, material: b.mesh.material }));
    const c = new THREE.Color();
    for (const [k, b] of m.bindings.entries()) {
      const g = this.saved[k].geometry, n = g.attributes.position.count;
      const colors = new Float32Array(n * 3);
      for (let i = 0; i < n; i++) { c.copy(RIGHT).lerp(LEFT, left[(b.offset + i) * 3]); colors.set([c.r, c.g, c.b], i * 3); }
      const pg = shallowGeometry(g);
      pg.morphAttributes = g.morphAttributes;
      pg.morphTargetsRelative = g.morphTargetsRelative;
      pg.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
      if (b.mesh.geometry !== g) b.mesh.geometry.dispose();
      b.mesh.geometry = pg;
      b.mesh.material = this.material;
    }
  }

  /** Puts the meshes' own geometry and materials back. */
  hide() {
    for (const s of this.saved) {
      if (s.mesh.geometry !== s.geometry) s.mesh.geometry.dispose();
      s.mesh.geometry = s.geometry;
      s.mesh.material = s.material;
    }
    this.saved = [];
  }
}
