// three_check.mjs: loads a temos-viz glTF export into three.js (Node, no browser) and reports how
// faithfully the motion arrives, against the NPY export of the same motion.
//
// Run (once: npm ci in tests/clients; three is pinned in package.json / package-lock.json):
//   node tests/clients/three_check.mjs --glb F.glb --npy F.npy --units-per-metre U [--times 0,1.5,3]
// F.npy is the NPY export of the same motion (same --seed); U is the MMM units per metre of the
// binary that wrote the files, 1 / kDisplayScale in motion/display_transform.h (640 for 1/640 m,
// 588.2352941 for 1.7 mm). A wrong U shows up as a large error: the fit has no scale.
//
// What it checks, as blender_check.py does: GLTFLoader.parse of the file, its first animation
// played with an AnimationMixer (mixer.setTime(t), updateMatrixWorld); the 21 bone world positions
// against the NPY joints (mirror fixed, x -> -x, and divided by U) at the same times, after ONE
// rigid fit (rotation about the vertical + translation, no scale) over all compared frames, since
// the export turns and moves the motion (face +Z, first root above the origin, floor at 0).
// pose_error and playback_error are the same here (three.js plays the file's key times in
// seconds); blender_check.py has two clocks. Also: floor (lowest joint over all keys), height
// (highest skinned vertex at t = 0, via SkinnedMesh.applyBoneTransform, above that floor; the
// rest mesh's top and extent), facing at t = 0 (as display_facing in motion/export_frame.h;
// should be +Z), keys and duration.
// Output: one line "CLIENT_RESULT {json}", exit 0; any failure prints a message and exits 1.
//
// three.js renames nodes with PropertyBinding.sanitizeNodeName ("Elbow.L" becomes "ElbowL": '.'
// is reserved in track paths); the glTF name stays in userData.name, which is what we look up.
import { readFileSync, existsSync } from 'node:fs';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const JOINTS = ['Pelvis', 'Spine', 'Chest', 'Neck', 'Head', 'Shoulder.L', 'Elbow.L', 'Wrist.L',
  'Shoulder.R', 'Elbow.R', 'Wrist.R', 'Hip.L', 'Knee.L', 'Ankle.L', 'Heel.L', 'Toe.L',
  'Hip.R', 'Knee.R', 'Ankle.R', 'Heel.R', 'Toe.R'];  // MMM order, motion/skeleton.cpp
const [LH, RH, LS, RS] = [11, 16, 5, 8];
const NPY_FPS = 100;

function fail(message) {
  console.error(`three_check.mjs: FAILED: ${message}`);
  process.exit(1);
}

function parseArgs(argv) {
  const a = {};
  for (let i = 0; i < argv.length; i += 2) {
    const key = argv[i], value = argv[i + 1];
    if (!['--glb', '--npy', '--units-per-metre', '--times'].includes(key) || value === undefined)
      fail(`usage: node three_check.mjs --glb F.glb --npy F.npy --units-per-metre U [--times 0,1.5,3] (at ${key})`);
    a[key.slice(2)] = value;
  }
  if (!a.glb || !a.npy || !a['units-per-metre']) fail('--glb, --npy and --units-per-metre are required');
  a.unitsPerMetre = Number(a['units-per-metre']);
  if (!(a.unitsPerMetre > 0)) fail('--units-per-metre must be a positive number');
  for (const f of [a.glb, a.npy]) if (!existsSync(f)) fail(`${f}: no such file`);
  return a;
}

// ---- NPY reference (same maths as blender_check.py) ----

// [T][21] arrays of [x, y, z] metres in the export frame. Format: magic, version, header length
// (u16 for v1, u32 for v2/3), a Python dict literal, then the data in C order.
function loadNpyMetres(path, unitsPerMetre) {
  const b = readFileSync(path);
  if (b.toString('latin1', 0, 6) !== '\x93NUMPY') fail(`${path}: not an NPY file`);
  const major = b[6];
  const headerLen = major === 1 ? b.readUInt16LE(8) : b.readUInt32LE(8);
  const start = major === 1 ? 10 : 12;
  const header = b.toString('latin1', start, start + headerLen);
  const descr = /'descr':\s*'([^']+)'/.exec(header)?.[1];
  const fortran = /'fortran_order':\s*(True|False)/.exec(header)?.[1];
  const shape = (/'shape':\s*\(([^)]*)\)/.exec(header)?.[1] ?? '').split(',').filter((s) => s.trim()).map(Number);
  if (fortran !== 'False') fail(`${path}: Fortran order is not supported`);
  if (descr !== '<f8' && descr !== '<f4') fail(`${path}: dtype ${descr}, expected <f8`);
  // [N,T,21,3]: the glTF plays its first animation, sample 0 (the first T*63 values).
  if (!(shape.length === 3 || shape.length === 4) || shape.at(-1) !== 3 || shape.at(-2) !== 21)
    fail(`${path}: expected [T,21,3] joints, got [${shape}]`);
  const frames = shape.at(-3);
  const size = descr === '<f8' ? 8 : 4;
  const at = (i) => (size === 8 ? b.readDoubleLE(start + headerLen + 8 * i) : b.readFloatLE(start + headerLen + 4 * i));
  const out = [];
  for (let f = 0; f < frames; f++) {
    const joints = [];
    for (let j = 0; j < 21; j++) {
      const i = (f * 21 + j) * 3;
      // The TEMOS frame is a mirror image: display = (-x, y, z) * scale.
      joints.push([-at(i) / unitsPerMetre, at(i + 1) / unitsPerMetre, at(i + 2) / unitsPerMetre]);
    }
    out.push(joints);
  }
  return out;
}

function npyAt(npy, t) {
  const f = Math.min(Math.max(t * NPY_FPS, 0), npy.length - 1);
  const i = Math.min(Math.floor(f), npy.length - 2), w = f - i;
  return npy[i].map((p, j) => p.map((v, k) => (1 - w) * v + w * npy[i + 1][j][k]));
}

function defaultTimes(duration) {
  // 9 times on the 0.08 s grid of the 12.5 fps source (keys of 12.5 and 25 fps exports).
  const ts = new Set();
  for (let i = 0; i <= 8; i++) ts.add(+Math.min(Math.round((duration * i) / 8 / 0.08) * 0.08, duration).toFixed(6));
  return [...ts].sort((x, y) => x - y);
}

// Rotation about Y (x' = c x + s z, z' = -s x + c z) + translation mapping ref onto got.
function rigidFit(ref, got) {
  const mean = (ps) => [0, 1, 2].map((k) => ps.reduce((s, p) => s + p[k], 0) / ps.length);
  const ca = mean(ref), cb = mean(got);
  let num = 0, den = 0;
  ref.forEach((p, i) => {
    const a = [p[0] - ca[0], p[2] - ca[2]], b = [got[i][0] - cb[0], got[i][2] - cb[2]];
    num += b[0] * a[1] - b[1] * a[0];
    den += b[0] * a[0] + b[1] * a[1];
  });
  const yaw = Math.atan2(num, den), c = Math.cos(yaw), s = Math.sin(yaw);
  const rot = (p) => [c * p[0] + s * p[2], p[1], -s * p[0] + c * p[2]];
  const rca = rot(ca);
  const tr = [cb[0] - rca[0], cb[1] - rca[1], cb[2] - rca[2]];
  return { apply: (p) => rot(p).map((v, k) => v + tr[k]), yaw, tr };
}

function errors(refFrames, gotFrames, times) {
  const ref = refFrames.flat(), got = gotFrames.flat();
  const fit = rigidFit(ref, got);
  const d = ref.map((p, i) => Math.hypot(...fit.apply(p).map((v, k) => v - got[i][k])));
  const worst = d.indexOf(Math.max(...d));
  return {
    max_m: d[worst], mean_m: d.reduce((s, v) => s + v, 0) / d.length,
    worst_joint: JOINTS[worst % 21], worst_time_s: times[Math.floor(worst / 21)],
    fit_yaw_deg: (fit.yaw * 180) / Math.PI, fit_translation_m: fit.tr,
  };
}

function facing(j) {
  const across = [0, 1, 2].map((k) => j[LH][k] - j[RH][k] + j[LS][k] - j[RS][k]);
  const f = [-across[2], 0, across[0]];  // across x up
  const len = Math.hypot(...f);
  return [f.map((v) => v / len), (Math.atan2(f[0], f[2]) * 180) / Math.PI];
}

// ---- three.js side ----

function parseGlb(path) {
  const bytes = readFileSync(path);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const npy = loadNpyMetres(args.npy, args.unitsPerMetre);
  const npyDuration = (npy.length - 1) / NPY_FPS;
  const times = args.times ? args.times.split(',').map(Number) : defaultTimes(npyDuration);
  if (times.some((t) => !(t >= 0 && t <= npyDuration + 1e-9))) fail(`--times must lie in 0..${npyDuration} s`);

  const gltf = await parseGlb(args.glb);
  const root = gltf.scene;
  const bones = JOINTS.map((name) => {
    let found = null;
    root.traverse((o) => { if (o.isBone && o.userData.name === name) found = o; });
    if (!found) fail(`no bone with glTF name ${name}`);
    return found;
  });
  const renamed = Object.fromEntries(bones.filter((b) => b.name !== b.userData.name).map((b) => [b.userData.name, b.name]));
  const meshes = [];
  root.traverse((o) => { if (o.isSkinnedMesh) meshes.push(o); });
  if (meshes.length === 0) fail('no skinned mesh');
  const clip = gltf.animations[0];
  if (!clip) fail('no animation');

  const mixer = new THREE.AnimationMixer(root);
  const action = mixer.clipAction(clip);
  // LoopOnce + clamp: with the default LoopRepeat, t = duration wraps to the first pose. A
  // finished LoopOnce action pauses, so every sample resets it before setTime.
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  const jointsAt = (t) => {
    action.reset().play();
    mixer.setTime(t);
    root.updateMatrixWorld(true);
    return bones.map((b) => b.getWorldPosition(new THREE.Vector3()).toArray());
  };

  const keys = [...new Set(clip.tracks.flatMap((tr) => Array.from(tr.times)))].sort((x, y) => x - y);
  const first = keys[0], last = keys.at(-1);
  // three.js keeps the file's key times in seconds: the key clock is the playback clock.
  const keyClock = (t) => t;

  const ref = times.map((t) => npyAt(npy, t));
  const pose = times.map((t) => jointsAt(keyClock(t)));
  const play = times.map((t) => jointsAt(t));
  const floor = Math.min(...keys.map((t) => Math.min(...jointsAt(t).map((p) => p[1]))));

  const j0 = jointsAt(first);  // also leaves the pose at t = 0 for the mesh
  const [face, faceYaw] = facing(j0);
  let posedMax = -Infinity, restMin = Infinity, restMax = -Infinity;
  const v = new THREE.Vector3();
  for (const m of meshes) {
    const pos = m.geometry.attributes.position;
    for (let i = 0; i < pos.count; i++) {
      v.fromBufferAttribute(pos, i).applyMatrix4(m.matrixWorld);
      restMin = Math.min(restMin, v.y);
      restMax = Math.max(restMax, v.y);
      m.applyBoneTransform(i, v.fromBufferAttribute(pos, i)).applyMatrix4(m.matrixWorld);
      posedMax = Math.max(posedMax, v.y);
    }
  }

  const result = {
    client: `three.js r${THREE.REVISION} (node ${process.versions.node})`,
    file: args.glb,
    times_s: times,
    pose_error: errors(ref, pose, times),
    playback_error: errors(ref, play, times),
    floor_m: floor,
    height: {
      mesh_t0_m: posedMax - floor, joints_t0_m: Math.max(...j0.map((p) => p[1])) - floor,
      rest_mesh_extent_m: restMax - restMin, rest_mesh_max_y_m: restMax, rest_mesh_min_y_m: restMin,
    },
    facing_t0: face, facing_yaw_deg: faceYaw,
    keys: keys.length, first_key_s: first, last_key_s: last,
    clip: clip.name, clip_duration_s: clip.duration,
    key_rate: (keys.length - 1) / (last - first),
    duration_played_s: last - first,
    npy_duration_s: npyDuration,
    file_key_span_s: last - first,
    renamed_bones: renamed,
  };
  console.log('CLIENT_RESULT ' + JSON.stringify(result));
}

main().catch((e) => fail(e?.stack ?? e));
