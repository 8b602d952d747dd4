/**
 * How human a gait is, beside the strict gait report (gait-report.ts): average speed, step
 * length, cadence, torso pitch and the stance knee's bend at mid-stance. A person walks at
 * 1.2-1.4 m/s, 100-120 steps/min, torso near vertical, stance knee nearly straight. Figures cover
 * the episode up to a fall (or its end); plain arithmetic on the recorded trace.
 */
import { POSTURE_FRAME } from '../body/posture.ts';
import { advanceAt, CONTACT_L, CONTACT_R, fallFrame, gaitReport, type GaitTrace } from './gait-report.ts';

export interface GaitQuality {
  /** Average speed along the start-to-target direction (m/s). */
  speed: number;
  /** Distance per counted step (m); 0 without steps. */
  stepLength: number;
  /** Counted steps per minute. */
  cadence: number;
  /** Torso (chest) pitch from vertical, degrees, forward positive: mean and largest magnitude. */
  torsoPitchMean: number;
  torsoPitchWorst: number;
  /** Stance knee bend at the middle of each single-support phase, degrees, mean (0 without any). */
  stanceKnee: number;
}

const DEG = 180 / Math.PI;

export function emptyGaitQuality(): GaitQuality {
  return { speed: 0, stepLength: 0, cadence: 0, torsoPitchMean: 0, torsoPitchWorst: 0, stanceKnee: 0 };
}

/** The quality figures of a trace with a posture trace; empty ones without. */
export function gaitQuality(t: GaitTrace): GaitQuality {
  const n = t.contacts.length,
    p = t.posture;
  if (n < 2 || !p) return emptyGaitQuality();
  const fall = fallFrame(t);
  const end = Math.min(t.episodeFrames, n) - 1;
  const last = fall >= 0 ? Math.min(fall, end) : end;
  if (last < 1) return emptyGaitQuality();
  const seconds = (last * t.every) / t.stepHz;
  const r = gaitReport(t);
  const dist = advanceAt(t, last);
  let sum = 0,
    worst = 0;
  for (let f = 0; f <= last; f++) {
    const a = p[f * POSTURE_FRAME];
    sum += a;
    if (Math.abs(a) > Math.abs(worst)) worst = a;
  }
  // Single-support runs: their middle frame, the stance leg's knee.
  let knee = 0,
    phases = 0,
    runStart = -1,
    runFoot = 0;
  for (let f = 0; f <= last + 1; f++) {
    const c = f <= last ? t.contacts[f] : 0;
    const single = c === CONTACT_L || c === CONTACT_R ? c : 0;
    if (single !== runFoot) {
      if (runFoot !== 0 && f - runStart >= 2) {
        const mid = (runStart + f - 1) >> 1;
        knee += p[mid * POSTURE_FRAME + (runFoot === CONTACT_L ? 1 : 2)];
        phases++;
      }
      runFoot = single;
      runStart = f;
    }
  }
  return {
    speed: dist / seconds,
    stepLength: r.steps > 0 ? dist / r.steps : 0,
    cadence: (r.steps * 60) / seconds,
    torsoPitchMean: (sum / (last + 1)) * DEG,
    torsoPitchWorst: worst * DEG,
    stanceKnee: phases > 0 ? (knee / phases) * DEG : 0,
  };
}

/** One line for people: "1.21 m/s, 0.62 m steps, 117 steps/min, torso 4.1° (worst 9.8°), stance knee 12°". */
export function formatGaitQuality(q: GaitQuality): string {
  return `${q.speed.toFixed(2)} m/s, ${q.stepLength.toFixed(2)} m steps, ${q.cadence.toFixed(0)} steps/min, torso ${q.torsoPitchMean.toFixed(1)}° (worst ${q.torsoPitchWorst.toFixed(1)}°), stance knee ${q.stanceKnee.toFixed(0)}°`;
}
