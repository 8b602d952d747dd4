/**
 * The peer for the physics figures: MuJoCo's humanoid (dm_control's model), native rollouts.
 * `mujocoSetup` runs the shared `../shared/bench/mujoco_humanoid.sh` once (it makes its venv under
 * /tmp and fetches the model on first use, a minute or two; its line is wall time), and
 * `mujocoCpuRound` times the same rollouts in CPU time (bench/mujoco_cpu.py, a median of 7) in a
 * fresh Python process: bench/physics.ts calls it once per round, between the engines' episodes,
 * so MuJoCo sees the same load as they do and the ratios are read round by round.
 */
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';

const SCRIPT = new URL('../../shared/bench/mujoco_humanoid.sh', import.meta.url).pathname;
const CPU_SCRIPT = new URL('./mujoco_cpu.py', import.meta.url).pathname;
const PYTHON = '/tmp/mjenv/bin/python';
const MODEL_DIR = '/tmp/mjmodel';

export interface MujocoSetup {
  wallMsPerSimSecond: number;
  line: string;
}

/** Runs the shared script: its venv, its model, its wall-time line; or why MuJoCo is not available. */
export function mujocoSetup(): MujocoSetup | { error: string } {
  if (!existsSync(SCRIPT)) return { error: `${SCRIPT} not found` };
  const r = spawnSync('bash', [SCRIPT], { encoding: 'utf8', timeout: 900_000 });
  const m = /mujoco humanoid: (\d+(?:\.\d+)?) ms per 10 s episode.*/.exec(r.stdout ?? '');
  if (!m)
    return {
      error: `Python/mujoco not available (${r.error?.message ?? `exit ${r.status}`}): ${(r.stderr || r.stdout || '').trim().split('\n').slice(-2).join(' ')}`,
    };
  return { wallMsPerSimSecond: Number(m[1]) / 10, line: m[0] };
}

/** CPU ms per simulated second of MuJoCo's rollouts in one Python process (after mujocoSetup), with its line. */
export function mujocoCpuRound(): { cpuMsPerSimSecond: number; line: string } | { error: string } {
  const cpu = spawnSync(PYTHON, [CPU_SCRIPT], { cwd: MODEL_DIR, encoding: 'utf8', timeout: 900_000 });
  const c = /mujoco humanoid: (\d+(?:\.\d+)?) ms CPU per 10 s episode.*/.exec(cpu.stdout ?? '');
  if (!c)
    return { error: `CPU timing failed: ${(cpu.stderr || cpu.error?.message || '').trim().split('\n').slice(-1)[0]}` };
  return { cpuMsPerSimSecond: Number(c[1]) / 10, line: c[0] };
}
