/**
 * Who is on the farm: the workers' heartbeats read from Redis, sorted into the workers that can
 * serve this run (same app version, the run's engine build, not refused) and those that cannot
 * (refused before they answer a job: their answer could only be a refusal or a result of other
 * physics). Heartbeats are Redis data: every string is escaped and bounded before it is shown.
 */
import type { Redis } from 'ioredis';
import { safeText } from '../core/text.ts';
import { HeartbeatSchema, type Heartbeat } from './heartbeat.ts';
import { HEARTBEAT_MATCH } from './protocol.ts';

export interface Roster {
  machines: number;
  /** Simulation slots of the workers that can serve the run. */
  workers: number;
  /** host:pid of those workers. */
  trusted: ReadonlySet<string>;
  /** Workers of another app version or without the run's engine build, not refused yet, with why. */
  incompatible: readonly { worker: string; why: string }[];
}

export const EMPTY_ROSTER: Roster = { machines: 0, workers: 0, trusted: new Set(), incompatible: [] };

export async function readHeartbeats(redis: Redis): Promise<Heartbeat[]> {
  const beats: Heartbeat[] = [];
  let cursor = '0';
  do {
    const [next, keys] = await redis.scan(cursor, 'MATCH', HEARTBEAT_MATCH, 'COUNT', 1000);
    cursor = next;
    if (!keys.length) continue;
    for (const text of await redis.mget(...keys)) {
      if (text === null) continue;
      try {
        const b = HeartbeatSchema.safeParse(JSON.parse(text));
        if (b.success) beats.push(b.data);
      } catch {
        /* not JSON: not a worker of ours */
      }
    }
  } while (cursor !== '0');
  return beats;
}

export function workerName(b: Pick<Heartbeat, 'host' | 'pid'>): string {
  return `${b.host}:${b.pid}`;
}

export function rosterOf(
  beats: readonly Heartbeat[],
  run: { app: string; engine: string },
  refused: (worker: string) => boolean,
): Roster {
  const fits = (b: Heartbeat) => b.app === run.app && b.engines.includes(run.engine);
  const ok = beats.filter((b) => fits(b) && !refused(workerName(b)));
  return {
    machines: new Set(ok.map((b) => b.host)).size,
    workers: ok.reduce((n, b) => n + b.slots, 0),
    trusted: new Set(ok.map(workerName)),
    incompatible: beats
      .filter((b) => !fits(b) && !refused(workerName(b)))
      .map((b) => ({
        worker: workerName(b),
        why: `it runs ${safeText(b.app, 100)} with ${b.engines.map((e) => safeText(e, 100)).join(' or ') || 'no engine'}, this run needs ${run.app} with ${run.engine}`,
      }))
      .sort((a, b) => (a.worker < b.worker ? -1 : a.worker > b.worker ? 1 : 0)),
  };
}

/** "farm: 2 machines, 4 workers, 1 refused": the progress line's farm part. */
export function rosterText(r: Pick<Roster, 'machines' | 'workers'>, refused: number): string {
  const { machines, workers } = r;
  return `farm: ${machines} machine${machines === 1 ? '' : 's'}, ${workers} worker${workers === 1 ? '' : 's'}${refused ? `, ${refused} refused` : ''}`;
}
