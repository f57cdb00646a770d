// The character plumbing on synthetic scene graphs: the head finder (skinned, separate nodes, one
// mesh), the head pose on top of the rest pose (pivot, neck share, inverse), the empty-target
// detector, ARKit coverage with stand-ins, and how an animation's interpolation is sampled.
import { describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { findHead } from '../../web/rig/find-head';
import { HeadRig } from '../../web/rig/head-pose';
import { emptyShapes } from '../../web/rig/empty-targets';
import { arkitCoverage } from '../../web/rig/coverage';
import { ARKIT_NAMES } from '../../web/rig/arkit';
import { sampleTimes } from '../../web/io/import-animations';
import { inTargetSet, notDriven, type TargetSet } from '../../web/rig/target-sets';

/** A mesh of `n` vertices on a small grid around `centre`, with morph targets named `names` (deltas given per name). */
function morphMesh(name: string, n: number, centre: THREE.Vector3, targets: Record<string, number>, skinned?: { skeleton: THREE.Skeleton; joints: number[][]; weights: number[][] }) {
  const pos = new Float32Array(n * 3);
  for (let i = 0; i < n; i++) { pos[i * 3] = centre.x + (i % 5) * 0.01; pos[i * 3 + 1] = centre.y + Math.floor(i / 5) * 0.01; pos[i * 3 + 2] = centre.z; }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.morphAttributes.position = Object.values(targets).map((d) => new THREE.BufferAttribute(new Float32Array(n * 3).map((_, k) => (k % 3 === 1 ? d : 0)), 3));
  g.morphTargetsRelative = true;
  let mesh: THREE.Mesh;
  if (skinned) {
    g.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(skinned.joints.flat(), 4));
    g.setAttribute('skinWeight', new THREE.Float32BufferAttribute(skinned.weights.flat(), 4));
    const sm = new THREE.SkinnedMesh(g, new THREE.MeshBasicMaterial());
    sm.bind(skinned.skeleton);
    mesh = sm;
  } else mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial());
  mesh.name = name;
  mesh.updateMorphTargets();
  mesh.morphTargetDictionary = Object.fromEntries(Object.keys(targets).map((k, i) => [k, i]));
  return mesh;
}

function skeletonRig() {
  const root = new THREE.Group();
  const hips = new THREE.Bone(); hips.name = 'pelvis'; hips.position.set(0, 1, 0);
  const neck = new THREE.Bone(); neck.name = 'b_neck'; neck.position.set(0, 0.5, 0); neck.quaternion.setFromEuler(new THREE.Euler(0.2, 0, 0));
  const head = new THREE.Bone(); head.name = 'cranium'; head.position.set(0, 0.1, 0); head.quaternion.setFromEuler(new THREE.Euler(-0.2, 0.1, 0));
  const jaw = new THREE.Bone(); jaw.name = 'jaw'; jaw.position.set(0, -0.05, 0.05);
  hips.add(neck); neck.add(head); head.add(jaw);
  root.add(hips);
  root.updateMatrixWorld(true);
  const skeleton = new THREE.Skeleton([hips, neck, head, jaw]);
  // 20 vertices: most on the head bone (index 2), some on the jaw, a few on the neck
  const joints = Array.from({ length: 20 }, (_, i) => (i < 12 ? [2, 3, 0, 0] : i < 17 ? [3, 2, 0, 0] : [1, 2, 0, 0]));
  const weights = Array.from({ length: 20 }, (_, i) => (i < 12 ? [0.9, 0.1, 0, 0] : i < 17 ? [0.7, 0.3, 0, 0] : [0.6, 0.4, 0, 0]));
  const face = morphMesh('face', 20, new THREE.Vector3(0, 1.6, 0.1), { jawOpen: 0.01 }, { skeleton, joints, weights });
  root.add(face);
  root.updateMatrixWorld(true);
  return { root, face, hips, neck, head };
}

describe('head finder', () => {
  it('skinned: the bone the face is weighted to most, whatever its name, with its parent as the neck', () => {
    const { root, face, head, neck } = skeletonRig();
    const h = findHead(root, [face]);
    expect(h.kind).toBe('bone');
    expect(h.nodes).toEqual([head]);
    expect(h.neck).toBe(neck);
    expect(h.pivot.distanceTo(new THREE.Vector3().setFromMatrixPosition(head.matrixWorld))).toBeLessThan(1e-9);
  });

  it('separate nodes: the common ancestor of face, eyes and teeth, turning about the face centre', () => {
    const root = new THREE.Group();
    const body = new THREE.Group(); body.name = 'Body'; body.position.set(0, -3, 0);
    const headGroup = new THREE.Group(); headGroup.name = 'grp_head'; headGroup.position.set(0, 4.5, 0);
    const face = morphMesh('face', 20, new THREE.Vector3(0, 0, 0), { jawOpen: 0.01 });
    const eyeL = morphMesh('eyeL', 10, new THREE.Vector3(0.03, 0.05, 0.02), { eyeLookUpLeft: 0.005 });
    const teeth = morphMesh('teeth', 10, new THREE.Vector3(0, -0.02, 0.01), { jawOpen: 0.01 });
    headGroup.add(face, eyeL, teeth);
    body.add(headGroup);
    root.add(body);
    root.updateMatrixWorld(true);
    const h = findHead(root, [face, eyeL, teeth]);
    expect(h.kind).toBe('ancestor');
    expect(h.nodes).toEqual([headGroup]);
    // the pivot is the meshes' box centre (in root space), not the group's origin
    const box = new THREE.Box3().setFromObject(headGroup, true);
    expect(h.pivot.distanceTo(box.getCenter(new THREE.Vector3()))).toBeLessThan(1e-6);
    // a 20° turn keeps the eye where it sits in the face, and turns about the pivot
    const rig = new HeadRig(root, h);
    const p = (o: THREE.Mesh, i: number) => new THREE.Vector3().fromBufferAttribute(o.geometry.attributes.position as THREE.BufferAttribute, i).applyMatrix4(o.matrixWorld);
    const d0 = p(eyeL, 3).distanceTo(p(face, 7));
    const x0 = p(face, 7);
    const q = new THREE.Quaternion().setFromEuler(new THREE.Euler(0.1, 0.35, -0.05));
    rig.apply(q.toArray(), [0, 0, 0]);
    root.updateMatrixWorld(true);
    expect(Math.abs(p(eyeL, 3).distanceTo(p(face, 7)) - d0)).toBeLessThan(1e-7);
    const expected = x0.clone().sub(h.pivot).applyQuaternion(q).add(h.pivot);
    expect(p(face, 7).distanceTo(expected)).toBeLessThan(1e-6);
    rig.reset();
    root.updateMatrixWorld(true);
    expect(p(face, 7).distanceTo(x0)).toBeLessThan(1e-9);
  });

  it('one mesh: its own node, about its bounding-box centre', () => {
    const root = new THREE.Group();
    const face = morphMesh('face', 20, new THREE.Vector3(5, 0, 0), { jawOpen: 0.01 });
    face.position.set(0, 2, 0);
    root.add(face);
    root.updateMatrixWorld(true);
    const h = findHead(root, [face]);
    expect(h.kind).toBe('mesh');
    expect(h.nodes).toEqual([face]);
    expect(h.pivot.x).toBeCloseTo(5.02, 6);
    expect(h.pivot.y).toBeCloseTo(2.015, 6);
  });
});

describe('head pose on a skinned rig', () => {
  it('turns the head bone by q in the root frame on top of its rest, the neck taking its share', () => {
    const { root, face, head, neck } = skeletonRig();
    const info = findHead(root, [face]);
    const rest = new THREE.Quaternion().setFromRotationMatrix(head.matrixWorld);
    const neckRest = new THREE.Quaternion().setFromRotationMatrix(neck.matrixWorld);
    const q = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 1, 0), 0.3);
    const rig = new HeadRig(root, info, { neckShare: 0.3 });
    rig.apply(q.toArray(), [0, 0, 0]);
    root.updateMatrixWorld(true);
    const now = new THREE.Quaternion().setFromRotationMatrix(head.matrixWorld);
    // the head's world rotation is q · rest (all of it), the neck's is 30% of q · its rest
    expect(now.angleTo(q.clone().multiply(rest))).toBeLessThan(1e-6);
    const neckNow = new THREE.Quaternion().setFromRotationMatrix(neck.matrixWorld);
    expect(neckNow.angleTo(new THREE.Quaternion().slerpQuaternions(new THREE.Quaternion(), q, 0.3).multiply(neckRest))).toBeLessThan(1e-6);
    // without a neck share the head turns about its own origin: its position does not change
    rig.reset();
    root.updateMatrixWorld(true);
    const plain = new HeadRig(root, info);
    const at = new THREE.Vector3().setFromMatrixPosition(head.matrixWorld);
    plain.apply(q.toArray(), [0, 0, 0]);
    root.updateMatrixWorld(true);
    expect(new THREE.Vector3().setFromMatrixPosition(head.matrixWorld).distanceTo(at)).toBeLessThan(1e-9);
    // and the head's local rotation maps back to q (how imported head channels become a take's head pose)
    expect(plain.rotationFromLocal(head.quaternion).angleTo(q)).toBeLessThan(1e-6);
    // export tracks: one rotation per frame on the head bone, no translation (the pivot is its origin)
    const tracks = plain.tracks({ times: [0, 1], rotation: [0, 0, 0, 1, ...q.toArray()], translation: [0, 0, 0, 0, 0, 0] }, (o) => (o === head ? 7 : undefined));
    expect(tracks.length).toBe(1);
    expect(tracks[0].node).toBe(7);
    expect(tracks[0].translation).toBeUndefined();
    head.quaternion.toArray().forEach((v, a) => expect(Math.abs(tracks[0].rotation[4 + a] - v)).toBeLessThan(1e-6));
  });
});

describe('empty targets and ARKit coverage', () => {
  it('flags targets whose deltas are all zero, relative or absolute', () => {
    const a = morphMesh('a', 10, new THREE.Vector3(), { jawOpen: 0, mouthOpen: 0.01, browInnerUp: 0 });
    const b = morphMesh('b', 10, new THREE.Vector3(), { browInnerUp: 0.02 });
    // an absolute morph attribute equal to the positions moves nothing
    const c = morphMesh('c', 10, new THREE.Vector3(1, 2, 3), { cheekPuff: 0 });
    c.geometry.morphTargetsRelative = false;
    c.geometry.morphAttributes.position = [c.geometry.attributes.position.clone()];
    expect([...emptyShapes([a, b, c])].sort()).toEqual(['cheekPuff', 'jawOpen']);
  });

  it('counts the ARKit targets a rig has and offers its own stand-ins for empty or missing ones', () => {
    const names = ['jawOpen', 'eyeBlinkLeft', 'EyeBlink_R', 'mouthOpen', 'Fcl_EYE_Close_L', 'viseme_aa'];
    const c = arkitCoverage(names, new Set(['jawOpen', 'eyeBlinkLeft']));
    expect(c.present).toEqual(['eyeBlinkRight']);
    expect(c.empty.sort()).toEqual(['eyeBlinkLeft', 'jawOpen']);
    expect(c.missing.length).toBe(49);
    expect(c.standIns).toContainEqual({ target: 'jawOpen', standIn: 'mouthOpen' });
    expect(c.standIns).toContainEqual({ target: 'eyeBlinkLeft', standIn: 'Fcl_EYE_Close_L' });
    expect(c.other).toEqual(['mouthOpen', 'Fcl_EYE_Close_L', 'viseme_aa']);
    // VRoid's own name wins over visemes when both are there
    expect(arkitCoverage(['jawOpen', 'viseme_aa', 'Fcl_MTH_A'], new Set(['jawOpen'])).standIns).toEqual([{ target: 'jawOpen', standIn: 'Fcl_MTH_A' }]);
    // a full rig has nothing to offer
    const full = arkitCoverage([...ARKIT_NAMES], new Set());
    expect([full.present.length, full.standIns.length]).toEqual([52, 0]);
  });
});

describe('animation sampling', () => {
  it('keeps LINEAR keys, holds STEP keys until the next, and samples CUBICSPLINE densely', () => {
    expect(sampleTimes([{ times: [0, 0.5, 1], interpolation: 'LINEAR' }], 1)).toEqual([0, 0.5, 1]);
    const step = sampleTimes([{ times: [0, 0.5, 1], interpolation: 'STEP' }], 1);
    expect(step.length).toBe(5);
    expect(step[1]).toBeCloseTo(0.5 - 1e-4, 9);
    const cubic = sampleTimes([{ times: [0, 1], interpolation: 'CUBICSPLINE' }], 1);
    expect(cubic.length).toBe(61);
    for (let i = 1; i < cubic.length; i++) expect(cubic[i]).toBeGreaterThan(cubic[i - 1]);
  });
});

describe('which targets drags and the camera use', () => {
  const rig = { names: ['jawOpen', 'mouthSmileLeft', 'viseme_aa', 'mouthOpen', 'eyeBlinkLeft'], empty: new Set(['eyeBlinkLeft']), standIns: new Map([['mouthOpen', 'jawOpen']]) };
  const pick = (set: TargetSet, writer: 'drag' | 'camera') => rig.names.filter((n) => inTargetSet(set, n, rig, writer));
  it('by default: drags leave visemes (on a rig with ARKit targets) and empty targets alone; the camera drives ARKit names and stand-ins', () => {
    expect(pick({ kind: 'default' }, 'drag')).toEqual(['jawOpen', 'mouthSmileLeft', 'mouthOpen']);
    expect(pick({ kind: 'default' }, 'camera')).toEqual(['jawOpen', 'mouthSmileLeft', 'mouthOpen']);
    // a viseme-only rig: drags may use its visemes
    expect(inTargetSet({ kind: 'default' }, 'viseme_aa', { names: ['viseme_aa', 'viseme_O'], empty: new Set(), standIns: new Map() }, 'drag')).toBe(true);
  });
  it('by choice: ARKit only, a region, a hand-picked list, never an empty target', () => {
    expect(pick({ kind: 'arkit' }, 'drag')).toEqual(['jawOpen', 'mouthSmileLeft']);
    expect(pick({ kind: 'region', region: 'mouth' }, 'drag')).toEqual(['mouthSmileLeft', 'mouthOpen']);
    expect(pick({ kind: 'picked', names: ['viseme_aa', 'eyeBlinkLeft'] }, 'camera')).toEqual(['viseme_aa']);
    expect(pick({ kind: 'all' }, 'drag')).not.toContain('eyeBlinkLeft');
  });
  it('says which ARKit names nothing shows', () => {
    const n = notDriven(rig);
    expect(n).toContain('eyeBlinkLeft');
    expect(n).not.toContain('jawOpen');
    expect(n.length).toBe(52 - 2);
  });
});
