/**
 * `window.blendface`: the handle headless tests (and curious users in the console) drive the
 * studio by. Everything here goes through the same objects the UI uses.
 */
import * as THREE from 'three';
import { computeMorphedAttributes } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import type { RigModel } from './rig/rig-model';
import type { Pose } from './state/pose';
import type { History } from './state/history';
import type { Viewport } from './view/viewport';
import type { PinTool } from './view/pins';

export interface Studio {
  ready: Promise<void>;
  pose: Pose;
  history: History;
  view: Viewport;
  pins: PinTool;
  readonly model: RigModel | null;
  openFiles(files: File[]): Promise<void>;
  undo(): void;
  redo(): void;
  messages: HTMLElement;
}

export function exposeTestApi(s: Studio) {
  const api = {
    ready: s.ready.then(() => true),
    names: () => [...s.pose.names],
    weights: () => Object.fromEntries(s.pose.names.map((n, i) => [n, s.pose.weights[i]])),
    weightArray: () => Array.from(s.pose.weights),
    set: (name: string, v: number) => s.pose.set(name, v, 'api'),
    setAll: (w: number[]) => s.pose.setAll(w, 'api'),
    rig: () => s.model && {
      label: s.model.label,
      targets: s.model.targets.map((t) => ({ ...t })),
      vertices: s.model.core.vertexCount,
      shapes: s.model.core.shapeCount,
      meshes: s.model.bindings.length,
    },
    message: () => (s.messages.hidden ? '' : s.messages.textContent ?? ''),
    pinCount: () => s.pins.pins.length,
    /** Page coordinates of a rig vertex (core index) at the current weights. */
    vertexScreen: (i: number) => {
      const m = s.model!;
      m.core.evaluate();
      const p = m.core.positions;
      return api.rootToScreen([p[i * 3], p[i * 3 + 1], p[i * 3 + 2]]);
    },
    rootToScreen: (p: number[]) => {
      const m = s.model!;
      const w = m.root.localToWorld(new THREE.Vector3(p[0], p[1], p[2])).project(s.view.camera);
      const r = s.view.canvas.getBoundingClientRect();
      return { x: r.left + ((w.x + 1) / 2) * r.width, y: r.top + ((1 - w.y) / 2) * r.height };
    },
    /** Root-space position of pin k at the current weights. */
    pinPosition: (k: number) => {
      s.model!.core.evaluate();
      return s.pins.pinPosition(s.pins.pins[k]).toArray();
    },
    /** Pixel size of one rig unit at vertex i's depth (for converting mouse moves to rig units). */
    unitsPerPixel: (i: number) => {
      const a = api.vertexScreen(i);
      const m = s.model!;
      const p = m.core.positions;
      const b = api.rootToScreen([p[i * 3] + 1, p[i * 3 + 1], p[i * 3 + 2]]);
      return 1 / Math.hypot(b.x - a.x, b.y - a.y);
    },
    /** Max |Wasm evaluation − three.js computeMorphedAttributes| over every morph mesh at the current weights. */
    compareWithThree: () => {
      const m = s.model!;
      m.core.evaluate();
      const P = m.core.positions;
      let worst = 0;
      const rootInv = new THREE.Matrix4().copy(m.root.matrixWorld).invert();
      for (const b of m.bindings) {
        let mesh = b.mesh;
        if (!mesh.geometry.attributes.normal) {
          // computeMorphedAttributes also morphs normals: give a normal-less rig some (positions are unaffected)
          const g = mesh.geometry.clone();
          g.computeVertexNormals();
          mesh = new THREE.Mesh(g, mesh.material);
          mesh.morphTargetInfluences = b.mesh.morphTargetInfluences;
        }
        const morphed = (computeMorphedAttributes(mesh) as { morphedPositionAttribute: THREE.BufferAttribute }).morphedPositionAttribute;
        const toRoot = new THREE.Matrix4().multiplyMatrices(rootInv, b.mesh.matrixWorld);
        const v = new THREE.Vector3();
        for (let i = 0; i < morphed.count; i++) {
          v.fromBufferAttribute(morphed, i).applyMatrix4(toRoot);
          const j = (b.offset + i) * 3;
          worst = Math.max(worst, Math.abs(v.x - P[j]), Math.abs(v.y - P[j + 1]), Math.abs(v.z - P[j + 2]));
        }
      }
      return worst;
    },
    renderNow: () => s.view.renderNow(),
    openFiles: s.openFiles,
    undo: s.undo,
    redo: s.redo,
  };
  (window as unknown as { blendface: typeof api }).blendface = api;
  return api;
}
