// Skins a glTF/GLB file with three.js (GLTFLoader, AnimationMixer, SkinnedMesh) and prints every
// mesh primitive's world-space vertex positions at the requested animation times, as JSON:
// {"samples": [{"animation": A, "time": T, "meshes": [{"node": N, "primitive": P, "positions": [x, y, z, ...]}]}]}
// Usage: NODE_PATH="$(npm root -g)" node tests/support/three_skin.mjs FILE SAMPLES.json
// where SAMPLES.json is [[animation index (null for the rest pose), time], ...].
// Exit status 3 when three is not installed.
// Images and textures are left out before loading (Node has no image decoder; they do not move
// vertices). Meshes are listed by glTF node index, then primitive index.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const require = createRequire(import.meta.url);
let THREE, GLTFLoader;
try {
  // The main entry is build/three.cjs; the loader imports the ES module beside it.
  const root = path.dirname(path.dirname(require.resolve('three')));
  THREE = await import(pathToFileURL(path.join(root, 'build/three.module.js')).href);
  ({ GLTFLoader } = await import(
    pathToFileURL(path.join(root, 'examples/jsm/loaders/GLTFLoader.js')).href
  ));
} catch (e) {
  console.log(JSON.stringify({ unavailable: String(e) }));
  process.exit(3);
}

// three's FileLoader reports progress with the browser's ProgressEvent, which Node lacks.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

const [file, samplesFile] = process.argv.slice(2);
const samples = JSON.parse(readFileSync(samplesFile, 'utf8'));
const json = gltfJson(file);
const gltf = await new GLTFLoader().parseAsync(JSON.stringify(json), '');
const meshes = listMeshes(gltf);
const mixer = new THREE.AnimationMixer(gltf.scene);
const actions = gltf.animations.map((clip) => {
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce);
  action.clampWhenFinished = true;
  return action;
});

const out = [];
for (const [animation, time] of samples) {
  mixer.stopAllAction();
  if (animation !== null) actions[animation].reset().play();
  mixer.setTime(time);
  // glTF rotations are unit quaternions; three.js keeps a key's quaternion as stored (SimpleSkin's
  // keys have norm 0.99985, which would shrink its matrices by 3e-4), so normalize as the spec says.
  gltf.scene.traverse((object) => object.quaternion.normalize());
  gltf.scene.updateMatrixWorld(true);
  out.push({ animation, time, meshes: meshes.map(worldPositions) });
}
console.log(JSON.stringify({ samples: out }));

// The glTF JSON of `file` with every buffer as a data URI and no images or textures.
function gltfJson(file) {
  const bytes = readFileSync(file);
  let json;
  let bin = null;
  if (bytes.readUInt32LE(0) === 0x46546c67) {
    const jsonLength = bytes.readUInt32LE(12);
    json = JSON.parse(bytes.subarray(20, 20 + jsonLength).toString('utf8'));
    const binStart = 20 + jsonLength;
    if (binStart + 8 <= bytes.length) {
      const binLength = bytes.readUInt32LE(binStart);
      bin = bytes.subarray(binStart + 8, binStart + 8 + binLength);
    }
  } else {
    json = JSON.parse(bytes.toString('utf8'));
  }
  const dataUri = (b) => 'data:application/octet-stream;base64,' + Buffer.from(b).toString('base64');
  for (const buffer of json.buffers ?? []) {
    if (buffer.uri === undefined) {
      buffer.uri = dataUri(bin);
    } else if (!buffer.uri.startsWith('data:')) {
      buffer.uri = dataUri(readFileSync(path.join(path.dirname(file), decodeURIComponent(buffer.uri))));
    }
  }
  delete json.images;
  delete json.textures;
  delete json.samplers;
  json.materials = (json.materials ?? []).map(() => ({}));
  return json;
}

// Every mesh primitive of the scene with its glTF node index and primitive index, in that order.
function listMeshes(gltf) {
  const found = [];
  gltf.scene.traverse((object) => {
    if (!object.isMesh) return;
    const own = gltf.parser.associations.get(object) ?? {};
    const node = own.nodes ?? gltf.parser.associations.get(object.parent)?.nodes;
    found.push({ object, node, primitive: own.primitives ?? 0 });
  });
  found.sort((a, b) => a.node - b.node || a.primitive - b.primitive);
  return found;
}

// World-space positions of one mesh primitive at the current pose.
function worldPositions({ object, node, primitive }) {
  const position = object.geometry.attributes.position;
  const v = new THREE.Vector3();
  const positions = [];
  for (let i = 0; i < position.count; i++) {
    v.fromBufferAttribute(position, i);
    if (object.isSkinnedMesh) object.applyBoneTransform(i, v);
    v.applyMatrix4(object.matrixWorld);
    positions.push(v.x, v.y, v.z);
  }
  return { node, primitive, positions };
}
