/**
 * A controller parameter carried by one gene, as the capture family's parameter tables
 * (capture-params.ts, capture-walk-params.ts, capture-recover-params.ts, gait-style-params.ts)
 * define them: gene values -1, 0 and +1 give lo, nominal and hi exactly, linearly on each side of
 * the nominal, so the all-zero genome is the hand-set controller.
 */
export interface GeneParam<N extends string = string> {
  name: N;
  lo: number;
  nominal: number;
  hi: number;
  description: string;
}

/** One table entry (the tables list them one per line). */
export function geneParam<N extends string>(
  name: N,
  lo: number,
  nominal: number,
  hi: number,
  description: string,
): GeneParam<N> {
  return { name, lo, nominal, hi, description };
}

/** Gene value in [-1, 1] -> parameter value: 0 the nominal, -1 lo, +1 hi. */
export function geneParamValue(q: GeneParam, x: number): number {
  if (x === 0) return q.nominal;
  return x > 0 ? q.hi - (1 - x) * (q.hi - q.nominal) : q.lo + (1 + x) * (q.nominal - q.lo);
}

/** The table's parameters from genome[at .. at + params.length). */
export function decodeGeneParams<N extends string>(
  params: readonly GeneParam<N>[],
  genome: Float32Array,
  at: number,
): Record<N, number> {
  const out = {} as Record<N, number>;
  for (let i = 0; i < params.length; i++) out[params[i].name] = geneParamValue(params[i], genome[at + i]);
  return out;
}

/**
 * The genes (to float32 precision) that give these parameter values, the others 0 (their
 * nominal); `label` names the table in the errors (an unknown name, a value out of range).
 */
export function geneParamGenes<N extends string>(
  params: readonly GeneParam<N>[],
  values: Readonly<Partial<Record<N, number>>>,
  label: string,
): Float32Array {
  const g = new Float32Array(params.length);
  for (const [name, v] of Object.entries(values) as [string, number][]) {
    const i = params.findIndex((q) => q.name === name);
    if (i < 0) throw new RangeError(`unknown ${label} parameter "${name}"`);
    const q = params[i];
    if (!(v >= q.lo && v <= q.hi))
      throw new RangeError(`${label} parameter ${name} = ${v} is outside its range [${q.lo}, ${q.hi}]`);
    g[i] =
      v === q.nominal ? 0 : v > q.nominal ? (v - q.nominal) / (q.hi - q.nominal) : (v - q.nominal) / (q.nominal - q.lo);
  }
  return g;
}
