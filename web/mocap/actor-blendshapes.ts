/**
 * The actor's own sparse blendshapes from a range-of-motion take (Ribera et al. 2017, survey
 * Eq 4.6/4.7): for each of the character's targets (its marker displacements s_k), the take's frame
 * most like it by Eq 4.6's cosine similarity c_kf = a_f·s_k / (‖a_f‖‖s_k‖) is the initial guess g_k
 * (kept to the markers the character's target moves); then, alternately with each frame's weights
 * (bounded, on the shared solver), the actor's blendshapes p_k minimise
 *
 *   E_Match = Σ_f ‖Σ_k w_fk p_k − a_f‖²   (the take's frames rebuilt),
 *   α E_Mesh = α Σ_k ω_k ⊙ ‖p_k − g_k‖²   (near the guesses; ω pulls harder where s_k is still),
 *   β E_CEG = β Σ_kl c_kl ‖(p_k − s_k) − (p_l − s_l)‖²   (related targets differ from the
 *             character's alike; c_kl the cosine of s_k and s_l, when positive),
 *
 * one K×K solve per marker. Retargeting with the p_k, then driving the character by the weights,
 * maps an actor onto a character with other proportions.
 *
 * @example
 * const actor = actorBlendshapes(motion, frames, model.basis, seen);
 * actor.basis; // K × (3M), the actor's displacement per target at weight 1
 */
import { CoreSolver } from '../core';
import { solveDense } from '../math/solve-dense';
import { runSteps, type Steps } from '../math/steps';

export interface ActorBlendshapeOptions {
  /** α, the pull towards the initial guesses, relative to the mean weight energy per target (default 1). */
  alpha?: number;
  /** β, the cross-expression term's weight, on the same scale (default 0.1). */
  beta?: number;
  /** Alternations of weights and blendshapes (default 3). */
  rounds?: number;
  /** A target whose best frame is less similar than this keeps the character's shape as its guess (default 0.5). */
  minSimilarity?: number;
  /** Frames used, evenly spaced, at most (default 400). */
  maxFrames?: number;
  /** κ and θ of the locality weight ω = ((1 + m)/(κ + m))^θ, m = |s_k| at the marker over its largest (default 0.1, 2). */
  kappa?: number;
  theta?: number;
}

export interface ActorBlendshapes {
  /** K × 3M: the actor's marker displacement per target at weight 1 (unseen targets: the character's). */
  basis: Float32Array;
  /** Per target, the frame its guess came from (−1: the character's shape) and that frame's similarity. */
  guessFrame: Int32Array;
  similarity: Float32Array;
  /** RMS of the frames' rebuild error, per round (rig units), and with the character's shapes before any round. */
  rms: number[];
  characterRms: number;
  ms: number;
}

/**
 * `motion`: frames × 3M marker displacements from the neutral (rig space), `frames` of them;
 * `character`: K × 3M, the character's marker displacements per target; `seen`: per target,
 * whether the markers see it (the others keep the character's shape and weight 0).
 */
export function actorBlendshapes(motion: Float32Array, frames: number, character: Float32Array, seen: boolean[], o: ActorBlendshapeOptions = {}): ActorBlendshapes {
  return runSteps(actorBlendshapeSteps(motion, frames, character, seen, o));
}

/** `actorBlendshapes` as steps that yield its progress (for a progress bar: `runStepsAsync`). */
export function* actorBlendshapeSteps(motion: Float32Array, frames: number, character: Float32Array, seen: boolean[], o: ActorBlendshapeOptions = {}): Steps<ActorBlendshapes> {
  const t0 = performance.now();
  const K = seen.length, R = character.length / K, M = R / 3;
  const alpha = o.alpha ?? 1, beta = o.beta ?? 0.1, rounds = o.rounds ?? 3, minSim = o.minSimilarity ?? 0.5;
  const kappa = o.kappa ?? 0.1, theta = o.theta ?? 2;
  // the training frames: evenly spaced, the still ones left out
  const norm = (x: ArrayLike<number>, off: number) => { let s = 0; for (let r = 0; r < R; r++) s += x[off + r] ** 2; return Math.sqrt(s); };
  const step = Math.max(1, Math.ceil(frames / (o.maxFrames ?? 400)));
  let most = 0;
  for (let f = 0; f < frames; f++) most = Math.max(most, norm(motion, f * R));
  const used: number[] = [];
  for (let f = 0; f < frames; f += step) if (norm(motion, f * R) > 0.02 * most) used.push(f);
  const F = used.length;
  const A = new Float64Array(F * R);
  used.forEach((f, j) => { for (let r = 0; r < R; r++) A[j * R + r] = motion[f * R + r]; });
  const S = Float64Array.from(character);
  const sNorm = Array.from({ length: K }, (_, k) => norm(S, k * R));
  // Eq 4.6: the most similar frame per target is its initial guess, on the markers the target moves
  const G = S.slice();
  const guessFrame = new Int32Array(K).fill(-1), similarity = new Float32Array(K);
  const peak = Array.from({ length: K }, (_, k) => { let p = 0; for (let m = 0; m < M; m++) p = Math.max(p, Math.hypot(S[k * R + m * 3], S[k * R + m * 3 + 1], S[k * R + m * 3 + 2])); return p; });
  const markerShare = (k: number, m: number) => (peak[k] > 0 ? Math.hypot(S[k * R + m * 3], S[k * R + m * 3 + 1], S[k * R + m * 3 + 2]) / peak[k] : 0);
  for (let k = 0; k < K; k++) {
    if (!seen[k] || !(sNorm[k] > 0)) continue;
    let best = -1, bestC = -Infinity;
    for (let j = 0; j < F; j++) {
      let dot = 0;
      for (let r = 0; r < R; r++) dot += A[j * R + r] * S[k * R + r];
      const c = dot / (norm(A, j * R) * sNorm[k]);
      if (c > bestC) { bestC = c; best = j; }
    }
    similarity[k] = bestC;
    if (best < 0 || bestC < minSim) continue;
    guessFrame[k] = used[best];
    for (let m = 0; m < M; m++) {
      const keep = Math.min(1, markerShare(k, m) / 0.2);
      for (let a = 0; a < 3; a++) G[k * R + m * 3 + a] = keep * A[best * R + m * 3 + a];
    }
  }
  // the cross-expression graph over the seen targets: c_kl = cos(s_k, s_l) when positive
  const ids = seen.flatMap((x, k) => (x && sNorm[k] > 0 ? [k] : []));
  const J = ids.length;
  const C = new Float64Array(J * J);
  for (let a = 0; a < J; a++) for (let b = a + 1; b < J; b++) {
    let dot = 0;
    for (let r = 0; r < R; r++) dot += S[ids[a] * R + r] * S[ids[b] * R + r];
    const c = Math.max(0, dot / (sNorm[ids[a]] * sNorm[ids[b]]));
    C[a * J + b] = C[b * J + a] = c;
  }
  const P = G.slice();
  const W = new Float64Array(F * J);
  const solver = new CoreSolver(J);
  const rebuildRms = (basis: Float64Array, w: Float64Array) => {
    let e = 0;
    for (let j = 0; j < F; j++) for (let r = 0; r < R; r++) {
      let v = -A[j * R + r];
      for (let a = 0; a < J; a++) v += w[j * J + a] * basis[ids[a] * R + r];
      e += v * v;
    }
    return Math.sqrt(e / (F * M));
  };
  // the share of the work done so far, for the progress: each weight fit is one unit, each round's shapes another
  const units = 2 + 2 * rounds;
  let done = 0;
  const fitWeights = function* (basis: Float64Array): Steps<void> {
    const mat = new Float64Array(R * J);
    for (let r = 0; r < R; r++) for (let a = 0; a < J; a++) mat[r * J + a] = basis[ids[a] * R + r];
    solver.setMatrix(R, mat);
    solver.setBounds(new Float64Array(J), new Float64Array(J).fill(1));
    const scale = ids.reduce((s, k) => s + norm(basis, k * R) ** 2, 0) / Math.max(1, J);
    solver.setRegularization(new Float64Array(J).fill(1e-3 * scale), new Float64Array(J).fill(1e-4 * scale));
    solver.setTemporal(0);
    for (let j = 0; j < F; j++) {
      if (j % 64 === 63) yield (done + j / F) / units;
      solver.setRhs(A.subarray(j * R, (j + 1) * R));
      solver.weights.fill(0);
      solver.solve();
      const w = solver.weights;
      for (let a = 0; a < J; a++) W[j * J + a] = w[a];
    }
    done++;
  };
  const rms: number[] = [];
  let characterRms = 0;
  try {
    yield* fitWeights(S);
    characterRms = rebuildRms(S, W);
    // W always holds the weights for the current P (the guesses first, then each round's shapes)
    yield* fitWeights(P);
    for (let round = 0; round < rounds; round++) {
      // the normal equations shared by every marker: WᵀW + β_eff L, plus α_eff ω per marker
      const WtW = new Float64Array(J * J);
      for (let j = 0; j < F; j++) for (let a = 0; a < J; a++) { const wa = W[j * J + a]; if (wa) for (let b = 0; b < J; b++) WtW[a * J + b] += wa * W[j * J + b]; }
      let tr = 0;
      for (let a = 0; a < J; a++) tr += WtW[a * J + a];
      const unit = Math.max(tr / J, 1e-9), aEff = alpha * unit, bEff = beta * unit;
      for (let m = 0; m < M; m++) {
        const sys = new Float64Array(J * J), rhs = new Float64Array(J * 3);
        for (let a = 0; a < J; a++) {
          const k = ids[a];
          const share = markerShare(k, m), omega = ((1 + share) / (kappa + share)) ** theta;
          let deg = 0;
          for (let b = 0; b < J; b++) {
            sys[a * J + b] = WtW[a * J + b] - bEff * C[a * J + b];
            deg += C[a * J + b];
          }
          sys[a * J + a] += aEff * omega + bEff * deg;
          for (let c = 0; c < 3; c++) {
            let v = aEff * omega * G[k * R + m * 3 + c];
            for (let j = 0; j < F; j++) v += W[j * J + a] * A[j * R + m * 3 + c];
            // β L S: the character's relations kept
            let ls = deg * S[k * R + m * 3 + c];
            for (let b = 0; b < J; b++) ls -= C[a * J + b] * S[ids[b] * R + m * 3 + c];
            rhs[a * 3 + c] = v + bEff * ls;
          }
        }
        if (m % 8 === 7) yield (done + m / M) / units;
        if (!solveDense(sys, rhs, J, 3)) continue;
        for (let a = 0; a < J; a++) for (let c = 0; c < 3; c++) P[ids[a] * R + m * 3 + c] = rhs[a * 3 + c];
      }
      done++;
      yield* fitWeights(P);
      rms.push(rebuildRms(P, W));
    }
  } finally {
    solver.dispose();
  }
  return { basis: Float32Array.from(P), guessFrame, similarity, rms, characterRms, ms: performance.now() - t0 };
}
