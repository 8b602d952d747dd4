/**
 * A WebGL context can be lost at any time (a GPU reset, a driver update, the browser reclaiming
 * contexts under memory pressure or after too many of them). three's renderer already asks for it
 * back (it cancels the loss event, which is what allows a restore) and rebuilds its GL state, its
 * programs, buffers and textures from the scene on the first render after the restore; until then
 * it draws nothing. What the page adds: it says so while the view is gone (the evolution, which
 * runs in workers, is not affected), and it draws again once the context is back, also when
 * nothing on the stage moved.
 */
export interface ContextLossHandlers {
  lost(): void;
  restored(): void;
}

/** Calls `lost` and `restored` as `canvas`'s context goes and comes back; returns a function that stops listening. */
export function watchContextLoss(canvas: HTMLCanvasElement, on: ContextLossHandlers): () => void {
  const lost = (e: Event) => {
    // three cancels it too; cancelling here as well keeps the restore possible whoever listens first.
    e.preventDefault();
    on.lost();
  };
  const restored = () => on.restored();
  canvas.addEventListener('webglcontextlost', lost);
  canvas.addEventListener('webglcontextrestored', restored);
  return () => {
    canvas.removeEventListener('webglcontextlost', lost);
    canvas.removeEventListener('webglcontextrestored', restored);
  };
}
