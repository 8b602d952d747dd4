/**
 * Human normative gait curves: healthy adults walking overground at comfortable speed
 * (about 1.3 m/s), sagittal angles over the gait cycle (initial contact 0 %, toe-off about 60 %),
 * the mean and a band of one standard deviation either side. Data, with its source; the lab
 * compares its curves with these (rmsFromNorm, withinBand) and the page draws the band.
 *
 * Sources (figures only): the mean curves' key values are read, rounded to a degree, from the
 * published ensemble-average curves of Kadaba, Ramakrishnan, Wootten 1990, "Measurement of
 * lower extremity kinematics during level walking", J Orthop Res 8(3):383-392 (40 adults),
 * Winter 2009, "Biomechanics and Motor Control of Human Movement", 4th ed., appendix A (normal
 * cadence), and Perry & Burnfield 2010, "Gait Analysis: Normal and Pathological Function", 2nd
 * ed., ch. 4-7 (hip, knee, ankle, pelvis); the trunk's from Thorstensson, Nilsson, Carlson,
 * Zomlefer 1984, "Trunk movements in human locomotion", Acta Physiol Scand 121(1):9-22; the
 * shoulder's from Murray, Sepic, Barnard 1967, "Patterns of sagittal rotation of the upper
 * limbs in walking", Phys Ther 47(4):272-284. The SDs are the between-subject SDs those papers
 * report, rounded and taken as constant over the cycle. Between the key values the curve is a
 * periodic Catmull-Rom spline (the cycle's 100 % is its 0 %).
 *
 * Signs (as core/gait/angles.ts): hip flexion +, knee flexion +, ankle dorsiflexion +, pelvis
 * tilt anterior +, pelvis obliquity up on the cycle's side +, trunk lean forward +, shoulder
 * flexion (arm forward) +. Pelvis tilt and trunk lean are relative to standing: the anatomical
 * offset of the pelvis (about 10 degrees anterior in a marker-based lab) is removed, since the
 * model's pelvis is level standing.
 */
import type { GaitCurveName } from './lab-schema.ts';
import { CYCLE_POINTS } from './lab-schema.ts';

export interface NormCurve {
  /** Key values: [percent of the cycle, degrees], 0 <= percent < 100, increasing. */
  readonly keys: readonly (readonly [number, number])[];
  /** Between-subject standard deviation (degrees), over the whole cycle. */
  readonly sd: number;
}

export const NORMS_NAME = 'adults, comfortable speed (Kadaba 1990; Winter 2009; Perry & Burnfield 2010)';
export const NORMS_SOURCE =
  'Kadaba et al. 1990 J Orthop Res 8(3); Winter 2009 Biomechanics and Motor Control of Human Movement 4th ed. app. A; Perry & Burnfield 2010 Gait Analysis 2nd ed.; trunk: Thorstensson et al. 1984 Acta Physiol Scand 121(1); shoulder: Murray et al. 1967 Phys Ther 47(4)';

export const NORMS: Readonly<Record<GaitCurveName, NormCurve>> = {
  hip: {
    sd: 5,
    keys: [
      [0, 30],
      [5, 29],
      [10, 26],
      [15, 22],
      [20, 18],
      [25, 14],
      [30, 10],
      [35, 5],
      [40, 1],
      [45, -4],
      [50, -9],
      [55, -8],
      [60, -2],
      [65, 7],
      [70, 17],
      [75, 25],
      [80, 31],
      [85, 34],
      [90, 34],
      [95, 32],
    ],
  },
  knee: {
    sd: 5,
    keys: [
      [0, 5],
      [5, 11],
      [10, 16],
      [15, 19],
      [20, 18],
      [25, 15],
      [30, 11],
      [35, 8],
      [40, 6],
      [45, 6],
      [50, 10],
      [55, 22],
      [60, 38],
      [65, 52],
      [70, 61],
      [75, 62],
      [80, 55],
      [85, 40],
      [90, 22],
      [95, 8],
    ],
  },
  ankle: {
    sd: 4,
    keys: [
      [0, 0],
      [5, -5],
      [10, -4],
      [15, 0],
      [20, 3],
      [25, 5],
      [30, 7],
      [35, 8],
      [40, 9],
      [45, 10],
      [50, 7],
      [55, -2],
      [60, -13],
      [63, -17],
      [67, -15],
      [70, -10],
      [75, -4],
      [80, -1],
      [85, 0],
      [90, 1],
      [95, 1],
    ],
  },
  pelvisTilt: {
    sd: 2,
    keys: [
      [0, 0],
      [10, -1],
      [20, 0],
      [35, 1],
      [45, 1.5],
      [55, 0],
      [65, -1],
      [75, -0.5],
      [85, 1],
      [95, 0.5],
    ],
  },
  pelvisObliquity: {
    sd: 2.5,
    keys: [
      [0, 0],
      [10, 4],
      [17, 5],
      [25, 4],
      [35, 2],
      [45, 0],
      [50, -2],
      [60, -4],
      [67, -5],
      [75, -4],
      [85, -2],
      [95, 0],
    ],
  },
  trunkLean: {
    sd: 3,
    keys: [
      [0, 4],
      [12, 5],
      [25, 3],
      [38, 4],
      [50, 4],
      [62, 5],
      [75, 3],
      [88, 4],
    ],
  },
  shoulder: {
    sd: 6,
    keys: [
      [0, -15],
      [10, -13],
      [20, -8],
      [30, -1],
      [40, 6],
      [50, 12],
      [55, 13],
      [60, 12],
      [70, 6],
      [80, -3],
      [90, -11],
      [95, -14],
    ],
  },
};

/** The value of a periodic Catmull-Rom spline through the key values at `pct` (0-100). */
export function normAt(c: NormCurve, pct: number): number {
  const k = c.keys,
    n = k.length;
  const p = ((pct % 100) + 100) % 100;
  let i = n - 1;
  for (let j = 0; j < n; j++) if (k[j][0] <= p) i = j;
  const at = (j: number): [number, number] => {
    const m = ((j % n) + n) % n;
    const wraps = Math.floor(j / n);
    return [k[m][0] + 100 * wraps, k[m][1]];
  };
  const [x0, y0] = at(i - 1),
    [x1, y1] = at(i),
    [x2, y2] = at(i + 1),
    [x3, y3] = at(i + 2);
  // Non-uniform spacing: tangents by finite differences over the neighbours (a cardinal spline).
  const m1 = (y2 - y0) / (x2 - x0),
    m2 = (y3 - y1) / (x3 - x1);
  const h = x2 - x1,
    t = (p - x1) / h;
  const t2 = t * t,
    t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * y1 + (t3 - 2 * t2 + t) * h * m1 + (-2 * t3 + 3 * t2) * y2 + (t3 - t2) * h * m2;
}

/** A norm's mean at the lab's CYCLE_POINTS points (0, 2, ..., 100 %). */
export function normCurve(name: GaitCurveName): number[] {
  const c = NORMS[name];
  const out: number[] = [];
  for (let i = 0; i < CYCLE_POINTS; i++) out.push(normAt(c, (100 * i) / (CYCLE_POINTS - 1)));
  return out;
}

/** Every norm's mean curve, computed once. */
export const NORM_CURVES: Readonly<Record<GaitCurveName, readonly number[]>> = Object.fromEntries(
  (Object.keys(NORMS) as GaitCurveName[]).map((n) => [n, normCurve(n)]),
) as Record<GaitCurveName, number[]>;
