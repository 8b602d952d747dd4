/** Play mode's test and measurement hook (window.__ragdollPlay): what the e2e specs read and do. */
import { PART } from '../../core/body/model.ts';
import type { TaskConfig } from '../../core/task.ts';
import type { PlayFrame } from '../../workers/play-api.ts';
import { heading } from './pick.ts';

/** What the hook reads of play mode (play-view.ts's PlayView). */
export interface PlaySource {
  readonly isOpen: boolean;
  readonly running: boolean;
  readonly frameData: PlayFrame | null;
  readonly task: TaskConfig | null;
  readonly pose: Float32Array;
  readonly flag: { x: number; z: number };
  readonly everFallen: boolean;
  readonly pushesApplied: number;
  readonly arrowFrames: number;
  readonly resets: number;
  readonly clock: { fps: number; realTime: number } | null;
  readonly input: {
    viewForward(): { x: number; z: number };
    pickAt(x: number, y: number): { kind: 'flag' | 'part' | 'none' };
  };
  readonly scene: { screenOf(x: number, y: number, z: number): { x: number; y: number } } | null;
  moveFlag(x: number, z: number, send: boolean): void;
  pushFrom(side: 'behind' | 'left' | 'right'): void;
}

export interface PlayHook {
  readonly open: boolean;
  readonly running: boolean;
  readonly step: number;
  readonly time: number;
  readonly fallen: boolean;
  readonly everFallen: boolean;
  readonly flag: { x: number; z: number };
  readonly pelvis: { x: number; y: number; z: number };
  /** The pelvis's forward direction on the ground (unit). */
  readonly heading: { x: number; z: number };
  /** Forward on the ground as the camera sees it (what the arrow keys move the flag along; unit). */
  readonly viewForward: { x: number; z: number };
  readonly fps: number;
  readonly realTime: number;
  readonly pushesApplied: number;
  /** Resets (R, the Reset button) since the page loaded. */
  readonly resets: number;
  readonly activePushes: number;
  /** Frames drawn with a push arrow on screen since the session started. */
  readonly arrowFrames: number;
  readonly zone: number;
  setFlag(x: number, z: number): void;
  pushFrom(side: 'behind' | 'left' | 'right'): void;
  /** What a press at these client coordinates would take hold of (nothing is pressed). */
  pickAt(clientX: number, clientY: number): 'flag' | 'part' | 'none';
  /** Client coordinates of a world point on the play canvas. */
  screenOf(x: number, y: number, z: number): { x: number; y: number };
}
declare global {
  interface Window {
    __ragdollPlay?: PlayHook;
  }
}

export function installPlayHook(v: PlaySource): void {
  window.__ragdollPlay = {
    get open() {
      return v.isOpen;
    },
    get running() {
      return v.running;
    },
    get step() {
      return v.frameData?.step ?? 0;
    },
    get time() {
      return v.frameData && v.task ? v.frameData.step / v.task.stepHz : 0;
    },
    get fallen() {
      return v.frameData?.fallen ?? false;
    },
    get everFallen() {
      return v.everFallen;
    },
    get flag() {
      return { ...v.flag };
    },
    get pelvis() {
      const o = PART.pelvis * 7;
      return { x: v.pose[o], y: v.pose[o + 1], z: v.pose[o + 2] };
    },
    get heading() {
      return heading(v.pose, PART.pelvis);
    },
    get viewForward() {
      return v.input.viewForward();
    },
    get fps() {
      return v.clock?.fps ?? 0;
    },
    get realTime() {
      return v.clock?.realTime ?? 1;
    },
    get pushesApplied() {
      return v.pushesApplied;
    },
    get resets() {
      return v.resets;
    },
    get activePushes() {
      return v.frameData?.pushes.length ?? 0;
    },
    get arrowFrames() {
      return v.arrowFrames;
    },
    get zone() {
      return v.frameData?.zone ?? 0;
    },
    setFlag: (x, z) => v.moveFlag(x, z, true),
    pushFrom: (side) => v.pushFrom(side),
    pickAt: (x, y) => v.input.pickAt(x, y).kind,
    screenOf: (x, y, z) => v.scene?.screenOf(x, y, z) ?? { x: Number.NaN, y: Number.NaN },
  };
}
