/**
 * Farm URLs and first connections, against real redis-servers: a URL that does not parse never
 * shows its password; a bad %-escape is a message, not a URIError with a stack trace (CLI and
 * worker); a password-protected server asked without one says how to give it (NOAUTH); rediss://
 * to a plain port and redis:// to a TLS port (a redis-server speaking TLS only, with a self-signed
 * certificate) name the mix-up and the fix at once instead of timing out or a bare ECONNRESET
 * (in the CLI and the worker as well); a database number the server
 * does not have is refused instead of silently using database 0; and Ctrl-C while Redis is down
 * ends the coordinator promptly (it used to hang in close() for 15 s and more).
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { FarmUrlError, parseRedisUrl, probe } from '../src/farm/connection.ts';
import { cli, startCli, tempDir, TINY } from './cli-helper.ts';
import { startTlsRedis, workerCli } from './farm-helper.ts';
import { startRedis, type RedisServer } from './redis-helper.ts';

let plain: RedisServer;
let locked: RedisServer;
let tls: RedisServer;

beforeAll(async () => {
  plain = await startRedis();
  locked = await startRedis({ args: ['--requirepass', 'hunter2'] });
  tls = await startTlsRedis(tempDir());
});

afterAll(async () => {
  await plain?.stop();
  await locked?.stop();
  await tls?.stop();
});

function urlError(text: string): string {
  try {
    parseRedisUrl(text, {});
  } catch (e) {
    expect(e).toBeInstanceOf(FarmUrlError);
    return (e as Error).message;
  }
  throw new Error(`${text} parsed`);
}

describe('farm connections: messages that help and never show a password', () => {
  it('an unparsable URL or a bad %-escape is named without its password', () => {
    const a = urlError('redis://:s3cr#t@x@127.0.0.1:16480');
    expect(a).not.toContain('s3cr');
    expect(a).toContain('"redis://***@127.0.0.1:16480"');
    expect(a).toContain('must be %-escaped');
    const b = urlError('redis://:p%zz@127.0.0.1:16480');
    expect(b).not.toContain('p%zz');
    expect(b).toBe(
      '"redis://***@127.0.0.1:16480": the password has a malformed %-escape; write special characters as %XX (% as %25, # as %23, @ as %40, / as %2F), or give the password in RAGDOLL_REDIS_PASSWORD',
    );
  });

  it('the CLI and the worker say so in one line, exit 2, no stack trace', async () => {
    const r = await cli(...TINY, '--farm', 'redis://:p%zz@127.0.0.1:1');
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(
      /^error: --farm: "redis:\/\/\*\*\*@127\.0\.0\.1:1": the password has a malformed %-escape/m,
    );
    expect(r.stderr).not.toMatch(/URIError|internal error|\n\s+at /);
    const w = await workerCli('redis://:p%zz@127.0.0.1:1');
    expect(w.code).toBe(2);
    expect(w.stderr).toContain('the password has a malformed %-escape');
    expect(w.stderr).not.toMatch(/URIError|internal error|\n\s+at /);
  }, 60_000);

  it('NOAUTH says how to give the password', async () => {
    await expect(probe(parseRedisUrl(locked.url, {}))).rejects.toThrow(
      /NOAUTH.*; the server needs a password: redis:\/\/:PASSWORD@host:port, or set RAGDOLL_REDIS_PASSWORD$/,
    );
  });

  it('rediss:// to a plain Redis port names the mix-up', async () => {
    await expect(probe(parseRedisUrl(`rediss://127.0.0.1:${plain.port}`, {}))).rejects.toThrow(
      /; the server speaks plain Redis, not TLS: use redis:\/\/ instead of rediss:\/\/$/,
    );
  }, 30_000);

  it('redis:// to a TLS port names the mix-up: use rediss://', async () => {
    const hint = '; the server does not answer plain Redis: if it speaks TLS, use rediss:// instead of redis://';
    const err = await probe(parseRedisUrl(`redis://127.0.0.1:${tls.port}`, {})).then(
      () => null,
      (e: Error) => e,
    );
    expect(err).toBeInstanceOf(FarmUrlError);
    expect(err!.message.startsWith(`cannot use Redis at redis://127.0.0.1:${tls.port}: `)).toBe(true);
    expect(err!.message.endsWith(hint)).toBe(true);
    // The same server asked over TLS answers (the hint is not said of every failure): only its certificate is unknown here.
    await expect(probe(parseRedisUrl(`rediss://localhost:${tls.port}`, {}))).rejects.toThrow(/self-signed certificate/);
    // The CLI and the worker: one line naming the fix, exit 2, no stack trace.
    const r = await cli(...TINY, '--farm', `redis://127.0.0.1:${tls.port}`);
    expect(r.code).toBe(2);
    const errors = r.stderr.split('\n').filter((l) => l.startsWith('error: '));
    expect(errors).toHaveLength(1);
    expect(errors[0].endsWith(hint)).toBe(true);
    expect(r.stderr).not.toMatch(/internal error|\n\s+at /);
    const w = await workerCli(`redis://127.0.0.1:${tls.port}`, '--workers', '1');
    expect(w.code).toBe(2);
    expect(w.stderr).toContain(hint);
    expect(w.stderr).not.toMatch(/internal error|\n\s+at /);
  }, 60_000);

  it('a database number the server does not have is refused', async () => {
    await expect(probe(parseRedisUrl(`${plain.url}/99`, {}))).rejects.toThrow(
      /database 99 does not exist on this server \(it has 16: 0-15\)/,
    );
    await expect(probe(parseRedisUrl(`${plain.url}/3`, {}))).resolves.toBeUndefined();
  });

  it('Ctrl-C while Redis is down stops the coordinator (it does not hang in close)', async () => {
    const redis = await startRedis();
    // No farm worker: the generation's jobs wait in the queue.
    const a = startCli([...TINY, '--generations', '3', '--farm', redis.url]);
    await expect.poll(a.stderrText, { timeout: 60_000 }).toMatch(/no farm worker is connected/);
    await redis.stop();
    await expect.poll(a.stderrText, { timeout: 30_000 }).toMatch(/Redis at \S+ lost/);
    a.child.kill('SIGINT');
    // A liveness check, not a speed one: before, close() waited for Redis for 15 s and more.
    const r = await Promise.race([a.done, new Promise<null>((resolve) => setTimeout(() => resolve(null), 10_000))]);
    if (r === null) a.child.kill('SIGKILL');
    expect(r?.code).toBe(130);
  }, 120_000);
});
