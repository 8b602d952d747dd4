/**
 * What a run file's log implies, checked against what the file says. The schema and
 * semanticProblems (validate.ts) check shapes and lengths; a file can pass them and still be
 * inconsistent: an elite whose fitness differs from its source's, a `best` list that is not
 * the best (or whose genomes are swapped), stats that are not the stats of the fitness values,
 * terms whose weighted mean is not the fitness, a status the generation count contradicts.
 * Continuing such a file would carry the damage forward, and a replay of it would vouch for the
 * wrong genome, so the CLI's loader refuses it, naming the field.
 *
 * Two passes: the per-generation arithmetic (no rebuild), then one rebuild of the whole log
 * (the strategy told every recorded generation in turn, no physics, as prepareResume does) for
 * the elites, the best list and the stop reason.
 */
import type { TermValues } from '../fitness/terms.ts';
import { resultFromRecord } from '../search/record.ts';
import { generationStats } from '../search/stats.ts';
import { createStrategy, eliteCount } from '../search/strategies.ts';
import type { GenerationRecord } from '../search/types.ts';
import { safeText } from '../text.ts';
import { mergeBest } from './best.ts';
import type { BestGenome, RunFile } from './types.ts';

/** At most this many problems are listed: the first ones say enough to find the damage. */
const MAX_PROBLEMS = 10;

const COMPLETE_REASONS = ['generations', 'target', 'stagnation'];
const STOPPED_REASONS = ['aborted', 'error'];

export interface ConsistencyOptions {
  /**
   * A log that no longer rebuilds (genomeHash) is not itself a problem: a replay then uses the
   * best genomes kept verbatim and says so. The checks that need the rebuild are skipped.
   */
  allowUnrebuilt?: boolean;
}

/** Every inconsistency found, each "field: problem" (empty: the file is consistent). */
export function consistencyProblems(run: RunFile, opts: ConsistencyOptions = {}): string[] {
  const out = arithmeticProblems(run);
  if (out.length < MAX_PROBLEMS) out.push(...logProblems(run, opts));
  return out.slice(0, MAX_PROBLEMS);
}

function same(a: number, b: number): boolean {
  return Object.is(a + 0, b + 0);
}

function termsAt(rec: GenerationRecord, i: number): TermValues {
  const t: Record<string, number> = {};
  for (const [n, v] of Object.entries(rec.terms)) t[n] = v[i];
  return t as TermValues;
}

/** Stats, terms, elite counts and status, from each generation's own numbers. */
function arithmeticProblems(run: RunFile): string[] {
  const out: string[] = [];
  const { task, ga } = run.config;
  const terms = task.fitness.terms;
  // The fitness is the weighted mean of the terms in config order (fitness/terms.ts scoreTrace);
  // a term listed twice keeps one value, and a task with scenarios aggregates each scenario's
  // mean (min or mean), so neither can be recomputed from the record's terms.
  const unique = new Set(terms.map((t) => t.term)).size === terms.length && !task.scenarios;
  const elites = eliteCount(run.config);
  for (const rec of run.generations) {
    if (out.length >= MAX_PROBLEMS) break;
    const at = `generations[${rec.index}]`;
    const stats = generationStats(rec.fitness, (i) => termsAt(rec, i));
    for (const k of ['best', 'mean', 'median', 'min', 'std', 'bestIndex'] as const) {
      if (!same(rec.stats[k], stats[k])) {
        out.push(`${at}.stats.${k}: ${rec.stats[k]} does not agree with the generation's fitness values (${stats[k]})`);
        break;
      }
    }
    const bt = rec.stats.bestTerms as Record<string, number>,
      want = stats.bestTerms as Record<string, number>;
    const btNames = Object.keys(bt);
    if (btNames.length !== Object.keys(want).length || btNames.some((n) => !(n in want) || !same(bt[n], want[n]))) {
      out.push(`${at}.stats.bestTerms: do not agree with the terms of candidate ${stats.bestIndex}`);
    }
    if (unique) {
      for (let i = 0; i < rec.fitness.length; i++) {
        let sum = 0,
          wsum = 0;
        for (const t of terms) {
          sum += t.weight * rec.terms[t.term][i];
          wsum += t.weight;
        }
        const f = wsum > 0 ? sum / wsum : 0;
        if (!same(f, rec.fitness[i])) {
          out.push(
            `${at}.terms: candidate ${i}'s terms give fitness ${f}, generations[${rec.index}].fitness[${i}] is ${rec.fitness[i]}`,
          );
          break;
        }
      }
    }
    const eliteFlags = rec.elite.filter(Boolean).length;
    const expected = rec.index === 0 ? 0 : elites;
    if (rec.reused !== eliteFlags || rec.reused !== expected)
      out.push(
        `${at}.reused: ${rec.reused}, but the generation has ${expected} elite${expected === 1 ? '' : 's'} (reused, not simulated) and ${ga.population - expected} simulated (evaluated ${rec.evaluated})`,
      );
  }
  const n = run.generations.length;
  const reason = run.stopReason;
  const shown = reason === null ? 'null' : JSON.stringify(safeText(reason, 60));
  if (run.status === 'running' && reason !== null)
    out.push(`stopReason: ${shown}, but a running run has none (status "running")`);
  if (run.status === 'running' && n > 0 && n >= ga.generations)
    out.push(`status: "running", but all ${ga.generations} generations are recorded (the run is complete)`);
  if (run.status === 'complete' && !COMPLETE_REASONS.includes(reason ?? ''))
    out.push(`stopReason: ${shown}; a complete run stopped by ${COMPLETE_REASONS.join(', ')}`);
  if (run.status === 'complete' && reason === 'generations' && n !== ga.generations)
    out.push(`status: "complete" (stop: generations) with ${n} of ${ga.generations} generations recorded`);
  if (run.status === 'complete' && n === 0) out.push('status: "complete" with no generation recorded');
  if (run.status === 'stopped' && !STOPPED_REASONS.includes(reason ?? ''))
    out.push(`stopReason: ${shown}; a stopped run was ${STOPPED_REASONS.join(' or ')}`);
  if (n > 0 && run.best.length === 0) out.push(`best: empty, but ${n} generation${n === 1 ? ' is' : 's are'} recorded`);
  return out;
}

/**
 * One rebuild of the whole log: each generation's elites against the results of their sources,
 * the best list against the one the log makes (mergeBest over the rebuilt genomes, as the driver
 * does), and the stop reason against the strategy's stop rules. A log that does not rebuild
 * (genomeHash) is reported at its first bad generation; the later checks then cannot be made.
 */
function logProblems(run: RunFile, opts: ConsistencyOptions): string[] {
  const out: string[] = [];
  let s;
  try {
    s = createStrategy(run.config, run.seed);
  } catch (e) {
    return [`config: cannot make the run's first generation: ${(e as Error).message}`];
  }
  let best: BestGenome[] = [];
  for (const rec of run.generations) {
    const at = `generations[${rec.index}]`;
    const cands = s.ask();
    const hash = s.genomeHash();
    if (hash !== rec.genomeHash) {
      if (opts.allowUnrebuilt) return out;
      out.push(
        `${at}.genomeHash: the log rebuilds genomes hashing to ${hash}, the file records ${safeText(rec.genomeHash, 20)} (made with other operators, config or seed, or edited)`,
      );
      return out;
    }
    for (let j = 0; j < cands.length && out.length < MAX_PROBLEMS; j++) {
      const known = cands[j].known;
      if (!known) continue;
      const here = resultFromRecord(rec, j);
      const diff: string[] = [];
      if (!same(here.fitness, known.fitness)) diff.push(`fitness ${here.fitness} vs ${known.fitness}`);
      if (here.stateHash !== known.stateHash) diff.push('stateHash');
      if (here.steps !== known.steps) diff.push('steps');
      if (here.flags.nonFinite !== known.flags.nonFinite || here.flags.outOfArena !== known.flags.outOfArena)
        diff.push('flags');
      if (
        Object.keys(known.terms).some(
          (t) => !same((here.terms as Record<string, number>)[t], (known.terms as Record<string, number>)[t]),
        )
      )
        diff.push('terms');
      if (diff.length)
        out.push(
          `${at}.fitness[${j}]: elite ${j} is an unchanged copy of a candidate of generation ${rec.index - 1}, but its recorded result differs from its source's (${diff.join(', ')})`,
        );
    }
    // Parents say where the view's selection goes next: ones the rebuild does not make would send it astray.
    if (rec.parents) {
      const j = cands.findIndex((c, k) => c.parents && String(c.parents) !== String(rec.parents![k]));
      if (j >= 0 && out.length < MAX_PROBLEMS)
        out.push(
          `${at}.parents[${j}]: [${rec.parents[j]}], but the log breeds candidate ${j} from [${cands[j].parents}] of generation ${rec.index - 1}`,
        );
    }
    if (rec.bestGait && cands[rec.stats.bestIndex]?.known?.gait) {
      const src = cands[rec.stats.bestIndex].known!.gait!;
      if (JSON.stringify(src) !== JSON.stringify(rec.bestGait))
        out.push(`${at}.bestGait: the best candidate is an elite, and its gait report differs from its source's`);
    }
    best = mergeBest(
      best,
      rec,
      cands.map((c) => c.genome),
    );
    try {
      s.advance(rec);
    } catch (e) {
      out.push(`${at}: cannot make the next generation from the recorded results: ${(e as Error).message}`);
      return out;
    }
  }
  out.push(...bestProblems(run.best, best));
  const reason = s.stopReason();
  if (run.status === 'complete' && reason !== run.stopReason)
    out.push(
      `stopReason: the file says ${JSON.stringify(safeText(run.stopReason ?? 'null', 60))}, the recorded fitness values give ${reason === null ? 'no stop yet' : JSON.stringify(reason)}`,
    );
  if (run.status !== 'complete' && reason !== null)
    out.push(
      `status: "${run.status}", but the recorded fitness values meet the stop criterion (${reason}): the run is complete`,
    );
  return out;
}

function bestProblems(stored: readonly BestGenome[], rebuilt: readonly BestGenome[]): string[] {
  const key = (b: BestGenome) => `generation ${b.generation} candidate ${b.candidate} (fitness ${b.fitness})`;
  const want = rebuilt.map(key),
    got = stored.map(key);
  if (want.join('|') !== got.join('|')) {
    return [
      `best: not the run's best distinct genomes: the log gives [${want.join(', ')}], the file has [${got.slice(0, 5).join(', ')}${got.length > 5 ? ', ...' : ''}]`,
    ];
  }
  const i = stored.findIndex((b, k) => b.genome !== rebuilt[k].genome);
  if (i >= 0)
    return [
      `best[${i}].genome: differs from the genome the log rebuilds for generation ${stored[i].generation}, candidate ${stored[i].candidate}`,
    ];
  return [];
}
