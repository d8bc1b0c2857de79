"""The Blender add-on, headless, in one Blender (run by tests/run.sh in each):

    python addon_test.py ZIP DOODLE SKETCH... -- or blender -b --python addon_test.py -- ...

Installs the add-on from its zip (as an extension where Blender has them, else as a legacy
add-on), sets the doodle binary in its preferences, runs File > Import > Motion Doodle sketch
on every sketch and Object > Animate Grease Pencil drawing on a Grease Pencil object built
here from the first sketch's strokes, and checks each scene. Prints one summary line; exits 1
with the problems on any."""

import json
import math
import os
import sys
import tempfile

import bpy
import addon_utils

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
zip_path, doodle, sketches = args[0], args[1], args[2:]
problems = []
version = bpy.app.version_string


def problem(where, what):
    problems.append(f"{where}: {what}")


# Install from the zip.
if bpy.app.version >= (4, 2, 0):
    bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default", enable_on_install=True)
    module = "bl_ext.user_default.motion_doodles"
    how = "extension"
else:
    bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    bpy.ops.preferences.addon_enable(module="motion_doodles")
    module = "motion_doodles"
    how = "legacy add-on"
addon = bpy.context.preferences.addons.get(module)
if addon is None:
    print(f"ADDON {version}: not enabled after installing {zip_path} as {how}")
    sys.exit(1)
addon.preferences.doodle_path = doodle
menu_ok = hasattr(bpy.types, "IMPORT_SCENE_OT_motion_doodle")


def gp_data():
    """Grease Pencil data: GPv3's (`grease_pencils_v3` in 4.3 to 4.5, `grease_pencils` from
    5.0), or GPv2's before 4.3."""
    return bpy.data.grease_pencils_v3 if hasattr(bpy.data, "grease_pencils_v3") else bpy.data.grease_pencils


def clear():
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    for coll in (bpy.data.meshes, bpy.data.armatures, bpy.data.cameras, bpy.data.actions, bpy.data.materials):
        for x in list(coll):
            coll.remove(x)
    for x in list(gp_data()):
        gps.remove(x)
    bpy.context.scene.timeline_markers.clear()
    bpy.context.scene.camera = None


def converted(sketch):
    """The glTF JSON of `sketch` as the doodle binary converts it, outside the add-on."""
    import subprocess
    import struct

    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "x.glb")
        subprocess.run([doodle, "convert", sketch, "-o", out], check=True, capture_output=True)
        with open(out, "rb") as f:
            head = f.read(20)
            return json.loads(f.read(struct.unpack("<I", head[12:16])[0]))


def glb_extras(sketch):
    """What the file says the clip is: its extras and duration (none without a doodle)."""
    doc = converted(sketch)
    if not doc.get("animations"):
        return None, 0.0
    a = doc["animations"][0]
    duration = max(doc["accessors"][s["input"]]["max"][0] for s in a["samplers"])
    return a["extras"], duration


def camera_aspect(sketch):
    """The file's camera's width over height."""
    o = converted(sketch)["cameras"][0]["orthographic"]
    return o["xmag"] / o["ymag"]


def check_scene(where, sketch, name):
    sc = bpy.context.scene
    arms = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    if len(arms) != 1:
        return problem(where, f"{len(arms)} armatures")
    arm = arms[0]
    if len(arm.data.bones) != 23:
        problem(where, f"{len(arm.data.bones)} bones")
    for o in bpy.data.objects:
        if o.type in {"CAMERA"} or o.name in {"background", "foreground", "water"}:
            if o.parent is not None:
                problem(where, f"{o.name} is parented to {o.parent.name}")
    stray = sorted(o.name for o in bpy.data.objects
                   if o.name not in {"armature", "body", "camera", "background", "foreground", "water", "drawing"})
    if stray:
        problem(where, f"objects the file does not hold: {stray}")
    body = bpy.data.objects.get("body")
    if body is None or body.parent != arm:
        problem(where, "body is not in the armature")
    if sc.camera is None or sc.camera.type != "CAMERA":
        problem(where, "no scene camera")
    action = arm.animation_data.action if arm.animation_data else None
    if sketch is not None and not glb_extras(sketch)[0]:
        # A sketch without a doodle: the character standing, no action, no markers.
        if action is not None or len(sc.timeline_markers):
            problem(where, "a sketch without a doodle has an action or markers")
        return 0, bone_error(arm)
    if action is None or action.name != name:
        return problem(where, f"action {action and action.name}, expected {name}")
    markers = sorted((m.frame, m.name) for m in sc.timeline_markers)
    fps = sc.render.fps / sc.render.fps_base
    if sketch is None:
        # A drawing with synthetic timing: its clip is not the file's; the scene agrees with
        # the action.
        frames = round(action.frame_range[1])
        expected_segments = max(1, len(markers))
    else:
        extras, duration = glb_extras(sketch)
        if abs(fps - extras["fps"]) > 1e-6:
            problem(where, f"scene at {fps} fps, the clip {extras['fps']}")
        frames = round(duration * extras["fps"])
        expected_segments = len(extras["segments"])
        if abs(action.frame_range[1] - frames) > 0.5:
            problem(where, f"action ends at frame {action.frame_range[1]}, the clip at {frames}")
    if (sc.frame_start, sc.frame_end) != (0, frames):
        problem(where, f"frame range {sc.frame_start}-{sc.frame_end}, expected 0-{frames}")
    if len(markers) != expected_segments:
        problem(where, f"{len(markers)} markers for {expected_segments} segments")
    if sc.camera is not None and sc.camera.data.type == "ORTHO":
        aspect = sc.render.resolution_x / sc.render.resolution_y
        extras_aspect = None
        if sketch is not None:
            extras_aspect = camera_aspect(sketch)
        if extras_aspect and abs(aspect - extras_aspect) > 0.01 * extras_aspect + 2.0 / sc.render.resolution_y:
            problem(where, f"render size {sc.render.resolution_x}x{sc.render.resolution_y}, the camera's aspect {extras_aspect:.3f}")
    worst = bone_error(arm)
    if worst > 10.0:
        problem(where, f"a single-child bone is {worst:.1f}° off its child")
    return len(markers), worst


def bone_error(arm):
    """How far (degrees) the worst single-child bone points off its child."""
    worst = 0.0
    for b in arm.data.bones:
        if len(b.children) == 1:
            d = b.children[0].head_local - b.head_local
            if d.length > 1e-6:
                worst = max(worst, math.degrees((b.tail_local - b.head_local).angle(d)))
    return worst


imported = 0
worst_bone = 0.0
for sketch in sketches:
    clear()
    name = os.path.splitext(os.path.basename(sketch))[0]
    result = bpy.ops.import_scene.motion_doodle(filepath=sketch)
    where = f"{version} import {os.path.basename(sketch)}"
    if "FINISHED" not in result:
        problem(where, f"the operator returned {result}")
        continue
    got = check_scene(where, sketch, name)
    if got:
        imported += 1
        worst_bone = max(worst_bone, got[1])

# A sketch the tool refuses: an error report, and nothing half-imported.
clear()
with tempfile.TemporaryDirectory() as tmp:
    bad = os.path.join(tmp, "six.json")
    with open(bad, "w") as f:
        json.dump({"format": "motion-doodles.strokes", "version": 1, "strokes": [
            {"layer": "skeleton", "points": [[0, 10 * k, 20 * k], [5, 10 * k + 8, 20 * k + 10]]} for k in range(6)]}, f)
    try:
        result = bpy.ops.import_scene.motion_doodle(filepath=bad)
    except RuntimeError as e:  # the operator's error report, raised in background mode
        result = {"CANCELLED"}
        if "six.json" not in str(e):
            problem(f"{version} refused sketch", f"the error does not name the file: {e}")
    if "CANCELLED" not in result:
        problem(f"{version} refused sketch", f"the operator returned {result}")
    if len(bpy.data.objects) or len(bpy.data.actions):
        problem(f"{version} refused sketch", "something was imported")

# Grease Pencil: the first sketch's strokes drawn in the front view, one layer each.
clear()
with open(sketches[0]) as f:
    log = json.load(f)
strokes = log["strokes"]
v3 = bpy.app.version >= (4, 3, 0)
gp = gp_data().new("drawing")
obj = bpy.data.objects.new("drawing", gp)
bpy.context.scene.collection.objects.link(obj)
layers = {}
timed = False
for s in strokes:
    lname = s.get("layer", "skeleton")
    if lname not in layers:
        layer = gp.layers.new(lname)
        layers[lname] = (layer, layer.frames.new(0))
    layer, frame = layers[lname]
    pts = s["points"]
    co = [(p[0] / 200.0, 0.0, -p[1] / 200.0) for p in pts]
    if v3:
        d = frame.drawing
        d.add_strokes([len(pts)])
        st = d.strokes[len(d.strokes) - 1]
        st.time_start = pts[0][2] / 1000.0
        for p, c, src in zip(st.points, co, pts):
            p.position = c
            p.delta_time = (src[2] - pts[0][2]) / 1000.0
            p.radius = 0.01
        timed = True
    else:
        st = frame.strokes.new()
        st.points.add(len(pts))
        for p, c in zip(st.points, co):
            p.co = c
        st.line_width = 10
for o in bpy.context.view_layer.objects:
    o.select_set(False)
bpy.context.view_layer.objects.active = obj
obj.select_set(True)
where = f"{version} grease pencil"
result = bpy.ops.object.motion_doodle_grease_pencil()
if "FINISHED" not in result:
    problem(where, f"the operator returned {result}")
else:
    # With point times the motion is the sketch's own: the file's segments and frames.
    check_scene(where, sketches[0] if timed else None, "drawing")
    if not obj.hide_get() or "drawing" not in bpy.data.objects:
        problem(where, "the drawing is not kept hidden")

status = "ok" if not problems else f"{len(problems)} problem(s)"
timing = "point times" if timed else "synthetic timing (this Blender's point times are read-only)"
print(f"ADDON {version}: installed as {how}; {imported} of {len(sketches)} sketches imported and set up; "
      f"Grease Pencil drawing animated with {timing}; single-child bones within {worst_bone:.1f}° of their child; {status}")
for p in problems:
    print("  problem:", p)
sys.stdout.flush()
os._exit(1 if problems else 0)
