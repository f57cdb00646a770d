/**
 * The auto-rig template: the built-in face (MediaPipe's canonical mesh, whose vertices are the
 * landmark network's points) with its 52 sculpted targets, read from the built-in rig's file —
 * the skin's positions and triangles, every shape's delta, and its inner parts (eyes, teeth) with
 * each vertex's part, so the parts' rigid motion per shape can be read off.
 *
 * @example
 * const t = templateFrom(gltf.scene);
 * t.surface.positions.length / 3; // 468
 * t.shapes.find((s) => s.name === 'jawOpen@0.5');
 */
import * as THREE from 'three';
import { parseShapeName } from '../rig/inbetweens';
import type { Surface } from '../core';

/** The built-in face's inner parts (the Part enum of web/rig/default-face/parts.ts). */
export const PART = { EyeLeft: 0, EyeRight: 1, Cavity: 2, UpperTeeth: 3, LowerTeeth: 4, Tongue: 5, Socket: 6 } as const;

export interface TemplateShape {
  /** The morph target's name (`jawOpen@0.5` for an in-between). */
  name: string;
  target: string;
  knot: number;
  /** Delta on the skin (x y z per template vertex, cm). */
  face: Float32Array;
  /** Delta on the inner parts. */
  parts: Float32Array;
}

export interface Template {
  surface: Surface;
  shapes: TemplateShape[];
  /** Target names in file order, with their knots. */
  targets: { name: string; knots: number[] }[];
  parts: { positions: Float32Array; part: Uint8Array };
  eyes: { left: { center: number[]; radius: number }; right: { center: number[]; radius: number } };
}

/** An attribute's values in vertex order (the file may interleave them). */
function valuesOf(a: THREE.BufferAttribute | THREE.InterleavedBufferAttribute): Float32Array {
  const out = new Float32Array(a.count * a.itemSize);
  for (let i = 0; i < a.count; i++) for (let c = 0; c < a.itemSize; c++) out[i * a.itemSize + c] = a.getComponent(i, c);
  return out;
}

function indexOf(g: THREE.BufferGeometry): Uint32Array {
  if (g.index) return Uint32Array.from(g.index.array as ArrayLike<number>);
  return Uint32Array.from({ length: g.attributes.position.count }, (_, i) => i);
}

/** Reads the template from the built-in rig's scene (throws if the scene is not that rig). */
export function templateFrom(scene: THREE.Object3D): Template {
  const meshes: THREE.Mesh[] = [];
  scene.traverse((o) => { if ((o as THREE.Mesh).isMesh) meshes.push(o as THREE.Mesh); });
  const skin = meshes.find((m) => m.geometry.attributes.position.count === 468 && m.geometry.morphAttributes.position?.length);
  const inner = meshes.find((m) => m.geometry.attributes._part);
  let extras: { eyes?: Template['eyes'] } | undefined;
  for (let o: THREE.Object3D | null = skin ?? null; o && !extras; o = o.parent) extras = (o.userData as { blendface?: typeof extras }).blendface;
  if (!skin || !inner || !extras?.eyes) throw new Error('the auto-rig template (the built-in face) is missing or out of date: run `npm run build`');
  const names: string[] = [];
  for (const [n, i] of Object.entries(skin.morphTargetDictionary ?? {})) names[i] = n;
  const innerDict = inner.morphTargetDictionary ?? {};
  const shapes: TemplateShape[] = names.map((name, i) => {
    const [target, knot] = parseShapeName(name);
    const j = innerDict[name];
    return {
      name, target, knot,
      face: valuesOf(skin.geometry.morphAttributes.position![i]),
      parts: j !== undefined ? valuesOf(inner.geometry.morphAttributes.position![j]) : new Float32Array(inner.geometry.attributes.position.count * 3),
    };
  });
  const targets: Template['targets'] = [];
  for (const s of shapes) {
    let t = targets.find((x) => x.name === s.target);
    if (!t) targets.push((t = { name: s.target, knots: [] }));
    t.knots.push(s.knot);
  }
  return {
    surface: { positions: valuesOf(skin.geometry.attributes.position), triangles: indexOf(skin.geometry) },
    shapes,
    targets,
    parts: { positions: valuesOf(inner.geometry.attributes.position), part: Uint8Array.from(valuesOf(inner.geometry.attributes._part)) },
    eyes: extras.eyes,
  };
}

/** ARKit targets defined only on top of another: mouthClose closes the lips of an opened jaw. */
export const CORRECTIVE_OF: Readonly<Record<string, string>> = { mouthClose: 'jawOpen' };

/**
 * Per template shape, the index of the shape it corrects (same knot, else the base's full shape) or −1.
 *
 * ```ts
 * correctiveBases(template)[template.shapes.findIndex((s) => s.name === 'mouthClose')]; // jawOpen's index
 * ```
 */
export function correctiveBases(template: Template): number[] {
  return template.shapes.map((s) => {
    const base = CORRECTIVE_OF[s.target];
    if (!base) return -1;
    const same = template.shapes.findIndex((b) => b.target === base && b.knot === s.knot);
    return same >= 0 ? same : template.shapes.findIndex((b) => b.target === base && b.knot === 1);
  });
}
