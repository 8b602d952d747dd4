/**
 * Redis URLs for the farm: redis://[user:password@]host[:port][/db] and rediss:// (TLS). A
 * password may also come from RAGDOLL_REDIS_PASSWORD, so it need not appear in a process list.
 * Messages only ever show the redacted URL.
 */
import type { ConnectionOptions } from 'bullmq';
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

export function parseRedisUrl(text: string, env: Record<string, string | undefined> = process.env): FarmConnection {
  let url: URL;
  try {
    url = new URL(text);
  } catch {
    throw new FarmUrlError(`${JSON.stringify(text)} is not a URL; expected redis://host:6379 or rediss://host:6380`);
  }
  if (url.protocol !== 'redis:' && url.protocol !== 'rediss:') {
    throw new FarmUrlError(
      `${JSON.stringify(url.protocol)} is not a Redis URL scheme; expected redis:// or rediss:// (TLS)`,
    );
  }
  if (!url.hostname) throw new FarmUrlError(`${text}: no host; expected redis://host:6379`);
  const db = url.pathname && url.pathname !== '/' ? Number(url.pathname.slice(1)) : 0;
  if (!Number.isInteger(db) || db < 0)
    throw new FarmUrlError(`${text}: database ${JSON.stringify(url.pathname.slice(1))} is not a whole number`);
  const port = url.port ? Number(url.port) : url.protocol === 'rediss:' ? 6380 : 6379;
  const password = url.password ? decodeURIComponent(url.password) : env.RAGDOLL_REDIS_PASSWORD || undefined;
  const username = url.username ? decodeURIComponent(url.username) : undefined;
  const host = url.hostname.replace(/^\[|\]$/g, '');
  const options: RedisOptions = {
    host,
    port,
    db,
    username,
    password,
    // TLS verifies the server certificate against Node's CAs (add yours with NODE_EXTRA_CA_CERTS).
    tls: url.protocol === 'rediss:' ? { servername: host } : undefined,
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
 * One connection attempt without retries, so a wrong address or password is reported at once
 * (the long-lived clients retry forever: once a run is going, a lost Redis is waited for).
 */
export async function probe(conn: FarmConnection): Promise<void> {
  const client = new Redis({
    ...conn.options,
    lazyConnect: true,
    retryStrategy: () => null,
    maxRetriesPerRequest: 0,
    connectTimeout: 10_000,
  });
  // The cause (ECONNREFUSED, WRONGPASS, a TLS error) arrives as an 'error' event; the rejection only says the connection closed.
  let cause: Error | null = null;
  client.on('error', (e: Error) => {
    cause ??= e;
  });
  try {
    await client.connect();
    await client.ping();
  } catch (e) {
    throw new FarmUrlError(`cannot use Redis at ${conn.display}: ${(cause ?? (e as Error)).message}`);
  } finally {
    client.disconnect();
  }
}
