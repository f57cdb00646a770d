/**
 * Transfer between rigs of the same topology: chosen targets of another loaded rig (same vertex
 * count and order, e.g. two Ready Player Me heads) copied onto this one, delta for delta. A name
 * this rig already has is replaced; new names are added at the end.
 *
 * @example
 * const { targets, added, replaced } = transferTargets(model, readTargets(model), other, ['mouthSmileLeft']);
 */
import type { RigModel } from '../../rig/rig-model';
import { EditError, readTargets, shapeDelta, targetNamed, type EditTarget } from '../rig-targets';

export function transferTargets(model: RigModel, targets: EditTarget[], from: RigModel, names: string[]): { targets: EditTarget[]; added: string[]; replaced: string[] } {
  const nv = model.core.vertexCount, nf = from.core.vertexCount;
  const meshes = (m: RigModel) => m.bindings.map((b) => b.mesh.geometry.attributes.position.count).join('+');
  if (nv !== nf || meshes(model) !== meshes(from)) throw new EditError(`the two rigs differ in topology (${meshes(from)} vertices against this rig's ${meshes(model)}): targets transfer only between meshes with the same vertices in the same order`);
  const source = readTargets(from);
  const out = [...targets];
  const added: string[] = [], replaced: string[] = [];
  for (const n of names) {
    const t = targetNamed(source, n);
    if (t.drivers) throw new EditError(`"${n}" is a combination target: transfer its drivers and make it here`);
    const copy: EditTarget = { name: n, lo: t.lo, hi: t.hi, group: t.group, shapes: t.shapes.map((s) => ({ knot: s.knot, delta: shapeDelta(from, s).slice() })) };
    const i = out.findIndex((x) => x.name === n);
    if (i >= 0) { out[i] = { ...copy, group: out[i].group ?? copy.group }; replaced.push(n); } else { out.push(copy); added.push(n); }
  }
  return { targets: out, added, replaced };
}
