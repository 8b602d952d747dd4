/** The farm's errors and how a refusal reads, shared by the coordinator and its parts. */
import type { RefusalKind, RefusedWorker } from '../core/runfile/types.ts';
import { safeText } from '../core/text.ts';

/**
 * What went wrong, for code to act on (the message is for people):
 * - redis: Redis cannot be used (unreachable, wrong password, TLS);
 * - no-trusted-worker: refused workers answer, and no trusted one has for the stall time;
 * - job-failed: a job failed on the workers (crashes, a key missing) more often than it is re-queued;
 * - verify: a result cannot be re-simulated here to check it;
 * - unsupported: a call asks for what the farm does not do (recordings, another engine build).
 */
export type FarmErrorCode = 'redis' | 'no-trusted-worker' | 'job-failed' | 'verify' | 'unsupported';

/** A farm problem the user must act on. */
export class FarmError extends Error {
  override name = 'FarmError';
  constructor(
    readonly code: FarmErrorCode,
    message: string,
  ) {
    super(message);
  }
}

/** A refusal's kind in words, for messages. */
export function kindText(kind: RefusalKind): string {
  switch (kind) {
    case 'differs':
      return 'a result differs';
    case 'malformed':
      return 'malformed answer';
    case 'incompatible':
      return 'another version or build';
    case 'refused':
      return 'it refused a job';
  }
}

/** The name a worker gave in an answer, when it gave one. */
export function answerer(x: unknown): string | null {
  const w = x && typeof x === 'object' ? (x as { worker?: unknown }).worker : undefined;
  return typeof w === 'string' && w.length > 0 && w.length <= 300 ? w : null;
}

export function errorMessage(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** The run's stop when refused workers answer and no trusted one has for `stallMs`: every refused worker named, and the fix. */
export function noTrustedWorker(
  refused: readonly RefusedWorker[],
  stallMs: number,
  needs: string,
  url: string,
): FarmError {
  const who = refused.map((r) => `${safeText(r.worker, 120)} (${kindText(r.kind)}: ${safeText(r.reason, 200)})`);
  return new FarmError(
    'no-trusted-worker',
    `no trusted farm worker has answered for ${Math.round(stallMs / 1000)} s; refused: ${who.join('; ')}; start a farm worker of ${needs} (npm run farm-worker -- ${url}), then continue with --resume`,
  );
}
