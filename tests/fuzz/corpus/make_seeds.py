#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_shading (byte layout of tests/fuzz/scene_from_bytes.hpp)."""
import os, struct

def unit(v):  return bytes([2, round(v * 255)])          # byte / 255
def signed(v): return bytes([3, int(v * 16) & 0xFF])     # signed byte / 16
def raw(v):   return bytes([0]) + struct.pack('<f', v)  # any float bit pattern

CHANNELS = {0: 3, 1: 3, 2: 4, 3: 1}  # rgb<float>, rgb<double>, rgba<float>, gray<double>

def colour(kind, v): return b''.join(unit(v) for _ in range(CHANNELS[kind]))
def vec(x, y, z): return signed(x) + signed(y) + signed(z)

def scene(kind, ka, kd, ks, n, e, ambient, dirs, points, spots, samples):
    out = bytes([kind]) + colour(kind, ka) + colour(kind, kd) + colour(kind, ks) + colour(kind, e) + signed(n)
    out += bytes([(1 if ambient is not None else 0) | (len(dirs) << 1) | (len(points) << 3) | (len(spots) << 5)])
    if ambient is not None: out += colour(kind, ambient)
    for d in dirs: out += vec(*d) + colour(kind, 0.1) + colour(kind, 0.8) + colour(kind, 1.0)
    for p, att in points:
        out += vec(*p) + colour(kind, 0.1) + colour(kind, 0.7) + colour(kind, 0.9)
        out += bytes([1]) + b''.join(unit(k) for k in att) if att else bytes([0])
    for p, d, cutoff, exponent in spots:
        out += vec(*p) + vec(*d) + raw(cutoff) + raw(exponent)
        out += colour(kind, 0.0) + colour(kind, 1.0) + colour(kind, 1.0) + bytes([0])
    out += vec(0, 0, 4) + vec(0, 0, 1)  # eye, view direction
    out += bytes([len(samples) - 1])
    for p, nrm in samples: out += vec(*p) + vec(*nrm)
    return out

seeds = {
    'lambert_one_light': scene(0, 0.2, 0.4, 0.0, 0, 0.0, 1.0, [(0, 0, 1)], [], [], [((0, 0, 0), (0, 0, 1))]),
    'phong_n4_double': scene(1, 0.2, 0.2, 0.6, 4, 0.0, 1.0, [(1, 0, 1)], [], [], [((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (1, 0, 1))]),
    'point_attenuated_rgba': scene(2, 0.2, 0.8, 0.5, 2, 0.1, 0.5, [], [((0, 0, 2), (0.5, 0.25, 0.1)), ((1, 1, 1), None)], [],
                                   [((0, 0, 0), (0, 0, 1)), ((0.5, 0, 0), (0, 1, 1))]),
    'spot_cone_gray': scene(3, 0.1, 0.7, 0.7, 7, 0.0, None, [], [], [((0, 0, 3), (0, 0, -1), 30.0, 8.0), ((2, 0, 2), (-1, 0, -1), 180.0, 0.0)],
                            [((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (0, 0, 1)), ((3, 0, 0), (0, 0, 1))]),
    'many_lights_overflow': scene(0, 1.0, 1.0, 1.0, 7, 1.0, 1.0, [(0, 0, 1), (1, 0, 1), (0, 1, 1)],
                                  [((0, 0, 1), None), ((0, 1, 1), None), ((1, 0, 1), None)], [], [((0, 0, 0), (0, 0, 1))]),
    'behind_surface': scene(1, 0.2, 0.8, 1.0, 0, 0.0, 1.0, [(0, 0, -1)], [((0, 0, -1), None)], [], [((0, 0, 0), (0, 0, 1))]),
}
here = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'shading')
os.makedirs(here, exist_ok=True)
for name, data in seeds.items():
    with open(os.path.join(here, name), 'wb') as f: f.write(data)
