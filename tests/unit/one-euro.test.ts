import { describe, expect, it } from 'vitest';
import { OneEuro } from '../../web/track/one-euro';
import { seededRandom } from '../support/random.mjs';

describe('One-Euro filter', () => {
  it('removes jitter at rest and follows a fast move with little lag', () => {
    const f = new OneEuro(1, { minCutoff: 1, beta: 2 });
    const uniform = seededRandom(1);
    const noise = () => (uniform() - 0.5) * 0.02;
    let rawVar = 0, outVar = 0;
    for (let i = 0; i < 120; i++) {
      const raw = 0.5 + noise();
      const out = f.filter([raw], i / 30)[0];
      if (i > 30) { rawVar += (raw - 0.5) ** 2; outVar += (out - 0.5) ** 2; }
    }
    expect(outVar).toBeLessThan(rawVar / 4);
    // a step to 1.0: within a few frames the filter is nearly there
    let out = 0;
    for (let i = 120; i < 126; i++) out = f.filter([1], i / 30)[0];
    expect(out).toBeGreaterThan(0.9);
  });
});
