/**
 * The built-in face's inner parts, one extra primitive: eyeballs (sclera, iris, pupil as vertex
 * colours), the mouth cavity, upper and lower teeth, and the tongue. Each vertex records which
 * part it belongs to so targets can move parts rigidly (eyes rotate, the jaw carries the lower
 * teeth and tongue).
 */
import type { Vec3 } from './mesh-tools';

export const enum Part { EyeLeft = 0, EyeRight = 1, Cavity = 2, UpperTeeth = 3, LowerTeeth = 4, Tongue = 5, Socket = 6 }

export interface PartsMesh {
  positions: number[];
  colors: number[];
  indices: number[];
  part: number[];
}

const SCLERA: Vec3 = [0.93, 0.92, 0.9], IRIS: Vec3 = [0.33, 0.22, 0.13], PUPIL: Vec3 = [0.03, 0.03, 0.03];

/** Adds an ellipsoid whose poles lie on ±z; `color(polar)` colours by angle from the +z pole. */
function ellipsoid(m: PartsMesh, part: Part, c: Vec3, r: Vec3, color: (polar: number) => Vec3, polar: number[], segments = 32) {
  const base = m.positions.length / 3;
  for (const th of polar) {
    for (let s = 0; s < segments; s++) {
      const ph = (s / segments) * Math.PI * 2;
      m.positions.push(c[0] + r[0] * Math.sin(th) * Math.cos(ph), c[1] + r[1] * Math.sin(th) * Math.sin(ph), c[2] + r[2] * Math.cos(th));
      m.colors.push(...color(th));
      m.part.push(part);
    }
  }
  for (let a = 0; a + 1 < polar.length; a++) {
    for (let s = 0; s < segments; s++) {
      const i0 = base + a * segments + s, i1 = base + a * segments + ((s + 1) % segments);
      const j0 = i0 + segments, j1 = i1 + segments;
      m.indices.push(i0, j0, i1, i1, j0, j1);
    }
  }
}

function polarRange(steps: number, to = Math.PI): number[] {
  const out = [1e-3];
  for (let i = 1; i <= steps; i++) out.push((i / steps) * to);
  return out;
}

/** An arc-shaped band of teeth: a strip along a parabola in xz, from y0 to y1. */
function teeth(m: PartsMesh, part: Part, y0: number, y1: number, zFront: number, halfWidth: number, depth: number) {
  const base = m.positions.length / 3;
  const n = 24;
  for (let i = 0; i <= n; i++) {
    const u = (i / n) * 2 - 1;
    const x = u * halfWidth, z = zFront - depth * u * u;
    for (const y of [y0, y1]) {
      m.positions.push(x, y, z);
      m.colors.push(0.94, 0.92, 0.86);
      m.part.push(part);
    }
  }
  for (let i = 0; i < n; i++) {
    const a = base + i * 2;
    m.indices.push(a, a + 1, a + 2, a + 2, a + 1, a + 3);
  }
}

export interface EyeSocket {
  center: Vec3;
  radius: number;
}

/**
 * Builds the inner parts for the given eye sockets and mouth placement.
 * @example
 * const parts = buildParts({ left, right }, { center: [0, -4.3, 3.9], width: 2.1 });
 */
export function buildParts(eyes: { left: EyeSocket; right: EyeSocket }, mouth: { center: Vec3; width: number }): PartsMesh {
  const m: PartsMesh = { positions: [], colors: [], indices: [], part: [] };
  const eyePolar = [1e-3, 0.08, 0.16, 0.24, 0.3, 0.36, 0.42, 0.5, 0.62, 0.8, 1.0, 1.3, 1.6, 2.0, 2.5, 3.1];
  const eyeColor = (th: number): Vec3 => (th < 0.17 ? PUPIL : th < 0.37 ? IRIS : SCLERA);
  for (const [part, s] of [[Part.EyeLeft, eyes.left], [Part.EyeRight, eyes.right]] as const) {
    ellipsoid(m, part, s.center, [s.radius, s.radius, s.radius], eyeColor, eyePolar, 36);
  }
  // sockets: pink backing behind each eye so the lid corners never show the void
  for (const s of [eyes.left, eyes.right]) {
    ellipsoid(m, Part.Socket, [s.center[0], s.center[1], s.center[2] + s.radius * 0.15], [s.radius * 1.7, s.radius * 1.05, s.radius * 0.25], () => [0.62, 0.36, 0.34], polarRange(8), 24);
  }
  const [mx, my, mz] = mouth.center;
  const w = mouth.width;
  // cavity: a dark ellipsoid behind the lips
  ellipsoid(m, Part.Cavity, [mx, my - 0.3, mz - 2.3], [w * 1.05, 1.9, 2.0], () => [0.22, 0.05, 0.06], polarRange(14), 32);
  teeth(m, Part.UpperTeeth, my + 0.35, my - 0.12, mz - 0.25, w * 0.82, 1.2);
  teeth(m, Part.LowerTeeth, my - 0.2, my - 0.62, mz - 0.45, w * 0.74, 1.1);
  ellipsoid(m, Part.Tongue, [mx, my - 0.85, mz - 1.7], [w * 0.7, 0.42, 1.6], () => [0.5, 0.1, 0.12], polarRange(12), 28);
  return m;
}
