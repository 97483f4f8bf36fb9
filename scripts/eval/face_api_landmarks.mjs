#!/usr/bin/env node
// face_api_landmarks.mjs - per-frame 68-point landmarks from an independent detector.
//
// WHY THIS EXISTS
//   facsimile tracks a face and reads FACS action units. To judge how well it
//   does, we want a second opinion that shares none of its code or models.
//   This script runs @vladmandic/face-api (SSD MobileNet v1 face detector +
//   the full 68-point landmark net, on TensorFlow.js's WASM backend) over
//   every frame of a video and writes the landmarks in the column layout of
//   OpenFace's FeatureExtraction CSV, so files from either tool can be read
//   by the same evaluation code.
//
//   It is an evaluation aid only: it is not part of the CMake build, the
//   tests or CI, and its node packages live outside the repository.
//
// SETUP (once, outside the repository)
//   mkdir -p $HOME/face-api-eval && cd $HOME/face-api-eval && npm init -y
//   npm install @vladmandic/face-api @tensorflow/tfjs @tensorflow/tfjs-backend-wasm
//
//   face-api's node-wasm bundle (dist/face-api.node-wasm.js) requires
//   @tensorflow/tfjs and @tensorflow/tfjs-backend-wasm; the model weights ship
//   inside the face-api package (its model/ folder). The native tfjs-node
//   backend is deliberately not used: it downloads a prebuilt binary at
//   install time, which is not always possible, and WASM is fast enough.
//   ffmpeg (5.1 or newer, for -fps_mode) and ffprobe must be on PATH; they
//   decode the video.
//
// USAGE
//   node scripts/eval/face_api_landmarks.mjs [options] VIDEO OUT.csv
//
//   Options:
//     --modules DIR         node_modules folder holding the packages above
//                           (default: $FACE_API_MODULES, else the usual
//                           require() lookup, which honours NODE_PATH)
//     --min-confidence X    SSD detection threshold (default 0.3)
//     --fps X               override the frame rate used for timestamps
//
//   Examples (equivalent):
//     node scripts/eval/face_api_landmarks.mjs --modules $HOME/face-api-eval/node_modules \
//         video.mp4 video.landmarks.csv
//     NODE_PATH=$HOME/face-api-eval/node_modules node scripts/eval/face_api_landmarks.mjs \
//         video.mp4 video.landmarks.csv
//
//   Speed: roughly 0.25-0.5 s per frame on one CPU core (the WASM backend is
//   single-threaded under node), so a 30 s clip takes a few minutes.
//
// OUTPUT (one row per decoded frame)
//   frame,face_id,timestamp,confidence,success,x_0,...,x_67,y_0,...,y_67
//     frame       1-based frame index
//     face_id     always 0 (only the largest face in each frame is kept)
//     timestamp   (frame - 1) / fps, in seconds, 3 decimals
//     confidence  SSD detection score of the kept face (0 when none)
//     success     1 when a face was found, else 0 (and all coordinates 0)
//     x_i, y_i    landmark i in input-image pixels, 2 decimals, in the iBUG
//                 68-point order (0-16 jaw, 17-26 brows, 27-35 nose,
//                 36-47 eyes, 48-67 mouth)
//   Progress goes to stderr every 50 frames. The file is written as
//   OUT.csv.partial and renamed when complete, so a file at OUT.csv is whole.

import { spawn, execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { performance } from 'node:perf_hooks';

const NUM_LANDMARKS = 68;
const PROGRESS_EVERY = 50;

// ---------------------------------------------------------------------------
// Command line

function usage(message) {
  if (message) process.stderr.write(`error: ${message}\n`);
  process.stderr.write(
    'usage: node face_api_landmarks.mjs [--modules DIR] [--min-confidence X] [--fps X] VIDEO OUT.csv\n');
  process.exit(2);
}

function parseArgs(argv) {
  const opts = {
    modules: process.env.FACE_API_MODULES || null,
    minConfidence: 0.3,
    fps: null,
  };
  const positional = [];
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) usage(`${arg} needs a value`);
      return argv[++i];
    };
    if (arg === '--modules') opts.modules = value();
    else if (arg === '--min-confidence') opts.minConfidence = Number(value());
    else if (arg === '--fps') opts.fps = Number(value());
    else if (arg === '-h' || arg === '--help') usage();
    else if (arg.startsWith('--')) usage(`unknown option ${arg}`);
    else positional.push(arg);
  }
  if (positional.length !== 2) usage('expected VIDEO and OUT.csv');
  if (!(opts.minConfidence >= 0 && opts.minConfidence <= 1)) usage('--min-confidence must be in [0, 1]');
  if (opts.fps !== null && !(opts.fps > 0)) usage('--fps must be positive');
  [opts.video, opts.out] = positional;
  return opts;
}

// ---------------------------------------------------------------------------
// Loading the packages
//
// ES-module imports ignore NODE_PATH and only search node_modules folders
// above this file, which (by design) hold nothing. A CommonJS require()
// created for the chosen folder finds the packages wherever they live.

function makeRequire(modulesDir) {
  if (!modulesDir) return createRequire(import.meta.url); // honours NODE_PATH
  const dir = path.resolve(modulesDir);
  if (!fs.existsSync(dir)) usage(`--modules folder not found: ${dir}`);
  // Resolving "from a file inside DIR" makes DIR itself the first node_modules
  // folder searched; the file need not exist.
  return createRequire(path.join(dir, '__resolve_from_here__.cjs'));
}

// require() with a hint on where the packages are looked for.
function requirePackage(require, name) {
  try {
    return require(name);
  } catch (err) {
    if (err?.code !== 'MODULE_NOT_FOUND') throw err;
    throw new Error(`cannot load ${name}; install it (see the SETUP note at the top of this file) `
      + 'and point --modules, FACE_API_MODULES or NODE_PATH at its node_modules folder');
  }
}

async function loadFaceApi(require, minConfidence) {
  const tf = requirePackage(require, '@tensorflow/tfjs');
  requirePackage(require, '@tensorflow/tfjs-backend-wasm'); // registers the 'wasm' backend
  const faceapi = requirePackage(require, '@vladmandic/face-api/dist/face-api.node-wasm.js');

  // In node the backend reads its .wasm binaries from its own dist/ folder.
  await tf.setBackend('wasm');
  await tf.ready();

  const modelDir = path.join(path.dirname(require.resolve('@vladmandic/face-api/package.json')), 'model');
  await faceapi.nets.ssdMobilenetv1.loadFromDisk(modelDir);
  await faceapi.nets.faceLandmark68Net.loadFromDisk(modelDir); // the full net, not the tiny one

  process.stderr.write(`face-api ${faceapi.version} on tfjs ${tf.version_core}, backend ${tf.getBackend()}\n`);
  return { tf, faceapi, options: new faceapi.SsdMobilenetv1Options({ minConfidence }) };
}

// ---------------------------------------------------------------------------
// Video decoding: ffprobe for the geometry, ffmpeg for raw RGB frames on a pipe

function parseRate(text) {
  // ffprobe gives rates as fractions such as "25/1" or "30000/1001".
  const [num, den] = String(text).split('/').map(Number);
  const rate = den ? num / den : num;
  return Number.isFinite(rate) && rate > 0 ? rate : null;
}

function probeVideo(video) {
  const json = execFileSync('ffprobe', [
    '-v', 'error', '-select_streams', 'v:0',
    '-show_entries', 'stream=width,height,avg_frame_rate,r_frame_rate,nb_frames',
    '-of', 'json', video,
  ], { encoding: 'utf8' });
  const stream = JSON.parse(json).streams?.[0];
  if (!stream || !(stream.width > 0) || !(stream.height > 0)) {
    throw new Error(`no video stream found in ${video}`);
  }
  return {
    width: stream.width,
    height: stream.height,
    fps: parseRate(stream.avg_frame_rate) ?? parseRate(stream.r_frame_rate),
    frames: Number(stream.nb_frames) || null, // not every container records it
  };
}

// Yields one Buffer of width*height*3 bytes (rgb24, row-major) per frame.
// `for await` pulls chunks on demand, so ffmpeg blocks on a full pipe
// instead of decoding the whole video into memory while detection runs.
async function* decodeFrames(video, width, height) {
  const frameBytes = width * height * 3;
  // -noautorotate keeps the decoded size equal to the probed coded size.
  // -fps_mode passthrough (ffmpeg >= 5.1) emits each decoded frame exactly
  // once; by default ffmpeg pads timestamp gaps with duplicated frames to
  // reach a constant rate (one extra frame in Megamind.avi, for example),
  // which would shift frame numbers against other readers such as OpenCV.
  const ffmpeg = spawn('ffmpeg', [
    '-v', 'error', '-noautorotate', '-i', video,
    '-fps_mode', 'passthrough', '-f', 'rawvideo', '-pix_fmt', 'rgb24', '-',
  ], { stdio: ['ignore', 'pipe', 'inherit'] });
  const exited = new Promise((resolve, reject) => {
    ffmpeg.on('error', reject);
    ffmpeg.on('close', (code) => resolve(code));
  });

  let pending = [];
  let pendingBytes = 0;
  for await (const chunk of ffmpeg.stdout) {
    pending.push(chunk);
    pendingBytes += chunk.length;
    while (pendingBytes >= frameBytes) {
      const all = pending.length === 1 ? pending[0] : Buffer.concat(pending, pendingBytes);
      yield all.subarray(0, frameBytes);
      const rest = all.subarray(frameBytes);
      pending = rest.length ? [rest] : [];
      pendingBytes = rest.length;
    }
  }
  const code = await exited;
  if (code !== 0) throw new Error(`ffmpeg exited with status ${code}`);
  if (pendingBytes) process.stderr.write(`warning: ${pendingBytes} trailing bytes ignored (partial frame)\n`);
}

// ---------------------------------------------------------------------------
// Per-frame detection

// Returns { score, points: [{x, y}] x 68 } for the largest face, or null.
async function largestFaceLandmarks(api, rgb, width, height) {
  const { tf, faceapi, options } = api;
  const image = tf.tensor3d(rgb, [height, width, 3], 'int32');
  try {
    const faces = await faceapi.detectAllFaces(image, options).withFaceLandmarks();
    let best = null;
    let bestArea = -1;
    for (const face of faces) {
      const { width: w, height: h } = face.detection.box;
      if (w * h > bestArea) {
        bestArea = w * h;
        best = face;
      }
    }
    if (!best) return null;
    // positions are already mapped back to input-image pixels.
    return { score: best.detection.score, points: best.landmarks.positions };
  } finally {
    image.dispose();
  }
}

function csvHeader() {
  const xs = Array.from({ length: NUM_LANDMARKS }, (_, i) => `x_${i}`);
  const ys = Array.from({ length: NUM_LANDMARKS }, (_, i) => `y_${i}`);
  return ['frame', 'face_id', 'timestamp', 'confidence', 'success', ...xs, ...ys].join(',');
}

function csvRow(frame, fps, face) {
  const timestamp = ((frame - 1) / fps).toFixed(3);
  if (!face) {
    const zeros = new Array(2 * NUM_LANDMARKS).fill('0');
    return [frame, 0, timestamp, '0', 0, ...zeros].join(',');
  }
  const xs = face.points.map((p) => p.x.toFixed(2));
  const ys = face.points.map((p) => p.y.toFixed(2));
  return [frame, 0, timestamp, face.score.toFixed(3), 1, ...xs, ...ys].join(',');
}

// ---------------------------------------------------------------------------

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  const started = performance.now();

  const info = probeVideo(opts.video);
  const fps = opts.fps ?? info.fps;
  if (!fps) throw new Error('could not read the frame rate; pass --fps');
  process.stderr.write(`${opts.video}: ${info.width}x${info.height}, ${fps.toFixed(3)} fps`
    + `${info.frames ? `, ${info.frames} frames` : ''}\n`);

  const api = await loadFaceApi(makeRequire(opts.modules), opts.minConfidence);

  const tmpPath = `${opts.out}.partial`;
  const fd = fs.openSync(tmpPath, 'w');
  let frame = 0;
  let found = 0;
  try {
    fs.writeSync(fd, `${csvHeader()}\n`);
    for await (const rgb of decodeFrames(opts.video, info.width, info.height)) {
      frame += 1;
      const face = await largestFaceLandmarks(api, rgb, info.width, info.height);
      if (face) found += 1;
      fs.writeSync(fd, `${csvRow(frame, fps, face)}\n`);
      if (frame % PROGRESS_EVERY === 0) {
        const secs = (performance.now() - started) / 1000;
        process.stderr.write(`frame ${frame}${info.frames ? `/${info.frames}` : ''}: `
          + `${found} with a face, ${secs.toFixed(1)} s\n`);
      }
    }
  } finally {
    fs.closeSync(fd);
  }
  fs.renameSync(tmpPath, opts.out);

  const secs = (performance.now() - started) / 1000;
  const share = frame ? (100 * found / frame).toFixed(1) : '0.0';
  process.stderr.write(`done: ${frame} frames, face found in ${found} (${share}%), `
    + `${secs.toFixed(1)} s total (${frame ? (1000 * secs / frame).toFixed(0) : 0} ms/frame) -> ${opts.out}\n`);
}

main().catch((err) => {
  process.stderr.write(`error: ${err?.stack ?? err}\n`);
  process.exit(1);
});
