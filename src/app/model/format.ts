/** Number and date formats of the runs library. */

/** Four decimals: enough to compare runs at a glance (replay shows all 17 digits). */
export function formatFitness(x: number | null): string {
  return x === null || !Number.isFinite(x) ? '–' : x.toFixed(4);
}

export function formatDate(iso: string): string {
  const d = new Date(iso);
  return Number.isNaN(d.getTime()) ? iso : d.toLocaleString(undefined, { year: 'numeric', month: 'short', day: 'numeric', hour: '2-digit', minute: '2-digit' });
}
