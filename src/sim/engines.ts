/**
 * The physics engine, as data: which build simulates is a choice, loaded on demand with a
 * dynamic import so a page downloads the one build it uses. A build implements the engine
 * contract (sim/engine.ts); today's are Rapier's two npm builds of one API (sim/world.ts), both
 * "compat" packages (WASM inlined), so they load in Node, browsers and workers without fetching
 * a .wasm file. (A second family, Jolt, was measured behind the same contract and not kept:
 * docs/physics.md "Jolt, measured and not kept".)
 *
 * A fitness is a function of the engine build, so a run file names the build it was made with
 * (`engineId()`), and replaying or resuming it selects that build again (`initPhysics(run.engine)`).
 * One build is active per thread at a time; `initPhysics` switches it (evaluations are synchronous,
 * so a switch never lands in the middle of one).
 */
import type RAPIER_T from '@dimforge/rapier3d-deterministic-compat';
import type { TaskConfig } from '../core/task.ts';
import type { Engine, RagdollSim } from './engine.ts';
import { buildWorld } from './world.ts';
import { setRapierModule } from './rapier-module.ts';

export type Rapier = typeof RAPIER_T;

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

/**
 * The Rapier family: every build is a module of the same API; world.ts builds the ragdoll with
 * the active one (RAPIER, set when initPhysics selects the build).
 */
function rapierBuild(load: () => Promise<{ default: Rapier }>): () => Promise<Engine> {
  return async () => {
    const R = (await load()).default;
    await R.init();
    return { family: 'rapier', version: R.version(), module: R, buildRagdoll: buildWorld } as RapierEngine;
  };
}
interface RapierEngine extends Engine {
  module: Rapier;
}

/**
 * Builds the project can create and replay runs with. Each passes the cross-engine determinism
 * tests (bit-identical trajectories in Node, Chromium and Firefox: tests/golden/<build>.json,
 * e2e/engine-builds.spec.ts). Rapier's SIMD build is ~1.4x faster than its deterministic one;
 * WASM SIMD (fixed-width, not relaxed) is specified deterministic. New runs use the first;
 * `--engine` and the page's engine setting choose another.
 */
export const ENGINE_BUILDS: readonly EngineBuild[] = [
  {
    package: '@dimforge/rapier3d-simd-compat',
    family: 'rapier',
    description: 'Rapier with WASM SIMD (fixed-width 128-bit): the fastest build; every current browser has WASM SIMD',
    load: rapierBuild(() => import('@dimforge/rapier3d-simd-compat') as unknown as Promise<{ default: Rapier }>),
  },
  {
    package: '@dimforge/rapier3d-deterministic-compat',
    family: 'rapier',
    description: 'Rapier with enhanced determinism, no SIMD: what runs made before the SIMD build used',
    load: rapierBuild(() => import('@dimforge/rapier3d-deterministic-compat')),
  },
];

/** The build new runs use. */
export const DEFAULT_ENGINE_PACKAGE = ENGINE_BUILDS[0].package;

// The active build's module when it is a Rapier build (rapier-module.ts, which world.ts reads
// without importing this registry). Read it at call time (not at import): initPhysics sets it.
export { RAPIER } from './rapier-module.ts';
let activePackage: string | null = null;
let active: Engine | null = null;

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
 * Loads and initialises a build (default: the one new runs use) and makes it the active one on
 * this thread. Accepts a package name or a full engine id from a run file; an id whose version
 * differs from the installed one is refused, since its results could not be reproduced.
 * Idempotent per build.
 */
export async function initPhysics(engine: string = DEFAULT_ENGINE_PACKAGE): Promise<void> {
  const build = findBuild(engine);
  let p = loaded.get(build.package);
  if (!p) {
    p = build.load();
    loaded.set(build.package, p);
  }
  const e = await p;
  if (engine.includes('@', 1) && engine !== `${build.package}@${e.version}`) {
    throw new Error(
      `engine ${engine} is not installed (this build has ${build.package}@${e.version}); its results could not be reproduced bit for bit`,
    );
  }
  if (e.family === 'rapier') setRapierModule((e as RapierEngine).module);
  active = e;
  activePackage = build.package;
}

/** Builds the ragdoll for one episode in the active build (the engine contract, sim/engine.ts). */
export function buildRagdoll(task: TaskConfig): RagdollSim {
  if (!active) throw new Error('no engine build is loaded yet: call initPhysics() first');
  return active.buildRagdoll(task);
}

/** "name@version" of the active engine build: part of what a fitness is a function of. */
export function engineId(): string {
  if (!activePackage) throw new Error('no engine build is loaded yet: call initPhysics() first');
  return `${activePackage}@${active!.version}`;
}
