/**
 * The stage: renderer, camera, ground with a 1 m grid, start and target zone markers, and the
 * lights. Built once; `setZones` moves the markers when the task changes. The sun's shadow
 * camera follows the point the camera looks at, so shadows stay sharp around the ragdolls
 * without a huge shadow map.
 */
import * as THREE from 'three';
import type { TaskConfig } from '../core/task.ts';

export interface Stage {
  renderer: THREE.WebGLRenderer;
  scene: THREE.Scene;
  camera: THREE.PerspectiveCamera;
  /** Places the start and target zone markers for a task. */
  setZones(task: TaskConfig): void;
  /** Keeps the sun (and its shadow frustum) over the point of interest. */
  aimSun(at: THREE.Vector3): void;
  /** Applies a size change of the canvas, if there was one (cheap: call it before every render). */
  resize(): void;
  render(): void;
}

const BACKGROUND = 0x141922;
/** Ground plane edge (m); its grid texture repeats once per metre. */
const GROUND_SIZE = 400;

function gridTexture(renderer: THREE.WebGLRenderer): THREE.CanvasTexture {
  const n = 128,
    c = document.createElement('canvas');
  c.width = c.height = n;
  const g = c.getContext('2d')!;
  g.fillStyle = '#232a35';
  g.fillRect(0, 0, n, n);
  g.fillStyle = '#414d62';
  // A line on two edges of the tile: one line per metre once repeated.
  g.fillRect(0, 0, n, 2);
  g.fillRect(0, 0, 2, n);
  const t = new THREE.CanvasTexture(c);
  t.colorSpace = THREE.SRGBColorSpace;
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  // An even number of tiles across a plane centred on the origin: lines fall on whole metres.
  t.repeat.set(GROUND_SIZE, GROUND_SIZE);
  t.anisotropy = Math.min(8, renderer.capabilities.getMaxAnisotropy());
  return t;
}
const SHADOW_HALF = 5;

/**
 * 'high': antialiasing, 2048 shadow map, up to 2x pixel ratio. 'low' (chosen automatically for
 * software renderers such as SwiftShader or llvmpipe, where every pixel costs CPU the
 * simulations need): no MSAA, a 1024 shadow map, and 0.75 of the CSS resolution (fill rate is
 * what a software rasteriser runs out of; the browser scales the canvas up).
 */
export type Quality = 'high' | 'low';

/** Whether WebGL runs on the CPU (a software rasteriser): then the view must be frugal. */
export function softwareRenderer(): boolean {
  try {
    const gl = document.createElement('canvas').getContext('webgl2');
    if (!gl) return true;
    const software = isSoftwareContext(gl);
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return software;
  } catch {
    return true;
  }
}

/** Whether a WebGL context draws on the CPU (its renderer's name says so). */
export function isSoftwareContext(gl: WebGLRenderingContext | WebGL2RenderingContext): boolean {
  const ext = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  return /swiftshader|llvmpipe|softpipe|software|basic render/i.test(name);
}

/**
 * The page's first WebGL renderer (the live view's), lent to the replay: one context for the page,
 * so opening a replay compiles no shader the live view has compiled already and creates no second
 * context (on a software rasteriser that costs seconds). Its canvas moves into the replay while
 * the replay is open; the live view does not draw then.
 */
export const sharedGl: { renderer: THREE.WebGLRenderer | null } = { renderer: null };

/** A stage on `canvas` with its own renderer, or on an existing renderer (and its canvas). */
export function createStage(target: HTMLCanvasElement | THREE.WebGLRenderer, quality: Quality = 'high'): Stage {
  const high = quality === 'high';
  let renderer: THREE.WebGLRenderer;
  if (target instanceof THREE.WebGLRenderer) renderer = target;
  else {
    renderer = new THREE.WebGLRenderer({ canvas: target, antialias: high, powerPreference: 'high-performance' });
    renderer.setPixelRatio(high ? Math.min(window.devicePixelRatio || 1, 2) : 0.75);
    renderer.shadowMap.enabled = true;
    // PCF with a filter radius: soft edges; PCFSoftShadowMap is gone from three r18x.
    renderer.shadowMap.type = THREE.PCFShadowMap;
    renderer.toneMapping = THREE.ACESFilmicToneMapping;
  }
  const canvas = renderer.domElement;

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  scene.fog = new THREE.Fog(BACKGROUND, 30, 90);

  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 300);
  camera.position.set(-1.8, 2.2, 4.6);

  scene.add(new THREE.HemisphereLight(0xcfe0ff, 0x2b2418, 1.1));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.castShadow = true;
  sun.shadow.mapSize.set(high ? 2048 : 1024, high ? 2048 : 1024);
  sun.shadow.radius = 4;
  sun.shadow.bias = -0.0005;
  sun.shadow.normalBias = 0.02;
  const sc = sun.shadow.camera;
  sc.left = -SHADOW_HALF;
  sc.right = SHADOW_HALF;
  sc.top = SHADOW_HALF;
  sc.bottom = -SHADOW_HALF;
  sc.near = 0.5;
  sc.far = 30;
  scene.add(sun, sun.target);

  // The ground carries a 1 m grid as a repeating texture rather than a GridHelper: long lines
  // that reach behind the camera are dropped by some rasterisers (SwiftShader), a texture is
  // one draw call, and mipmapping fades it smoothly into the distance.
  const ground = new THREE.Mesh(
    new THREE.PlaneGeometry(GROUND_SIZE, GROUND_SIZE),
    new THREE.MeshStandardMaterial({ map: gridTexture(renderer), roughness: 0.95, metalness: 0 }),
  );
  ground.rotation.x = -Math.PI / 2;
  ground.receiveShadow = true;
  scene.add(ground);

  // Zone markers: flat discs slightly above the grid (no z-fighting), and a pole on the target.
  const zoneGeo = new THREE.CircleGeometry(1, 48);
  const ringGeo = new THREE.RingGeometry(0.96, 1, 64);
  const startDisc = new THREE.Mesh(
    zoneGeo,
    new THREE.MeshBasicMaterial({ color: 0x4f8cff, transparent: true, opacity: 0.25, depthWrite: false }),
  );
  const startRing = new THREE.Mesh(ringGeo, new THREE.MeshBasicMaterial({ color: 0x7fb0ff }));
  const targetDisc = new THREE.Mesh(
    zoneGeo,
    new THREE.MeshBasicMaterial({ color: 0xff9f43, transparent: true, opacity: 0.3, depthWrite: false }),
  );
  const targetRing = new THREE.Mesh(ringGeo, new THREE.MeshBasicMaterial({ color: 0xffc078 }));
  for (const m of [startDisc, startRing, targetDisc, targetRing]) {
    m.rotation.x = -Math.PI / 2;
    m.renderOrder = 1;
    scene.add(m);
  }
  const pole = new THREE.Mesh(
    new THREE.CylinderGeometry(0.02, 0.02, 2, 8),
    new THREE.MeshStandardMaterial({ color: 0xffc078, emissive: 0x553300 }),
  );
  pole.castShadow = true;
  const flag = new THREE.Mesh(
    new THREE.PlaneGeometry(0.4, 0.25),
    new THREE.MeshStandardMaterial({ color: 0xff9f43, side: THREE.DoubleSide, emissive: 0x442200 }),
  );
  scene.add(pole, flag);
  // A faint line from start to target shows the direction of the task.
  const pathGeo = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3(1, 0, 0)]);
  const path = new THREE.Line(
    pathGeo,
    new THREE.LineDashedMaterial({ color: 0x9aa7bd, dashSize: 0.2, gapSize: 0.15, transparent: true, opacity: 0.6 }),
  );
  scene.add(path);

  function setZones(task: TaskConfig): void {
    const sx = task.start.x,
      sz = task.start.z,
      tx = task.target.x,
      tz = task.target.z,
      r = task.target.radius;
    startDisc.position.set(sx, 0.004, sz);
    startDisc.scale.setScalar(0.5);
    startRing.position.set(sx, 0.005, sz);
    startRing.scale.setScalar(0.5);
    targetDisc.position.set(tx, 0.004, tz);
    targetDisc.scale.setScalar(r);
    targetRing.position.set(tx, 0.005, tz);
    targetRing.scale.setScalar(r);
    pole.position.set(tx, 1, tz);
    flag.position.set(tx + 0.2, 1.85, tz);
    const pos = pathGeo.attributes.position as THREE.BufferAttribute;
    pos.setXYZ(0, sx, 0.006, sz);
    pos.setXYZ(1, tx, 0.006, tz);
    pos.needsUpdate = true;
    pathGeo.computeBoundingSphere();
    path.computeLineDistances();
  }

  function aimSun(at: THREE.Vector3): void {
    sun.position.set(at.x + 4, at.y + 9, at.z + 3);
    sun.target.position.copy(at);
  }

  // The canvas's CSS size, as a ResizeObserver reports it: reading clientWidth every frame would
  // force a style and layout pass per frame. null: no change since the last resize().
  let pending: { w: number; h: number } | null = { w: canvas.clientWidth, h: canvas.clientHeight };
  if (typeof ResizeObserver !== 'undefined') {
    new ResizeObserver((entries) => {
      const r = entries[entries.length - 1].contentRect;
      pending = { w: r.width, h: r.height };
    }).observe(canvas);
  }
  function resize(): void {
    if (typeof ResizeObserver === 'undefined') pending = { w: canvas.clientWidth, h: canvas.clientHeight };
    if (!pending) return;
    const w = Math.max(1, Math.round(pending.w)),
      h = Math.max(1, Math.round(pending.h));
    pending = null;
    const c = renderer.domElement;
    if (c.width !== Math.floor(w * renderer.getPixelRatio()) || c.height !== Math.floor(h * renderer.getPixelRatio()))
      renderer.setSize(w, h, false);
    // Always this stage's own camera: a renderer shared with another stage may have the size already.
    if (camera.aspect !== w / h) {
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
  }

  return { renderer, scene, camera, setZones, aimSun, resize, render: () => renderer.render(scene, camera) };
}
