# SPDX-License-Identifier: MIT OR Apache-2.0
"""Motion Doodles for Blender: import a sketch file, or animate a Grease Pencil drawing, as an
animated character set up in the scene. The conversion is the `doodle` command's."""

bl_info = {
    "name": "Motion Doodles",
    "author": "motion-doodles",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "File > Import > Motion Doodle sketch; Object > Animate Grease Pencil drawing",
    "description": "Turn a sketched character and a motion doodle into an animated armature",
    "category": "Import-Export",
}

import math
import os
import tempfile

import bpy
from bpy.props import StringProperty
from bpy_extras.io_utils import ImportHelper

from . import bridge


class MotionDoodlesPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    doodle_path: StringProperty(
        name="doodle binary",
        description="The doodle command; empty: the one on the PATH",
        subtype="FILE_PATH",
        default="",
    )

    def draw(self, context):
        self.layout.prop(self, "doodle_path")


def _prefs(context):
    addon = context.preferences.addons.get(__package__)
    return addon.preferences if addon else None


def _doodle(context):
    prefs = _prefs(context)
    return bridge.find_doodle(prefs.doodle_path if prefs else "")


_KINDS = ("objects", "meshes", "armatures", "cameras", "actions", "materials", "images")


def _snapshot():
    return {k: set(getattr(bpy.data, k)) for k in _KINDS}


def _remove_new(before):
    """Removes what an import left half-made."""
    for k in _KINDS:
        coll = getattr(bpy.data, k)
        for item in list(coll):
            if item not in before[k]:
                coll.remove(item)


def _import_glb(path):
    kwargs = {"filepath": path}
    # Our meshes carry no normals: flat shading costs nothing, and Debian's Blender 3.4 needs
    # it with Debian's numpy.
    options = bpy.ops.import_scene.gltf.get_rna_type().properties.keys()
    if "import_shading" in options:
        kwargs["import_shading"] = "FLAT"
    # Bones drawn as bones: from 4.2 the importer would give them an icosphere as custom shape,
    # a stray object in the scene.
    if "disable_bone_shape" in options:
        kwargs["disable_bone_shape"] = True
    result = bpy.ops.import_scene.gltf(**kwargs)
    if "FINISHED" not in result:
        raise bridge.DoodleError(f"{path}: Blender's glTF importer did not finish ({result})")


def _set_up_scene(context, glb, name, new_objects):
    """The scene's frame rate and range from the clip, the side camera as the scene camera at
    its aspect, the action named after the sketch, and a marker at every segment's start."""
    info = bridge.clip_info(glb)
    scene = context.scene
    fps = info["fps"]
    if info["animated"]:
        scene.frame_start = 0
        scene.frame_end = max(1, round(info["duration"] * fps))
    cameras = [o for o in new_objects if o.type == "CAMERA"]
    if cameras:
        scene.camera = cameras[0]
        if info["aspect"]:
            r = scene.render
            r.resolution_percentage = 100
            r.resolution_x = max(4, min(16384, round(r.resolution_y * info["aspect"])))
    for o in new_objects:
        if o.type == "ARMATURE" and o.animation_data and o.animation_data.action:
            o.animation_data.action.name = name
    for s in info["segments"]:
        scene.timeline_markers.new(bridge.segment_label(s), frame=round(float(s.get("start", 0.0)) * fps))
    return info


def _set_fps(scene, fps):
    whole = max(1, round(fps))
    scene.render.fps = whole
    scene.render.fps_base = whole / fps


def convert_and_import(op, context, sketch, name):
    """Converts `sketch`, imports the result and sets the scene up; nothing stays of a failed
    attempt. Returns the operator's result."""
    try:
        exe = _doodle(context)
    except bridge.DoodleError as e:
        op.report({"ERROR"}, str(e))
        return {"CANCELLED"}
    with tempfile.TemporaryDirectory(prefix="motion-doodles-") as tmp:
        glb = os.path.join(tmp, name + ".glb")
        try:
            warnings = bridge.convert(exe, sketch, glb)
        except bridge.DoodleError as e:
            op.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        for w in warnings:
            op.report({"WARNING"}, w)
        before = _snapshot()
        try:
            # The importer turns seconds into frames at the scene's rate: set it first (a
            # sketch without a doodle leaves the scene's as it is).
            info = bridge.clip_info(glb)
            if info["animated"]:
                _set_fps(context.scene, info["fps"])
            _import_glb(glb)
            new_objects = [o for o in bpy.data.objects if o not in before["objects"]]
            _set_up_scene(context, glb, name, new_objects)
        except Exception as e:  # an importer failure of any kind: leave nothing half-made
            _remove_new(before)
            op.report({"ERROR"}, f"{sketch}: the import failed: {e}")
            return {"CANCELLED"}
    return {"FINISHED"}


class IMPORT_SCENE_OT_motion_doodle(bpy.types.Operator, ImportHelper):
    """Convert a sketch with a motion doodle and import the animated character"""

    bl_idname = "import_scene.motion_doodle"
    bl_label = "Import Motion Doodle sketch"
    bl_options = {"REGISTER", "UNDO"}

    filter_glob: StringProperty(default="*.svg;*.json;*.ndjson;*.inkml", options={"HIDDEN"})

    def execute(self, context):
        name = os.path.splitext(os.path.basename(self.filepath))[0] or "doodle"
        return convert_and_import(self, context, self.filepath, name)


def _gp_strokes(obj):
    """The strokes of a Grease Pencil object, in the front view (x right, up), with their
    times where the drawing recorded them."""
    m = obj.matrix_world
    out = []

    def color_of(index):
        slots = obj.material_slots
        mat = slots[index].material if 0 <= index < len(slots) else None
        gp = getattr(mat, "grease_pencil", None) if mat else None
        c = gp.color if gp else (0.0, 0.0, 0.0, 1.0)
        srgb = [max(0.0, min(1.0, x)) ** (1 / 2.2) for x in c[:3]]
        return "#%02x%02x%02x" % tuple(round(x * 255) for x in srgb)

    if obj.type == "GREASEPENCIL":  # Grease Pencil 3 (Blender 4.3 and later)
        for layer in obj.data.layers:
            frame = layer.current_frame() or (layer.frames[0] if len(layer.frames) else None)
            if frame is None or frame.drawing is None:
                continue
            for s in frame.drawing.strokes:
                pts = [m @ p.position for p in s.points]
                start = getattr(s, "time_start", 0.0)
                times = [start + p.delta_time for p in s.points]
                width = 2.0 * max((p.radius for p in s.points), default=0.005)
                out.append({
                    "layer": layer.name,
                    "points": [(p.x, p.z) for p in pts],
                    "times": times,
                    "color": color_of(s.material_index),
                    "width": width,
                })
    else:  # Grease Pencil 2: point times from each stroke's start, no stroke start times
        clock = 0.0
        for layer in obj.data.layers:
            frame = layer.active_frame or (layer.frames[0] if len(layer.frames) else None)
            if frame is None:
                continue
            for s in frame.strokes:
                pts = [m @ p.co for p in s.points]
                # Point times (from each stroke's start) are there from Blender 3.6; where
                # the stroke's own start is not, strokes follow each other with a pause.
                rel = [getattr(p, "time", 0.0) for p in s.points]
                times = None
                if rel and max(rel) > 0.0:
                    start = getattr(s, "time_start", None)
                    times = [(clock if start is None else start) + t for t in rel]
                    clock = times[-1] + bridge.SYNTHETIC_PAUSE_MS / 1000.0
                out.append({
                    "layer": layer.info,
                    "points": [(p.x, p.z) for p in pts],
                    "times": times,
                    "color": color_of(s.material_index),
                    "width": s.line_width / 1000.0,
                })
    return out


class OBJECT_OT_motion_doodle_grease_pencil(bpy.types.Operator):
    """Animate the active Grease Pencil drawing (drawn in the front view, layers named like
    the sketch layers) as a Motion Doodles character"""

    bl_idname = "object.motion_doodle_grease_pencil"
    bl_label = "Animate Grease Pencil drawing"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        o = context.active_object
        return o is not None and o.type in {"GPENCIL", "GREASEPENCIL"}

    def execute(self, context):
        import json

        obj = context.active_object
        log, warnings = bridge.stroke_log(_gp_strokes(obj))
        if not log["strokes"]:
            self.report({"ERROR"}, f"{obj.name}: the drawing has no strokes")
            return {"CANCELLED"}
        for w in warnings:
            self.report({"WARNING"}, f"{obj.name}: {w}")
        with tempfile.TemporaryDirectory(prefix="motion-doodles-gp-") as tmp:
            sketch = os.path.join(tmp, obj.name + ".json")
            with open(sketch, "w", encoding="utf-8") as f:
                json.dump(log, f)
            result = convert_and_import(self, context, sketch, obj.name)
        if "FINISHED" in result:
            # The drawing is kept, hidden.
            obj.hide_set(True)
            obj.hide_render = True
        return result


def _menu_import(self, context):
    self.layout.operator(IMPORT_SCENE_OT_motion_doodle.bl_idname, text="Motion Doodle sketch (.svg, .json, .ndjson, .inkml)")


def _menu_object(self, context):
    self.layout.operator(OBJECT_OT_motion_doodle_grease_pencil.bl_idname)


_CLASSES = (MotionDoodlesPreferences, IMPORT_SCENE_OT_motion_doodle, OBJECT_OT_motion_doodle_grease_pencil)


def register():
    for c in _CLASSES:
        bpy.utils.register_class(c)
    bpy.types.TOPBAR_MT_file_import.append(_menu_import)
    bpy.types.VIEW3D_MT_object.append(_menu_object)


def unregister():
    bpy.types.VIEW3D_MT_object.remove(_menu_object)
    bpy.types.TOPBAR_MT_file_import.remove(_menu_import)
    for c in reversed(_CLASSES):
        bpy.utils.unregister_class(c)
