/**
 * The capture controller's route (core/control/capture.ts): the flags it walks through, the
 * wanted speed, whether it walks or stands, and the desired heading turning toward the next flag
 * at a bounded rate (the heading frame its feedback is measured in: a push does not turn it).
 * Only + - * / and sqrt.
 */
import type { Sensors, Zone } from './controller.ts';
import { PART } from '../body/model.ts';
import type { Heading } from './frames.ts';

/** The heading turns toward the flag at most this fast (rad/s, as a share of the unit vector per second). */
const TURN_RATE = 1.0;
/** Within this many metres of the final flag the wanted speed falls linearly to 0. */
const SLOW_RADIUS = 1.0;

/** The route's settings of the capture encodings (their schema: encodings/capture.ts SETTINGS). */
export interface RouteSettings {
  standRadius?: number;
  targetSpeed?: number;
  resumeRadius?: number;
  walkBack?: number;
}

export class FlagRoute {
  private zones: Zone[];
  /** The flag it heads for (index into zones). */
  leg = 0;
  /** The wanted walking speed (m/s); 0: it stands. */
  speed: number;
  private readonly standRadius2: number;
  /**
   * resumeRadius squared, or -1 without one (today's route: it walks whenever the final flag lies
   * beyond standRadius, mid-recovery too).
   */
  private readonly resume2: number;
  /** With a resumeRadius: it has stood within standRadius of the final flag and not walked since. */
  private arrived = false;
  /** walkBack squared, or -1 without one. */
  private readonly back2: number;
  /** It has stood within standRadius of the final flag (walkBack's walk back starts only after). */
  private stood = false;

  constructor(zones: Zone[], settings: RouteSettings) {
    const stand = settings.standRadius ?? 0,
      resume = settings.resumeRadius;
    if (resume !== undefined && !(resume >= stand))
      throw new RangeError(`encoding.resumeRadius (${resume}) must be at least encoding.standRadius (${stand})`);
    this.zones = zones;
    this.speed = settings.targetSpeed ?? 0;
    this.standRadius2 = stand * stand;
    this.resume2 = resume === undefined ? -1 : resume * resume;
    this.back2 = settings.walkBack === undefined ? -1 : settings.walkBack * settings.walkBack;
  }

  /** Play mode: a new single flag (the last flag's radius), and from now on this one. */
  retarget(x: number, z: number): void {
    const last = this.zones[this.zones.length - 1];
    this.zones = [{ x, z, radius: last.radius }];
    this.leg = 0;
    this.arrived = false;
    this.stood = false;
  }

  /** Moves on to the next flag once the pelvis is inside the current one (not past the last). */
  nextZone(s: Sensors): void {
    if (this.leg >= this.zones.length - 1) return;
    const z = this.zones[this.leg];
    const x = z.x - s.pos[PART.pelvis * 3],
      y = z.z - s.pos[PART.pelvis * 3 + 2];
    if (x * x + y * y < z.radius * z.radius) this.leg++;
  }

  /**
   * Whether it walks (called once a control step, before its transitions; standing: both feet
   * down, not stepping): a wanted speed and the final flag farther than standRadius. With a
   * resumeRadius, once it has stood within standRadius of the final flag a push that carries it
   * out does not start the walk back mid-recovery: it walks again only from a finished stand
   * farther than resumeRadius, and then until it stands within standRadius again.
   */
  walking(s: Sensors, standing: boolean): boolean {
    if (!(this.speed > 0)) return false;
    const z = this.zones[this.leg];
    const x = z.x - s.pos[PART.pelvis * 3],
      y = z.z - s.pos[PART.pelvis * 3 + 2];
    if (this.leg < this.zones.length - 1) return true;
    const d2 = x * x + y * y;
    if (this.back2 >= 0 && standing && d2 < this.standRadius2) this.stood = true;
    if (this.resume2 < 0) return d2 >= this.standRadius2;
    if (!this.arrived) {
      if (d2 >= this.standRadius2) return true;
      if (standing) this.arrived = true;
      return false;
    }
    if (!standing || d2 < this.resume2) return false;
    this.arrived = false;
    return true;
  }

  /**
   * With a walkBack: once it has stood at the final flag and lies within walkBack of it, the unit
   * vector toward the flag in the heading frame h (forward, right) into out, and true: the walk
   * back keeps its heading and steps toward the flag, sideways or backward, instead of turning
   * toward it while walking forward (a flag behind it nearer than the turning circle is circled).
   */
  walkingBack(s: Sensors, h: Heading, out: { f: number; s: number }): boolean {
    if (!this.stood || this.leg < this.zones.length - 1) return false;
    const z = this.zones[this.leg];
    const x = z.x - s.pos[PART.pelvis * 3],
      y = z.z - s.pos[PART.pelvis * 3 + 2];
    const d2 = x * x + y * y;
    if (!(d2 < this.back2) || d2 < 1e-12) return false;
    const n = Math.sqrt(d2);
    out.f = (x * h.hx + y * h.hz) / n;
    out.s = (-x * h.hz + y * h.hx) / n;
    return true;
  }

  /** The heading h turns toward the flag it heads for, by at most TURN_RATE per second (dt seconds a call). */
  turn(s: Sensors, h: Heading, dt: number): void {
    const z = this.zones[this.leg];
    let x = z.x - s.pos[PART.pelvis * 3],
      y = z.z - s.pos[PART.pelvis * 3 + 2];
    const n = Math.sqrt(x * x + y * y);
    if (n < 1e-6) return;
    x /= n;
    y /= n;
    const k = TURN_RATE * dt;
    let hx = h.hx + k * (x - h.hx),
      hz = h.hz + k * (y - h.hz);
    const m = Math.sqrt(hx * hx + hz * hz);
    if (m < 1e-6) {
      // Exactly behind: turn a quarter toward the right first.
      hx = -h.hz;
      hz = h.hx;
    } else {
      hx /= m;
      hz /= m;
    }
    h.hx = hx;
    h.hz = hz;
  }

  /** The wanted speed: the set speed, falling linearly to 0 over the last SLOW_RADIUS metres to the final flag. */
  wantedSpeed(s: Sensors): number {
    if (this.leg < this.zones.length - 1) return this.speed;
    const z = this.zones[this.leg];
    const x = z.x - s.pos[PART.pelvis * 3],
      y = z.z - s.pos[PART.pelvis * 3 + 2];
    const d = Math.sqrt(x * x + y * y);
    return d >= SLOW_RADIUS ? this.speed : (this.speed * d) / SLOW_RADIUS;
  }
}
