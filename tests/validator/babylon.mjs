// Loads each file named on the command line with Babylon.js's glTF loader (in node, on its
// NullEngine) and checks, printing one line per file:
// - every node of the file is there under its own name (a mesh, a transform node, a bone or
//   a camera), so a script's scene.getNodeByName finds it;
// - every animation is there as an animation group of its own name;
// - played at ten times each, every joint's world position is finite, and with Babylon's own
//   culling a camera following the hips from the side at 2.5 m draws every piece of the body
//   that is in its view.
// Exits 1 on the first file that fails.
import { readFileSync } from 'node:fs';
import { NullEngine } from '@babylonjs/core/Engines/nullEngine.js';
import { Scene } from '@babylonjs/core/scene.js';
import { FreeCamera } from '@babylonjs/core/Cameras/freeCamera.js';
import { Vector3 } from '@babylonjs/core/Maths/math.vector.js';
import { Frustum } from '@babylonjs/core/Maths/math.frustum.js';
import { Engine } from '@babylonjs/core/Engines/engine.js';
import { Logger } from '@babylonjs/core/Misc/logger.js';
import { LoadAssetContainerAsync } from '@babylonjs/core/Loading/sceneLoader.js';
import '@babylonjs/loaders/glTF/2.0/index.js';

Logger.LogLevels = Logger.ErrorLogLevel;
const fail = (file, what) => {
  console.error(`${file}: ${what}`);
  process.exit(1);
};
const engine = new NullEngine();
for (const file of process.argv.slice(2)) {
  const data = readFileSync(file);
  const json = JSON.parse(data.subarray(20, 20 + data.readUInt32LE(12)).toString());
  const scene = new Scene(engine);
  const c = await LoadAssetContainerAsync(new Uint8Array(data), scene, { pluginExtension: '.glb' });
  c.addAllToScene();
  // The file's own camera renders the frames.
  scene.activeCamera = scene.cameras[0];
  if (!scene.activeCamera) fail(file, 'no camera');
  for (const n of json.nodes) {
    if (n.name !== undefined && !scene.getNodeByName(n.name) && !scene.skeletons.some((s) => s.bones.some((b) => b.name === n.name))) {
      fail(file, `no node named ${n.name}: the name did not survive`);
    }
  }
  const groups = scene.animationGroups.map((g) => g.name);
  for (const a of json.animations ?? []) if (!groups.includes(a.name)) fail(file, `no animation group named ${a.name}`);
  const joints = json.skins[0].joints.map((j) => scene.getTransformNodeByName(json.nodes[j].name));
  if (joints.some((j) => !j)) fail(file, 'a joint has no transform node');
  const body = scene.meshes.filter((m) => m.skeleton && m.getTotalVertices() > 0);
  if (body.length === 0) fail(file, 'no skinned mesh');
  const hips = scene.getTransformNodeByName('hips');
  const follow = new FreeCamera('follow', Vector3.Zero(), scene);
  follow.fov = (30 * Math.PI) / 180;
  for (const g of scene.animationGroups) {
    g.start(false);
    for (let k = 0; k <= 9; k++) {
      const t = g.from + ((g.to - g.from) * k) / 9;
      g.goToFrame(t);
      scene.render();
      for (const j of joints) {
        const p = j.getAbsolutePosition();
        if (![p.x, p.y, p.z].every(Number.isFinite)) fail(file, `${g.name}: ${j.name} not finite`);
      }
      // Seen by a camera on the hips, every piece of the body is drawn (culled by its own
      // bounds, as Babylon takes them by default).
      const h = hips.getAbsolutePosition().clone();
      scene.activeCamera = follow;
      follow.position = new Vector3(h.x - 2.5, h.y, h.z);
      follow.setTarget(h);
      scene.render();
      const drawn = scene.getActiveMeshes();
      const active = drawn.data.slice(0, drawn.length);
      const planes = Frustum.GetPlanes(scene.getTransformMatrix());
      for (const m of body) {
        if (active.includes(m)) continue;
        // Culled: wrongly so if any of its skinned vertices is in view.
        const p = m.getPositionData(true, true);
        const world = m.getWorldMatrix();
        for (let i = 0; i < p.length; i += 3) {
          const v = Vector3.TransformCoordinates(new Vector3(p[i], p[i + 1], p[i + 2]), world);
          if (planes.every((f) => f.dotCoordinate(v) >= 0)) fail(file, `${g.name}: Babylon culls ${m.name} at frame ${t.toFixed(1)} while it is in view of a camera on the hips`);
        }
      }
      scene.activeCamera = scene.cameras[0];
    }
    g.stop();
  }
  console.log(`${file}: Babylon.js ${Engine.Version} kept ${json.nodes.length} node names and ${groups.length} animations, and drew the body at every sampled frame`);
  scene.dispose();
}
