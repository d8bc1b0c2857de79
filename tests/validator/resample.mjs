// Runs glTF-Transform's `resample` (its default tolerance, 1e-4) over each file named after the
// first two arguments, and prints how many animation keys it drops. Resample assumes readers
// that slerp; Blender interpolates quaternion components one by one, for which our files keep
// neighbouring rotations within 20° even on a turn of steady speed (a flip), and resample drops
// those keys. So the keys it drops where the keys either side are more than 20° apart are
// counted apart (by its walk written out, which must drop as many keys as it does).
// Exits 1 if a file loses the first argument's percentage of its keys or more, or the second
// argument's percentage beyond those needed for the 20° spans and the clips' cut frames.
import { Logger, NodeIO } from '@gltf-transform/core';
import { resample } from '@gltf-transform/functions';

const [limit, beyond, ...files] = process.argv.slice(2).map((a, k) => (k < 2 ? Number(a) : a));
const io = new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR));
const samplers = (doc) => doc.getRoot().listAnimations().flatMap((a) => a.listChannels());
const keys = (doc) => samplers(doc).reduce((n, c) => n + c.getSampler().getInput().getCount(), 0);
// Resample's own walk (keyframe-resample's resampleDebug, written out): which keys it drops,
// and of those, how many it drops where the last kept key and the next are more than 20° apart.
const slerp = (a, b, t) => {
  let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const s = d < 0 ? -1 : 1;
  d = Math.abs(d);
  let [k0, k1] = [1 - t, t];
  if (1 - d > 1e-6) {
    const w = Math.acos(d);
    [k0, k1] = [Math.sin((1 - t) * w) / Math.sin(w), Math.sin(t * w) / Math.sin(w)];
  }
  return a.map((x, i) => k0 * x + k1 * s * b[i]);
};
// The times the clips are cut at (each clip's `start` and `end` in the `doodle` animation's
// seconds): with `--clips` every channel of `doodle` keys them, so that each clip holds the
// doodle's own keys there, and resample drops those where they lie on a line.
const cutTimes = (doc) =>
  doc
    .getRoot()
    .listAnimations()
    .flatMap((a) => {
      const e = a.getExtras();
      return typeof e.start === 'number' && typeof e.end === 'number' ? [e.start, e.end] : [];
    });
const walk = (doc) => {
  let [dropped, wide, cuts] = [0, 0, 0];
  const cutAt = cutTimes(doc);
  for (const animation of doc.getRoot().listAnimations()) {
    const doodle = animation.getName() === 'doodle';
    for (const c of animation.listChannels()) {
      const rotation = c.getTargetPath() === 'rotation';
      const input = c.getSampler().getInput();
      const out = c.getSampler().getOutput();
      const t = (k) => input.getScalar(k);
      const v = (k) => out.getElement(k, new Array(out.getElementSize()).fill(0));
      let last = 0;
      for (let i = 1; i + 1 < input.getCount(); i++) {
        const [a, x, b] = [v(last), v(i), v(i + 1)];
        const u = (t(i) - t(last)) / (t(i + 1) - t(last));
        const s = rotation ? slerp(a, b, u) : a.map((y, k) => y + (b[k] - y) * u);
        if (s.every((y, k) => Math.abs(y - x[k]) <= 1e-4)) {
          dropped += 1;
          const dot = rotation ? Math.min(1, Math.abs(a.reduce((n, y, k) => n + y * b[k], 0))) : 1;
          if ((2 * Math.acos(dot) * 180) / Math.PI > 20) wide += 1;
          else if (doodle && cutAt.some((ct) => Math.abs(ct - t(i)) < 1e-6)) cuts += 1;
        } else {
          last = i;
        }
      }
    }
  }
  return { dropped, wide, cuts };
};
let bad = 0;
for (const file of files) {
  const doc = await io.read(file);
  const before = keys(doc);
  const ours = walk(doc);
  await doc.transform(resample());
  const dropped = before - keys(doc);
  if (dropped !== ours.dropped) {
    console.error(`${file}: resample dropped ${dropped} keys, its walk written out ${ours.dropped}`);
    bad += 1;
  }
  const forBlender = ours.wide;
  const pct = (x) => (before > 0 ? (100 * x) / before : 0);
  const forClips = ours.cuts ? `, ${ours.cuts} at the clips' cut frames` : '';
  console.log(
    `${file}: resample drops ${dropped} of ${before} keys (${pct(dropped).toFixed(2)}%), ` +
      `${forBlender} of them kept for rotation spans within 20°${forClips}`,
  );
  if (pct(dropped) >= limit || pct(dropped - forBlender - ours.cuts) >= beyond) bad += 1;
}
process.exit(bad > 0 ? 1 : 0);
