# Imports a glTF in headless Blender and prints what an animator would see, as one JSON line
# prefixed "DOODLE-CHECK ": the armature's bones, the action, its frame range, and the world
# head position of every bone at the given times (seconds), and the name each bone's mirror
# has by Blender's own rule. Arguments after "--": the file,
# the frame rate, then the times.
import json
import sys

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
path, fps, times = args[0], float(args[1]), [float(t) for t in args[2:]]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = int(round(fps))
scene.render.fps_base = scene.render.fps / fps
# The importer's defaults, as an animator meets them; but Blender before 3.6 calls numpy.bool
# in its default (normals) shading path, which numpy 1.24 removed: Debian's Blender 3.4 with
# Debian's numpy needs flat shading to import at all.
options = {}
if bpy.app.version < (3, 6, 0):
    import numpy
    if not hasattr(numpy, "bool"):
        options["import_shading"] = 'FLAT'
bpy.ops.import_scene.gltf(filepath=path, **options)
arm = next((o for o in bpy.data.objects if o.type == 'ARMATURE'), None)
out = {"version": bpy.app.version_string, "bones": [], "action": None, "frame_range": None,
       "poses": []}
if arm is not None:
    out["bones"] = [b.name for b in arm.data.bones]
    # Blender's own mirroring: the name each bone flips to (X-Mirror, Symmetrize, pose paste
    # flipped use it).
    out["flipped"] = {b.name: bpy.utils.flip_name(b.name) for b in arm.data.bones}
    ad = arm.animation_data
    act = ad.action if ad and ad.action else (bpy.data.actions[0] if bpy.data.actions else None)
    if act is not None:
        if ad is None:
            ad = arm.animation_data_create()
        ad.action = act
        out["action"] = act.name
        out["frame_range"] = list(act.frame_range)
    for t in times:
        f = t * fps
        scene.frame_set(int(f), subframe=f - int(f))
        bpy.context.view_layer.update()
        heads = {pb.name: list(arm.matrix_world @ pb.head) for pb in arm.pose.bones}
        out["poses"].append({"time": t, "heads": heads})
print("DOODLE-CHECK " + json.dumps(out))
