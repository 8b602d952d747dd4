/**
 * The page's one WebGL canvas (the live view's, sharedGl in scene.ts) lent to a view over the
 * page, the replay's or play mode's: moved into the view in place of the view's own slot (a moved
 * canvas keeps its WebGL context, so no second context and no shader compiled twice), and back
 * where it came from when given back. Lent again while lent (play mode over the replay), it comes
 * back to the view that held it.
 */
export interface LentCanvas {
  take(): void;
  giveBack(): void;
}

/**
 * `slot`: the element the canvas stands in for (hidden while it does). `as`: the classes the canvas
 * takes while lent and a test id it carries meanwhile (its own comes back with it).
 */
export function lendCanvas(
  canvas: HTMLCanvasElement,
  slot: HTMLElement,
  as: { className: string; testid?: string },
): LentCanvas {
  const home = canvas.ownerDocument.createComment('3D view lent');
  let ownTestid: string | undefined;
  /** The classes the canvas did not have already: those go when it is given back. */
  let added: string[] = [];
  return {
    take() {
      if (canvas.parentNode === slot.parentNode && slot.hidden) return;
      canvas.replaceWith(home);
      slot.before(canvas);
      slot.hidden = true;
      added = as.className.split(/\s+/).filter((c) => c && !canvas.classList.contains(c));
      canvas.classList.add(...added);
      if (as.testid !== undefined) {
        ownTestid = canvas.dataset.testid;
        canvas.dataset.testid = as.testid;
      }
    },
    giveBack() {
      if (!home.parentNode) return;
      canvas.classList.remove(...added);
      if (as.testid !== undefined) {
        if (ownTestid === undefined) delete canvas.dataset.testid;
        else canvas.dataset.testid = ownTestid;
      }
      home.replaceWith(canvas);
    },
  };
}
