// Loads each file named on the command line with Babylon.js's glTF loader (in node, on its
// NullEngine) and checks, printing one line per file:
// - every node of the file is there under its own name (a mesh, a transform node, a bone or
//   a camera), so a script's scene.getNodeByName finds it;
// - every animation is there as an animation group of its own name;
// - played at ten times each, every joint's world position is finite.
// Exits 1 on the first file that fails.
import { readFileSync } from 'node:fs';
import { NullEngine } from '@babylonjs/core/Engines/nullEngine.js';
import { Scene } from '@babylonjs/core/scene.js';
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
    }
    g.stop();
  }
  console.log(`${file}: Babylon.js ${Engine.Version} kept ${json.nodes.length} node names and ${groups.length} animations`);
  scene.dispose();
}
