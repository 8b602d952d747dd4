/**
 * Reading run files: JSON, then the schema, then the cross-field checks a schema cannot
 * express (generation order, array lengths against the population, elite layout, best genomes
 * that decode and match the log). Older shapes the schema no longer takes are rewritten first
 * (migrate.ts). Every problem is reported with its field path; reading never modifies the input.
 */
import { genomeLength } from '../control/encodings.ts';
import { termNames } from '../search/record.ts';
import { strategyOwns } from '../search/registry.ts';
import { eliteCount } from '../search/strategies.ts';
import { formatIssues } from '../validate.ts';
import { decodeGenome } from './codec.ts';
import { migrateRunFile } from './migrate.ts';
import { RunFileSchema } from './schema.ts';
import { RUN_FORMAT, RUN_VERSION, RunFileError, type RunFile } from './types.ts';
import { errorText } from '../util/error-text.ts';

/** Enough to fix a file; a systematically broken one would otherwise print thousands of lines. */
const MAX_PROBLEMS = 20;

function limit(problems: string[]): string[] {
  if (problems.length <= MAX_PROBLEMS) return problems;
  return [...problems.slice(0, MAX_PROBLEMS), `... and ${problems.length - MAX_PROBLEMS} more problems`];
}

function lineColumn(text: string, pos: number): string {
  let line = 1,
    col = 1;
  for (let i = 0; i < pos && i < text.length; i++) {
    if (text.charCodeAt(i) === 10) {
      line++;
      col = 1;
    } else col++;
  }
  return `line ${line} column ${col}`;
}

function parseJson(text: string, source?: string): unknown {
  if (typeof text !== 'string') throw new RunFileError('expected the text of a run file', source);
  if (text.trim() === '') throw new RunFileError('the file is empty', source);
  try {
    return JSON.parse(text);
  } catch (e) {
    const msg = errorText(e);
    const m = /position (\d+)/.exec(msg);
    const pos = m ? Number(m[1]) : null;
    const end = text.trimEnd().length;
    const truncated = /end of (json )?(input|data)/i.test(msg) || (pos !== null && pos >= end);
    const at = pos !== null ? ` at ${lineColumn(text, pos)}` : '';
    throw new RunFileError(
      truncated
        ? `not valid JSON: the text ends in the middle of a value${at}; the file looks truncated (${msg})`
        : `not valid JSON${at} (${msg})`,
      source,
    );
  }
}

function describe(x: unknown): string {
  if (x === null) return 'null';
  if (Array.isArray(x)) return 'an array';
  if (typeof x === 'string') return JSON.stringify(x.length > 40 ? x.slice(0, 40) + '...' : x);
  return typeof x === 'object' ? 'an object' : String(x);
}

/** Format and version first: a file from elsewhere, or from a newer app, deserves one clear sentence rather than a list of schema errors. */
function checkHeader(x: unknown, source?: string): void {
  if (typeof x !== 'object' || x === null || Array.isArray(x))
    throw new RunFileError(
      `expected a JSON object at the top level, got ${describe(x)}; this is not a ragdoll-ga run file`,
      source,
    );
  const o = x as Record<string, unknown>;
  if (o.format !== RUN_FORMAT) {
    throw new RunFileError(
      `format: ${o.format === undefined ? 'missing' : `expected "${RUN_FORMAT}", got ${describe(o.format)}`}; this is not a ragdoll-ga run file`,
      source,
    );
  }
  const v = o.version;
  if (typeof v === 'number' && Number.isInteger(v) && v > RUN_VERSION) {
    throw new RunFileError(
      `run file version ${v} is newer than this app supports (${RUN_VERSION}); update ragdoll-ga`,
      source,
    );
  }
  if (!(typeof v === 'number' && Number.isInteger(v) && v >= 1))
    throw new RunFileError(
      `version: expected a whole number from 1 to ${RUN_VERSION}, got ${v === undefined ? 'nothing' : describe(v)}`,
      source,
    );
}

/** Cross-field checks on a value that already matches the schema. */
export function semanticProblems(run: RunFile): string[] {
  const out: string[] = [];
  const { ga, task } = run.config;
  const P = ga.population;
  const names = termNames(task);
  if (run.generations.length > ga.generations)
    out.push(
      `generations: ${run.generations.length} generations recorded, but config.ga.generations is ${ga.generations}`,
    );
  const islandSize = P / ga.islands.count;
  run.generations.forEach((g, i) => {
    const at = `generations[${i}]`;
    if (g.index !== i)
      out.push(`${at}.index: expected ${i} (generations are numbered 0, 1, 2, ... in order), got ${g.index}`);
    const len = (field: string, a: readonly unknown[] | undefined) => {
      if (a !== undefined && a.length !== P)
        out.push(`${at}.${field}: has ${a.length} entries, expected ${P} (config.ga.population)`);
    };
    len('fitness', g.fitness);
    len('stateHash', g.stateHash);
    len('elite', g.elite);
    len('steps', g.steps);
    len('flags', g.flags);
    for (const n of names) {
      if (!(n in g.terms)) out.push(`${at}.terms.${n}: missing (the task's fitness uses this term)`);
      else len(`terms.${n}`, g.terms[n]);
    }
    for (const n of Object.keys(g.terms))
      if (!names.includes(n)) out.push(`${at}.terms.${n}: not a term of this task's fitness (${names.join(', ')})`);
    const elites = i === 0 ? 0 : eliteCount(run.config);
    // The first elites of every island (one island: the first of the generation).
    const eliteAt = (j: number) => j % islandSize < elites / ga.islands.count;
    const badElite = g.elite.findIndex((e, j) => e !== eliteAt(j));
    const layout =
      ga.islands.count > 1
        ? `the first ${elites / ga.islands.count} candidates of each island (config.ga.elitism) are the elites`
        : `the first ${elites} candidates (config.ga.elitism) are the elites`;
    if (badElite >= 0)
      out.push(
        `${at}.elite[${badElite}]: expected ${eliteAt(badElite)}; ${i === 0 ? 'generation 0 has no elites' : strategyOwns(ga.strategy, 'elitism') ? layout : `${ga.strategy} has no elites`}`,
      );
    if (g.evaluated + g.reused !== P)
      out.push(`${at}: evaluated (${g.evaluated}) + reused (${g.reused}) must equal the population (${P})`);
    if (g.stats.bestIndex >= P)
      out.push(`${at}.stats.bestIndex: ${g.stats.bestIndex} is not a candidate (population ${P})`);
    if (g.parents) {
      len('parents', g.parents);
      g.parents.forEach((ps, j) => {
        if (i === 0 && ps.length)
          out.push(`${at}.parents[${j}]: generation 0 has no previous generation, expected no parents`);
        const bad = ps.findIndex((p) => p >= P);
        if (bad >= 0)
          out.push(
            `${at}.parents[${j}][${bad}]: ${ps[bad]} is not a candidate of the previous generation (population ${P})`,
          );
      });
    }
  });
  (run.refusedWorkers ?? []).forEach((r, i) => {
    if (r.kind === 'differs' && (r.island === undefined || r.index === undefined))
      out.push(`refusedWorkers[${i}]: a differing result names its island and index`);
    if (r.island !== undefined && r.island >= ga.islands.count)
      out.push(
        `refusedWorkers[${i}].island: ${r.island} is not an island (config.ga.islands.count ${ga.islands.count})`,
      );
  });
  (run.redone ?? []).forEach((r, i) => {
    if (r.through < r.from) out.push(`redone[${i}]: through (${r.through}) is before from (${r.from})`);
  });
  const len = genomeLength(task);
  run.best.forEach((b, i) => {
    const at = `best[${i}]`;
    const g = run.generations[b.generation];
    if (!g) {
      out.push(`${at}.generation: ${b.generation} is not a recorded generation (0..${run.generations.length - 1})`);
      return;
    }
    if (b.candidate >= P) {
      out.push(`${at}.candidate: ${b.candidate} is not a candidate (population ${P})`);
      return;
    }
    if (g.fitness[b.candidate] !== b.fitness)
      out.push(
        `${at}.fitness: ${b.fitness} differs from generations[${b.generation}].fitness[${b.candidate}] (${g.fitness[b.candidate]})`,
      );
    try {
      const genome = decodeGenome(b.genome, `${at}.genome`);
      if (genome.length !== len) out.push(`${at}.genome: ${genome.length} floats, the task needs ${len}`);
    } catch (e) {
      out.push(e instanceof RunFileError ? e.problems.join('; ') : String(e));
    }
  });
  return out;
}

/** Validates a parsed value (e.g. from IndexedDB) as a run file; returns a checked copy. */
export function validateRunFile(x: unknown, source?: string): RunFile {
  checkHeader(x, source);
  const r = RunFileSchema.safeParse(migrateRunFile(x));
  if (!r.success) throw new RunFileError(limit(formatIssues(r.error.issues, '').split('\n')), source);
  const run = r.data as RunFile;
  const problems = semanticProblems(run);
  if (problems.length) throw new RunFileError(limit(problems), source);
  return run;
}

/** Parses and validates the text of a run file; `source` (a file name) prefixes every message. */
export function parseRunFile(text: string, source?: string): RunFile {
  return validateRunFile(parseJson(text, source), source);
}
