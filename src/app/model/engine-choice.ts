/**
 * The page's "Physics engine" setting for new runs: the engine builds registered in
 * ENGINE_BUILDS (sim/engines.ts), the default one first as the registry has it, every other one
 * labelled opt-in. The choice is not part of the run config (a fitness is a function of it, so
 * the run file records the id the workers report, as the CLI's --engine does); a replay or resume
 * always uses the run's own build. Naming a build here loads nothing: its code is fetched by the
 * workers only when a run or replay asks for it.
 */
import { DEFAULT_ENGINE_PACKAGE, ENGINE_BUILDS, type EngineBuild } from '../../sim/engines.ts';

export interface EngineOption {
  value: string;
  label: string;
  title: string;
}

type Builds = readonly Pick<EngineBuild, 'package' | 'family' | 'description'>[];

/**
 * One option per registered build: its family and whether it is the default first (a closed
 * select in the narrow form shows only the start of its label), then its package (what run
 * files name).
 */
export function engineOptions(
  builds: Builds = ENGINE_BUILDS,
  defaultPackage: string = DEFAULT_ENGINE_PACKAGE,
): EngineOption[] {
  return builds.map((b) => {
    const role = b.package === defaultPackage ? 'default' : 'opt-in';
    return { value: b.package, label: `${b.family} · ${role} · ${b.package}`, title: `${b.description}.` };
  });
}

/** The setting's hover help: what it changes, and each build's own description. */
export function engineHelp(builds: Builds = ENGINE_BUILDS, defaultPackage: string = DEFAULT_ENGINE_PACKAGE): string {
  const listed = builds
    .map((b) => `${b.package}${b.package === defaultPackage ? ' (default)' : ''}: ${b.description}`)
    .join('; ');
  return `Physics engine build that simulates a new run, recorded in its run file (a replay or resume always uses the run's own build; results are bit-identical within a build, not between builds). An opt-in build is downloaded only when chosen: ${listed}.`;
}

/**
 * The build a form value names, or an error that says what is known. An empty or missing value
 * is the default build (as the CLI without --engine).
 */
export function parseEngineChoice(
  value: string | undefined,
  builds: Builds = ENGINE_BUILDS,
  defaultPackage: string = DEFAULT_ENGINE_PACKAGE,
): { engine: string; error: string | null } {
  const v = (value ?? '').trim();
  if (v === '') return { engine: defaultPackage, error: null };
  if (builds.some((b) => b.package === v)) return { engine: v, error: null };
  return {
    engine: defaultPackage,
    error: `unknown engine build "${v}" (known: ${builds.map((b) => b.package).join(', ')})`,
  };
}
