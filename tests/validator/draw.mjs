// The drawing page in a real browser: Debian's Chromium, headless, driven by playwright-core
// with real pointer events (through the DevTools protocol, a pen with pressure for some
// strokes). It draws the walker of examples/walker.json stroke by stroke at its own pace,
// sets the ground, checks the rig read live at each pen-up (bones and labels on the page, the
// live region's words), the doodle labelled while it is drawn, the character played on the
// page (scrubbed, paused, sped up), saves the stroke log and the SVG, converts against `doodle draw`, and
// checks what comes back; then a rig error, marked on its stroke; then the page opened as a
// file.
//
//   node draw.mjs DOODLE WALKER.json OUT
//
// OUT gets draw-page.png (after drawing), draw-converted.png, drawing.json, drawing.svg,
// converted.glb (to validate), and the server's folder.
import { chromium } from "playwright-core";
import { spawn, execFileSync } from "node:child_process";
import { readFileSync, writeFileSync, mkdirSync } from "node:fs";
import { connect } from "node:net";
import { join, resolve } from "node:path";

const [doodle, walkerPath, out] = process.argv.slice(2).map((p) => resolve(p));
mkdirSync(out, { recursive: true });
const walker = JSON.parse(readFileSync(walkerPath, "utf8"));
const failures = [];
const check = (ok, what) => {
  if (!ok) failures.push(what);
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
};
const sleepUntil = async (t) => {
  for (;;) {
    const left = t - performance.now();
    if (left <= 0) return;
    await new Promise((r) => setTimeout(r, left > 4 ? left - 2 : 0));
  }
};

// The server, on a free port.
const server = spawn(doodle, ["draw", "--out", join(out, "server")], { stdio: ["ignore", "pipe", "inherit"] });
const url = await new Promise((res, rej) => {
  let text = "";
  server.stdout.on("data", (d) => {
    text += d;
    const m = text.match(/http:\/\/127\.0\.0\.1:\d+\//);
    if (m) res(m[0]);
  });
  server.on("exit", (code) => rej(new Error(`doodle draw exited with ${code}`)));
  setTimeout(() => rej(new Error("doodle draw printed no URL")), 10000);
});

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
try {
  const context = await browser.newContext({ acceptDownloads: true, viewport: { width: 1400, height: 820 } });
  const page = await context.newPage();
  page.on("dialog", (d) => d.accept());
  page.on("pageerror", (e) => check(false, `no error on the page: ${e}`));
  await page.goto(url);
  const cdp = await context.newCDPSession(page);

  // Canvas px to page px.
  const at = async () => {
    const box = await page.locator("#canvas").boundingBox();
    return ([x, y]) => [box.x + (x * box.width) / 1000, box.y + (y * box.height) / 600];
  };
  // One stroke with real pointer events at the pace of its points (times in ms from its start).
  const stroke = async (points, pen) => {
    const map = await at();
    const mouse = (type, p) => {
      const [x, y] = map(p);
      const pressure = pen ? { pointerType: "pen", force: p[3] ?? 0.5 } : {};
      return cdp.send("Input.dispatchMouseEvent", { type, x, y, button: "left", buttons: type === "mouseReleased" ? 0 : 1, clickCount: 1, ...pressure });
    };
    // Each event is sent at its time, without waiting for the page to take the one before:
    // the browser delivers moves once a frame, as a pen's, the others as coalesced events.
    const start = performance.now();
    const t0 = points[0][2];
    const sent = [mouse("mousePressed", points[0])];
    for (const p of points.slice(1)) {
      await sleepUntil(start + p[2] - t0);
      sent.push(mouse("mouseMoved", p));
    }
    sent.push(mouse("mouseReleased", points[points.length - 1]));
    await Promise.all(sent);
  };
  const keys = { skeleton: "1", annotation: "2", motion: "3", background: "4", foreground: "5", water: "6" };

  // The ground, dragged along the page's ground line to y = 480.
  await page.keyboard.press("g");
  await stroke([[300, 470, 0], [500, 476, 40], [700, 480, 80]], false);
  await page.keyboard.press("1");
  // The walker, stroke by stroke; the annotations with a pen whose pressure rises.
  let midDoodle = [];
  for (const s of walker.strokes) {
    await page.keyboard.press(keys[s.layer]);
    const pen = s.layer === "annotation";
    const pts = s.points.map((p, k) => (pen ? [p[0], p[1], p[2], 0.2 + (0.7 * k) / s.points.length] : p));
    // While the doodle is drawn, what the page reads of it, every 50 ms.
    let polling = s.layer === "motion";
    const poll = (async () => {
      while (polling) {
        midDoodle.push(await page.evaluate(() => [state.active !== null, state.motion ? state.motion.committed : 0, document.querySelector("#live").textContent]));
        await new Promise((r) => setTimeout(r, 50));
      }
    })();
    await stroke(pts, pen);
    polling = false;
    await poll;
    await new Promise((r) => setTimeout(r, 60));
  }
  const whileDown = midDoodle.filter(([down]) => down);
  const committedWhileDown = Math.max(0, ...whileDown.map(([, c]) => c));
  check(committedWhileDown >= 3 && whileDown.some(([, c, t]) => c >= 3 && /doodle: (\w+ )?step forward, (\w+ )?step forward, (\w+ )?step forward/.test(t)),
    `the doodle is labelled while it is drawn (${committedWhileDown} segments committed with the pen still down)`);
  await page.waitForFunction(() => state.motion && state.motion.committed === state.motion.segments.length && !document.querySelector("#live").textContent.includes("being drawn"), null, { timeout: 5000 }).catch(() => {});
  const doodleWords = await page.evaluate(() => document.querySelector("#live").textContent.split(" · ").find((w) => w.startsWith("doodle: ")) || "");
  // As `doodle motion` reads the walker, in the page's words.
  const segs = JSON.parse(execFileSync(doodle, ["motion", "--json", walkerPath])).segments;
  const wordsOf = (g) => (g.style === "tiptoe" ? "tiptoe " : g.style === "stomp" ? "stomping " : "") + g.kind.replace(/_/g, " ") +
    (g.rotations > 1 ? ` ×${g.rotations}` : g.kind.endsWith("flip") ? " ×1" : "") + (g.kind === "stand" ? "" : " " + g.direction.replace("_", " "));
  const wantWords = "doodle: " + segs.map(wordsOf).join(", ");
  check(doodleWords === wantWords, `after pen-up the status line reads the doodle as doodle motion does: ${doodleWords}`);
  // The live rig: read at each pen-up, the skeleton's bones and labels drawn once its links
  // are, and said in the live region.
  const live = () => page.evaluate(() => document.querySelector("#live").textContent);
  await page.waitForFunction(() => document.querySelector("#live").textContent.startsWith("rig: "), null, { timeout: 5000 }).catch(() => {});
  const said = await live();
  check(/^rig: head, torso, .*foot.*; facing (right|left)/.test(said), `the live region states the rig: ${said.slice(0, 120)}`);
  const rigLabels = await page.evaluate(() => (state.rig ? state.rig.links.map((l) => l.label) : []));
  check(["head", "torso", "upper_arm", "lower_arm", "upper_leg", "lower_leg", "foot"].every((l) => rigLabels.includes(l)), `the page holds the rig's seven links (${rigLabels})`);
  const guides = await page.evaluate(() => state.rig && state.rig.guides);
  check(guides && Math.abs(guides.ground_y - 480) < 1 && guides.walk_height_y < guides.ground_y && guides.max_step > 0 && /steps end below \d+ px above the ground, longest step \d+ px/.test(said),
    `the guides: the ground, the walk height and the longest step (${JSON.stringify(guides)})`);
  // Playback: within moments of the doodle's pen-up the character moves on the page.
  const upAt = performance.now();
  await page.waitForFunction(() => state.showPlay && state.playing, null, { timeout: 5000 }).catch(() => {});
  const [playing, lag] = await page.evaluate(() => [state.showPlay && state.playing, state.playingAt - state.penUpAt]);
  check(playing && lag < 200, `the character plays on the page ${Math.round(lag)} ms after the doodle's pen-up (${Math.round(performance.now() - upAt)} ms after the last check)`);
  const shotA = await page.locator("#canvas").screenshot();
  await new Promise((r) => setTimeout(r, 400));
  const shotB = await page.locator("#canvas").screenshot();
  check(!shotA.equals(shotB), "successive screenshots of the playing canvas differ");
  // The figure's box travels the doodle's way: its middle at the start and halfway.
  const travel = await page.evaluate(() => {
    const p = state.play;
    const mid = (f) => { let lo = Infinity, hi = -Infinity; f.forEach((pts, j) => { if (p.strokes[j].far) return; for (let n = 0; n < pts.length; n += 2) { lo = Math.min(lo, pts[n]); hi = Math.max(hi, pts[n]); } }); return (lo + hi) / 2; };
    const m = state.motion.segments.filter((g) => g.landing);
    return [mid(p.frames[0]), mid(p.frames[Math.floor(p.frames.length / 2)]), m[0].takeoff[0], m[Math.floor(m.length / 2)].landing[0]];
  });
  check(Math.sign(travel[1] - travel[0]) === Math.sign(travel[3] - travel[2]) && Math.abs(travel[1] - travel[0]) > 50, `the figure travels the doodle's way (${travel.map(Math.round)})`);
  // Scrub, Space, speed; the status line says the playback.
  await page.$eval("#scrub", (el) => { el.value = "500"; el.dispatchEvent(new Event("input")); });
  const scrubbed = await page.evaluate(() => [state.playing, state.t, document.querySelector("#clock").textContent, document.querySelector("#live").textContent]);
  check(!scrubbed[0] && Math.abs(scrubbed[1] - 0.5) < 1e-6 && /^0\.50 \//.test(scrubbed[2]) && /paused at 0\.5 s/.test(scrubbed[3]), `the bar scrubs and pauses (${scrubbed[2]})`);
  await page.evaluate(() => document.activeElement && document.activeElement.blur());
  await page.keyboard.press(" ");
  await page.selectOption("#speed", "2");
  await page.evaluate(() => document.activeElement && document.activeElement.blur());
  const resumed = await page.evaluate(() => [state.playing, state.speed, document.querySelector("#live").textContent]);
  check(resumed[0] && resumed[1] === 2 && /playing at 2×/.test(resumed[2]), `Space plays again, at the speed chosen (${resumed[2].split(" · ").pop()})`);
  // [ and ] step the speed down and up; ← and → a frame back and on, paused.
  await page.keyboard.press("[");
  const slower = await page.evaluate(() => state.speed);
  await page.keyboard.press("]");
  await page.keyboard.press("]");
  const faster = await page.evaluate(() => state.speed);
  check(slower === 1.5 && faster === 2, `[ and ] change the speed (${slower}×, then ${faster}×)`);
  await page.screenshot({ path: join(out, "draw-playing.png") });
  await page.keyboard.press(" ");
  const t0 = await page.evaluate(() => state.t);
  await page.keyboard.press("ArrowRight");
  await page.keyboard.press("ArrowRight");
  const stepped = await page.evaluate(() => [state.t, state.playing, state.play.fps]);
  check(!stepped[1] && Math.abs(stepped[0] - (Math.round(t0 * stepped[2]) + 2) / stepped[2]) < 1e-6, `→ steps a frame on, paused (${t0.toFixed(3)} s to ${stepped[0].toFixed(3)} s)`);
  await page.keyboard.press("Escape");
  await page.screenshot({ path: join(out, "draw-page.png") });
  // A stray stroke on the foreground, by its button, then undone with Z.
  const count = () => page.evaluate(() => state.strokes.length);
  await page.click("#layer-foreground");
  await stroke([[100, 100, 0], [150, 120, 30], [200, 100, 60]], false);
  const drawn = await count();
  const layer = await page.evaluate(() => state.strokes[state.strokes.length - 1].layer);
  await page.keyboard.press("z");
  check(drawn === walker.strokes.length + 1 && layer === "foreground" && (await count()) === walker.strokes.length, "a layer button picks the layer, and Z undoes the stroke");

  // Save: the stroke log and the SVG.
  const saved = [];
  const downloads = new Promise((res) => {
    page.on("download", async (d) => {
      saved.push(d);
      if (saved.length === 2) res();
    });
  });
  await page.click("#save");
  await downloads;
  page.removeAllListeners("download");
  for (const d of saved) await d.saveAs(join(out, d.suggestedFilename()));
  const log = JSON.parse(readFileSync(join(out, "drawing.json"), "utf8"));
  check(log.format === "motion-doodles.strokes" && log.version === 1, "the saved log is a stroke log");
  check(Math.abs(log.ground_y - 480) < 1, `the ground is where it was dragged (${log.ground_y})`);
  check(log.strokes.length === walker.strokes.length, `${log.strokes.length} strokes saved of ${walker.strokes.length}`);
  check(log.strokes.every((s, i) => s.layer === walker.strokes[i]?.layer), "every stroke on the layer it was drawn on");
  let times = true, pressure = true, shape = true;
  log.strokes.forEach((s, i) => {
    const w = walker.strokes[i];
    const d = (p) => p[p.length - 1][2] - p[0][2];
    // Each stroke lasts as long as it was drawn (within a frame or two of the browser's).
    if (!(Math.abs(d(s.points) - d(w.points)) <= 0.05 * d(w.points) + 40)) times = false;
    if (!s.points.every((p, k) => k === 0 || p[2] >= s.points[k - 1][2])) times = false;
    const pen = w.layer === "annotation";
    if (pen !== s.points.every((p) => p.length === 4 && p[3] > 0 && p[3] <= 1)) pressure = false;
    // Most samples arrive (coalesced events), and where they were drawn.
    if (s.points.length < 0.8 * w.points.length) shape = false;
    const end = s.points[s.points.length - 1], wend = w.points[w.points.length - 1];
    if (Math.hypot(end[0] - wend[0], end[1] - wend[1]) > 1) shape = false;
  });
  check(times, "every stroke lasts as long as it was drawn, its times never going back");
  check(pressure, "the pen strokes carry pressure, the mouse strokes none");
  check(shape, "the samples arrive where they were drawn");
  const inspect = JSON.parse(execFileSync(doodle, ["inspect", "--json", join(out, "drawing.json"), join(out, "drawing.svg")]));
  const [fj, fs] = inspect.files;
  check(fj.format === "json" && fj.strokes.every((s) => s.timing === "recorded"), "the log imports, timed as recorded");
  check(fs.format === "svg" && fs.strokes.every((s) => s.timing === "data-t"), "the SVG imports, timed by data-t");
  check(fs.strokes.map((s) => s.layer).join() === fj.strokes.map((s) => s.layer).join(), "the SVG's layers are the log's");
  const kinds = (file) => JSON.parse(execFileSync(doodle, ["motion", "--json", file])).segments.map((s) => s.kind).join(" ");
  const want = kinds(walkerPath);
  check(kinds(join(out, "drawing.json")) === want, `the saved doodle reads as the walker's: ${kinds(join(out, "drawing.json"))}`);
  execFileSync(doodle, ["convert", join(out, "drawing.json"), "-o", join(out, "saved.glb")]);

  // Convert against the server: the preview sheet in the page, the .glb downloaded.
  const glb = page.waitForEvent("download");
  await page.click("#convert");
  const download = await glb;
  await download.saveAs(join(out, "converted.glb"));
  await page.waitForFunction(() => document.querySelector("#preview")?.complete && document.querySelector("#preview").naturalWidth > 0);
  const shown = await page.evaluate(() => [document.querySelector("#preview").naturalWidth, document.querySelector("#result p").textContent]);
  check(shown[0] >= 1000, `the preview sheet is shown (${shown[0]} px wide)`);
  check(shown[1].startsWith(`${want.split(" ").length} segments: ${want.split(" ").join(", ")}`), `the page lists the segments: ${shown[1]}`);
  check(readFileSync(join(out, "converted.glb")).subarray(0, 4).toString() === "glTF", "the download is a .glb");
  await page.screenshot({ path: join(out, "draw-converted.png") });

  // The mode key: pressed twice before the doodle (as drawn → step → jump), the first low arc
  // reads as a jump; pressed once (step) just before the high jump's arc, that reads as a
  // high step. The button and the live region say the pending press, and the key is back
  // to "as drawn" once the reader has used it.
  await page.click("#clear");
  for (const s of walker.strokes.filter((s) => s.layer !== "motion")) {
    await page.keyboard.press(keys[s.layer]);
    await stroke(s.points, false);
  }
  await page.keyboard.press("m");
  await page.click("#mode");
  const pending = await page.evaluate(() => [document.querySelector("#mode").textContent, document.querySelector("#mode").getAttribute("aria-pressed"), document.querySelector("#live").textContent]);
  check(/^Next arc: jump/.test(pending[0]) && pending[1] === "true" && /next arc: jump \(mode key\)/.test(pending[2]), `M and the button set the next arc (${pending[0].replace(/M$/, "")}; ${pending[2].split(" · ").filter((w) => w.startsWith("next")).join("")})`);
  await page.keyboard.press("3");
  const doodleStroke = walker.strokes.find((s) => s.layer === "motion");
  const d0 = doodleStroke.points[0][2];
  const jumpArc = segs.find((g) => g.kind === "jump");
  let buttonMid = "";
  const pressing = (async () => {
    // Once the first arc is read, the key is back to "as drawn"; then M, before the jump.
    await sleepUntil(performance.now() + (jumpArc.start_ms - 300 - d0));
    buttonMid = await page.evaluate(() => document.querySelector("#mode").textContent);
    await page.keyboard.press("m");
  })();
  await stroke(doodleStroke.points, false);
  await pressing;
  await page.waitForFunction(() => state.motion && state.motion.committed === state.motion.segments.length && !state.nextMode, null, { timeout: 5000 }).catch(() => {});
  const keyed = await page.evaluate(() => [strokeLog().modes, state.motion.segments.map((g) => [g.kind, g.mode_key || null]), document.querySelector("#live").textContent]);
  check(/^Next arc: as drawn/.test(buttonMid), `once the first arc is read the key is back to as drawn (${buttonMid.replace(/M$/, "")})`);
  check(keyed[0].length === 2 && keyed[0][0].read === "jump" && keyed[0][1].read === "step", `the presses are in the stroke log (${JSON.stringify(keyed[0])})`);
  const keyedKinds = keyed[1].map(([k, m]) => k + (m ? `(${m})` : "")).join(" ");
  check(keyedKinds === "jump(jump) step step stand step(step) stand front_flip step", `the doodle reads by the key: ${keyedKinds}`);
  check(/doodle: jump forward \(mode key\), .*, step forward \(mode key\), /.test(keyed[2]), `the live region says which arcs the key made: ${keyed[2].split(" · ").find((w) => w.startsWith("doodle")).slice(0, 160)}`);
  writeFileSync(join(out, "mode-key.json"), JSON.stringify(await page.evaluate(() => strokeLog())));
  const converted = JSON.parse(execFileSync(doodle, ["motion", "--json", join(out, "mode-key.json")])).segments.map((g) => g.kind + (g.mode_key ? `(${g.mode_key})` : "")).join(" ");
  check(converted === keyedKinds, `doodle motion reads the saved log as the page did: ${converted}`);
  // The drawing, its arcs labelled, not the playback.
  await page.waitForFunction(() => state.showPlay, null, { timeout: 5000 }).catch(() => {});
  await page.keyboard.press("Escape");
  await page.screenshot({ path: join(out, "draw-mode-key.png") });

  // Idle and trickling connections from any local program do not hold a second page back.
  const port = Number(new URL(url).port);
  const sockets = [];
  for (let k = 0; k < 20; k++) sockets.push(connect(port, "127.0.0.1"));
  const trickle = (head) => {
    const c = connect(port, "127.0.0.1", () => c.write(head));
    const timer = setInterval(() => c.write("x"), 500);
    c.on("close", () => clearInterval(timer));
    c.on("error", () => clearInterval(timer));
    sockets.push(c);
    return timer;
  };
  const timers = [trickle(`GET / HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nX-Slow: `), trickle(`POST /rig HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nContent-Length: 100000\r\n\r\n`)];
  await new Promise((r) => setTimeout(r, 300));
  const second = await context.newPage();
  const openedAt = performance.now();
  await second.goto(url);
  const secondCdp = await context.newCDPSession(second);
  const sbox = await second.locator("#canvas").boundingBox();
  const spx = ([x, y]) => ({ x: sbox.x + (x * sbox.width) / 1000, y: sbox.y + (y * sbox.height) / 600 });
  const first0 = walker.strokes[0].points;
  await secondCdp.send("Input.dispatchMouseEvent", { type: "mousePressed", ...spx(first0[0]), button: "left", buttons: 1, clickCount: 1 });
  for (const p of first0.slice(1)) await secondCdp.send("Input.dispatchMouseEvent", { type: "mouseMoved", ...spx(p), button: "left", buttons: 1 });
  await secondCdp.send("Input.dispatchMouseEvent", { type: "mouseReleased", ...spx(first0[first0.length - 1]), button: "left", buttons: 0, clickCount: 1 });
  const answered = await second.waitForFunction(() => document.querySelector("#live").textContent.length > 0, null, { timeout: 3000 }).then(() => true, () => false);
  const took = Math.round(performance.now() - openedAt);
  check(answered && took < 3000, `with 20 idle and 2 trickling connections open, a second page loads and reads its first stroke (${took} ms)`);
  timers.forEach(clearInterval);
  sockets.forEach((c) => c.destroy());
  await second.close();

  // A rig error: the message on the page, and the stroke it names marked.
  await page.click("#clear");
  await page.keyboard.press("1");
  const sk = walker.strokes.filter((s) => s.layer === "skeleton");
  // One link is no figure yet: the live region says what is missing, naming strokes.
  await stroke(sk[0].points, false);
  await page.waitForFunction(() => document.querySelector("#live").textContent.startsWith("no rig yet"), null, { timeout: 5000 }).catch(() => {});
  const first = await live();
  check(/^no rig yet: found .*stroke/.test(first) && (await page.evaluate(() => state.rig === null)), `after one stroke the live region says what is missing: ${first.slice(0, 120)}`);
  await page.click("#clear");
  for (const [i, s] of sk.entries()) {
    // The third link drawn as a dot.
    const pts = i === 2 ? [s.points[0], [s.points[0][0] + 0.5, s.points[0][1], s.points[0][2] + 30]] : s.points;
    await stroke(pts, false);
  }
  await page.click("#convert");
  await page.waitForFunction(() => document.querySelector("#error").textContent.length > 0);
  const [message, marked] = await page.evaluate(() => [document.querySelector("#error").textContent, state.marked]);
  check(/stroke 2 is a dot/.test(message), `the rig error is on the page: ${message}`);
  check(marked.length === 1 && marked[0] === 2, `the stroke it names is marked (${marked})`);
  await page.screenshot({ path: join(out, "draw-error.png") });

  // The page opened as a file: it draws and saves; Convert is for the server.
  execFileSync(doodle, ["draw", "--save-page", join(out, "page.html")]);
  const filePage = await context.newPage();
  await filePage.goto("file://" + join(out, "page.html"));
  check(await filePage.locator("#convert").isHidden(), "opened as a file, the page has no Convert button");
  const fileCdp = await context.newCDPSession(filePage);
  const box = await filePage.locator("#canvas").boundingBox();
  const px = (x, y) => ({ x: box.x + (x * box.width) / 1000, y: box.y + (y * box.height) / 600 });
  await fileCdp.send("Input.dispatchMouseEvent", { type: "mousePressed", ...px(100, 100), button: "left", buttons: 1, clickCount: 1 });
  for (let k = 1; k <= 10; k++) {
    await new Promise((r) => setTimeout(r, 10));
    await fileCdp.send("Input.dispatchMouseEvent", { type: "mouseMoved", ...px(100 + 10 * k, 100 + 5 * k), button: "left", buttons: 1 });
  }
  await fileCdp.send("Input.dispatchMouseEvent", { type: "mouseReleased", ...px(200, 150), button: "left", buttons: 0, clickCount: 1 });
  const fileSaved = filePage.waitForEvent("download");
  await filePage.keyboard.press("s");
  const fd = await fileSaved;
  await fd.saveAs(join(out, "file-page.json"));
  const fileLog = JSON.parse(readFileSync(join(out, "file-page.json"), "utf8"));
  check(fileLog.strokes.length === 1 && fileLog.strokes[0].points.length >= 10, "opened as a file, the page saves its strokes");
} finally {
  await browser.close();
  server.kill();
}
writeFileSync(join(out, "draw.txt"), failures.length ? failures.join("\n") + "\n" : "ok\n");
if (failures.length) {
  console.error(`${failures.length} check(s) of the drawing page failed`);
  process.exit(1);
}
