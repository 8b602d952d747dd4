/**
 * One tab at a time continues a stored run. The tab evolving a run holds a Web Lock named for it
 * from the run's start (or resume) to its end; another tab of this origin asking to resume it is
 * refused at once instead of evolving a run whose generations it may not write. The browser
 * lets go of a closed or crashed tab's locks by itself.
 */

export interface RunLock {
  release(): void;
}

function lockName(runId: string): string {
  return `ragdoll-ga run ${runId}`;
}

/** The page's lock manager; absent where Web Locks are not offered (e.g. an insecure context). */
function pageLocks(): LockManager | undefined {
  return (globalThis.navigator as Navigator | undefined)?.locks;
}

/**
 * Takes the lock of run `runId` if no tab holds it; null if one does. Without Web Locks every
 * request succeeds: runs are then as unguarded as before locks existed, never blocked.
 */
export function tryLockRun(runId: string, locks: LockManager | undefined = pageLocks()): Promise<RunLock | null> {
  if (!locks) return Promise.resolve({ release() {} });
  return new Promise((resolve, reject) => {
    locks
      .request(lockName(runId), { ifAvailable: true }, (lock) => {
        if (!lock) {
          resolve(null);
          return undefined;
        }
        // Held until release() settles the promise the callback returned.
        return new Promise<void>((done) => resolve({ release: () => done() }));
      })
      .catch(reject);
  });
}

/** Whether some tab (this one included) holds the lock of run `runId` right now. */
export async function runLocked(runId: string, locks: LockManager | undefined = pageLocks()): Promise<boolean> {
  const lock = await tryLockRun(runId, locks);
  lock?.release();
  return lock === null;
}

/** Continuing a run that another tab is evolving was refused. */
export class RunLockedError extends Error {
  override name = 'RunLockedError';
}
