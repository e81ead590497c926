#!/usr/bin/env node
// quadface legibility: renders neutral and the six expressions with `quadface render`, has a
// pretrained facial-expression classifier (classifier.mjs) read each image, and writes the
// confusion matrix. docs/legibility.md gives the method; run.sh installs the npm packages.
//
//   node legibility.mjs run --modules DIR --quadface BIN --out DIR --head NAME=HEADDIR ...
//        [--fdt DIR] [--set frontal1|frontal|full] [--look painted|grey] [--size N] [--reuse]
//        [--batch]   (one `quadface sheet` per head and pose, cut into the cases: the same
//                     renderer and camera, one process per pose instead of one per case)
//        [--average N] (each case's scores: the mean over the image and N copies with noise of
//                     +-2/255 per channel, fixed per case; default 8, 0 = the image alone)
//   node legibility.mjs classify --modules DIR [--expect CLASS] [--average N] IMAGE.png ...
//   node legibility.mjs stability --modules DIR [--copies N] [--amplitude A] [--seed S] IMAGE.png ...
//        (how often the verdict survives noise of +-A/255 per channel, invisible at A = 2)
//   node legibility.mjs areas --modules DIR --neutral N.png --out DIR [--average N] IMAGE.png ...
//        (what the judge reads where: each expression image blended with the neutral one area
//         at a time, areas.mjs; the blends are written to --out and classified)
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { AREAS, areaBlends, blendFile } from './areas.mjs';
import { CLASSES, loadClassifier } from './classifier.mjs';

const EXPRESSIONS = ['smile', 'sad', 'fear', 'surprise', 'anger', 'disgust'];
const SETS = {
  // The issue's grid: neutral + six x t x yaw x pitch.
  full: { t: [0.5, 1, 1.25], yaw: [-20, 0, 20], pitch: [-10, 0, 10] },
  frontal: { t: [0.5, 1, 1.25], yaw: [0], pitch: [0] },
  frontal1: { t: [1], yaw: [0], pitch: [0] },
};

function fail(message, code = 2) {
  process.stderr.write(`legibility: ${message}\n`);
  process.exit(code);
}

function parseArgs(argv) {
  const options = { head: [], positional: [] };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (!a.startsWith('--')) { options.positional.push(a); continue; }
    const key = a.slice(2);
    if (key === 'reuse' || key === 'batch') { options[key] = true; continue; }
    if (i + 1 >= argv.length) fail(`${a} needs a value`);
    const value = argv[++i];
    if (key === 'head') options.head.push(value); else options[key] = value;
  }
  return options;
}

export function cases(set) {
  const grid = SETS[set];
  if (!grid) fail(`--set ${set}: expected one of ${Object.keys(SETS).join(', ')}`);
  const out = [];
  for (const yaw of grid.yaw) {
    for (const pitch of grid.pitch) {
      out.push({ expression: 'neutral', t: 0, yaw, pitch });
      for (const expression of EXPRESSIONS) {
        for (const t of grid.t) out.push({ expression, t, yaw, pitch });
      }
    }
  }
  return out;
}

function caseFile(c) {
  const n = (v) => String(v).replace('-', 'm').replace('.', 'p');
  return `${c.expression}_t${n(c.t)}_y${n(c.yaw)}_p${n(c.pitch)}.png`;
}

function render(bin, args) {
  return new Promise((resolve, reject) => {
    const child = spawn(bin, args, { stdio: ['ignore', 'ignore', 'pipe'] });
    let err = '';
    child.stderr.on('data', (d) => { err += d; });
    child.on('error', reject);
    child.on('close', (code) => (code === 0 ? resolve()
      : reject(new Error(`${bin} ${args.join(' ')} exited ${code}: ${err.trim()}`))));
  });
}

function matrixMarkdown(rows) {
  const cols = [...CLASSES, 'no face'];
  const lines = [`| shown \\ read | ${cols.join(' | ')} | correct |`,
    `|---|${cols.map(() => '---:').join('|')}|---:|`];
  for (const truth of CLASSES) {
    const mine = rows.filter((r) => r.expression === truth);
    if (mine.length === 0) continue;
    const counts = cols.map((c) => mine.filter((r) => r.top === c).length);
    const ok = mine.filter((r) => r.top === truth).length;
    lines.push(`| ${truth} | ${counts.join(' | ')} | ${ok}/${mine.length} |`);
  }
  const ok = rows.filter((r) => r.top === r.expression).length;
  lines.push(`| all | ${cols.map(() => '').join(' | ')} | ${ok}/${rows.length} ` +
    `(${(100 * ok / Math.max(rows.length, 1)).toFixed(0)}%) |`);
  return lines.join('\n');
}

function caseTable(rows) {
  // kept: of the image and its noisy copies, how many read as the averaged verdict on their own.
  const lines = ['| expression | t | yaw | pitch | read as | p(shown) | p(read) | kept |',
    '|---|---:|---:|---:|---|---:|---:|---:|'];
  for (const r of rows) {
    const p = (c) => (r.scores[c] ?? 0).toFixed(2);
    lines.push(`| ${r.expression} | ${r.t} | ${r.yaw} | ${r.pitch} | ${r.top} | ` +
      `${p(r.expression)} | ${r.face ? p(r.top) : '-'} | ${r.copies ? `${r.kept}/${r.copies + 1}` : '-'} |`);
  }
  return lines.join('\n');
}


// Renders every case of one pose as one sheet (rows: neutral and the six; columns: the set's t
// values; no padding) and cuts it into one PNG per case. With --pad 0 the tiles fill the sheet
// right and bottom of the label bands, so their origin is the sheet size minus the tiles.
async function renderPoseSheet(o, dir, imageDir, grid, pose, PNG) {
  const size = Number(o.size ?? 512);
  const rows = ['neutral', ...EXPRESSIONS];
  const sheetFile = path.join(imageDir, `sheet_y${pose.yaw}_p${pose.pitch}.png`);
  const args = ['sheet', '--head', dir, '--rows', rows.join(','), '--t', grid.t.join(','),
    '--yaw', String(pose.yaw), '--pitch', String(pose.pitch), '--tile', String(size),
    '--pad', '0', '--label-size', '6', '--png-level', '0', '--look', o.look ?? 'painted',
    '-o', sheetFile, '--quiet'];
  if (o.fdt) args.push('--fdt', o.fdt);
  await render(o.quadface, args);
  const sheet = PNG.sync.read(fs.readFileSync(sheetFile));
  const left = sheet.width - grid.t.length * size;
  const top = sheet.height - rows.length * size;
  if (left < 0 || top < 0) throw new Error(`${sheetFile}: ${sheet.width}x${sheet.height} is smaller than its tiles`);
  for (let r = 0; r < rows.length; ++r) {
    for (let c = 0; c < grid.t.length; ++c) {
      if (rows[r] === 'neutral' && c > 0) continue;
      const tile = new PNG({ width: size, height: size });
      PNG.bitblt(sheet, tile, left + c * size, top + r * size, size, size, 0, 0);
      const spec = { expression: rows[r], t: rows[r] === 'neutral' ? 0 : grid.t[c], ...pose };
      fs.writeFileSync(path.join(imageDir, caseFile(spec)), PNG.sync.write(tile));
    }
  }
  fs.unlinkSync(sheetFile);
}

// Independent uniform noise of at most `amplitude`/255 per colour channel, from a fixed-seed
// xorshift: copy k of an image is the same in every run.
function* noisyCopies(png, copies, amplitude, seed) {
  let state = (seed >>> 0) || 1;
  const next = () => { state ^= state << 13; state >>>= 0; state ^= state >>> 17; state ^= state << 5; state >>>= 0; return state; };
  for (let k = 0; k < copies; ++k) {
    const data = Buffer.from(png.data);
    for (let i = 0; i < data.length; ++i) {
      if (i % 4 === 3) continue;
      const d = (next() % (2 * amplitude + 1)) - amplitude;
      data[i] = Math.min(255, Math.max(0, data[i] + d));
    }
    yield { width: png.width, height: png.height, data };
  }
}

// FNV-1a of a case's file name: each case its own noise, the same in every run.
function seedOf(text) {
  let h = 0x811c9dc5;
  for (let i = 0; i < text.length; ++i) { h ^= text.charCodeAt(i); h = Math.imul(h, 0x01000193) >>> 0; }
  return h;
}

function averageCount(o) {
  const n = Number(o.average ?? 8);
  if (!(Number.isInteger(n) && n >= 0 && n <= 100)) fail(`--average ${o.average}: expected 0..100`);
  return n;
}

// The judge's verdict on an image, steadied (docs/legibility.md, method): the scores averaged
// over the image and `copies` invisibly noisy copies of it, the top class that of the mean.
// `kept` counts the copies (and the image) whose own top class is that one.
async function classifyAveraged(classifier, file, copies) {
  const png = classifier.readPng(file);
  const base = await classifier.classifyPixels(png);
  if (copies === 0 || !base.face) return { ...base, kept: 1, copies: 0 };
  const verdicts = [base];
  for (const copy of noisyCopies(png, copies, 2, seedOf(path.basename(file)))) {
    verdicts.push(await classifier.classifyPixels(copy));
  }
  const scores = Object.fromEntries(CLASSES.map((c) => [c,
    Math.round(1000 * verdicts.reduce((sum, v) => sum + (v.scores[c] ?? 0), 0) / verdicts.length) / 1000]));
  const top = CLASSES.reduce((a, b) => (scores[b] > scores[a] ? b : a), CLASSES[0]);
  const kept = verdicts.filter((v) => v.top === top).length;
  return { face: true, confidence: base.confidence, scores, top, kept, copies, single: base.top };
}

async function runCases(o) {
  for (const k of ['modules', 'quadface', 'out']) if (!o[k]) fail(`run needs --${k}`);
  if (o.head.length === 0) fail('run needs at least one --head NAME=HEADDIR');
  const list = cases(o.set ?? 'frontal1');
  const average = averageCount(o);
  const classifier = await loadClassifier(o.modules);
  const results = [];
  for (const spec of o.head) {
    const eq = spec.indexOf('=');
    if (eq <= 0) fail(`--head ${spec}: expected NAME=HEADDIR`);
    const [name, dir] = [spec.slice(0, eq), spec.slice(eq + 1)];
    if (!fs.existsSync(path.join(dir, 'head.json'))) fail(`--head ${spec}: ${dir}/head.json not found`);
    const imageDir = path.join(o.out, name);
    fs.mkdirSync(imageDir, { recursive: true });
    // One render runs ahead of the classifier, so the two overlap.
    const renderCase = async (c) => {
      const file = path.join(imageDir, caseFile(c));
      if (o.reuse && fs.existsSync(file)) return file;
      const args = ['render', '--head', dir, '--expression', c.expression, '--t', String(c.t),
        '--yaw', String(c.yaw), '--pitch', String(c.pitch), '--size', `${o.size ?? 512}x${o.size ?? 512}`,
        '--look', o.look ?? 'painted', '-o', file, '--quiet'];
      if (o.fdt) args.push('--fdt', o.fdt);
      await render(o.quadface, args);
      return file;
    };
    if (o.batch) {
      const grid = SETS[o.set ?? 'frontal1'];
      const { PNG } = createRequire(path.join(path.resolve(o.modules), 'node_modules', 'x.js'))('pngjs');
      for (const yaw of grid.yaw) {
        for (const pitch of grid.pitch) {
          const probe = path.join(imageDir, caseFile({ expression: 'neutral', t: 0, yaw, pitch }));
          if (!(o.reuse && fs.existsSync(probe))) await renderPoseSheet(o, dir, imageDir, grid, { yaw, pitch }, PNG);
        }
      }
      o = { ...o, reuse: true };
    }
    let next = renderCase(list[0]);
    for (let i = 0; i < list.length; ++i) {
      const file = await next;
      if (i + 1 < list.length) next = renderCase(list[i + 1]);
      const verdict = await classifyAveraged(classifier, file, average);
      const row = { head: name, ...list[i], image: path.relative(o.out, file), ...verdict };
      results.push(row);
      process.stderr.write(`${name} ${list[i].expression} t=${list[i].t} yaw=${list[i].yaw} ` +
        `pitch=${list[i].pitch}: ${verdict.top} ${verdict.face ? verdict.scores[verdict.top].toFixed(2) : ''}\n`);
    }
  }
  const heads = [...new Set(results.map((r) => r.head))];
  let md = `# Legibility: ${o.set ?? 'frontal1'} set, ${o.look ?? 'painted'} look\n\n` +
    `Classifier: @vladmandic/human ${classifier.version} emotion model, tfjs ${classifier.backend()} backend; ` +
    (average > 0 ? `each case's scores averaged over the image and ${average} copies with noise of +-2/255 per channel.\n`
                 : 'each case\'s scores from the image alone.\n');
  for (const h of heads) {
    const mine = results.filter((r) => r.head === h);
    md += `\n## ${h}: all cases\n\n${matrixMarkdown(mine)}\n`;
    const t1 = mine.filter((r) => r.yaw === 0 && r.pitch === 0 && (r.t === 1 || r.expression === 'neutral'));
    md += `\n## ${h}: t = 1, frontal\n\n${matrixMarkdown(t1)}\n`;
    md += `\n### ${h}: every case\n\n${caseTable(mine)}\n`;
  }
  fs.writeFileSync(path.join(o.out, 'results.json'), JSON.stringify(results, null, 1) + '\n');
  fs.writeFileSync(path.join(o.out, 'confusion.md'), md);
  process.stdout.write(md);
}

async function classifyFiles(o) {
  if (!o.modules) fail('classify needs --modules DIR');
  if (o.positional.length === 0) fail('classify needs IMAGE.png ...');
  if (o.expect && !CLASSES.includes(o.expect)) fail(`--expect ${o.expect}: not one of ${CLASSES.join(', ')}`);
  for (const f of o.positional) if (!fs.existsSync(f)) fail(`${f}: no such file`);
  const average = o.average === undefined ? 0 : averageCount(o);
  const classifier = await loadClassifier(o.modules);
  let wrong = 0;
  for (const f of o.positional) {
    const verdict = await classifyAveraged(classifier, f, average);
    process.stdout.write(JSON.stringify({ image: f, ...verdict }) + '\n');
    if (o.expect && verdict.top !== o.expect) {
      process.stderr.write(`legibility: ${f} reads as ${verdict.top}, expected ${o.expect}\n`);
      ++wrong;
    }
  }
  return wrong === 0 ? 0 : 1;
}

// The judge's stability: each image is classified as it is and as N copies with independent
// uniform noise of at most A/255 per channel (a fixed-seed xorshift, so runs repeat). A verdict
// that such noise flips says more about the classifier than about the face.
async function stability(o) {
  if (!o.modules) fail('stability needs --modules DIR');
  if (o.positional.length === 0) fail('stability needs IMAGE.png ...');
  const copies = Number(o.copies ?? 10);
  const amplitude = Number(o.amplitude ?? 2);
  if (!(Number.isInteger(copies) && copies >= 1 && copies <= 1000)) fail(`--copies ${o.copies}: expected 1..1000`);
  if (!(Number.isInteger(amplitude) && amplitude >= 1 && amplitude <= 64)) fail(`--amplitude ${o.amplitude}: expected 1..64`);
  for (const f of o.positional) if (!fs.existsSync(f)) fail(`${f}: no such file`);
  const classifier = await loadClassifier(o.modules);
  const seed = Number(o.seed ?? 1);
  for (const f of o.positional) {
    const png = classifier.readPng(f);
    const base = await classifier.classify(f);
    const tops = {};
    let kept = 0, lo = 1, hi = 0;
    const mean = Object.fromEntries(CLASSES.map((c) => [c, 0]));
    for (const copy of noisyCopies(png, copies, amplitude, seed)) {
      const v = await classifier.classifyPixels(copy);
      tops[v.top] = (tops[v.top] ?? 0) + 1;
      if (v.top === base.top) ++kept;
      for (const c of CLASSES) mean[c] += (v.scores[c] ?? 0) / copies;
      const s = v.scores[base.top] ?? 0;
      lo = Math.min(lo, s); hi = Math.max(hi, s);
    }
    process.stdout.write(JSON.stringify({ image: f, top: base.top, score: base.scores[base.top] ?? 0,
      kept, copies, amplitude, score_range: [lo, hi], tops,
      mean: Object.fromEntries(CLASSES.map((c) => [c, Math.round(1000 * mean[c]) / 1000])) }) + '\n');
  }
  return 0;
}

// The judge on area blends (areas.mjs): one markdown row per image and blend, the image itself
// first, then each area alone on the neutral face and the image without that area.
async function areas(o) {
  for (const k of ['modules', 'neutral', 'out']) if (!o[k]) fail(`areas needs --${k}`);
  if (o.positional.length === 0) fail('areas needs IMAGE.png ...');
  for (const f of [o.neutral, ...o.positional]) if (!fs.existsSync(f)) fail(`${f}: no such file`);
  const average = o.average === undefined ? 4 : averageCount(o);
  const classifier = await loadClassifier(o.modules);
  const { PNG } = createRequire(path.join(path.resolve(o.modules), 'node_modules', 'x.js'))('pngjs');
  let neutral;
  try {
    neutral = classifier.readPng(o.neutral);
  } catch (e) {
    fail(`${o.neutral}: not a PNG the judge can read (${e.message})`);
  }
  const cell = (v) => `${v.top} | ${CLASSES.map((c) => (v.scores[c] ?? 0).toFixed(2)).join(' | ')}`;
  let md = `| image | blend | read as | ${CLASSES.join(' | ')} |\n|---|---|---|${CLASSES.map(() => '---:|').join('')}\n`;
  md += `| ${path.basename(o.neutral)} | as it is | ${cell(await classifyAveraged(classifier, o.neutral, average))} |\n`;
  // Every blend is made before any is written: an image that does not fit writes nothing.
  const blendsOf = [];
  for (const f of o.positional) {
    try {
      blendsOf.push(await areaBlends(classifier, neutral, classifier.readPng(f)));
    } catch (e) {
      fail(`${f} against ${o.neutral}: ${e.message}`);
    }
  }
  fs.mkdirSync(o.out, { recursive: true });
  for (const [k, f] of o.positional.entries()) {
    md += `| ${path.basename(f)} | as it is | ${cell(await classifyAveraged(classifier, f, average))} |\n`;
    for (const { name, png } of blendsOf[k]) {
      const file = blendFile(o.out, f, name);
      fs.writeFileSync(file, PNG.sync.write(png));
      md += `| | ${name} | ${cell(await classifyAveraged(classifier, file, average))} |\n`;
    }
  }
  process.stdout.write(`areas: ${AREAS.join(', ')}\n\n${md}`);
  return 0;
}

const [command, ...rest] = process.argv.slice(2);
const options = parseArgs(rest);
try {
  if (command === 'run') await runCases(options);
  else if (command === 'classify') process.exitCode = await classifyFiles(options);
  else if (command === 'stability') process.exitCode = await stability(options);
  else if (command === 'areas') process.exitCode = await areas(options);
  else fail('usage: legibility.mjs run|classify|stability|areas ... (see the header of this file)');
} catch (e) {
  fail(e.message, 1);
}
