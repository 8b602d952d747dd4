import { beforeAll, describe, expect, it } from 'vitest';
import {
  createActionFrame,
  ENCODING_NAMES,
  geneAt,
  geneCount,
  geneSize,
  genomeLength,
  getEncoding,
  partStrengths,
  randomGenome,
} from '../src/core/control/encodings.ts';
import { JOINTS, PART, PART_COUNT } from '../src/core/body/model.ts';
import { resolveTask } from '../src/core/task.ts';
import { Rng } from '../src/core/util/rng.ts';
import { createSensors } from '../src/core/control/controller.ts';
import { geneToAngle } from '../src/core/control/gait.ts';
import { loadEngine, type Engine } from '../src/sim/engines.ts';
import { evaluate } from '../src/sim/evaluate.ts';
import { jointAngles } from './fixtures/pose-math.ts';

let engine: Engine;

describe('encodings', () => {
  beforeAll(async () => {
    engine = await loadEngine();
  });

  for (const name of ENCODING_NAMES) {
    it(`${name}: random genomes lie in [-1, 1]; randomPart changes exactly one part block of one gene`, () => {
      const task = resolveTask({ episodeSeconds: 1, encoding: { name } });
      const enc = getEncoding(name);
      const g = randomGenome(task, Rng.from(1, 'enc'));
      expect(g.length).toBe(geneCount(task) * geneSize(enc));
      expect(g.every((x) => x >= -1 && x <= 1)).toBe(true);
      const before = g.slice();
      const gene = Math.min(5, geneCount(task) - 1);
      enc.randomPart(Rng.from(2, 'enc'), g, gene, PART.shinL);
      const changed = [...g.keys()].filter((i) => g[i] !== before[i]);
      const start = gene * geneSize(enc) + enc.headerSize + PART.shinL * enc.partSize;
      expect(changed.length).toBeGreaterThan(0);
      expect(changed.every((i) => i >= start && i < start + enc.partSize)).toBe(true);
    });
  }

  it("torque: the controller scales each gene by the part's strength, decoding only when the gene changes", () => {
    const task = resolveTask({ episodeSeconds: 1, encoding: { name: 'torque' } });
    const g = new Float32Array(genomeLength(task)).fill(0.5);
    const out = createActionFrame();
    const strength = partStrengths(task.encoding);
    const c = getEncoding('torque').controller(g, task);
    const s = createSensors();
    expect(c.closedLoop).toBe(false);
    expect(c.control(s, out)).toBe(true);
    for (let i = 0; i < PART_COUNT; i++) expect(out.torque[i * 3 + 1]).toBeCloseTo(0.5 * strength.torque[i], 4);
    expect(c.control(s, out)).toBe(false);
    s.step = 1;
    expect(c.control(s, out)).toBe(true);
  });

  it('open-loop controllers hold the last gene after the genome ends (the judging second)', () => {
    const task = resolveTask({ episodeSeconds: 1, encoding: { name: 'motor', holdSteps: 6 } });
    const g = new Float32Array(genomeLength(task));
    const last = geneCount(task) - 1;
    g[last * geneSize(getEncoding('motor')) + PART.shinR * 3 + 2] = -1;
    const c = getEncoding('motor').controller(g, task),
      out = createActionFrame(),
      s = createSensors();
    s.step = 5 * task.stepHz;
    expect(c.control(s, out)).toBe(true);
    expect(out.target[PART.shinR * 3 + 2]).toBe(geneToAngle(-1, PART.shinR * 3 + 2));
  });

  it('cycleGenes repeats a short genome over the episode', () => {
    const task = resolveTask({
      preset: 'walk',
      episodeSeconds: 4,
      encoding: { name: 'motor', holdSteps: 8, cycleGenes: 8 },
    });
    expect(geneCount(task)).toBe(8);
    expect(geneAt(task, 0)).toBe(0);
    expect(geneAt(task, 8 * 8)).toBe(0);
    expect(geneAt(task, 8 * 8 + 9)).toBe(1);
  });

  it('motor: joints follow their targets (0 = standing pose, +1 = upper limit)', () => {
    // At the encoding's default 4 iterations a loaded knee yields as the body sinks on it (the
    // solver converges less along the leg); 12 iterations show the target itself.
    const task = resolveTask({
      preset: 'stand',
      episodeSeconds: 1,
      solverIterations: 12,
      encoding: { name: 'motor', holdSteps: 6 },
    });
    const enc = getEncoding('motor');
    const g = new Float32Array(genomeLength(task));
    for (let k = 0; k < geneCount(task); k++) {
      g[k * geneSize(enc) + PART.forearmL * 3 + 2] = 1; // elbow fully bent: 2.5 rad
      g[k * geneSize(enc) + PART.shinR * 3 + 2] = -0.5; // knee half bent: -1.2 rad
    }
    const r = evaluate(g, task, engine, { record: true });
    const elbow = JOINTS.find((j) => j.child === PART.forearmL)!,
      knee = JOINTS.find((j) => j.child === PART.shinR)!;
    expect(jointAngles(r.poses, 50, elbow)[2]).toBeCloseTo(2.5, 1);
    expect(jointAngles(r.poses, 50, knee)[2]).toBeCloseTo(-1.2, 1);
  });
});
