/**
 * StoreError: every failure of the run store, with a message a person can act on. Raw
 * IndexedDB errors (DOMExceptions with terse names) are translated here once, so the UI can
 * show `err.message` as is and nothing upstream has to know IndexedDB's vocabulary.
 */

export type StoreErrorCode =
  | 'quota' // the browser refused to store more data
  | 'not-found' // no run with that id
  | 'conflict' // a write that would overlap or reorder what is stored (e.g. another tab)
  | 'unavailable' // IndexedDB missing, blocked, closed, or upgraded by another tab
  | 'corrupt' // stored records that do not form a valid run
  | 'invalid' // the caller passed something that cannot be stored
  | 'unknown';

export class StoreError extends Error {
  override name = 'StoreError';
  constructor(
    readonly code: StoreErrorCode,
    message: string,
    options?: { cause?: unknown },
  ) {
    super(message, options);
  }
}

function errorName(e: unknown): string {
  if (e && typeof e === 'object' && 'name' in e && typeof (e as { name: unknown }).name === 'string')
    return (e as { name: string }).name;
  return '';
}

function errorMessage(e: unknown): string {
  if (e instanceof Error) return e.message;
  if (e && typeof e === 'object' && 'message' in e) return String((e as { message: unknown }).message);
  return String(e);
}

/**
 * Translates any error thrown while `action` (e.g. "saving generation 3 of run 'walk 1'") was
 * running into a StoreError. StoreErrors pass through unchanged.
 */
export function toStoreError(e: unknown, action: string): StoreError {
  if (e instanceof StoreError) return e;
  const name = errorName(e);
  const detail = errorMessage(e);
  switch (name) {
    case 'QuotaExceededError':
      return new StoreError(
        'quota',
        `Storage is full: the browser refused to save while ${action}; nothing of it was written and what was stored before is intact. Export and delete some runs, or allow this site more storage, then try again.`,
        { cause: e },
      );
    case 'ConstraintError':
      return new StoreError(
        'conflict',
        `A record already exists while ${action} (another tab may be writing the same run). Reload the library.`,
        { cause: e },
      );
    case 'DataCloneError':
      return new StoreError('invalid', `Cannot store this data while ${action}: ${detail}`, { cause: e });
    case 'InvalidStateError':
    case 'TransactionInactiveError':
      return new StoreError(
        'unavailable',
        `The run database is closed (another tab may have upgraded or deleted it) while ${action}. Reload the page.`,
        { cause: e },
      );
    case 'VersionError':
      return new StoreError(
        'unavailable',
        `The run database was created by a newer version of this app (${detail}) while ${action}. Reload the page or open the newer version.`,
        { cause: e },
      );
    case 'AbortError':
      return new StoreError(
        'unknown',
        `The browser aborted the storage transaction while ${action}${detail ? `: ${detail}` : ''}. Nothing was written.`,
        { cause: e },
      );
    case 'UnknownError':
      return new StoreError(
        'unknown',
        `The browser's storage failed while ${action} (${detail || 'no details'}). Private browsing or a full disk can cause this.`,
        { cause: e },
      );
    default:
      return new StoreError('unknown', `Storage error while ${action}: ${name ? `${name}: ` : ''}${detail}`, {
        cause: e,
      });
  }
}
