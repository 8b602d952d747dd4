/**
 * Redis URLs for the farm: redis://[user:password@]host[:port][/db] and rediss:// (TLS). A
 * password may also come from RAGDOLL_REDIS_PASSWORD, so it need not appear in a process list.
 * Messages only ever show the redacted URL.
 */
import type { ConnectionOptions } from 'bullmq';
import { isIP, Socket } from 'node:net';
import { Redis, type RedisOptions } from 'ioredis';

export class FarmUrlError extends Error {
  override name = 'FarmUrlError';
}

export interface FarmConnection {
  /** For ioredis clients. */
  options: RedisOptions;
  /** The same options as BullMQ's types spell them (it hands them to ioredis). */
  bullmq: ConnectionOptions;
  /** The URL without its password, for messages. */
  display: string;
}

/** The URL with whatever stands between "//" and the last "@" (user and password) replaced: safe to show. */
export function redactUrl(text: string): string {
  const m = /^([a-z][a-z0-9+.-]*:\/\/)(.*)@/i.exec(text);
  return m ? `${m[1]}***@${text.slice(m[0].length)}` : text;
}

function decodePart(part: string, what: string, shown: string): string {
  try {
    return decodeURIComponent(part);
  } catch {
    throw new FarmUrlError(
      `${shown}: the ${what} has a malformed %-escape; write special characters as %XX (% as %25, # as %23, @ as %40, / as %2F), or give the password in RAGDOLL_REDIS_PASSWORD`,
    );
  }
}

export function parseRedisUrl(text: string, env: Record<string, string | undefined> = process.env): FarmConnection {
  // Messages show the URL without its user and password, whatever else is wrong with it.
  const shown = JSON.stringify(redactUrl(text));
  let url: URL;
  try {
    url = new URL(text);
  } catch {
    throw new FarmUrlError(
      `${shown} is not a URL; expected redis://host:6379 or rediss://host:6380${text.includes('@') ? ' (a password with #, @, / or % must be %-escaped: # as %23, @ as %40, or give it in RAGDOLL_REDIS_PASSWORD)' : ''}`,
    );
  }
  if (url.protocol !== 'redis:' && url.protocol !== 'rediss:') {
    throw new FarmUrlError(
      `${JSON.stringify(url.protocol)} is not a Redis URL scheme; expected redis:// or rediss:// (TLS)`,
    );
  }
  if (!url.hostname) throw new FarmUrlError(`${shown}: no host; expected redis://host:6379`);
  if (url.hash || url.search)
    throw new FarmUrlError(
      `${shown}: unexpected ${url.hash ? '"#..."' : '"?..."'} after the host (a password with # or ? must be %-escaped: # as %23, ? as %3F)`,
    );
  const dbText = url.pathname && url.pathname !== '/' ? url.pathname.slice(1) : '0';
  const db = /^\d{1,6}$/.test(dbText) ? Number(dbText) : NaN;
  if (!Number.isInteger(db) || db < 0)
    throw new FarmUrlError(`${shown}: database ${JSON.stringify(dbText)} is not a whole number`);
  const port = url.port ? Number(url.port) : url.protocol === 'rediss:' ? 6380 : 6379;
  const password = url.password ? decodePart(url.password, 'password', shown) : env.RAGDOLL_REDIS_PASSWORD || undefined;
  const username = url.username ? decodePart(url.username, 'user name', shown) : undefined;
  const host = url.hostname.replace(/^\[|\]$/g, '');
  const options: RedisOptions = {
    host,
    port,
    db,
    username,
    password,
    // TLS verifies the server certificate against Node's CAs (add yours with NODE_EXTRA_CA_CERTS).
    // (SNI takes a host name only: an IP address is not sent, as TLS requires.)
    tls: url.protocol === 'rediss:' ? (isIP(host) ? {} : { servername: host }) : undefined,
    // BullMQ's blocking connections need unlimited retries; a lost server is waited for, not given up on.
    maxRetriesPerRequest: null,
    retryStrategy: (times) => Math.min(times * 200, 2000),
  };
  const auth = username || password ? `${username ?? ''}${password ? ':***' : ''}@` : '';
  return {
    options,
    bullmq: options as ConnectionOptions,
    display: `${url.protocol}//${auth}${url.host}${db ? `/${db}` : ''}`,
  };
}

/**
 * What answers at the address, asked in plain text: a Redis server replies to PING (+PONG, or
 * -NOAUTH / -ERR when it wants a password), a TLS server answers plain text with an alert or
 * closes the connection. Used to explain a failed connection: rediss:// to a plain port, or
 * redis:// to a TLS one, otherwise end in a bare timeout or ECONNRESET.
 */
export function plainProbe(host: string, port: number, ms = 2000): Promise<'redis' | 'not-redis' | 'silent'> {
  return new Promise((resolve) => {
    const sock = new Socket();
    let got = '';
    const done = (v: 'redis' | 'not-redis' | 'silent') => {
      sock.destroy();
      resolve(v);
    };
    sock.setTimeout(ms, () => done('silent'));
    sock.on('error', () => done(got ? 'not-redis' : 'silent'));
    sock.on('close', () => done(/^[+-]/.test(got) ? 'redis' : got ? 'not-redis' : 'silent'));
    sock.on('data', (b: Buffer) => {
      got += b.toString('latin1');
      if (/^[+-]/.test(got)) done('redis');
      else if (got.length) done('not-redis');
    });
    sock.connect(port, host, () => sock.write('PING\r\n'));
  });
}

/** The fix for a failed connection, when the failure says what it is. */
async function hint(conn: FarmConnection, e: Error): Promise<string> {
  const msg = e.message;
  if (/NOAUTH/i.test(msg))
    return '; the server needs a password: redis://:PASSWORD@host:port, or set RAGDOLL_REDIS_PASSWORD';
  if (/WRONGPASS|invalid password|invalid username-password/i.test(msg))
    return '; the password (or user) is wrong: check the URL or RAGDOLL_REDIS_PASSWORD';
  if (/ECONNREFUSED/.test(msg)) return '; nothing listens there: is redis-server running, on that port?';
  const tls = !!conn.options.tls;
  const answer = await plainProbe(conn.options.host!, conn.options.port!);
  if (tls && answer === 'redis') return `; the server speaks plain Redis, not TLS: use redis:// instead of rediss://`;
  if (!tls && answer !== 'redis' && /ECONNRESET|closed|ETIMEDOUT|timeout|Connection is closed/i.test(msg))
    return `; the server does not answer plain Redis: if it speaks TLS, use rediss:// instead of redis://`;
  return '';
}

/**
 * One connection attempt without retries, so a wrong address or password is reported at once
 * (the long-lived clients retry forever: once a run is going, a lost Redis is waited for), with
 * the fix when the failure names one; and the database number checked against the server's
 * (Redis has 16 by default; ioredis would otherwise stay on 0 without a word).
 */
export async function probe(conn: FarmConnection): Promise<void> {
  const db = conn.options.db ?? 0;
  const client = new Redis({
    ...conn.options,
    db: 0,
    lazyConnect: true,
    retryStrategy: () => null,
    maxRetriesPerRequest: 0,
    connectTimeout: 5_000,
  });
  // The cause (ECONNREFUSED, WRONGPASS, a TLS error) arrives as an 'error' event; the rejection only says the connection closed.
  let cause: Error | null = null;
  client.on('error', (e: Error) => {
    cause ??= e;
  });
  try {
    try {
      await client.connect();
      await client.ping();
    } catch (e) {
      const err = cause ?? (e as Error);
      throw new FarmUrlError(`cannot use Redis at ${conn.display}: ${err.message}${await hint(conn, err)}`);
    }
    if (db > 0) {
      try {
        await client.select(db);
      } catch (e) {
        let count = '';
        try {
          const r = (await client.config('GET', 'databases')) as string[];
          if (r[1]) count = ` (it has ${r[1]}: 0-${Number(r[1]) - 1})`;
        } catch {
          /* CONFIG may be disabled: the count stays unsaid */
        }
        throw new FarmUrlError(
          `cannot use Redis at ${conn.display}: database ${db} does not exist on this server${count}: ${(e as Error).message}`,
        );
      }
    }
  } finally {
    client.disconnect();
  }
}
