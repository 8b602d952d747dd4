/**
 * A real redis-server for tests: a child process on a free port, no persistence, stopped by
 * its pid (scripts/lib/processes.ts). Needs `redis-server` on PATH (.ci/run installs it).
 */
export { freePort, startRedis, type RedisServer } from '../scripts/lib/processes.ts';
