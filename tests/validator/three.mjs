// Loads each file named on the command line with three.js's GLTFLoader (in node, as a game's
// web client would) and plays every animation with an AnimationMixer, frame by frame at
// 60 fps. Checks, and prints one line per file:
// - every bone's world transform is finite at every frame of every animation;
// - each clip after `doodle` lasts as its extras say (end - start), and at every frame poses
//   the skeleton as `doodle` does at the same moment (start + t), moved by the clip's
//   `origin` (where it starts on the track), within 0.1 mm;
// - `hips` stays over the `root` bone, which carries the travel; with root motion (a root
//   that rests on the ground) `root` stays on the ground (y = 0);
// - every node's name in the file finds its object by `getObjectByName`;
// - with three.js's own frustum culling as the renderer does it (each skinned primitive's
//   sphere taken once, at the first frame drawn), a camera following the hips from the side
//   at 2.5 m never culls a piece of the body that is in its view, in any animation played
//   from a fresh load.
// Exits 1 on the first file that fails.
import { readFile } from 'node:fs/promises';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const fail = (file, what) => {
  console.error(`${file}: ${what}`);
  process.exit(1);
};

for (const file of process.argv.slice(2)) {
  const data = await readFile(file);
  const buffer = data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength);
  const load = () => new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
  const gltf = await load();
  // The reference (`doodle`) plays on a scene of its own: a mixer writes a property only when
  // its own value changes, so on a shared scene a clip holding still would show the
  // reference's pose instead of its own.
  const other = await load();
  const bonesOf = (g) => {
    const out = [];
    g.scene.traverse((o) => {
      if (o.isBone) out.push(o);
    });
    return out;
  };
  const bones = bonesOf(gltf);
  const otherBones = bonesOf(other);
  if (bones.length === 0) fail(file, 'no bones');
  // Names as written: three.js keeps every node's name from the file (it strips `. : / [ ]`
  // where a name has them), and a script finds each joint by it.
  for (const n of gltf.parser.json.nodes) {
    if (n.name === undefined) continue;
    const o = gltf.scene.getObjectByName(n.name);
    if (!o) fail(file, `getObjectByName('${n.name}') finds nothing: the name did not survive`);
  }
  const pose = (mixer, t, g = gltf, bs = bones) => {
    mixer.setTime(t);
    g.scene.updateMatrixWorld(true);
    return bs.map((b) => new THREE.Vector3().setFromMatrixPosition(b.matrixWorld));
  };
  const whole = gltf.animations.find((a) => a.name === 'doodle');
  const clips = gltf.animations.filter((a) => a !== whole);
  let frames = 0;
  let worst = 0;
  const root = bones.find((b) => b.name === 'root');
  const hips = bones.find((b) => b.name === 'hips');
  if (!root) fail(file, 'no root bone');
  const rootNode = gltf.parser.json.nodes.find((n) => n.name === 'root');
  const rootMoves = (rootNode.translation ?? [0, 0, 0])[1] === 0;
  for (const clip of gltf.animations) {
    // Played once and held at the end, as an engine plays a clip: a frame at the very end (by
    // rounding, a hair past it) is the last pose, not the first one of a loop.
    const play = (mixer, c) => {
      const action = mixer.clipAction(c);
      action.setLoop(THREE.LoopOnce);
      action.clampWhenFinished = true;
      action.play();
    };
    const mixer = new THREE.AnimationMixer(gltf.scene);
    play(mixer, clip);
    const extras = gltf.parser.json.animations.find((a) => a.name === clip.name).extras ?? {};
    let reference = null;
    // A walk cycle (`extras.loop`) is bent to close: it poses near the doodle, not on it.
    if (clip !== whole && whole && !extras.loop) {
      const length = extras.end - extras.start;
      if (!(Math.abs(clip.duration - length) < 1e-4)) fail(file, `${clip.name} lasts ${clip.duration} s, not ${length}`);
      reference = new THREE.AnimationMixer(other.scene);
      play(reference, other.animations.find((a) => a.name === 'doodle'));
    }
    for (let t = 0; t <= clip.duration + 1e-9; t += 1 / 60) {
      let want = null;
      // A clip starts at the origin; `origin` is where that is in the whole animation.
      if (reference) want = pose(reference, extras.start + t, other, otherBones).map((p) => p.sub(new THREE.Vector3(...(extras.origin ?? [0, 0, 0]))));
      const got = pose(mixer, t);
      frames += 1;
      got.forEach((p, k) => {
        if (![p.x, p.y, p.z].every(Number.isFinite)) fail(file, `${clip.name}: ${bones[k].name} not finite at ${t}`);
        if (want) worst = Math.max(worst, p.distanceTo(want[k]));
      });
      const r = got[bones.indexOf(root)];
      if (rootMoves && Math.abs(r.y) > 1e-6) fail(file, `${clip.name}: root off the ground (${r.y}) at ${t}`);
      if (Math.abs(got[bones.indexOf(hips)].z - r.z) > 1e-5) fail(file, `${clip.name}: hips not over root at ${t}`);
    }
    mixer.stopAllAction();
  }
  // Culling, as WebGLRenderer does it: `Frustum.intersectsObject`, which takes a skinned
  // mesh's bounding sphere once, from its bones as they are at the first frame drawn.
  let culled = 0;
  for (const a of gltf.parser.json.animations ?? []) {
    const fresh = await load();
    const meshes = [];
    fresh.scene.traverse((o) => {
      if (o.isSkinnedMesh) meshes.push(o);
    });
    const freshHips = fresh.scene.getObjectByName('hips');
    const clip = fresh.animations.find((c) => c.name === a.name);
    const mixer = new THREE.AnimationMixer(fresh.scene);
    const action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce);
    action.clampWhenFinished = true;
    action.play();
    const camera = new THREE.PerspectiveCamera(30, 16 / 9, 0.05, 100);
    for (let t = 0; t <= clip.duration + 1e-9; t += 1 / 30) {
      mixer.setTime(t);
      fresh.scene.updateMatrixWorld(true);
      const h = new THREE.Vector3().setFromMatrixPosition(freshHips.matrixWorld);
      camera.position.set(h.x - 2.5, h.y, h.z);
      camera.lookAt(h);
      camera.updateMatrixWorld(true);
      const frustum = new THREE.Frustum().setFromProjectionMatrix(
        new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse),
      );
      for (const m of meshes) {
        if (!m.frustumCulled || frustum.intersectsObject(m)) continue;
        // Culled: wrongly so if any of its skinned vertices is in view.
        const pos = m.geometry.attributes.position;
        const v = new THREE.Vector3();
        for (let i = 0; i < pos.count; i++) {
          m.applyBoneTransform(i, v.fromBufferAttribute(pos, i)).applyMatrix4(m.matrixWorld);
          if (frustum.containsPoint(v)) {
            culled += 1;
            fail(file, `${a.name}: three.js culls ${m.name} at ${t.toFixed(3)} s while it is in view of a camera on the hips`);
          }
        }
      }
    }
  }
  // A clip plays the doodle's own keys. What is left is three.js's own: it takes a 16-bit key
  // as it is (a little off unit length) at the key, but normalizes between two equal keys, and
  // the clip and `doodle` meet such a key from either side.
  if (worst > 0.0001) fail(file, `a clip strays ${(worst * 1000).toFixed(3)} mm from doodle`);
  console.log(
    `${file}: three.js ${THREE.REVISION} played ${gltf.animations.length} animations (${clips.length} clips), ` +
      `${frames} frames, ${bones.length} bones${rootMoves ? ', root motion' : ''}; clips within ${(worst * 1000).toFixed(3)} mm of doodle; the body culled at ${culled} frames`,
  );
}
