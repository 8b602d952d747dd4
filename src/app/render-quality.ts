/**
 * How the page draws, decided once for all its 3D views (the live scene and the replay):
 * `?quality=high|low` overrides the automatic choice (low on a software rasteriser, where every
 * pixel costs CPU the simulations need), `?fps=N` caps the frame rate.
 */
import { softwareRenderer, type Quality } from './scene.ts';

export interface RenderQuality {
  quality: Quality;
  software: boolean;
  /** Frame cap from ?fps= (null: none given). */
  fpsParam: number | null;
}

let decided: RenderQuality | null = null;

export function renderQuality(): RenderQuality {
  if (decided) return decided;
  const params = new URLSearchParams(location.search);
  const software = softwareRenderer();
  const q = params.get('quality');
  const fps = Number(params.get('fps'));
  decided = {
    quality: q === 'low' || q === 'high' ? q : software ? 'low' : 'high',
    software,
    fpsParam: fps > 0 ? fps : null,
  };
  return decided;
}
