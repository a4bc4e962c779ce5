# blender -b --python scripts/blender-check.py -- file.glb [skeg.json]: imports the glTF with Blender's
# own importer and, given the reference (scripts/blender-check.ts), plays its clip and compares.
import bpy, json, sys
import numpy
if "bool" not in vars(numpy):
    numpy.bool = bool  # Debian: Blender 3.4's glTF importer still uses np.bool, gone from numpy 1.24
from mathutils import Vector
argv = sys.argv[sys.argv.index('--') + 1:]
glb, ref = argv[0], (argv[1] if len(argv) > 1 else None)
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb)
arms = [o for o in bpy.data.objects if o.type == 'ARMATURE']
meshes = [o for o in bpy.data.objects if o.type == 'MESH']
skinned = [m for m in meshes if any(mod.type == 'ARMATURE' for mod in m.modifiers)]
print('BLENDER', bpy.app.version_string, 'armatures', len(arms), 'bones', sum(len(a.data.bones) for a in arms), 'meshes', len(meshes), 'skinned', len(skinned),
      'vertices', sum(len(m.data.vertices) for m in meshes), 'vertex groups', sum(len(m.vertex_groups) for m in skinned), 'actions', [a.name for a in bpy.data.actions])
if ref:
    r = json.load(open(ref))
    arm = arms[0]
    # The clip's action that moves bones (an importer that splits a clip makes more than one).
    acts = [a for a in bpy.data.actions if a.name.startswith(r['clip'])]
    act = max(acts, key=lambda a: sum(1 for c in a.fcurves if c.data_path.startswith('pose.bones')))
    arm.animation_data.action = act
    scene = bpy.context.scene
    fps = scene.render.fps / scene.render.fps_base
    f0 = act.frame_range[0]
    print('action', act.name, 'frame range', tuple(act.frame_range), 'scene fps', fps)
    worst = 0.0
    for f, pos in enumerate(r['positions']):
        t = f / r['fps']
        frame = f0 + t * fps
        scene.frame_set(int(frame), subframe=frame - int(frame))
        for j, name in enumerate(r['joints']):
            pb = arm.pose.bones.get(name)
            if pb is None:
                continue
            head = arm.matrix_world @ pb.head
            x, y, z = pos[3 * j:3 * j + 3]
            d = (head - Vector((x, -z, y))).length
            worst = max(worst, d)
    missing = [n for n in r['joints'] if n not in arm.pose.bones]
    print('RESULT frames', len(r['positions']), 'joints compared', len(r['joints']) - len(missing), 'missing', missing, 'worst mm %.4f' % (worst * 1000))

    # The skinned body at the last frame: Blender's evaluated mesh against three.js' skinned vertices (same order).
    last = len(r['positions']) - 1
    frame = f0 + last / r['fps'] * fps
    scene.frame_set(int(frame), subframe=frame - int(frame))
    dg = bpy.context.evaluated_depsgraph_get()
    m = skinned[0]
    me = m.evaluated_get(dg).to_mesh()
    ref_v = r['skinnedLast']
    if len(me.vertices) * 3 == len(ref_v):
        w = 0.0; total = 0.0
        for i, v in enumerate(me.vertices):
            p = m.matrix_world @ v.co
            d = (p - Vector((ref_v[3*i], -ref_v[3*i+2], ref_v[3*i+1]))).length
            w = max(w, d); total += d
        print('SKIN vertices', len(me.vertices), 'mean mm %.4f' % (total / len(me.vertices) * 1000), 'max mm %.4f' % (w * 1000))
    else:
        print('SKIN vertex count differs', len(me.vertices), len(ref_v) // 3)
