// Loads a TypeScript worker entry under Node 20. A worker started with
// `execArgv: ['--import', 'tsx']` still fails on its .ts entry there ("Unknown file extension
// .ts"): the loader hooks are not in place when the entry is resolved. Registering tsx from a
// plain .mjs first, then importing the entry, works. The entry's URL arrives as argv[2] so the
// worker's workerData stays the caller's own.
import { register } from 'tsx/esm/api';

register();
await import(process.argv[2]);
