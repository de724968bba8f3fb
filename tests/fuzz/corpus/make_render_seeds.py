#!/usr/bin/env python3
"""Writes the seed corpora of fuzz_raster (corpus/raster) and fuzz_gl (corpus/gl): a few small
valid scenes in the byte layouts of tests/fuzz/fuzz_raster.cpp and tests/fuzz/fuzz_gl.cpp
(numbers use byte_source::number's mode bytes: 2 = byte/255, 3 = signed byte/16, 0 = raw float)."""
import os, struct

def unit(v):   return bytes([2, round(v * 255)])
def signed(v): return bytes([3, int(round(v * 16)) & 0xFF])
def raw(v):    return bytes([0]) + struct.pack('<f', v)
def vec(x, y, z): return signed(x) + signed(y) + signed(z)
def rgb(v): return unit(v) * 3

# ---- fuzz_raster: config byte, scene_from_bytes (rgb), draw_input
def raster_scene(double, interp, policy, verts, tris, depth=True, size=(16, 12), cull=0, normals=True, mv=3, proj=3):
    out = bytes([(1 if double else 0) | (interp << 1) | (policy << 3)])
    out += rgb(0.2) + rgb(0.7) + rgb(0.5) + rgb(0.0) + signed(8)   # ka kd ks e n
    out += bytes([1 | (1 << 1) | (1 << 3)])                          # 1 ambient, 1 directional, 1 point
    out += rgb(0.2)
    out += vec(0, 0, 1) + rgb(0.0) + rgb(0.8) + rgb(1.0)
    out += vec(1, 1, 2) + rgb(0.0) + rgb(0.6) + rgb(0.6) + bytes([0])
    out += vec(0, 0, 4) + vec(0, 0, 1) + bytes([0]) + vec(0, 0, 0) + vec(0, 0, 1)  # eye, view dir, 1 sample
    out += bytes([2 | (0x20 if depth else 0), size[0], size[1]])    # size mode 2: explicit w, h; guard 1
    out += bytes([7])                                                # tile 8
    out += bytes([0])                                                # viewport = whole target
    out += bytes([cull])                                             # cull, ccw, top-left, 8 bits
    out += bytes([len(verts) | (0 if normals else 0x20)])
    for v in verts: out += vec(*v)
    if normals:
        for _ in verts: out += vec(0, 0, 1)
    out += bytes([len(tris)])
    for t in tris: out += bytes(t)
    out += bytes([mv, proj])
    return out

quad = [(-1, -1, -3), (1, -1, -3), (1, 1, -3), (-1, 1, -3)]
raster = {
    'gouraud_quad_clamp': raster_scene(False, 2, 0, quad, [(0, 1, 2), (0, 2, 3)]),
    'phong_quad_double_peak': raster_scene(True, 1, 2, quad, [(0, 1, 2), (0, 2, 3)]),
    'flat_hdr_no_depth': raster_scene(False, 0, 1, quad, [(0, 1, 2)], depth=False, size=(7, 5)),
    'one_pixel_back_culled': raster_scene(True, 2, 0, quad, [(0, 2, 1), (0, 1, 2)], size=(1, 1), cull=1),
    'index_out_of_range': raster_scene(False, 2, 0, quad, [(0, 1, 5)]),
    'behind_eye_perspective': raster_scene(False, 1, 0, [(-1, -1, 3), (1, -1, -3), (0, 1, 0.25)], [(0, 1, 2)], mv=3, proj=3),
}

# ---- fuzz_gl: width, height, 8 positions, 8 normals, then op codes
def gl_ops(ops, w=12, h=10):
    out = bytes([w - 1, h - 1])
    pos = [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0), (0, 0, 0.5), (0.5, -0.5, -0.5), (-0.5, 0.5, 0), (0, 1, 0)]
    out += b''.join(vec(*p) for p in pos) + b''.join(vec(0, 0, 1) for _ in pos)
    return out + b''.join(ops)

KNOWN = ['POINTS', 'LINES', 'LINE_LOOP', 'LINE_STRIP', 'TRIANGLES', 'TRIANGLE_STRIP', 'TRIANGLE_FAN', 'QUADS',
         'QUAD_STRIP', 'POLYGON', 'CULL_FACE', 'LIGHTING', 'DEPTH_TEST', 'NORMALIZE', 'RESCALE_NORMAL', 'LIGHT0',
         'LIGHT1', 'LIGHT2', 'LIGHT7', 'LIGHT8', 'AMBIENT', 'DIFFUSE', 'SPECULAR', 'POSITION']
def enum(name): return bytes([KNOWN.index(name)])
enable_lighting = bytes([0]) + enum('LIGHTING') + bytes([0]) + enum('LIGHT0') + bytes([0]) + enum('DEPTH_TEST')
light_position = bytes([2, 0]) + enum('POSITION') + signed(0) + signed(0) + signed(1) + signed(0)
triangle = bytes([16, 0, 3, 0, 1, 2])                 # begin(TRIANGLES), 3 array vertices, end
fan = bytes([16, 2, 5, 0, 1, 2, 3, 4])                # begin(TRIANGLE_FAN)
# draw_elements: flag byte (no raw enum), mode TRIANGLES, count 6, 12 index bytes, type UNSIGNED_INT
elements = bytes([18, 0, 4, 6, 0, 1, 2, 0, 2, 3, 0, 0, 0, 0, 0, 0, 0])
arrays_on = bytes([17, 3])
read_back = bytes([23, 0, 0, 12, 10, 1])
scale_zero = bytes([9]) + signed(0) + signed(0) + signed(1) + signed(1) + bytes([1])  # scalef(0, 1, 1)
gl = {
    'lit_triangle': gl_ops([enable_lighting, light_position, triangle, read_back]),
    'unlit_fan': gl_ops([fan, read_back]),
    'draw_elements_lit': gl_ops([enable_lighting, arrays_on, elements, read_back]),
    'singular_modelview_normals': gl_ops([enable_lighting, scale_zero, triangle, read_back]),
}

here = os.path.dirname(os.path.abspath(__file__))
for folder, seeds in (('raster', raster), ('gl', gl)):
    os.makedirs(os.path.join(here, folder), exist_ok=True)
    for name, data in seeds.items():
        with open(os.path.join(here, folder, name), 'wb') as f:
            f.write(data)
