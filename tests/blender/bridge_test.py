"""The add-on's Blender-free half (blender/motion_doodles/bridge.py), by plain Python:

    python3 bridge_test.py DOODLE SKETCH.json

Segment names, stroke logs from drawn strokes (named layers, the order rule, recorded and
synthetic timing), what a converted file says of its clip, and the tool's error line."""

import json
import os
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "blender", "motion_doodles"))
import bridge  # noqa: E402

doodle, sketch = sys.argv[1], sys.argv[2]
failures = []


def expect(what, got, want):
    if got != want:
        failures.append(f"{what}: got {got!r}, want {want!r}")


label = bridge.segment_label
expect("step", label({"kind": "step", "style": "normal", "direction": "forward"}), "step forward")
expect("tiptoe", label({"kind": "step", "style": "tiptoe", "direction": "backward"}), "tiptoe step backward")
expect("jump", label({"kind": "jump", "direction": "in_place"}), "jump in place")
expect("flip", label({"kind": "front_flip", "rotations": 2, "direction": "forward"}), "front flip ×2")
expect("back flip", label({"kind": "back_flip", "rotations": 1, "direction": "backward"}), "back flip ×1 backward")
expect("stomp", label({"kind": "stomp_in_place", "direction": "in_place"}), "stomp in place")
expect("stand", label({"kind": "stand"}), "stand")

# Recorded times, named layers: kept, in time order, metres to px with y down.
strokes = [
    {"layer": "Motion", "points": [(0.0, 0.0), (1.0, 0.5)], "times": [2.0, 2.5], "color": "#ff0000", "width": 0.01},
    {"layer": "skeleton", "points": [(0.0, 1.0), (0.0, 2.0)], "times": [0.0, 0.25], "color": "#000000", "width": 0.01},
]
log, warnings = bridge.stroke_log(strokes)
expect("format", (log["format"], log["version"]), ("motion-doodles.strokes", 1))
expect("layers in time order", [s.get("layer") for s in log["strokes"]], ["skeleton", "motion"])
expect("points", log["strokes"][0]["points"], [[0.0, -200.0, 0.0], [0.0, -400.0, 250.0]])
expect("timed warnings", warnings, [])

# Unnamed layers: the order rule (no layer field), with a warning naming them.
strokes[0]["layer"], strokes[1]["layer"] = "Lines", "skeleton"
log, warnings = bridge.stroke_log(strokes)
expect("order rule", [("layer" in s) for s in log["strokes"]], [False, False])
expect("order rule warning", len(warnings), 1)

# No times: synthetic timing at 400 px/s with 250 ms pauses, in drawing order.
for s in strokes:
    s["times"] = None
    s["layer"] = "skeleton"
log, warnings = bridge.stroke_log(strokes)
expect("synthetic warning", any("synthetic timing" in w for w in warnings), True)
t = [p[2] for s in log["strokes"] for p in s["points"]]
expect("synthetic times", [round(x, 3) for x in t], [0.0, 559.017, 809.017, 1309.017])

# A converted file: its fps, duration, segments and camera aspect.
with tempfile.TemporaryDirectory() as tmp:
    glb = os.path.join(tmp, "w.glb")
    expect("warnings of a clean sketch", bridge.convert(doodle, sketch, glb), [])
    info = bridge.clip_info(glb)
    expect("animated", info["animated"], True)
    expect("fps", info["fps"], 60.0)
    expect("duration on a whole frame", abs(info["duration"] * 60 - round(info["duration"] * 60)) < 1e-3, True)
    expect("segments", len(info["segments"]) > 0, True)
    expect("aspect", info["aspect"] is not None and info["aspect"] > 0, True)
    # The tool's error line, without its prefix.
    bad = os.path.join(tmp, "bad.json")
    with open(bad, "w") as f:
        f.write("{}")
    try:
        bridge.convert(doodle, bad, os.path.join(tmp, "bad.glb"))
        failures.append("a bad sketch converted")
    except bridge.DoodleError as e:
        expect("error line names the file", str(e).startswith(bad + ":"), True)
try:
    bridge.find_doodle(os.path.join(tempfile.gettempdir(), "no-such-doodle"))
    failures.append("a missing binary was found")
except bridge.DoodleError as e:
    expect("missing binary", "not an executable file" in str(e), True)

for f in failures:
    print("  failure:", f)
print(f"bridge: {'ok' if not failures else str(len(failures)) + ' failure(s)'}")
sys.exit(1 if failures else 0)
