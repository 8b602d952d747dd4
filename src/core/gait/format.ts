/**
 * The gait lab's figures for people: rows of (figure, value, human reference), shared by the
 * judge's table and the page's Gait panel, so both say the same thing the same way.
 */
import type { GaitCurveName, GaitLab } from './lab-schema.ts';

/** The curves' names for people. */
export const CURVE_LABELS: Readonly<Record<GaitCurveName, string>> = {
  hip: 'hip',
  knee: 'knee',
  ankle: 'ankle',
  pelvisTilt: 'pelvis tilt',
  pelvisObliquity: 'pelvis obliquity',
  trunkLean: 'trunk lean',
  shoulder: 'shoulder',
};

export interface LabRow {
  label: string;
  value: string;
  /** Healthy adults at comfortable speed (docs/gait-lab.md gives the sources). */
  human: string;
}

const f = (x: number | null, d: number, unit = ''): string => (x === null ? '—' : `${x.toFixed(d)}${unit}`);
const pct = (x: number): string => `${(x * 100).toFixed(0)} %`;

/** Human figures for the spatio-temporal rows and the effort (Collins et al. 2005 for the cost of transport). */
export const HUMAN = {
  speed: '1.2-1.4 m/s',
  cadence: '100-120 /min',
  stepLength: '0.65-0.75 m',
  stepOverLeg: '0.7-0.8',
  stance: '60 %',
  double: '20 %',
  clearance: '~0.1 m',
  kneePeak: '60-65°',
  trunk: '≤ 5°',
  shoulder: '30-40°, r < 0',
  cot: '0.05 (ASIMO 1.6)',
} as const;

/** The figures' rows (curves' RMS from the norm after them). */
export function labRows(lab: GaitLab): LabRow[] {
  const rows: LabRow[] = [
    { label: 'speed', value: f(lab.speed, 2, ' m/s'), human: HUMAN.speed },
    { label: 'cadence', value: f(lab.cadence, 0, ' /min'), human: HUMAN.cadence },
    { label: 'step length', value: f(lab.stepLength, 2, ' m'), human: HUMAN.stepLength },
    { label: 'step / leg length', value: f(lab.stepLengthOverLeg, 2), human: HUMAN.stepOverLeg },
    { label: 'stance / swing', value: `${pct(lab.stanceShare)} / ${pct(lab.swingShare)}`, human: '60 / 40 %' },
    { label: 'double support', value: pct(lab.doubleSupportShare), human: HUMAN.double },
    { label: 'foot clearance', value: f(lab.footClearance, 3, ' m'), human: HUMAN.clearance },
    { label: 'swing knee peak', value: f(lab.swingKneePeak, 0, '°'), human: HUMAN.kneePeak },
    {
      label: 'trunk lean median / p95',
      value: `${f(lab.trunkLeanMedian, 1, '°')} / ${f(lab.trunkLeanP95, 1, '°')}`,
      human: HUMAN.trunk,
    },
    {
      label: 'shoulder swing, r with hip',
      value: `${f(lab.shoulderSwing, 0, '°')}, r ${f(lab.shoulderHipCorrelation, 2)}`,
      human: HUMAN.shoulder,
    },
    {
      label: 'cost of transport',
      value: lab.effort.costOfTransport === null ? '— (no torques)' : f(lab.effort.costOfTransport, 3),
      human: HUMAN.cot,
    },
  ];
  for (const c of lab.curves)
    rows.push({
      label: `${CURVE_LABELS[c.name]} RMS from human`,
      value: `${f(c.rmsFromNorm, 1, '°')} (${c.withinBand === null ? '—' : pct(c.withinBand)} in band)`,
      human: '±1 SD',
    });
  return rows;
}

/** A plain-text table of the figures (the judge prints it). */
export function formatLabTable(lab: GaitLab): string {
  const rows = labRows(lab);
  const w0 = Math.max(...rows.map((r) => r.label.length), 6),
    w1 = Math.max(...rows.map((r) => r.value.length), 5);
  const head = `${'figure'.padEnd(w0)}  ${'value'.padEnd(w1)}  human`;
  const lines = rows.map((r) => `${r.label.padEnd(w0)}  ${r.value.padEnd(w1)}  ${r.human}`);
  const window = `window ${lab.window.from.toFixed(1)}-${lab.window.to.toFixed(1)} s${lab.window.fell ? ' (ends at a fall)' : ''}, ${lab.steadyCycles} steady cycles of ${lab.cycles}`;
  return [window, head, ...lines].join('\n');
}

/** One short cell of the main figures (the bench's rows): "1.25 m/s 132/min 0.54 m, RMS 11/26/24°, CoT 0.97". */
export function labCell(lab: GaitLab): string {
  if (lab.steadyCycles === 0) return 'no cycle';
  const rms = (n: GaitCurveName) => lab.curves.find((c) => c.name === n)?.rmsFromNorm?.toFixed(0) ?? '-';
  const cot = lab.effort.costOfTransport;
  return `${lab.speed.toFixed(2)} m/s ${lab.cadence.toFixed(0)}/min ${lab.stepLength.toFixed(2)} m, RMS ${rms('hip')}/${rms('knee')}/${rms('ankle')}°, CoT ${cot === null ? '-' : cot.toFixed(2)}`;
}
