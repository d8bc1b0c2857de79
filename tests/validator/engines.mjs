// Every file named on the command line, loaded in three.js and in Babylon.js in headless
// Chromium (software WebGL), each engine with its default settings and its own glTF loader,
// every animation played and drawn at ten times by a camera that follows the hips from the
// side. Checks, and prints one line per file:
// - the body's ink is on the picture at every sampled frame, every pixel of it: the world
//   layers hidden, the frame drawn as the engine draws it by default has as many ink pixels as
//   with culling turned off for the body, so neither engine culls a piece of it in view
//   anywhere along its walk;
// - every joint, read back from the engine, is within 1 mm of where a reader written here
//   from the glTF specification puts it (node TRS, linear and spherical-linear keys);
// - every node is there under its name as written;
// - no error on the page or its console.
// Exits 1 on the first failure.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
const modules = join(here, 'node_modules');
const fail = (what) => {
  console.error(what);
  process.exit(1);
};

// --- The specification's reader: nodes, their parents, and each animation sampled at t.
function readGlb(bytes) {
  const json = JSON.parse(bytes.subarray(20, 20 + bytes.readUInt32LE(12)).toString());
  const at = 20 + bytes.readUInt32LE(12);
  const bin = bytes.subarray(at + 8, at + 8 + bytes.readUInt32LE(at));
  const accessor = (i) => {
    const a = json.accessors[i];
    const v = json.bufferViews[a.bufferView];
    const n = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 }[a.type];
    const size = { 5126: 4, 5123: 2, 5122: 2, 5121: 1, 5120: 1 }[a.componentType];
    const stride = v.byteStride ?? n * size;
    const out = [];
    for (let k = 0; k < a.count; k++) {
      const e = [];
      for (let c = 0; c < n; c++) {
        const o = (v.byteOffset ?? 0) + (a.byteOffset ?? 0) + k * stride + c * size;
        let x;
        switch (a.componentType) {
          case 5126: x = bin.readFloatLE(o); break;
          case 5122: x = bin.readInt16LE(o); if (a.normalized) x = Math.max(x / 32767, -1); break;
          case 5123: x = bin.readUInt16LE(o); if (a.normalized) x /= 65535; break;
          case 5121: x = bin.readUInt8(o); if (a.normalized) x /= 255; break;
          default: x = bin.readInt8(o); if (a.normalized) x = Math.max(x / 127, -1);
        }
        e.push(x);
      }
      out.push(e);
    }
    return out;
  };
  const parent = json.nodes.map(() => -1);
  json.nodes.forEach((n, i) => (n.children ?? []).forEach((c) => (parent[c] = i)));
  return { json, accessor, parent };
}

const slerp = (a, b, u) => {
  let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const s = d < 0 ? -1 : 1;
  d *= s;
  if (d > 0.9995) {
    const q = a.map((x, k) => x + (s * b[k] - x) * u);
    const l = Math.hypot(...q);
    return q.map((x) => x / l);
  }
  const th = Math.acos(d);
  const [wa, wb] = [Math.sin((1 - u) * th) / Math.sin(th), (s * Math.sin(u * th)) / Math.sin(th)];
  return a.map((x, k) => wa * x + wb * b[k]);
};

// World positions of every node at `t` of animation `index`.
function worldAt(g, index, t) {
  const trs = g.json.nodes.map((n) => ({ t: n.translation ?? [0, 0, 0], r: n.rotation ?? [0, 0, 0, 1], s: n.scale ?? [1, 1, 1] }));
  const anim = g.json.animations[index];
  for (const ch of anim.channels) {
    const s = anim.samplers[ch.sampler];
    const times = g.accessor(s.input).map((e) => e[0]);
    const values = g.accessor(s.output);
    let k = times.findIndex((x) => x > t);
    if (k < 0) k = times.length - 1;
    const a = Math.max(k - 1, 0);
    const u = times[k] > times[a] ? Math.min(Math.max((t - times[a]) / (times[k] - times[a]), 0), 1) : 0;
    const step = s.interpolation === 'STEP';
    const v = ch.target.path === 'rotation'
      ? (step ? values[a] : slerp(values[a], values[k], u))
      : values[a].map((x, c) => (step ? x : x + (values[k][c] - x) * u));
    if (ch.target.path === 'translation') trs[ch.target.node].t = v;
    if (ch.target.path === 'rotation') trs[ch.target.node].r = v;
    if (ch.target.path === 'scale') trs[ch.target.node].s = v;
  }
  const local = (n) => {
    const [x, y, z, w] = trs[n].r;
    const [sx, sy, sz] = trs[n].s;
    return [
      [(1 - 2 * (y * y + z * z)) * sx, 2 * (x * y + z * w) * sx, 2 * (x * z - y * w) * sx, 0],
      [2 * (x * y - z * w) * sy, (1 - 2 * (x * x + z * z)) * sy, 2 * (y * z + x * w) * sy, 0],
      [2 * (x * z + y * w) * sz, 2 * (y * z - x * w) * sz, (1 - 2 * (x * x + y * y)) * sz, 0],
      [...trs[n].t, 1],
    ];
  };
  const mul = (a, b) => b.map((col) => [0, 1, 2, 3].map((r) => a[0][r] * col[0] + a[1][r] * col[1] + a[2][r] * col[2] + a[3][r] * col[3]));
  const world = [];
  const resolve = (n) => world[n] ?? (world[n] = g.parent[n] < 0 ? local(n) : mul(resolve(g.parent[n]), local(n)));
  return g.json.nodes.map((_, n) => resolve(n)[3].slice(0, 3));
}

// --- The page: both engines, as a game's web client loads them.
const page = `<!doctype html><html><body style="margin:0;background:#fff">
<canvas id="three" width="480" height="270"></canvas><canvas id="babylon" width="480" height="270"></canvas>
<script type="importmap">{"imports": {
  "three": "/m/three/build/three.module.js", "three/addons/": "/m/three/examples/jsm/",
  "@babylonjs/core/": "/m/@babylonjs/core/", "@babylonjs/loaders/": "/m/@babylonjs/loaders/",
  "babylonjs-gltf2interface": "/empty.js"}}</script>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { Engine } from '@babylonjs/core/Engines/engine.js';
import { Scene } from '@babylonjs/core/scene.js';
import { FreeCamera } from '@babylonjs/core/Cameras/freeCamera.js';
import { HemisphericLight } from '@babylonjs/core/Lights/hemisphericLight.js';
import { Vector3, Color4 } from '@babylonjs/core/Maths/math.js';
import { LoadAssetContainerAsync } from '@babylonjs/core/Loading/sceneLoader.js';
import '@babylonjs/loaders/glTF/2.0/index.js';

// Dark pixels (ink) in a canvas, read through a 2D copy.
const ink = (canvas) => {
  const c = document.createElement('canvas');
  [c.width, c.height] = [canvas.width, canvas.height];
  const x = c.getContext('2d');
  x.drawImage(canvas, 0, 0);
  const d = x.getImageData(0, 0, c.width, c.height).data;
  let n = 0;
  for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] < 3 * 160 && d[i + 3] > 0) n++;
  return n;
};

window.three = async (bytes, index, plan) => {
  const canvas = document.getElementById('three');
  const renderer = new THREE.WebGLRenderer({ canvas, preserveDrawingBuffer: true });
  renderer.setClearColor(0xffffff, 1);
  const gltf = await new Promise((res, rej) => new GLTFLoader().parse(new Uint8Array(bytes).buffer, '', res, rej));
  const scene = new THREE.Scene();
  scene.add(gltf.scene);
  const camera = new THREE.PerspectiveCamera(40, 16 / 9, 0.05, 200);
  const names = gltf.parser.json.nodes.map((n) => n.name).filter((n) => n !== undefined);
  const missing = names.filter((n) => !gltf.scene.getObjectByName(n));
  const clip = gltf.animations.find((a) => a.name === gltf.parser.json.animations[index].name);
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce);
  action.clampWhenFinished = true;
  action.play();
  // The body alone: the world layers' ink would hide a body that is not drawn.
  const body = [];
  gltf.scene.traverse((o) => {
    if (o.isSkinnedMesh) body.push(o);
    else if (o.isMesh) o.visible = false;
  });
  const out = [];
  for (const { t, eye, at } of plan) {
    mixer.setTime(t);
    camera.position.set(...eye);
    camera.lookAt(...at);
    body.forEach((m) => (m.frustumCulled = false));
    renderer.render(scene, camera);
    const all = ink(canvas);
    body.forEach((m) => (m.frustumCulled = true));
    renderer.render(scene, camera);
    const joints = {};
    gltf.scene.updateMatrixWorld(true);
    for (const n of names) {
      const o = gltf.scene.getObjectByName(n);
      if (o) joints[n] = new THREE.Vector3().setFromMatrixPosition(o.matrixWorld).toArray();
    }
    out.push({ t, ink: ink(canvas), all, joints });
  }
  renderer.dispose();
  return { missing, out };
};

window.babylon = async (bytes, index, plan) => {
  const canvas = document.getElementById('babylon');
  const engine = new Engine(canvas, false, { preserveDrawingBuffer: true });
  const scene = new Scene(engine);
  scene.clearColor = new Color4(1, 1, 1, 1);
  new HemisphericLight('light', new Vector3(0, 1, 0), scene);
  const c = await LoadAssetContainerAsync(new Uint8Array(bytes), scene, { pluginExtension: '.glb' });
  c.addAllToScene();
  const camera = new FreeCamera('follow', Vector3.Zero(), scene);
  camera.fov = (40 * Math.PI) / 180;
  camera.minZ = 0.05;
  scene.activeCamera = camera;
  // Babylon compiles its shaders in the background and draws a mesh once they are ready, as
  // a game's first frames do.
  await scene.whenReadyAsync();
  // The loader turns glTF's right-handed frame into Babylon's under a root node: positions
  // are compared, and the camera placed, in the file's own frame under it.
  const root = scene.getMeshByName('__root__');
  const toWorld = (p) => Vector3.TransformCoordinates(Vector3.FromArray(p), root.computeWorldMatrix(true));
  const toFile = (p) => Vector3.TransformCoordinates(p, root.computeWorldMatrix(true).clone().invert());
  const byName = (n) => scene.getTransformNodeByName(n) ?? scene.getMeshByName(n) ?? scene.getCameraByName(n);
  const body = scene.meshes.filter((m) => m.skeleton);
  for (const m of scene.meshes) if (!m.skeleton && m.getTotalVertices() > 0) m.isVisible = false;
  const group = scene.animationGroups.find((g) => g.name === window.animationNames[index]);
  for (const g of scene.animationGroups) g.stop();
  group.start(false);
  group.pause();
  const out = [];
  for (const { t, eye, at } of plan) {
    group.goToFrame(group.from + t * 60);
    camera.position = toWorld(eye);
    camera.setTarget(toWorld(at));
    body.forEach((m) => (m.alwaysSelectAsActiveMesh = true));
    scene.render();
    const all = ink(canvas);
    body.forEach((m) => (m.alwaysSelectAsActiveMesh = false));
    scene.render();
    const joints = {};
    for (const n of window.nodeNames) {
      const o = byName(n);
      if (o && o.getAbsolutePosition) joints[n] = toFile(o.computeWorldMatrix(true).getTranslation()).asArray();
    }
    out.push({ t, ink: ink(canvas), all, joints });
  }
  const missing = window.nodeNames.filter((n) => !byName(n) && !scene.skeletons.some((s) => s.bones.some((b) => b.name === n)));
  scene.dispose();
  engine.dispose();
  return { missing, out };
};
window.ready = true;
</script></body></html>`;

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--no-first-run', '--disable-background-networking'],
});
try {
  // One page for every file: the engines' modules load once.
  const context = await browser.newContext({ viewport: { width: 1000, height: 300 } });
  const tab = await context.newPage();
  const errors = [];
    tab.on('pageerror', (e) => errors.push(String(e)));
    tab.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    await tab.route('http://engines.test/**', (route) => {
      const path = new URL(route.request().url()).pathname;
      if (path === '/') return route.fulfill({ contentType: 'text/html', body: page });
      if (path === '/empty.js') return route.fulfill({ contentType: 'text/javascript', body: 'export {};' });
      if (path.startsWith('/m/')) {
        try {
          return route.fulfill({ contentType: 'text/javascript', body: readFileSync(join(modules, path.slice(3))) });
        } catch {
          return route.fulfill({ status: 404, body: '' });
        }
      }
      return route.fulfill({ status: 404, body: '' });
    });
  await tab.goto('http://engines.test/');
  await tab.waitForFunction(() => window.ready === true, null, { timeout: 60000 });
  for (const file of process.argv.slice(2)) {
    const bytes = readFileSync(file);
    const g = readGlb(bytes);
    let worstThree = 0;
    let worstBabylon = 0;
    errors.length = 0;
    const nodeNames = g.json.nodes.map((n) => n.name).filter((n) => n !== undefined);
    await tab.evaluate(([a, n]) => { window.animationNames = a; window.nodeNames = n; }, [g.json.animations.map((a) => a.name), nodeNames]);
    const hips = g.json.nodes.findIndex((n) => n.name === 'hips');
    const joints = g.json.skins[0].joints.map((j) => g.json.nodes[j].name);
    let frames = 0;
    for (let index = 0; index < g.json.animations.length; index++) {
      const a = g.json.animations[index];
      const end = Math.max(...a.samplers.map((s) => g.json.accessors[s.input].max[0]));
      // Ten times on whole frames, first to last, and the spec's pose and camera at each.
      const plan = [...Array(10).keys()].map((k) => {
        const t = Math.round(((end * k) / 9) * 60) / 60;
        const w = worldAt(g, index, t);
        const h = w[hips];
        return { t, want: w, eye: [h[0] - 4, h[1], h[2]], at: h };
      });
      for (const engine of ['three', 'babylon']) {
        const got = await tab.evaluate(([e, b, i, p]) => window[e](b, i, p), [engine, [...bytes], index, plan.map(({ t, eye, at }) => ({ t, eye, at }))]);
        if (got.missing.length) fail(`${file}: ${engine}: no node named ${got.missing.join(', ')}`);
        got.out.forEach((f, k) => {
          if (f.all < 50) fail(`${file}: ${a.name}: the body is off ${engine}'s picture at ${f.t.toFixed(3)} s (${f.all} pixels)`);
          if (f.ink !== f.all) fail(`${file}: ${a.name}: ${engine} draws ${f.ink} of the body's ${f.all} pixels at ${f.t.toFixed(3)} s with its default culling`);
          for (const n of joints) {
            const p = f.joints[n];
            const q = plan[k].want[g.json.nodes.findIndex((x) => x.name === n)];
            if (!p) fail(`${file}: ${engine}: joint ${n} not found`);
            const d = Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
            if (engine === 'three') worstThree = Math.max(worstThree, d);
            else worstBabylon = Math.max(worstBabylon, d);
            if (!(d <= 0.001)) fail(`${file}: ${a.name}: ${engine} puts ${n} ${(d * 1000).toFixed(3)} mm from the specification's reader at ${f.t.toFixed(3)} s`);
          }
        });
        frames += got.out.length;
      }
    }
    if (errors.length) fail(`${file}: errors on the page: ${errors.slice(0, 3).join(' | ')}`);
    console.log(`${file}: three.js and Babylon.js in Chromium drew the body at all ${frames} sampled frames of ${g.json.animations.length} animations; joints within ${(worstThree * 1000).toFixed(3)} mm (three.js) and ${(worstBabylon * 1000).toFixed(3)} mm (Babylon.js) of the specification's reader`);
  }
  await context.close();
} finally {
  await browser.close();
}
