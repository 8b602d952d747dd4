/**
 * Farm workers announce themselves with a key that expires unless refreshed: the coordinator
 * counts machines and simulation slots from these keys, and a worker killed with -9 simply
 * disappears from the count once its key expires.
 */
import { z } from 'zod';

export const HEARTBEAT_EVERY_MS = 3000;
export const HEARTBEAT_TTL_S = 10;

export const HeartbeatSchema = z
  .object({
    host: z.string().max(255),
    pid: z.number().int().min(0),
    slots: z.number().int().min(1).max(4096),
    app: z.string().max(200),
    /** Engine builds (ids) this worker can simulate. */
    engines: z.array(z.string().max(200)).max(16),
  })
  .strict();
export type Heartbeat = z.infer<typeof HeartbeatSchema>;
