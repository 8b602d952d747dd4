/** The farm's errors and how a refusal reads, shared by the coordinator and its parts. */
import type { RefusalKind } from '../core/runfile/types.ts';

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
