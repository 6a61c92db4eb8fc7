"""Check that Blender's glTF importer reads our .glb and that each arm's hand follows its samples.

  velocurve gltf SCENE.json -o /tmp/a.glb && velocurve sample SCENE.json > /tmp/a.json
  blender -b --python scripts/blender_gltf_check.py -- /tmp/a.glb /tmp/a.json

Imports with the importer's defaults (it turns glTF's y-up into Blender's z-up, so Blender's
coordinates are the scene's own again), sets the scene's frame rate to the file's first, then
for each sequence finds the group `arm_<sequence>`, its `hand` empty (Blender renames the second
arm's objects `hand.001` etc.), and compares the hand's world position at t_n = n/fps with the
sample p_n. Prints one line per sequence and exits 1 when a check fails.
"""
import json
import sys

import bpy
import numpy

# Debian's Blender 3.4 importer uses numpy.bool, which Debian's numpy 1.24 no longer has (it needs
# the python3-numpy package: apt-get install python3-numpy). Restore the alias.
if not hasattr(numpy, 'bool'):
    numpy.bool = bool

glb_path, json_path = sys.argv[sys.argv.index('--') + 1:][:2]
samples = json.load(open(json_path))
bpy.ops.wm.read_factory_settings(use_empty=True)
sc = bpy.context.scene
# The importer places keyframe t at frame t·fps of the scene's rate: use the file's.
ts = [s['t'] for s in samples['velocity']]
fps = round(1 / (ts[1] - ts[0])) if len(ts) > 1 else 24
sc.render.fps = fps
bpy.ops.import_scene.gltf(filepath=glb_path)
names = sorted(o.name for o in bpy.data.objects)
print('blender', bpy.app.version_string, 'objects', names)
ok = True


def descendants(ob):
    for c in ob.children:
        yield c
        yield from descendants(c)


for seq in ('velocity', 'linear'):
    group = bpy.data.objects['arm_' + seq]
    chain = {o.name.split('.')[0]: o for o in descendants(group)}
    missing = [n for n in ('shoulder', 'elbow', 'wrist', 'hand') if n not in chain]
    hand = chain.get('hand')
    if missing or hand is None:
        print(seq, 'missing nodes', missing)
        ok = False
        continue
    # The importer makes the first animation active and keeps the others as actions named
    # '<animation>_<object>' (in NLA tracks): make this sequence's actions the active ones.
    for o in chain.values():
        act = bpy.data.actions.get(seq + '_' + o.name)
        if act:
            o.animation_data_create().action = act
    worst = 0.0
    for n, s in enumerate(samples[seq]):
        sc.frame_set(n)  # t_n·fps = n
        p = hand.matrix_world.translation
        worst = max(worst, sum((p[i] - s['p'][i]) ** 2 for i in range(3)) ** 0.5)
    actions = sorted({o.animation_data.action.name for o in chain.values()
                      if o.animation_data and o.animation_data.action})
    print(seq, 'chain', [chain[n].name for n in ('shoulder', 'elbow', 'wrist', 'hand')],
          'actions', actions, 'fps', sc.render.fps, 'samples', len(samples[seq]),
          'max hand error', worst)
    ok = ok and worst < 1e-4
for name in ('curve', 'samples_velocity', 'samples_linear', 'surface_g', 'surface_q'):
    ob = bpy.data.objects.get(name)
    print(name, 'vertices', len(ob.data.vertices) if ob and ob.type == 'MESH' else None)
sys.exit(0 if ok else 1)
