/**
 * The SVG of `npm run bench:evolve`: one panel per task, fitness over evaluations, a solid line
 * for each run's best per generation and a dashed one for its mean, one colour per strategy
 * (seeds share their strategy's colour). Hand-written SVG: no plotting dependency for one chart.
 */

export interface Series {
  task: string;
  strategy: string;
  seed: number;
  /** One point per generation: evaluations so far (x), best and mean fitness of that generation. */
  points: { evaluations: number; best: number; mean: number }[];
}

const PANEL_W = 380,
  PANEL_H = 280;
const M = { left: 48, right: 14, top: 30, bottom: 40 };
const PALETTE = ['#1f6fb4', '#d0452b', '#2a9d55', '#8e5cc2', '#c08a12'];

const esc = (s: string) => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
const num = (x: number) => String(Math.round(x * 10) / 10);

/** Round tick steps (1, 2, 5 × 10^k) giving at most `max` intervals over [0, hi]. */
function ticks(hi: number, max = 5): number[] {
  if (!(hi > 0)) return [0];
  const raw = hi / max;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((k) => k * mag).find((s) => s >= raw)!;
  const out: number[] = [];
  for (let v = 0; v <= hi + step * 1e-9; v += step) out.push(Number(v.toPrecision(12)));
  return out;
}

function label(v: number): string {
  return Math.abs(v) >= 1000 ? `${Number((v / 1000).toPrecision(3))}k` : String(Number(v.toPrecision(3)));
}

export function plotSvg(series: readonly Series[], title: string): string {
  const tasks = [...new Set(series.map((s) => s.task))];
  const strategies = [...new Set(series.map((s) => s.strategy))];
  const colour = (st: string) => PALETTE[strategies.indexOf(st) % PALETTE.length];
  const legendH = 26;
  const width = Math.max(1, tasks.length) * PANEL_W,
    height = PANEL_H + legendH + 24;
  const out: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="sans-serif" font-size="11">`,
    `<rect width="${width}" height="${height}" fill="#fff"/>`,
    `<text x="${width / 2}" y="16" text-anchor="middle" font-size="13" font-weight="bold">${esc(title)}</text>`,
  ];
  tasks.forEach((task, ti) => {
    const ox = ti * PANEL_W,
      oy = 24;
    const runs = series.filter((s) => s.task === task);
    const xMax = Math.max(1, ...runs.flatMap((r) => r.points.map((p) => p.evaluations)));
    const yData = Math.max(0, ...runs.flatMap((r) => r.points.map((p) => p.best)));
    const yMax = yData > 0 ? Math.min(1, Math.ceil(yData * 10 + 1e-9) / 10) : 1;
    const pw = PANEL_W - M.left - M.right,
      ph = PANEL_H - M.top - M.bottom;
    const X = (v: number) => ox + M.left + (v / xMax) * pw;
    const Y = (v: number) => oy + M.top + ph - (Math.min(v, yMax) / yMax) * ph;
    out.push(
      `<g>`,
      `<text x="${ox + M.left + pw / 2}" y="${oy + M.top - 10}" text-anchor="middle" font-size="12" font-weight="bold">${esc(task)}</text>`,
    );
    for (const t of ticks(yMax)) {
      out.push(
        `<line x1="${num(X(0))}" y1="${num(Y(t))}" x2="${num(X(xMax))}" y2="${num(Y(t))}" stroke="#e4e4e4"/>`,
        `<text x="${num(X(0) - 5)}" y="${num(Y(t) + 4)}" text-anchor="end">${label(t)}</text>`,
      );
    }
    for (const t of ticks(xMax)) {
      out.push(
        `<line x1="${num(X(t))}" y1="${num(Y(0))}" x2="${num(X(t))}" y2="${num(Y(0) + 4)}" stroke="#444"/>`,
        `<text x="${num(X(t))}" y="${num(Y(0) + 16)}" text-anchor="middle">${label(t)}</text>`,
      );
    }
    out.push(
      `<polyline points="${num(X(0))},${num(Y(yMax))} ${num(X(0))},${num(Y(0))} ${num(X(xMax))},${num(Y(0))}" fill="none" stroke="#444"/>`,
      `<text x="${ox + M.left + pw / 2}" y="${oy + PANEL_H - 8}" text-anchor="middle">evaluations</text>`,
      `<text transform="translate(${ox + 12},${oy + M.top + ph / 2}) rotate(-90)" text-anchor="middle">fitness</text>`,
    );
    for (const r of runs) {
      const line = (key: 'best' | 'mean', dash: string) =>
        `<polyline points="${r.points.map((p) => `${num(X(p.evaluations))},${num(Y(p[key]))}`).join(' ')}" fill="none" stroke="${colour(r.strategy)}" stroke-width="1.5" stroke-opacity="0.85"${dash}><title>${esc(`${task}, ${r.strategy}, seed ${r.seed}: ${key}`)}</title></polyline>`;
      out.push(line('best', ''), line('mean', ' stroke-dasharray="4 3"'));
    }
    out.push(`</g>`);
  });
  let lx = 12;
  const ly = PANEL_H + 24 + 14;
  for (const st of strategies) {
    out.push(
      `<line x1="${lx}" y1="${ly}" x2="${lx + 24}" y2="${ly}" stroke="${colour(st)}" stroke-width="2"/>`,
      `<text x="${lx + 30}" y="${ly + 4}">${esc(st)} best</text>`,
    );
    lx += 110;
    out.push(
      `<line x1="${lx}" y1="${ly}" x2="${lx + 24}" y2="${ly}" stroke="${colour(st)}" stroke-width="2" stroke-dasharray="4 3"/>`,
      `<text x="${lx + 30}" y="${ly + 4}">${esc(st)} mean</text>`,
    );
    lx += 120;
  }
  out.push(
    `<text x="${lx}" y="${ly + 4}" fill="#555">one line per seed; best and mean fitness of each generation</text>`,
    '</svg>',
  );
  return out.join('\n') + '\n';
}
