// The legibility judge: @vladmandic/human's pretrained emotion model (7 classes) behind its
// BlazeFace detector and FaceMesh, on tfjs's wasm backend, with every weight read from the npm
// package on disk. Nothing is fetched from the network: the library loads its models with
// fetch(), which Node's fetch cannot do for file:// URLs, so fetch answers those from the file
// system and refuses everything else.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

// The classifier's labels, mapped to quadface's expression names.
export const CLASS_OF_LABEL = {
  angry: 'anger', disgust: 'disgust', fear: 'fear', happy: 'smile',
  sad: 'sad', surprise: 'surprise', neutral: 'neutral',
};
export const CLASSES = ['neutral', 'smile', 'sad', 'fear', 'surprise', 'anger', 'disgust'];

function installFileFetch() {
  globalThis.fetch = async (url) => {
    const text = String(url instanceof Request ? url.url : url);
    if (!text.startsWith('file://')) {
      throw new Error(`legibility: refusing to fetch ${text} (the models come from node_modules)`);
    }
    const file = fileURLToPath(text);
    const body = fs.readFileSync(file);
    const type = file.endsWith('.json') ? 'application/json' : 'application/octet-stream';
    return new Response(body, { status: 200, headers: { 'content-type': type } });
  };
}

// modules: the folder holding node_modules (installed from package-lock.json).
export async function loadClassifier(modules) {
  const root = path.join(path.resolve(modules), 'node_modules');
  const humanDir = path.join(root, '@vladmandic', 'human');
  if (!fs.existsSync(path.join(humanDir, 'models', 'emotion.json'))) {
    throw new Error(`legibility: ${humanDir}/models/emotion.json not found (npm ci in ${modules})`);
  }
  installFileFetch();
  const require = createRequire(path.join(root, 'index.js'));
  // By path: the package's exports map has no "./" keys for this file.
  const lib = require(path.join(humanDir, 'dist', 'human.node-wasm.js'));
  const { PNG } = require('pngjs');
  const wasmDir = path.join(root, '@tensorflow', 'tfjs-backend-wasm', 'dist') + path.sep;
  const human = new lib.Human({
    backend: 'wasm',
    wasmPath: pathToFileURL(wasmDir).href,
    modelBasePath: pathToFileURL(path.join(humanDir, 'models') + path.sep).href,
    debug: false,
    async: true,
    warmup: 'none',
    cacheSensitivity: 0, // every image is a new case: no frame-to-frame caching
    filter: { enabled: false },
    face: {
      enabled: true,
      detector: { rotation: false, maxDetected: 1, minConfidence: 0.2, return: false },
      mesh: { enabled: true },
      iris: { enabled: false },
      description: { enabled: false },
      emotion: { enabled: true, minConfidence: 0 },
      antispoof: { enabled: false },
      liveness: { enabled: false },
    },
    body: { enabled: false }, hand: { enabled: false }, object: { enabled: false },
    gesture: { enabled: false }, segmentation: { enabled: false },
  });
  await human.load();
  const tf = human.tf;

  const rgbOf = (png) => {
    const rgb = new Uint8Array(png.width * png.height * 3);
    for (let i = 0, j = 0; i < png.data.length; i += 4, j += 3) {
      rgb[j] = png.data[i]; rgb[j + 1] = png.data[i + 1]; rgb[j + 2] = png.data[i + 2];
    }
    return rgb;
  };

  // One PNG -> { face: bool, confidence, scores: {class: p}, top }.
  // One decoded PNG ({ width, height, data: RGBA }) -> verdict; classify(file) reads it first.
  async function classifyPixels(png) {
    const input = tf.tensor3d(rgbOf(png), [png.height, png.width, 3], 'int32');
    let result;
    try {
      result = await human.detect(input);
    } finally {
      tf.dispose(input);
    }
    const face = result.face && result.face[0];
    if (!face) return { face: false, confidence: 0, scores: {}, top: 'no face' };
    const scores = Object.fromEntries(CLASSES.map((c) => [c, 0]));
    for (const e of face.emotion || []) scores[CLASS_OF_LABEL[e.emotion]] = e.score;
    const top = CLASSES.reduce((a, b) => (scores[b] > scores[a] ? b : a), CLASSES[0]);
    return { face: true, confidence: face.score, scores, top };
  }
  // The facemesh's named landmark groups of the one face ({ lipsUpperOuter: [[x, y, z], ...] ...},
  // in image pixels), or null: where the judge sees the brows, eyes, nose and mouth.
  async function landmarks(png) {
    const input = tf.tensor3d(rgbOf(png), [png.height, png.width, 3], 'int32');
    try {
      const result = await human.detect(input);
      return result.face && result.face[0] ? result.face[0].annotations : null;
    } finally {
      tf.dispose(input);
    }
  }
  const classify = (file) => classifyPixels(PNG.sync.read(fs.readFileSync(file)));
  return { classify, classifyPixels, landmarks, readPng: (file) => PNG.sync.read(fs.readFileSync(file)), version: human.version, backend: () => tf.getBackend() };
}
