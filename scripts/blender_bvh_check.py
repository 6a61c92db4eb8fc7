"""Check that Blender's BVH importer reads our BVH and that the hand tip follows the samples.

  velocurve bvh SCENE.json > /tmp/a.bvh && velocurve sample SCENE.json > /tmp/a.json
  blender -b --python scripts/blender_bvh_check.py -- /tmp/a.bvh /tmp/a.json

Imports with axis_up='Z', axis_forward='Y' (our scenes are z-up), then compares the world
position of the wrist bone's tail (the End Site) at every frame with the velocity samples.
"""
import builtins
import json
import sys

import bpy

# Debian's Blender 3.4 importer calls open(path, 'rU'), which Python 3.11 rejects; drop the 'U'.
_open = builtins.open
builtins.open = lambda f, mode='r', *a, **k: _open(f, mode.replace('U', ''), *a, **k)

bvh_path, json_path = sys.argv[sys.argv.index('--') + 1:][:2]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_anim.bvh(filepath=bvh_path, axis_forward='Y', axis_up='Z', frame_start=1,
                        use_fps_scale=False, update_scene_fps=True)
ob = bpy.context.object
sc = bpy.context.scene
samples = json.load(open(json_path))['velocity']
worst = 0.0
for n, s in enumerate(samples):
    sc.frame_set(n + 1)
    tip = ob.matrix_world @ ob.pose.bones['wrist'].tail
    worst = max(worst, sum((tip[i] - s['p'][i]) ** 2 for i in range(3)) ** 0.5)
print('blender', bpy.app.version_string, 'bones', [b.name for b in ob.pose.bones],
      'action frames', tuple(ob.animation_data.action.frame_range), 'fps', sc.render.fps,
      'samples', len(samples), 'max tip error', worst)
