/**
 * Test scenes for semaphore recognition (docs/gestures.md §9): a SECOND body model, not the
 * templates' one, on a cluttered background with pixel noise. Per scene: limb lengths within
 * ±15 % of the Vitruvian ones, other forearm and upper-arm widths, other sleeves (bare skin
 * above the elbow, or a cuff over the forearm) and colours, one of two skin tones other than
 * the template's with the forearms a shade off the face, and each arm 10° off its ideal angle.
 * Seeded: the same scenes every run.
 */
import { Raster, type Rgb } from '../src/gestures/paint';
import { mulberry32 } from '../src/mocap/synth/noise';
import { leftArmCrosses, rightArmCrosses, semaphorePose, type SemaphoreSymbol } from '../src/gestures/semaphore';
import { bodyExtent, renderBody, VITRUVIAN, type VitruvianModel, type VitruvianPlacement } from '../src/gestures/vitruvian';

/** Two skin tones, both unlike the template's (222, 170, 135). */
export const SCENE_SKIN_TONES: readonly Rgb[] = [
  [240, 196, 170],
  [141, 92, 62],
];

const CLOTHES: readonly Rgb[] = [
  [30, 110, 60], [200, 200, 210], [60, 60, 65], [150, 30, 40], [20, 40, 90], [210, 180, 40], [90, 60, 130], [240, 240, 235],
];

export interface SceneSpec {
  symbol: SemaphoreSymbol;
  /** Head height in pixels. */
  head: number;
  /** Position within the free room, each in [−1, 1] (0: centred). */
  offsetX: number;
  offsetY: number;
  /** Pixel noise σ (0–255 units). */
  noise: number;
  /** Index into SCENE_SKIN_TONES. */
  tone: number;
  seed: number;
}

export interface Scene {
  raster: Raster;
  model: VitruvianModel;
  placement: VitruvianPlacement;
}

function scaled(c: Rgb, k: number): Rgb {
  return [Math.min(255, c[0] * k), Math.min(255, c[1] * k), Math.min(255, c[2] * k)];
}

/** The second body model, drawn at random around the Vitruvian proportions. */
export function secondModel(random: () => number, tone: Rgb): VitruvianModel {
  const u = (lo: number, hi: number) => lo + (hi - lo) * random();
  const shirt = CLOTHES[Math.floor(random() * CLOTHES.length)]!;
  const sleeve = random() < 0.5 ? shirt : CLOTHES[Math.floor(random() * CLOTHES.length)]!;
  const hair: Rgb = random() < 0.5 || tone[0] < 180 ? [25, 20, 18] : [95, 65, 40];
  return {
    ...VITRUVIAN,
    shoulderHalfWidth: VITRUVIAN.shoulderHalfWidth * u(0.85, 1.15),
    upperArm: VITRUVIAN.upperArm * u(0.85, 1.15),
    forearm: VITRUVIAN.forearm * u(0.85, 1.15),
    upperArmWidth: u(0.3, 0.44),
    forearmWidth: u(0.22, 0.38),
    sleeve: u(0.82, 1.12),
    crossElbow: [u(0.2, 0.42), u(-0.6, -0.32)],
    torsoLength: VITRUVIAN.torsoLength * u(0.9, 1.1),
    waistHalfWidth: VITRUVIAN.waistHalfWidth * u(0.9, 1.1),
    headWidth: VITRUVIAN.headWidth * u(0.93, 1.07),
    colours: {
      face: tone,
      forearm: scaled(tone, u(0.9, 1.08)),
      hair,
      shirt,
      sleeve,
    },
  };
}

/** Position of a colour in the chroma plane (s cos 2πh, s sin 2πh) of HSV. */
function chromaOf(c: Rgb): [number, number] {
  const max = Math.max(...c);
  const min = Math.min(...c);
  const s = max > 0 ? (max - min) / max : 0;
  let h = 0;
  if (max > min) {
    const d = max - min;
    if (max === c[0]) h = ((c[1] - c[2]) / d + 6) % 6;
    else if (max === c[1]) h = (c[2] - c[0]) / d + 2;
    else h = (c[0] - c[1]) / d + 4;
    h /= 6;
  }
  return [s * Math.cos(2 * Math.PI * h), s * Math.sin(2 * Math.PI * h)];
}

/** Skin chroma to keep clutter away from: the scene tones and the template's. */
const SKIN_CHROMA = [...SCENE_SKIN_TONES, VITRUVIAN.colours.face].map(chromaOf);

/**
 * A cluttered background: a base colour under rectangles, discs and stripes of random colours,
 * none of them skin-coloured (colour segmentation cannot tell a skin-coloured wall from an arm),
 * plus a few small skin-coloured specks the forearm choice must ignore.
 */
export function clutter(raster: Raster, random: () => number, count = 40, skin?: Rgb): void {
  const { width: W, height: H } = raster;
  const colour = (): Rgb => {
    for (;;) {
      const c: Rgb = [255 * random(), 255 * random(), 255 * random()];
      const [u, v] = chromaOf(c);
      if (Math.max(...c) < 50 || SKIN_CHROMA.every(([a, b]) => Math.hypot(u - a, v - b) > 0.15)) return c;
    }
  };
  raster.fill(colour());
  const size = Math.min(W, H);
  for (let i = 0; i < count; i++) {
    const x = random() * W;
    const y = random() * H;
    const r = size * (0.02 + 0.1 * random());
    const kind = random();
    if (kind < 0.4) {
      const w = r * (0.5 + random());
      const h = r * (0.5 + random());
      raster.polygon([[x - w, y - h], [x + w, y - h], [x + w, y + h], [x - w, y + h]], colour());
    } else if (kind < 0.75) {
      raster.ellipse(x, y, r, r * (0.4 + 0.6 * random()), random() * Math.PI, colour());
    } else {
      const a = random() * Math.PI;
      const l = size * (0.1 + 0.3 * random());
      raster.capsule(x, y, x + l * Math.cos(a), y + l * Math.sin(a), 1 + r * 0.12, colour());
    }
  }
  if (skin) {
    for (let i = 0; i < 3; i++) raster.ellipse(random() * W, random() * H, size * 0.012, size * 0.008, random() * Math.PI, skin);
  }
}

/** Renders one scene (width × height, with ground-truth labels). */
export function renderScene(spec: SceneSpec, width: number, height: number): Scene {
  const random = mulberry32(spec.seed);
  const raster = new Raster(width, height, true);
  const tone = SCENE_SKIN_TONES[spec.tone]!;
  clutter(raster, random, 40, tone);
  const model = secondModel(random, tone);
  const pose = semaphorePose(spec.symbol);
  const off = () => (random() < 0.5 ? -10 : 10);
  const ext = bodyExtent(model);
  const h = spec.head;
  const roomX = Math.max(0, width / 2 - ext.half * h);
  const roomY = Math.max(0, (height - (ext.up + ext.down) * h) / 2);
  const placement: VitruvianPlacement = {
    x: width / 2 + spec.offsetX * roomX,
    y: height / 2 + ((ext.up - ext.down) / 2) * h + spec.offsetY * roomY,
    head: h,
    right: pose.right + off(),
    left: pose.left + off(),
    // Which arm crosses is the symbol's, whatever the 10° do to the angle.
    rightCrosses: rightArmCrosses(pose.right),
    leftCrosses: leftArmCrosses(pose.left),
  };
  renderBody(raster, model, placement);
  raster.addNoise(spec.noise, random);
  return { raster, model, placement };
}

/** The bench's grid: 5 scales × 5 positions × 3 noise levels × 2 skin tones per symbol. */
export const SCENE_HEADS = [44, 49, 54, 59, 64] as const;
export const SCENE_OFFSETS: readonly (readonly [number, number])[] = [[0, 0], [-0.8, -0.8], [0.8, -0.8], [-0.8, 0.8], [0.8, 0.8]];
export const SCENE_NOISE = [0, 6, 12] as const;

export function sceneGrid(symbols: readonly SemaphoreSymbol[]): SceneSpec[] {
  const out: SceneSpec[] = [];
  let seed = 1;
  for (const symbol of symbols) {
    for (const head of SCENE_HEADS) {
      for (const [offsetX, offsetY] of SCENE_OFFSETS) {
        for (const noise of SCENE_NOISE) {
          for (let tone = 0; tone < SCENE_SKIN_TONES.length; tone++) out.push({ symbol, head, offsetX, offsetY, noise, tone, seed: seed++ });
        }
      }
    }
  }
  return out;
}
