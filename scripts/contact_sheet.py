# Contact sheet of creature files: one three-quarter view each, in a grid, rendered by Blender's
# workbench on the CPU with the files' vertex colours. Run through scripts/contact-sheet.
#   blender -b --factory-startup --python-exit-code 1 --python contact_sheet.py -- OUT.png COLS TILE_W TILE_H FOCUS A.glb B.glb ...
# FOCUS is `body` (the whole creature, framed alike) or `head` (a close-up of the vertices
# skinned to head, jaw and eyes; for swimmers, to the front spine bone).
import bpy, sys, os
import numpy as np
if not hasattr(np, "bool"):
    np.bool = bool
from mathutils import Vector

argv = sys.argv[sys.argv.index("--") + 1:]
png, cols, tw, th, focus = argv[0], int(argv[1]), int(argv[2]), int(argv[3]), argv[4]
files = argv[5:]
HEAD_GROUPS = {"head", "jaw", "eye_L", "eye_R", "spine_00"}
tiles = []
for k, src in enumerate(files):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=src)
    sc = bpy.context.scene
    dg = bpy.context.evaluated_depsgraph_get()
    pts, head_pts = [], []
    for o in sc.objects:
        if o.type != "MESH":
            continue
        names = {g.index: g.name for g in o.vertex_groups}
        ev = o.evaluated_get(dg); me = ev.to_mesh()
        for v in me.vertices:
            p = ev.matrix_world @ v.co
            pts.append(p)
            if any(names.get(g.group) in HEAD_GROUPS and g.weight > 0.5 for g in o.data.vertices[v.index].groups):
                head_pts.append(p)
        ev.to_mesh_clear()
    sel = head_pts if focus == "head" and head_pts else pts
    lo = Vector((min(p.x for p in sel), min(p.y for p in sel), min(p.z for p in sel)))
    hi = Vector((max(p.x for p in sel), max(p.y for p in sel), max(p.z for p in sel)))
    if focus != "head":
        lo.z = min(lo.z, 0.0)
    c = (lo + hi) / 2; size = max((hi - lo).length, 1e-3)
    allp = Vector((min(p.x for p in pts), min(p.y for p in pts), 0.0))
    bpy.ops.mesh.primitive_plane_add(size=max((hi - lo).length, 1.0) * 20, location=(c.x, c.y, 0))
    ground = bpy.context.active_object
    mat = bpy.data.materials.new("ground"); mat.diffuse_color = (0.55, 0.55, 0.5, 1); ground.data.materials.append(mat)
    sc.render.engine = "BLENDER_WORKBENCH"
    sh = sc.display.shading
    sh.light = "STUDIO"; sh.color_type = "VERTEX"; sh.show_shadows = True; sh.show_cavity = False
    sc.display.shadow_focus = 0.2
    sc.render.resolution_x, sc.render.resolution_y = tw, th
    world = bpy.data.worlds.new("w"); sc.world = world; world.color = (0.6, 0.62, 0.66)
    cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam")); sc.collection.objects.link(cam); sc.camera = cam
    cam.data.type = "ORTHO"; cam.data.ortho_scale = size * (1.05 if focus == "head" else 0.95)
    # glTF +Z (front) is Blender -Y: a three-quarter view from the front left, a little above.
    d = Vector((0.8, -0.9, 0.45) if focus == "head" else (0.75, -0.75, 0.6)).normalized()
    cam.location = c + d * size * 3
    cam.rotation_euler = (c - cam.location).to_track_quat("-Z", "Y").to_euler()
    out = png + f".{k}.png"
    sc.render.filepath = out; bpy.ops.render.render(write_still=True); tiles.append(out)
rows = (len(tiles) + cols - 1) // cols
sheet_px = np.full((rows * th, cols * tw, 4), 0.6, np.float32); sheet_px[..., 3] = 1.0
for i, t in enumerate(tiles):
    im = bpy.data.images.load(t)
    a = np.array(im.pixels[:], np.float32).reshape(th, tw, 4)
    r, cidx = i // cols, i % cols
    # Blender's pixel rows run bottom to top.
    y0 = (rows - 1 - r) * th
    sheet_px[y0:y0 + th, cidx * tw:(cidx + 1) * tw] = a
sheet = bpy.data.images.new("sheet", cols * tw, rows * th); sheet.pixels = sheet_px.ravel()
sheet.filepath_raw = png; sheet.file_format = "PNG"; sheet.save()
for t in tiles:
    os.remove(t)
print("wrote", png)
