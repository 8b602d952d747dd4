/**
 * Eigen-decomposition of a symmetric matrix by cyclic Jacobi rotations (Rutishauser's variant,
 * as in Numerical Recipes' `jacobi`). Each rotation is computed with + − × ÷ and sqrt only, in a
 * fixed order, so the eigenvectors come out bit-identical in every JS engine (a LAPACK-style QR
 * iteration would be just as exact but much longer to write; for the few hundred dimensions a
 * full covariance is used at, Jacobi is fast enough).
 */

/** Sweeps before giving up; a symmetric matrix converges quadratically, typically in 6–10. */
const MAX_SWEEPS = 50;

export interface Eigen {
  /** Eigenvalues, in the order of the vectors' columns (not sorted). */
  values: Float64Array;
  /** Row-major n×n, column j is the unit eigenvector of values[j]. */
  vectors: Float64Array;
}

/** Eigenvalues and eigenvectors of the symmetric n×n row-major matrix `m` (not modified; only its upper triangle is read). */
export function symmetricEigen(m: Float64Array, n: number): Eigen {
  if (m.length !== n * n)
    throw new RangeError(`symmetricEigen: expected ${n * n} entries for ${n}×${n}, got ${m.length}`);
  const a = Float64Array.from(m);
  const v = new Float64Array(n * n);
  const d = new Float64Array(n);
  const b = new Float64Array(n);
  const z = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    v[i * n + i] = 1;
    d[i] = b[i] = a[i * n + i];
  }

  for (let sweep = 1; sweep <= MAX_SWEEPS; sweep++) {
    let off = 0;
    for (let p = 0; p < n - 1; p++) for (let q = p + 1; q < n; q++) off += Math.abs(a[p * n + q]);
    if (off === 0) break;
    // Early sweeps skip small elements; later ones rotate everything that is not negligible.
    const threshold = sweep < 4 ? (0.2 * off) / (n * n) : 0;
    for (let p = 0; p < n - 1; p++) {
      for (let q = p + 1; q < n; q++) {
        const apq = a[p * n + q];
        const g = 100 * Math.abs(apq);
        if (sweep > 4 && Math.abs(d[p]) + g === Math.abs(d[p]) && Math.abs(d[q]) + g === Math.abs(d[q])) {
          a[p * n + q] = 0;
          continue;
        }
        if (!(Math.abs(apq) > threshold)) continue;
        let h = d[q] - d[p];
        let t: number;
        if (Math.abs(h) + g === Math.abs(h)) {
          t = apq / h;
        } else {
          const theta = (0.5 * h) / apq;
          t = 1 / (Math.abs(theta) + Math.sqrt(1 + theta * theta));
          if (theta < 0) t = -t;
        }
        const c = 1 / Math.sqrt(1 + t * t);
        const s = t * c;
        const tau = s / (1 + c);
        h = t * apq;
        z[p] -= h;
        z[q] += h;
        d[p] -= h;
        d[q] += h;
        a[p * n + q] = 0;
        for (let j = 0; j < p; j++) rotate(a, j * n + p, j * n + q, s, tau);
        for (let j = p + 1; j < q; j++) rotate(a, p * n + j, j * n + q, s, tau);
        for (let j = q + 1; j < n; j++) rotate(a, p * n + j, q * n + j, s, tau);
        for (let j = 0; j < n; j++) rotate(v, j * n + p, j * n + q, s, tau);
      }
    }
    for (let p = 0; p < n; p++) {
      b[p] += z[p];
      d[p] = b[p];
      z[p] = 0;
    }
  }
  return { values: d, vectors: v };
}

/** Rotates the pair (x[i], x[j]) by the angle whose sine is s (tau = s / (1 + cos)): NR's ROTATE. */
function rotate(x: Float64Array, i: number, j: number, s: number, tau: number): void {
  const g = x[i],
    h = x[j];
  x[i] = g - s * (h + g * tau);
  x[j] = h + s * (g - h * tau);
}
