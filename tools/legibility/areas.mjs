// What the judge reads where: an expression image and the neutral image of the same head and
// camera are blended area by area (brows, eyes, nose, mouth, chin, found by the judge's own
// facemesh on both images), and the judge classifies each blend: the neutral face with one area
// of the expression ("only"), and the expression with one area put back to neutral ("without").
// An area whose "only" blend moves the verdict is one the judge reads; one whose "without"
// blend leaves it is one it ignores.
import path from 'node:path';

export const AREAS = ['brows', 'eyes', 'nose', 'mouth', 'chin'];

const GROUPS = {
  brows: ['rightEyebrowUpper', 'rightEyebrowLower', 'leftEyebrowUpper', 'leftEyebrowLower', 'midwayBetweenEyes'],
  eyes: ['rightEyeUpper0', 'rightEyeLower0', 'rightEyeLower2', 'leftEyeUpper0', 'leftEyeLower0', 'leftEyeLower2'],
  nose: ['midwayBetweenEyes', 'noseTip', 'noseBottom', 'noseRightCorner', 'noseLeftCorner'],
  mouth: ['lipsUpperOuter', 'lipsLowerOuter'],
};

const centre = (points) => points.reduce((a, p) => [a[0] + p[0] / points.length, a[1] + p[1] / points.length], [0, 0]);

function bounds(points) {
  const xs = points.map((p) => p[0]);
  const ys = points.map((p) => p[1]);
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
}

// One area's box [x0, y0, x1, y1] on one face's landmarks, padded in units of the distance
// between the eye centres (s): the brows' box reaches up over the glabella and lower forehead,
// the chin's from the lower lip to the bottom of the face outline.
function areaBox(a, area) {
  const s = Math.hypot(...[0, 1].map((k) => centre(a.rightEyeLower0)[k] - centre(a.leftEyeLower0)[k]));
  if (area === 'chin') {
    const lips = bounds(a.lipsLowerOuter);
    const face = bounds(a.silhouette);
    return [lips[0] - 0.1 * s, lips[3], lips[2] + 0.1 * s, face[3] + 0.05 * s];
  }
  const b = bounds(GROUPS[area].flatMap((g) => a[g]));
  const pad = { brows: [0.15, 0.35, 0.15, 0.03], eyes: [0.1, 0.05, 0.1, 0.1], nose: [0.12, 0.0, 0.12, 0.05],
    mouth: [0.15, 0.12, 0.15, 0.08] }[area];
  return [b[0] - pad[0] * s, b[1] - pad[1] * s, b[2] + pad[2] * s, b[3] + pad[3] * s];
}

// The blend weight of the area at each pixel: 1 inside the union of the area's boxes on both
// faces, falling linearly to 0 over `feather` pixels outside it.
function areaMask(width, height, boxes, feather) {
  const mask = new Float32Array(width * height);
  for (let y = 0; y < height; ++y) {
    for (let x = 0; x < width; ++x) {
      let w = 0;
      for (const [x0, y0, x1, y1] of boxes) {
        const d = Math.max(x0 - x, x - x1, y0 - y, y - y1, 0);
        w = Math.max(w, 1 - d / feather);
      }
      mask[y * width + x] = Math.max(0, w);
    }
  }
  return mask;
}

function blend(base, other, mask) {
  const data = Buffer.from(base.data);
  for (let i = 0; i < mask.length; ++i) {
    const m = mask[i];
    if (m === 0) continue;
    for (let c = 0; c < 3; ++c) data[4 * i + c] = Math.round(base.data[4 * i + c] * (1 - m) + other.data[4 * i + c] * m);
  }
  return { width: base.width, height: base.height, data };
}

// neutral, expression: decoded PNGs of one size. Returns [{ name, png }] with the area blends.
export async function areaBlends(classifier, neutral, expression) {
  if (neutral.width !== expression.width || neutral.height !== expression.height) {
    throw new Error('the neutral and the expression image differ in size');
  }
  const marks = [await classifier.landmarks(neutral), await classifier.landmarks(expression)];
  if (!marks[0] || !marks[1]) throw new Error('the judge finds no face in one of the images');
  const out = [];
  for (const area of AREAS) {
    const boxes = marks.map((a) => areaBox(a, area));
    const feather = 0.04 * Math.max(neutral.width, neutral.height);
    const mask = areaMask(neutral.width, neutral.height, boxes, feather);
    out.push({ name: `only-${area}`, png: blend(neutral, expression, mask) });
    out.push({ name: `without-${area}`, png: blend(expression, neutral, mask) });
  }
  return out;
}

// The blend's file: the image's folder and name (two heads' cases share names), then the blend.
export const blendFile = (dir, image, name) =>
  path.join(dir, `${path.basename(path.dirname(path.resolve(image)))}_${path.basename(image, '.png')}_${name}.png`);
