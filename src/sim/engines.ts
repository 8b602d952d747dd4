/**
 * The physics engine, as data: which build simulates is a choice, loaded on demand with a
 * dynamic import so a page downloads the one build it uses. A build implements the engine
 * contract (sim/engine.ts); today's are Rapier's two npm builds of one API (sim/rapier-engine.ts),
 * both "compat" packages (WASM inlined), so they load in Node, browsers and workers without
 * fetching a .wasm file. (A second family, Jolt, was measured behind the same contract and not
 * kept: docs/lab/jolt.md.)
 *
 * A fitness is a function of the engine build, so a run file names the build it was made with
 * (`engine.id`), and replaying or resuming it loads that build again (`loadEngine(run.engine)`).
 * The Engine that loadEngine returns is passed to what simulates (evaluate(), an Episode); no
 * build is "active": two builds serve one thread side by side.
 */
import type { Engine } from './engine.ts';
import { rapierEngine, type Rapier } from './rapier-engine.ts';

export type { Engine };
export { rapierModule, type Rapier, type RapierEngine } from './rapier-engine.ts';

export interface EngineBuild {
  /** npm package name: the first part of an engine id. */
  package: string;
  /** The engine family (sim/engine.ts) the build belongs to. */
  family: string;
  /** What it is, for help text and docs. */
  description: string;
  /** Loads and initialises the build: the engine contract's Engine (sim/engine.ts). */
  load: () => Promise<Engine>;
}

/** A build of the Rapier family: its module, initialised, behind the contract (sim/rapier-engine.ts). */
function rapierBuild(pkg: string, description: string, load: () => Promise<{ default: Rapier }>): EngineBuild {
  return {
    package: pkg,
    family: 'rapier',
    description,
    load: async () => {
      const R = (await load()).default;
      await R.init();
      return rapierEngine(pkg, R);
    },
  };
}

/**
 * Builds the project can create and replay runs with. Each passes the cross-engine determinism
 * tests (bit-identical trajectories in Node, Chromium and Firefox: tests/golden/<build>.json,
 * e2e/engine-builds.spec.ts). Rapier's SIMD build is ~1.4x faster than its deterministic one;
 * WASM SIMD (fixed-width, not relaxed) is specified deterministic. New runs use the first;
 * `--engine` and the page's engine setting choose another.
 */
export const ENGINE_BUILDS: readonly EngineBuild[] = [
  rapierBuild(
    '@dimforge/rapier3d-simd-compat',
    'Rapier with WASM SIMD (fixed-width 128-bit): the fastest build; every current browser has WASM SIMD',
    () => import('@dimforge/rapier3d-simd-compat') as unknown as Promise<{ default: Rapier }>,
  ),
  rapierBuild(
    '@dimforge/rapier3d-deterministic-compat',
    'Rapier with enhanced determinism, no SIMD: what runs made before the SIMD build used',
    () => import('@dimforge/rapier3d-deterministic-compat'),
  ),
];

/** The build new runs use. */
export const DEFAULT_ENGINE_PACKAGE = ENGINE_BUILDS[0].package;

/**
 * Each build's Engine, loaded once per realm: an engine module instantiates its WASM once per
 * realm anyway, so this memo only mirrors what the platform keeps. Nothing here says which build
 * simulates.
 */
const loaded = new Map<string, Promise<Engine>>();

/** The package of an engine id ("name@version") or of a bare package name. */
export function enginePackage(idOrPackage: string): string {
  const at = idOrPackage.lastIndexOf('@');
  return at > 0 ? idOrPackage.slice(0, at) : idOrPackage;
}

/**
 * The build a user names for a new run: a package ("@dimforge/rapier3d-deterministic-compat")
 * or a family ("rapier": its first build). Throws naming what is known.
 */
export function chooseEngine(name: string): string {
  const build = ENGINE_BUILDS.find((b) => b.package === name) ?? ENGINE_BUILDS.find((b) => b.family === name);
  if (!build) throw new Error(`unknown engine "${name}" (known: ${engineChoices()})`);
  return build.package;
}

/** The builds and families a user can name, for help text and errors. */
export function engineChoices(): string {
  const families = [...new Set(ENGINE_BUILDS.map((b) => b.family))];
  return `${ENGINE_BUILDS.map((b) => b.package).join(', ')}; or a family: ${families.join(', ')}`;
}

function findBuild(idOrPackage: string): EngineBuild {
  const pkg = enginePackage(idOrPackage);
  const build = ENGINE_BUILDS.find((b) => b.package === pkg);
  if (!build)
    throw new Error(`unknown engine build "${idOrPackage}" (known: ${ENGINE_BUILDS.map((b) => b.package).join(', ')})`);
  return build;
}

/**
 * Loads and initialises a build (default: the one new runs use) and returns its Engine, to pass
 * to evaluate() or an Episode. Accepts a package name or a full engine id from a run file; an id
 * whose version differs from the installed one is refused, since its results could not be
 * reproduced. Each build loads once per realm.
 */
export async function loadEngine(engine: string = DEFAULT_ENGINE_PACKAGE): Promise<Engine> {
  const build = findBuild(engine);
  let p = loaded.get(build.package);
  if (!p) {
    p = build.load();
    loaded.set(build.package, p);
    // A failed load is not kept: the next call tries again.
    p.catch(() => loaded.delete(build.package));
  }
  const e = await p;
  if (engine.includes('@', 1) && engine !== e.id) {
    throw new Error(
      `engine ${engine} is not installed (this build has ${e.id}); its results could not be reproduced bit for bit`,
    );
  }
  return e;
}
