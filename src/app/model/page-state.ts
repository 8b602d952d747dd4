/**
 * The page's own state in one record, changed in one place: `update(patch)` writes the fields
 * that differ and tells the subscribers which ones did. The run itself lives in the controller
 * (evolve-controller.ts) and the settings in the form; this holds what the page keeps between
 * their events: whether a start is pending, the counters of the status line, the overlays on
 * top of the 3D view. No DOM here: the views (mount-page.ts) subscribe and render.
 */
import type { FormResult } from './form-model.ts';

export interface PageState {
  /** The form's latest result (null until the form has validated its first values). */
  form: FormResult | null;
  /** A run is in progress (the controller's state is not idle). */
  busy: boolean;
  /** Evolve was pressed and the run is about to start (the store may still be opening). */
  pendingStart: boolean;
  /** Workers of the run in progress: its measured speed is stored with them. */
  runWorkers: number;
  /** Candidates of the generation under way, and how many of them have a result. */
  population: number;
  doneInGen: number;
  /** Episodes simulated for the GA since the page loaded (the test hook's evaluations). */
  evaluations: number;
  /** How the last run ended, for the status line while idle (null: none yet, or one under way). */
  lastOutcome: 'complete' | 'stopped' | 'failed' | null;
  /** The best fitness of the completed generations. */
  completedBest: number | null;
  /** The replay view covers the page (the live scene is not drawn then, only its clock runs on). */
  replayOpen: boolean;
  /** Play mode covers the page (it draws on the page's canvas; the live scene is not drawn then). */
  playOpen: boolean;
  /** The 3D view's WebGL context is lost right now (the page says so; evolution goes on). */
  glLost: boolean;
}

export type PageKey = keyof PageState;

export const INITIAL_PAGE_STATE: Readonly<PageState> = {
  form: null,
  busy: false,
  pendingStart: false,
  runWorkers: 1,
  population: 0,
  doneInGen: 0,
  evaluations: 0,
  lastOutcome: null,
  completedBest: null,
  replayOpen: false,
  playOpen: false,
  glLost: false,
};

export type PageListener = (state: Readonly<PageState>, changed: ReadonlySet<PageKey>) => void;

export interface PageStore {
  /** The current state (a fresh object after every update that changed something). */
  readonly state: Readonly<PageState>;
  /** Writes the fields of `patch` that differ (Object.is), then calls the subscribers of those fields, in subscription order. */
  update(patch: Partial<PageState>): void;
  /** Calls `listener` after each update that changes one of `keys`; returns the unsubscribe. */
  subscribe(keys: readonly PageKey[], listener: PageListener): () => void;
}

export function createPageState(initial: Partial<PageState> = {}): PageStore {
  let state: Readonly<PageState> = { ...INITIAL_PAGE_STATE, ...initial };
  const listeners: { keys: ReadonlySet<PageKey>; listener: PageListener }[] = [];
  return {
    get state() {
      return state;
    },
    update(patch) {
      const changed = new Set<PageKey>();
      for (const k of Object.keys(patch) as PageKey[]) {
        if (!Object.hasOwn(INITIAL_PAGE_STATE, k))
          throw new Error(`page state: no field "${k}" (fields: ${Object.keys(INITIAL_PAGE_STATE).join(', ')})`);
        if (!Object.is(patch[k], state[k])) changed.add(k);
      }
      if (changed.size === 0) return;
      state = { ...state, ...patch };
      // A copy: a listener that subscribes or unsubscribes does not change who hears this update.
      for (const { keys, listener } of listeners.slice()) {
        for (const k of changed)
          if (keys.has(k)) {
            listener(state, changed);
            break;
          }
      }
    },
    subscribe(keys, listener) {
      const entry = { keys: new Set(keys), listener };
      listeners.push(entry);
      return () => {
        const i = listeners.indexOf(entry);
        if (i >= 0) listeners.splice(i, 1);
      };
    },
  };
}
