// Runs glTF-Transform's `resample` (its default tolerance, 1e-4) over each file named after the
// first argument, and prints how many animation keys it drops. Exits 1 if it drops the first
// argument's percentage of a file's keys or more: a lean file leaves it nothing to do.
import { Logger, NodeIO } from '@gltf-transform/core';
import { resample } from '@gltf-transform/functions';

const [limit, ...files] = process.argv.slice(2);
const io = new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR));
const keys = (doc) =>
  doc
    .getRoot()
    .listAnimations()
    .flatMap((a) => a.listSamplers())
    .reduce((n, s) => n + s.getInput().getCount(), 0);
let bad = 0;
for (const file of files) {
  const doc = await io.read(file);
  const before = keys(doc);
  await doc.transform(resample());
  const after = keys(doc);
  const dropped = before - after;
  const percent = before > 0 ? (100 * dropped) / before : 0;
  console.log(`${file}: resample drops ${dropped} of ${before} keys (${percent.toFixed(2)}%)`);
  if (percent >= Number(limit)) bad += 1;
}
process.exit(bad > 0 ? 1 : 0);
