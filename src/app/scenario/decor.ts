/**
 * What a recorded episode's task puts on the stage beyond the ragdoll: its ground (slope or
 * bumps), its pushes as arrows at the part while they act, and for a course its flags, the one
 * being headed for, and the path walked so far. Frame by frame from the recording alone (the
 * pushes and flags are the task's, resolved as the simulator resolves them).
 */
import * as THREE from 'three';
import { PART } from '../../core/body/model.ts';
import { FRAME_FLOATS, POSE_STRIDE } from '../../core/body/pose.ts';
import { pushSteps, resolvePushes, type PushSteps } from '../../core/scenario/pushes.ts';
import { scenarioTasks } from '../../core/scenario/scenarios.ts';
import type { TaskConfig } from '../../core/task.ts';
import { CourseMarks } from './course-marks.ts';
import { GroundMesh } from './ground-mesh.ts';
import { PushArrows } from './push-arrows.ts';

/** Frames between points of the path walked. */
const PATH_EVERY = 6;

export class ScenarioDecor {
  private readonly ground: GroundMesh;
  private readonly arrows: PushArrows;
  private readonly course: CourseMarks;
  private pushes: PushSteps[] = [];
  private path = new Float32Array(0);
  /** Per frame: the zone the walker heads for (a course), or null. */
  private zones: Uint8Array | null = null;
  private readonly active: PushSteps[] = [];
  private shownPath = -1;
  private shownZone = -1;

  constructor(scene: THREE.Scene) {
    this.ground = new GroundMesh(scene);
    this.arrows = new PushArrows(scene);
    this.course = new CourseMarks(scene);
  }

  private task: TaskConfig | null = null;
  private tracked: Float32Array | null = null;

  /** A new task (and its recording, if at hand): `task` may have scenarios (then the recording is its first one's). */
  load(task: TaskConfig, poses: Float32Array | null = null): void {
    const t = (this.task = task.scenarios ? scenarioTasks(task)[0] : task);
    this.ground.set(t);
    this.course.set(t);
    this.pushes = pushSteps(resolvePushes(t.pushes), t.stepHz);
    this.tracked = null;
    this.path = new Float32Array(0);
    this.zones = null;
    this.shownPath = this.shownZone = -1;
    this.course.clearPath();
    if (poses) this.track(poses);
  }

  /** The recording whose path and flags are drawn (recomputed only when it is another one). */
  track(poses: Float32Array): void {
    const t = this.task;
    if (!t || poses === this.tracked) return;
    this.tracked = poses;
    const frames = Math.floor(poses.length / FRAME_FLOATS),
      o = PART.pelvis * POSE_STRIDE;
    const n = t.waypoints ? Math.floor((frames - 1) / PATH_EVERY) + 1 : 0;
    this.path = new Float32Array(n * 3);
    for (let k = 0; k < n; k++) {
      const f = k * PATH_EVERY * FRAME_FLOATS + o;
      this.path[k * 3] = poses[f];
      this.path[k * 3 + 1] = 0.02;
      this.path[k * 3 + 2] = poses[f + 2];
    }
    // The zone headed for, as the controller moves on: once the pelvis is inside a waypoint.
    this.zones = null;
    if (t.waypoints) {
      const zones = (this.zones = new Uint8Array(frames));
      const wp = t.waypoints;
      let z = 0;
      for (let k = 0; k < frames; k++) {
        const f = k * FRAME_FLOATS + o;
        if (z < wp.length && Math.hypot(poses[f] - wp[z].x, poses[f + 2] - wp[z].z) < wp[z].radius) z++;
        zones[k] = z;
      }
    }
    this.shownPath = this.shownZone = -1;
    this.course.clearPath();
  }

  /** Draws what acts at recorded frame `k` (the pose after step k). */
  frame(k: number, poses: Float32Array): void {
    this.track(poses);
    const a = this.active;
    a.length = 0;
    // A frame past the recording (a playback clock ahead of a late recording) shows no push.
    if ((k + 1) * FRAME_FLOATS <= poses.length) for (const p of this.pushes) if (p.from <= k && k < p.to) a.push(p);
    this.arrows.show(a, poses, k * FRAME_FLOATS);
    if (this.path.length > 0) {
      const n = Math.min(this.path.length / 3, Math.floor(k / PATH_EVERY) + 1);
      if (n !== this.shownPath) {
        this.course.setPath(this.path, n);
        this.shownPath = n;
      }
    }
    if (this.zones) {
      const z = this.zones[Math.min(k, this.zones.length - 1)];
      if (z !== this.shownZone) {
        this.course.highlight(z);
        this.shownZone = z;
      }
    }
  }

  clear(): void {
    this.arrows.hide();
    this.course.clearPath();
    this.shownPath = -1;
  }

  /** The task's pushes in physics steps (for lists). */
  get pushList(): readonly PushSteps[] {
    return this.pushes;
  }
}
