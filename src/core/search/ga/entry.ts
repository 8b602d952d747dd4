/**
 * The genetic algorithm's entry in STRATEGIES (search/registry.ts): its settings (elitism, the
 * operators, islands, an initial genome), their defaults and checks, and how to make it.
 */
import { z } from 'zod';
import { finite } from '../../validate.ts';
import type { SearchStrategy } from '../search.ts';
import { defaultIslandConfig, type GaConfig, type RunConfig, type SettingsIssue } from '../settings.ts';
import { CROSSOVERS, type CrossoverKind } from './crossover.ts';
import { IslandStrategy, islandPopulation } from './islands.ts';
import { MUTATIONS, type MutationKind } from './mutation.ts';
import { SELECTIONS, type SelectionKind } from './selection.ts';
import { Strategy } from './strategy.ts';

const rate = () => finite().min(0).max(1);
/** A registry's names as a non-empty tuple (what z.enum takes). */
const namesOf = <K extends string>(registry: Readonly<Record<K, unknown>>) => Object.keys(registry) as [K, ...K[]];
export const SELECTION_KINDS: readonly SelectionKind[] = namesOf(SELECTIONS);
export const CROSSOVER_KINDS: readonly CrossoverKind[] = namesOf(CROSSOVERS);
export const MUTATION_KINDS: readonly MutationKind[] = namesOf(MUTATIONS);

const IslandsSchema = z
  .object({
    count: z.number().int().min(1).max(1024),
    migrateEvery: z.number().int().min(1),
    migrants: z.number().int().min(1),
  })
  .strict();

const schema = z
  .object({
    elitism: z.number().int().min(0),
    selection: z
      .object({
        kind: z.enum(namesOf(SELECTIONS)),
        tournamentSize: z.number().int().min(1),
      })
      .strict(),
    crossover: z
      .object({
        kind: z.enum(namesOf(CROSSOVERS)),
        rate: rate(),
      })
      .strict(),
    mutation: z
      .object({
        kind: z.enum(namesOf(MUTATIONS)),
        rate: rate(),
        sigma: finite().min(0).max(2),
      })
      .strict(),
    // A default, not required: run files from before the island model are one population.
    islands: IslandsSchema.default(defaultIslandConfig),
    /**
     * The initial population drawn around a genome (candidate 0 is the genome itself, the others
     * it plus gaussian noise of `spread` per gene, clamped to [-1, 1]) instead of at random: a run
     * may start from a walker. Recorded in the run file like every setting, so the run still
     * rebuilds from its log. Absent: random (every run before it).
     */
    init: z
      .object({
        /** The genome as a run file stores it (base64 of little-endian float32). */
        genome: z
          .string()
          .min(4)
          .max(1_000_000)
          .regex(/^[A-Za-z0-9+/]+={0,2}$/, "expected base64 (a run file's best[].genome)"),
        spread: finite().min(0).max(2),
      })
      .strict()
      .optional(),
  })
  .strict();

/**
 * Sized for the thesis's reach task on 10 s torque episodes: 2 reused elites per generation.
 * Tournament selection (k = 3) keeps a steady selection pressure whatever the fitness scale
 * (reach values cluster near 0 early on, where roulette barely discriminates); the thesis's
 * crossover and partial mutation are the defaults. A partial-gene rate of 0.05 re-draws one
 * part's block in about 30 of the 600 genes per child: small steps, so good motions are not destroyed.
 */
function defaults(): Pick<GaConfig, 'elitism' | 'selection' | 'crossover' | 'mutation' | 'islands'> {
  return {
    elitism: 2,
    selection: { kind: 'tournament', tournamentSize: 3 },
    crossover: { kind: 'variable', rate: 0.8 },
    mutation: { kind: 'partial-gene', rate: 0.05, sigma: 0.2 },
    islands: defaultIslandConfig(),
  };
}

/** Per island: with one island these are the plain GA's rules. */
function validate(ga: GaConfig): SettingsIssue[] {
  const K = ga.islands.count;
  if (ga.population % K !== 0 || ga.population / K < 2) {
    return [
      {
        path: ['islands', 'count'],
        message: `${K} islands cannot share a population of ${ga.population}: population must be a multiple of the island count, with at least 2 candidates per island`,
      },
    ];
  }
  const P = ga.population / K;
  const of = K > 1 ? `the population of one island (${P} = population / islands.count)` : `population (${P})`;
  const out: SettingsIssue[] = [];
  if (ga.elitism >= P)
    out.push({ path: ['elitism'], message: `must be less than ${of}: at least one candidate must be bred` });
  if (ga.selection.tournamentSize > P)
    out.push({ path: ['selection', 'tournamentSize'], message: `must be at most ${of}` });
  if (K > 1 && ga.islands.migrants >= P)
    out.push({ path: ['islands', 'migrants'], message: `must be less than ${of}` });
  return out;
}

export const gaEntry = {
  name: 'ga',
  description: 'genetic algorithm: selection, crossover, mutation, elitism',
  schema,
  defaults,
  validate,
  create: (config: RunConfig, seed: number): SearchStrategy =>
    config.ga.islands.count > 1 ? new IslandStrategy(config, seed) : new Strategy(config, seed),
  // Per island: the first slots of every island are its elites (islands.ts).
  elites: (config: RunConfig) => Math.min(config.ga.elitism, islandPopulation(config)),
} as const;
