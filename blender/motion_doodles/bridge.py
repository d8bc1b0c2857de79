# SPDX-License-Identifier: MIT OR Apache-2.0
"""What the add-on does that needs no Blender: running `doodle`, reading what a `.glb` says
of its clip, naming segments, and turning drawn strokes into a `motion-doodles.strokes` log.
Kept free of `bpy` so that it can be tested by plain Python."""

import json
import math
import os
import shutil
import struct
import subprocess

SKETCH_LAYERS = ("skeleton", "annotation", "motion", "background", "foreground", "water")

# Canvas px per metre of the Grease Pencil drawing: the tool scales the character to its
# height whatever the drawing's size, so this only keeps the numbers in the usual range.
PX_PER_METRE = 200.0

# Formats.md's synthetic timing: pen speed and the pause between strokes.
SYNTHETIC_PX_PER_S = 400.0
SYNTHETIC_PAUSE_MS = 250.0


class DoodleError(Exception):
    """The tool's one-line error (its `error:` line), or why it could not run."""


def find_doodle(configured=""):
    """The `doodle` binary: the one configured, else the one on the PATH."""
    if configured:
        path = os.path.abspath(os.path.expanduser(configured))
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise DoodleError(f"the doodle binary set in the add-on's preferences, {path}, is not an executable file")
        return path
    found = shutil.which("doodle")
    if not found:
        raise DoodleError("no doodle binary on the PATH: install it, or set its path in the add-on's preferences")
    return found


def convert(exe, sketch, glb):
    """Runs `doodle convert sketch -o glb`; returns its warning lines, raises DoodleError with
    its error line."""
    try:
        run = subprocess.run([exe, "convert", sketch, "-o", glb], capture_output=True, text=True, timeout=600)
    except (OSError, subprocess.SubprocessError) as e:
        raise DoodleError(f"{exe}: cannot run: {e}") from e
    lines = run.stderr.splitlines()
    if run.returncode != 0:
        errors = [l[len("error: "):] for l in lines if l.startswith("error: ")]
        raise DoodleError(errors[0] if errors else (lines[-1] if lines else f"doodle exited with {run.returncode}"))
    return [l[len("warning: "):] for l in lines if l.startswith("warning: ")]


def glb_json(path):
    """The JSON chunk of a `.glb`."""
    with open(path, "rb") as f:
        head = f.read(20)
        if len(head) < 20 or head[:4] != b"glTF":
            raise DoodleError(f"{path}: not a .glb file")
        length, kind = struct.unpack("<I4s", head[12:20])
        if kind != b"JSON":
            raise DoodleError(f"{path}: no JSON chunk first")
        return json.loads(f.read(length).decode("utf-8"))


def clip_info(path):
    """What the add-on sets the scene up from: whether there is an animation, its fps,
    duration (s) and segments, the camera's aspect (width over height)."""
    doc = glb_json(path)
    info = {"animated": False, "fps": 60.0, "duration": 0.0, "segments": [], "aspect": None}
    for a in doc.get("animations", []):
        info["animated"] = True
        extras = a.get("extras") or {}
        info["fps"] = float(extras.get("fps", info["fps"]))
        info["segments"] = extras.get("segments", [])
        for s in a.get("samplers", []):
            acc = doc["accessors"][s["input"]]
            if acc.get("max"):
                info["duration"] = max(info["duration"], float(acc["max"][0]))
    for c in doc.get("cameras", []):
        o = c.get("orthographic")
        if o and o.get("ymag"):
            info["aspect"] = float(o["xmag"]) / float(o["ymag"])
    return info


def segment_label(s):
    """A segment's name on the timeline: `step forward`, `tiptoe step backward`, `jump in
    place`, `front flip ×2`, `stand`."""
    kind = s.get("kind", "")
    direction = (s.get("direction") or "").replace("_", " ")
    if kind == "stand":
        return "stand"
    if kind == "stomp_in_place":
        return "stomp in place"
    if kind in ("front_flip", "back_flip"):
        label = f"{kind.replace('_', ' ')} ×{s.get('rotations', 1)}"
        return label if direction in ("", "forward") else f"{label} {direction}"
    if kind == "step":
        style = s.get("style", "normal")
        label = "step" if style == "normal" else f"{style} step"
        return f"{label} {direction}".strip()
    return f"{kind} {direction}".strip()


def stroke_log(strokes):
    """A `motion-doodles.strokes` document from drawn strokes, and its warnings.

    Each stroke: `layer` (the drawing's layer name), `points` as (x, up) in metres in the
    front view, `times` (s from any origin per point, or None where the drawing has none),
    `color` (`#rrggbb`), `width` (m). Layers named like the sketch's layers name them;
    otherwise the order rule of formats.md applies. Without recorded times the strokes get
    formats.md's synthetic timing, in drawing order."""
    warnings = []
    named = [s["layer"].strip().lower() in SKETCH_LAYERS for s in strokes]
    use_layers = all(named)
    if any(named) and not use_layers:
        bad = sorted({s["layer"] for s, n in zip(strokes, named) if not n})
        warnings.append(
            "layers " + ", ".join(bad) + " are not sketch layers ("
            + ", ".join(SKETCH_LAYERS) + "): the order rule decides every stroke's layer"
        )
    timed = all(s["times"] is not None and len(s["times"]) == len(s["points"]) for s in strokes)
    if timed:
        spread = [t for s in strokes for t in s["times"]]
        timed = bool(spread) and max(spread) > min(spread)
    if not timed:
        warnings.append("the drawing holds no point times: synthetic timing (400 px/s, 250 ms between strokes)")
    out = []
    clock = 0.0
    order = list(range(len(strokes)))
    if timed:
        order.sort(key=lambda k: strokes[k]["times"][0] if strokes[k]["times"] else 0.0)
    for k in order:
        s = strokes[k]
        pts = [(x * PX_PER_METRE, -up * PX_PER_METRE) for x, up in s["points"]]
        if not pts:
            continue
        if timed:
            ts = [t * 1000.0 for t in s["times"]]
        else:
            ts = [clock]
            for a, b in zip(pts, pts[1:]):
                ts.append(ts[-1] + math.dist(a, b) / SYNTHETIC_PX_PER_S * 1000.0)
            clock = ts[-1] + SYNTHETIC_PAUSE_MS
        entry = {
            "points": [[round(x, 3), round(y, 3), round(t, 3)] for (x, y), t in zip(pts, ts)],
            "color": s.get("color", "#000000"),
            "width": round(max(s.get("width", 0.01) * PX_PER_METRE, 0.5), 3),
        }
        if use_layers:
            entry = {"layer": s["layer"].strip().lower(), **entry}
        out.append(entry)
    if timed and out:
        # Times never go back from one stroke to the next (formats.md §1).
        last = -math.inf
        for e in out:
            for p in e["points"]:
                p[2] = max(p[2], last)
                last = p[2]
    return {"format": "motion-doodles.strokes", "version": 1, "strokes": out}, warnings
