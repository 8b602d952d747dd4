/** Number and date formats of the runs library and the page's panels. */
import type { GaitReport } from '../../core/fitness/gait-report.ts';

/** Four decimals: enough to compare runs at a glance (replay shows all 17 digits). */
export function formatFitness(x: number | null): string {
  return x === null || !Number.isFinite(x) ? '–' : x.toFixed(4);
}

export function formatDate(iso: string): string {
  const d = new Date(iso);
  return Number.isNaN(d.getTime())
    ? iso
    : d.toLocaleString(undefined, {
        year: 'numeric',
        month: 'short',
        day: 'numeric',
        hour: '2-digit',
        minute: '2-digit',
      });
}

/**
 * The strict gait report as label/value rows for the page's panels: how far toward the target,
 * how many alternating steps, whether the ragdoll stayed up through the judging second after
 * the episode (or when it fell), and the share of time with both feet in the air.
 */
export function gaitRows(r: GaitReport): Array<[label: string, value: string, title: string]> {
  return [
    [
      'distance',
      `${r.distance.toFixed(2)} m`,
      'advance of the pelvis along the start-to-target direction at the end of the episode',
    ],
    [
      'steps',
      String(r.steps),
      'touchdowns of alternating feet, at least 0.1 s apart, each landing ahead of the other foot, before any fall',
    ],
    [
      'upright',
      r.upright ? `yes, through ${r.seconds.toFixed(1)} s` : `fell at ${(r.fallSeconds ?? r.seconds).toFixed(2)} s`,
      'head at or above 60 % of its standing height at every moment, judged through one extra second after the episode',
    ],
    ['flight', `${(r.flight * 100).toFixed(1)} %`, 'share of the time (until a fall) with both feet off the ground'],
  ];
}
