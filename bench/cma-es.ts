/**
 * `npm run bench cma-es`: how many generations CMA-ES (core/search/cma-es/cma-es.ts) needs on
 * the classic test problems, full and diagonal covariance, 10 to 50 dimensions. The counts are
 * deterministic (fixed seeds, exact arithmetic), so they change only when the algorithm does;
 * the milliseconds are this machine's. A table, not a test: the unit suite only checks that
 * each covariance kind converges (tests/cma-es.test.ts).
 */
import { loadavg } from 'node:os';
import type { CovarianceKind } from '../src/core/search/cma-es/cma-es.ts';
import { ellipsoid, minimise, rosenbrock, sphere, type Objective } from '../tests/fixtures/cma-problems.ts';

interface Problem {
  name: string;
  f: Objective;
  dim: number;
  covariance: CovarianceKind;
  /** Most generations allowed. */
  budget: number;
  target: number;
}

export const CMA_PROBLEMS: readonly Problem[] = [
  ...(['full', 'diagonal'] as const).flatMap((covariance) =>
    (
      [
        [10, 250],
        [30, 450],
        [50, 650],
      ] as const
    ).map(([dim, budget]) => ({ name: 'sphere', f: sphere, dim, covariance, budget, target: 1e-10 })),
  ),
  { name: 'rosenbrock', f: rosenbrock, dim: 10, covariance: 'full', budget: 1200, target: 1e-10 },
  { name: 'rosenbrock', f: rosenbrock, dim: 30, covariance: 'diagonal', budget: 8000, target: 1e-6 },
  { name: 'ellipsoid (condition 1e6)', f: ellipsoid, dim: 30, covariance: 'diagonal', budget: 800, target: 1e-10 },
];

export function benchCmaEs(): void {
  console.log(`\nCMA-ES on test problems (mean 0, σ0 0.5, λ = 4 + ⌊3 ln n⌋; load average ${loadavg()[0].toFixed(1)})`);
  console.log('| problem | n | covariance | target | generations (budget) | reached | best f | final σ | ms |');
  console.log('|---|---:|---|---:|---:|---|---:|---:|---:|');
  for (const p of CMA_PROBLEMS) {
    const t0 = performance.now();
    const r = minimise(p.f, p.dim, p.covariance, p.budget, p.target);
    const ms = performance.now() - t0;
    const reached = r.best < p.target ? 'yes' : 'NO';
    console.log(
      `| ${p.name} | ${p.dim} | ${p.covariance} | ${p.target.toExponential(0)} | ${r.generations} (${p.budget}) | ${reached} | ${r.best.toExponential(2)} | ${r.sigma.toExponential(2)} | ${ms.toFixed(0)} |`,
    );
  }
}
