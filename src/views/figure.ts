/**
 * The stick figure (three.js): bones as shaded cylinders from the clip's joint positions,
 * left limbs amber and right limbs violet, a floor grid, an orbit camera that follows the
 * root. Optional: a ghost pose (frame j of a hovered plot cell, turned and moved onto the
 * figure's root and heading unless asked for where it really was), the mirror ghost (W Ψ at the
 * same time, drawn by reflecting the pose in the body's sagittal plane and swapping left and
 * right) and the root's trail on the floor.
 *
 * The container carries `data-frame` (the pose shown) and `data-ghost-frame`; the joint
 * positions as drawn are read back through the `figure` probe (./inspect.ts).
 */
import {
  AmbientLight, BufferGeometry, Color, CylinderGeometry, DirectionalLight, Float32BufferAttribute, Fog,
  HemisphereLight, InstancedMesh, Line, LineBasicMaterial, LineSegments, Matrix4, Mesh, MeshBasicMaterial, MeshLambertMaterial,
  PerspectiveCamera, Quaternion, RingGeometry, Scene, SphereGeometry, Vector2, Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { PageClip } from '../app/clipData';
import { overviewTrail, trailWindow } from '../mocap/rootTrail';
import { CLICK_SLOP_PX, floorPointAt } from './floorPick';
import { registerProbe } from './inspect';

export interface FigureOptions {
  mirror: boolean;
  trail: boolean;
  follow: boolean;
  /**
   * Draw the ghost where the body really was at frame j. Off (the default), the ghost stands on
   * the figure's root facing its heading: the comparison Ψ makes, which removes both.
   */
  ghostActual: boolean;
}

export interface StickFigure {
  readonly element: HTMLElement;
  setClip(clip: PageClip | null): void;
  setFrame(frame: number): void;
  /** A second pose drawn as a ghost, or null. */
  setGhost(frame: number | null): void;
  setOptions(o: Partial<FigureOptions>): void;
  /** A target marked on the floor (x, z; metres), or null; the container carries it as `data-marker`. */
  setMarker(point: readonly [number, number] | null): void;
  /** Called with the floor point (x, z; metres) under a click (a press that did not orbit), or null: none. */
  onFloorPick(handler: ((x: number, z: number) => void) | null): void;
  /** Frames rendered so far (for measuring playback). */
  readonly renders: number;
  destroy(): void;
}

export const SIDE_COLOURS = { left: '#ffb347', right: '#9d8cff', axial: '#e6e9ef' } as const;

const BONE_RADIUS = 0.022;
/** Side of the floor grid (m); the fog fades it out before its edge. */
const FLOOR_SIZE = 24;
/** The trail's overview points, and the stretch (s either side of the frame) drawn in full. */
const TRAIL_OVERVIEW_POINTS = 1000;
const TRAIL_DETAIL_SECONDS = 4;
/** Joints outside the 15-joint model that the figure leaves out (with everything under them). */
const OUTSIDE_MODEL = /eye|thumb|index|mid\d|ring|pinky|finger/i;
const JOINT_RADIUS = 0.03;

interface Skeleton3D {
  bones: InstancedMesh;
  joints: InstancedMesh;
  head: Mesh;
}

/**
 * A floor grid of short segments (half-metre cells, a brighter line every metre). One long line
 * per row, as GridHelper draws, vanishes in some renderers (SwiftShader) once an end lies
 * behind the camera; short segments only lose the piece that does.
 */
function floorGrid(size: number, cx: number, cz: number): LineSegments {
  const cell = 0.5;
  const n = Math.round(size / cell);
  const half = (n * cell) / 2;
  const pos: number[] = [];
  const col: number[] = [];
  const major = new Color('#434957');
  const minor = new Color('#2a2e37');
  for (let a = 0; a <= n; a++) {
    const c = a % 2 === 0 ? major : minor;
    const u = -half + a * cell;
    for (let b = 0; b < n; b++) {
      const v0 = -half + b * cell;
      const v1 = v0 + cell;
      pos.push(cx + u, 0, cz + v0, cx + u, 0, cz + v1, cx + v0, 0, cz + u, cx + v1, 0, cz + u);
      for (let k = 0; k < 4; k++) col.push(c.r, c.g, c.b);
    }
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new Float32BufferAttribute(pos, 3));
  g.setAttribute('color', new Float32BufferAttribute(col, 3));
  return new LineSegments(g, new LineBasicMaterial({ vertexColors: true }));
}

/**
 * Antialiased where a GPU draws; a software rasteriser (SwiftShader, llvmpipe: headless or
 * blocklisted GPUs) spends most of a frame on multisampling, so there playback keeps 60 fps
 * without it.
 */
function createRenderer(): WebGLRenderer {
  const r = new WebGLRenderer({ antialias: true });
  const gl = r.getContext();
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  if (!/swiftshader|llvmpipe|softpipe|software/i.test(name)) return r;
  r.dispose();
  r.forceContextLoss();
  return new WebGLRenderer({ antialias: false });
}

export function mountFigure(container: HTMLElement): StickFigure {
  const root = document.createElement('div');
  root.className = 'figure';
  root.setAttribute('data-testid', 'figure');
  root.setAttribute('role', 'img');
  root.setAttribute('aria-label', 'Stick figure');
  container.appendChild(root);

  let renderer: WebGLRenderer | null = null;
  try {
    renderer = createRenderer();
  } catch (err) {
    root.innerHTML = `<p class="figure-fallback">The 3D view needs WebGL, which this browser did not give (${(err as Error).message}). Everything else works.</p>`;
  }
  const scene = new Scene();
  scene.background = new Color('#15171c');
  // The floor fades out instead of ending at a hard edge.
  scene.fog = new Fog('#15171c', 9, 30);
  const camera = new PerspectiveCamera(38, 1.5, 0.05, 200);
  camera.position.set(2.6, 1.7, 3.6);
  scene.add(new HemisphereLight('#dfe6ff', '#30343d', 1.6));
  scene.add(new AmbientLight('#ffffff', 0.35));
  const sun = new DirectionalLight('#ffffff', 1.6);
  sun.position.set(3, 6, 4);
  scene.add(sun);
  let grid = floorGrid(FLOOR_SIZE, 0, 0);
  scene.add(grid);

  const controls = renderer ? new OrbitControls(camera, renderer.domElement) : null;
  if (renderer) {
    renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    root.appendChild(renderer.domElement);
    renderer.domElement.setAttribute('aria-label', 'Stick figure: drag to orbit, wheel to zoom, click the floor to send the figure there (Drive)');
    renderer.domElement.tabIndex = -1;
  }
  controls?.target.set(0, 0.9, 0);
  if (controls) {
    controls.enableDamping = false;
    controls.addEventListener('change', () => requestRender());
  }

  const boneGeom = new CylinderGeometry(1, 1, 1, 10, 1);
  const jointGeom = new SphereGeometry(1, 12, 8);
  const solid = new MeshLambertMaterial({ color: '#ffffff' });
  const ghostMat = new MeshLambertMaterial({ color: '#ffffff', transparent: true, opacity: 0.3, depthWrite: false });
  const mirrorMat = new MeshBasicMaterial({ color: '#7ee0c3', transparent: true, opacity: 0.28, depthWrite: false });

  let clip: PageClip | null = null;
  let frame = 0;
  let ghostFrame: number | null = null;
  const opts: FigureOptions = { mirror: false, trail: true, follow: true, ghostActual: false };
  let main: Skeleton3D | null = null;
  let ghost: Skeleton3D | null = null;
  let mirror: Skeleton3D | null = null;
  let trail: Line | null = null;
  let trailDetail: Line | null = null;
  let gridCentre: [number, number] = [0, 0];
  let boneList: Array<[number, number]> = [];
  let headBone = -1;
  let hiddenJoint: boolean[] = [];
  /** Highest joint height over the clip (m), for framing. */
  let clipTop = 1.8;
  const topProbe = new Vector3();
  let lastRoot: Vector3 | null = null;
  let queued = false;
  let renders = 0;
  const mirrorBuf = { p: new Float32Array(0) };
  const ghostBuf = { p: new Float32Array(0) };
  const sizeBuf = new Vector2();

  function makeSkeleton(material: MeshLambertMaterial | MeshBasicMaterial, coloured: boolean): Skeleton3D {
    const c = clip!;
    const bones = new InstancedMesh(boneGeom, material, Math.max(1, boneList.length));
    const joints = new InstancedMesh(jointGeom, material, c.clip.joints.length);
    const col = new Color();
    boneList.forEach(([, child], k) => {
      const side = c.clip.joints[child]!.side;
      col.set(coloured ? SIDE_COLOURS[side] : '#cfd6e4');
      bones.setColorAt(k, col);
    });
    c.clip.joints.forEach((j, k) => {
      col.set(coloured ? SIDE_COLOURS[j.side] : '#cfd6e4');
      joints.setColorAt(k, col);
    });
    const head = new Mesh(jointGeom, material);
    head.visible = headBone >= 0;
    scene.add(bones, joints, head);
    return { bones, joints, head };
  }

  function dropSkeleton(s: Skeleton3D | null): void {
    if (!s) return;
    scene.remove(s.bones, s.joints, s.head);
    s.bones.dispose();
    s.joints.dispose();
  }

  const m = new Matrix4();
  const q = new Quaternion();
  const up = new Vector3(0, 1, 0);
  const a = new Vector3();
  const b = new Vector3();
  const d = new Vector3();
  const scl = new Vector3();
  const zero = new Vector3(0, 0, 0);

  /** Poses a skeleton from positions p (joints × 3) starting at offset o. */
  function pose(s: Skeleton3D, p: Float32Array, o: number): void {
    boneList.forEach(([parent, child], k) => {
      a.set(p[o + parent * 3]!, p[o + parent * 3 + 1]!, p[o + parent * 3 + 2]!);
      b.set(p[o + child * 3]!, p[o + child * 3 + 1]!, p[o + child * 3 + 2]!);
      d.subVectors(b, a);
      const len = d.length();
      q.setFromUnitVectors(up, len > 1e-9 ? d.multiplyScalar(1 / len) : up);
      scl.set(BONE_RADIUS, len, BONE_RADIUS);
      m.compose(a.add(b).multiplyScalar(0.5), q, scl);
      s.bones.setMatrixAt(k, m);
    });
    s.bones.instanceMatrix.needsUpdate = true;
    const nj = clip!.clip.joints.length;
    scl.setScalar(JOINT_RADIUS);
    q.identity();
    for (let j = 0; j < nj; j++) {
      a.set(p[o + j * 3]!, p[o + j * 3 + 1]!, p[o + j * 3 + 2]!);
      m.compose(a, q, hiddenJoint[j] ? zero : scl);
      s.joints.setMatrixAt(j, m);
    }
    s.joints.instanceMatrix.needsUpdate = true;
    if (headBone >= 0) {
      const [parent, child] = boneList[headBone]!;
      a.set(p[o + parent * 3]!, p[o + parent * 3 + 1]!, p[o + parent * 3 + 2]!);
      b.set(p[o + child * 3]!, p[o + child * 3 + 1]!, p[o + child * 3 + 2]!);
      s.head.position.copy(a.add(b).multiplyScalar(0.5));
      s.head.scale.setScalar(Math.max(0.07, a.distanceTo(b) * 0.5 + 0.04));
    }
  }

  /**
   * The mirror pose at frame f: each joint takes its twin's position reflected in the body's
   * sagittal plane (through the root, along the heading).
   */
  function mirrorPositions(f: number): Float32Array {
    const c = clip!;
    const nj = c.clip.joints.length;
    if (mirrorBuf.p.length !== nj * 3) mirrorBuf.p = new Float32Array(nj * 3);
    const out = mirrorBuf.p;
    const P = c.positions;
    const o = f * nj * 3;
    const rx = P[o]!;
    const rz = P[o + 2]!;
    // Body x axis (left-right) in the world: the rest x axis turned by the heading about +y.
    const hd = c.state.heading[f] ?? 0;
    const ux = Math.cos(hd);
    const uz = -Math.sin(hd);
    for (let j = 0; j < nj; j++) {
      const t = c.clip.joints[j]!.twin;
      const px = P[o + t * 3]! - rx;
      const py = P[o + t * 3 + 1]!;
      const pz = P[o + t * 3 + 2]! - rz;
      const along = px * ux + pz * uz;
      out[j * 3] = rx + px - 2 * along * ux;
      out[j * 3 + 1] = py;
      out[j * 3 + 2] = rz + pz - 2 * along * uz;
    }
    return out;
  }

  /**
   * Frame j's pose as Ψ compares it with frame i's (docs/conventions.md §2: heading and
   * horizontal position removed): turned about the vertical through its root by the heading
   * difference and moved onto frame i's root. Heights are kept.
   */
  function alignedGhost(j: number, i: number): Float32Array {
    const c = clip!;
    const nj = c.clip.joints.length;
    if (ghostBuf.p.length !== nj * 3) ghostBuf.p = new Float32Array(nj * 3);
    const out = ghostBuf.p;
    const P = c.positions;
    const oj = j * nj * 3;
    const oi = i * nj * 3;
    const dh = (c.state.heading[i] ?? 0) - (c.state.heading[j] ?? 0);
    const cos = Math.cos(dh);
    const sin = Math.sin(dh);
    const rxj = P[oj]!, rzj = P[oj + 2]!, rxi = P[oi]!, rzi = P[oi + 2]!;
    for (let k = 0; k < nj; k++) {
      const x = P[oj + k * 3]! - rxj;
      const z = P[oj + k * 3 + 2]! - rzj;
      out[k * 3] = rxi + x * cos + z * sin;
      out[k * 3 + 1] = P[oj + k * 3 + 1]!;
      out[k * 3 + 2] = rzi - x * sin + z * cos;
    }
    return out;
  }

  /**
   * The trail: a thinned overview of the whole track, and the full track uploaded once of
   * which only the stretch around the current frame is drawn (src/mocap/rootTrail.ts).
   */
  function buildTrail(): void {
    for (const t of [trail, trailDetail]) if (t) { scene.remove(t); t.geometry.dispose(); }
    trail = trailDetail = null;
    if (!clip) return;
    const n = clip.nFrames;
    const xz = clip.state.rootXZ;
    const og = new BufferGeometry();
    og.setAttribute('position', new Float32BufferAttribute(overviewTrail(xz, n, TRAIL_OVERVIEW_POINTS, 0.004), 3));
    trail = new Line(og, new LineBasicMaterial({ color: '#7aa2f7', transparent: true, opacity: 0.45 }));
    const pts = new Float32Array(n * 3);
    for (let f = 0; f < n; f++) {
      pts[f * 3] = xz[f * 2]!;
      pts[f * 3 + 1] = 0.006;
      pts[f * 3 + 2] = xz[f * 2 + 1]!;
    }
    const dg = new BufferGeometry();
    dg.setAttribute('position', new Float32BufferAttribute(pts, 3));
    trailDetail = new Line(dg, new LineBasicMaterial({ color: '#7aa2f7', transparent: true, opacity: 0.85 }));
    trailDetail.frustumCulled = false;
    trail.visible = trailDetail.visible = opts.trail;
    scene.add(trail, trailDetail);
  }

  /** Re-centres the fixed-size floor under the figure when it has walked away from its middle. */
  function keepFloorUnder(x: number, z: number): void {
    const cx = Math.round(x);
    const cz = Math.round(z);
    if (Math.abs(cx - gridCentre[0]) < FLOOR_SIZE / 4 && Math.abs(cz - gridCentre[1]) < FLOOR_SIZE / 4) return;
    scene.remove(grid);
    grid.geometry.dispose();
    grid = floorGrid(FLOOR_SIZE, cx, cz);
    gridCentre = [cx, cz];
    scene.add(grid);
  }

  function requestRender(): void {
    if (queued) return;
    queued = true;
    requestAnimationFrame(render);
  }

  function render(): void {
    queued = false;
    if (!renderer) return;
    const t0 = performance.now();
    const w = Math.max(1, root.clientWidth);
    const h = Math.max(1, root.clientHeight);
    const size = renderer.getSize(sizeBuf);
    if (size.x !== w || size.y !== h) {
      renderer.setSize(w, h, false);
      renderer.domElement.style.width = '100%';
      renderer.domElement.style.height = '100%';
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
    if (clip && main) {
      const nj = clip.clip.joints.length;
      const f = Math.max(0, Math.min(clip.nFrames - 1, frame));
      const P = clip.positions;
      pose(main, P, f * nj * 3);
      if (opts.follow && controls) {
        const r = new Vector3(P[f * nj * 3]!, 0, P[f * nj * 3 + 2]!);
        if (lastRoot) {
          const delta = r.clone().sub(lastRoot);
          camera.position.add(delta);
          controls.target.add(delta);
        }
        lastRoot = r;
        controls.update();
      }
      const showGhost = ghostFrame !== null && ghostFrame !== f;
      if (ghost) {
        ghost.bones.visible = ghost.joints.visible = showGhost;
        ghost.head.visible = showGhost && headBone >= 0;
        if (showGhost) {
          const j = Math.max(0, Math.min(clip.nFrames - 1, ghostFrame!));
          if (opts.ghostActual) pose(ghost, P, j * nj * 3);
          else pose(ghost, alignedGhost(j, f), 0);
        }
      }
      if (mirror) {
        mirror.bones.visible = mirror.joints.visible = opts.mirror;
        mirror.head.visible = opts.mirror && headBone >= 0;
        if (opts.mirror) pose(mirror, mirrorPositions(f), 0);
      }
      if (trail) trail.visible = opts.trail;
      if (trailDetail) {
        trailDetail.visible = opts.trail;
        const w = trailWindow(f, clip.nFrames, Math.round(TRAIL_DETAIL_SECONDS * clip.fps));
        trailDetail.geometry.setDrawRange(w.start, w.count);
      }
      keepFloorUnder(P[f * nj * 3]!, P[f * nj * 3 + 2]!);
      root.dataset.frame = String(f);
      // Where the clip's highest point would appear above the root (0 top edge … 1 bottom).
      topProbe.set(P[f * nj * 3]!, clipTop, P[f * nj * 3 + 2]!).project(camera);
      root.dataset.viewTop = ((1 - topProbe.y) / 2).toFixed(3);
      if (showGhost) root.dataset.ghostFrame = String(ghostFrame); else delete root.dataset.ghostFrame;
    }
    renderer.render(scene, camera);
    renders++;
    root.dataset.renders = String(renders);
    root.dataset.renderMs = (performance.now() - t0).toFixed(2);
  }

  function setClip(next: PageClip | null): void {
    dropSkeleton(main); dropSkeleton(ghost); dropSkeleton(mirror);
    main = ghost = mirror = null;
    clip = next;
    lastRoot = null;
    if (!next) { buildTrail(); requestRender(); return; }
    const joints = next.clip.joints;
    boneList = [];
    headBone = -1;
    // Eyes, fingers and thumbs (BVH skeletons carry them; ASF hands end in two short ones) are
    // outside the thesis's model and drawn as a tangle at this size: neither bones nor joints.
    hiddenJoint = joints.map(() => false);
    joints.forEach((j, k) => {
      hiddenJoint[k] = OUTSIDE_MODEL.test(j.name) || (j.parent >= 0 && hiddenJoint[j.parent]!);
    });
    joints.forEach((j, k) => {
      if (j.parent < 0 || hiddenJoint[k]) return;
      const s = j.segment;
      if (Math.hypot(s[0], s[1], s[2]) * next.clip.metresPerUnit < 1e-4) return;
      if (j.canonical === 'head') headBone = boneList.length;
      boneList.push([j.parent, k]);
    });
    main = makeSkeleton(solid, true);
    ghost = makeSkeleton(ghostMat, false);
    mirror = makeSkeleton(mirrorMat as unknown as MeshLambertMaterial, false);
    // A floor of fixed size under the figure (it follows the figure: its cost does not grow with
    // how far the clip travels); the fog hides its edge.
    scene.remove(grid);
    grid.geometry.dispose();
    gridCentre = [Math.round(next.positions[0]!), Math.round(next.positions[2]!)];
    grid = floorGrid(FLOOR_SIZE, gridCentre[0], gridCentre[1]);
    scene.add(grid);
    const nj = joints.length;
    const P = next.positions;
    const r = new Vector3(P[0]!, 0, P[2]!);
    // The whole clip's height (hands raised at some point, a jump), not the first frame's.
    let minY = Infinity;
    let maxY = -Infinity;
    const every = Math.max(1, Math.floor(next.nFrames / 2000));
    for (let f = 0; f < next.nFrames; f += every) {
      for (let j = 0; j < nj; j++) {
        const y = P[(f * nj + j) * 3 + 1]!;
        if (Number.isFinite(y)) { minY = Math.min(minY, y); maxY = Math.max(maxY, y); }
      }
    }
    minY = Math.min(0, minY);
    if (Number.isFinite(maxY)) clipTop = maxY;
    const height = Number.isFinite(maxY - minY) ? Math.max(0.5, maxY - minY) : 1.7;
    const facing = next.state.heading[0] ?? 0;
    // Three-quarter view from the front (+z is forward in CMU data).
    const dist = height * 2.3;
    camera.position.set(r.x + dist * Math.sin(facing + 0.6), height * 1.2, r.z + dist * Math.cos(facing + 0.6));
    controls?.target.set(r.x, height * 0.45, r.z);
    controls?.update();
    lastRoot = r;
    frame = 0;
    ghostFrame = null;
    buildTrail();
    requestRender();
  }

  // The target of a drive: a ring on the floor, its outer edge at the reach (0.5 m).
  const marker = new Mesh(new RingGeometry(0.4, 0.5, 48).rotateX(-Math.PI / 2), new MeshBasicMaterial({ color: '#f7768e', transparent: true, opacity: 0.9 }));
  marker.visible = false;
  scene.add(marker);

  const resize = new ResizeObserver(() => requestRender());
  resize.observe(root);

  // A click on the floor (a press released where it started; a drag orbits) picks a point.
  let floorPick: ((x: number, z: number) => void) | null = null;
  let pressed: { x: number; y: number } | null = null;
  renderer?.domElement.addEventListener('pointerdown', (e) => { pressed = e.button === 0 ? { x: e.clientX, y: e.clientY } : null; });
  renderer?.domElement.addEventListener('pointerup', (e) => {
    const p = pressed;
    pressed = null;
    if (!p || !floorPick || Math.hypot(e.clientX - p.x, e.clientY - p.y) > CLICK_SLOP_PX) return;
    const r = renderer!.domElement.getBoundingClientRect();
    const hit = floorPointAt(camera, ((e.clientX - r.left) / r.width) * 2 - 1, 1 - ((e.clientY - r.top) / r.height) * 2);
    if (hit) floorPick(hit[0], hit[1]);
  });

  /** Joint centres of a drawn skeleton, from its instance matrices (null when hidden). */
  const probeMatrix = new Matrix4();
  function drawnJoints(s: Skeleton3D | null): number[][] | null {
    if (!s || !s.joints.visible) return null;
    const out: number[][] = [];
    for (let j = 0; j < s.joints.count; j++) {
      s.joints.getMatrixAt(j, probeMatrix);
      const e = probeMatrix.elements;
      out.push([e[12]!, e[13]!, e[14]!]);
    }
    return out;
  }
  registerProbe('figure', () => (clip && main && root.dataset.frame !== undefined
    ? {
      frame: Number(root.dataset.frame), joints: clip.clip.joints.map((j) => j.name), pose: drawnJoints(main)!, ghost: drawnJoints(ghost), mirror: drawnJoints(mirror),
      hidden: clip.clip.joints.filter((_, k) => hiddenJoint[k]).map((j) => j.name),
      bones: boneList.map(([p, c]) => [clip!.clip.joints[p]!.name, clip!.clip.joints[c]!.name] as [string, string]),
    }
    : null));

  return {
    element: root,
    setClip,
    setFrame(f) {
      if (f === frame) return;
      frame = f;
      requestRender();
    },
    setGhost(f) {
      if (f === ghostFrame) return;
      ghostFrame = f;
      requestRender();
    },
    setOptions(o) {
      Object.assign(opts, o);
      if (o.follow === true && clip) lastRoot = null;
      requestRender();
    },
    setMarker(point) {
      if (!point) { marker.visible = false; delete root.dataset.marker; requestRender(); return; }
      marker.position.set(point[0], 0.006, point[1]);
      marker.visible = true;
      root.dataset.marker = `${point[0]},${point[1]}`;
      requestRender();
    },
    onFloorPick(handler) { floorPick = handler; },
    get renders() { return renders; },
    destroy() {
      resize.disconnect();
      controls?.dispose();
      renderer?.dispose();
      root.remove();
    },
  };
}
