/**
 * How the page draws, the same for all its 3D views (the live scene, the replay, play mode):
 * `?quality=high|low` overrides the automatic choice (low on a software rasteriser, where every
 * pixel costs CPU the simulations need), `?fps=N` caps the frame rate. Nothing is cached: the
 * page decides once (mountPage) and the views drawing on the page's renderer read it from that
 * renderer's own context, so no second context is created to find out.
 */
import { isSoftwareContext, softwareRenderer, type Quality } from './scene.ts';

export interface RenderQuality {
  quality: Quality;
  software: boolean;
  /** Frame cap from ?fps= (null: none given). */
  fpsParam: number | null;
}

/** From the address's parameters and a context already made (none: a probe context, let go at once). */
export function renderQuality(
  gl?: WebGLRenderingContext | WebGL2RenderingContext | null,
  search: string = location.search,
): RenderQuality {
  const params = new URLSearchParams(search);
  const software = gl ? isSoftwareContext(gl) : softwareRenderer();
  const q = params.get('quality');
  const fps = Number(params.get('fps'));
  return {
    quality: q === 'low' || q === 'high' ? q : software ? 'low' : 'high',
    software,
    fpsParam: fps > 0 ? fps : null,
  };
}
