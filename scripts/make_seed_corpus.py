#!/usr/bin/env python3
"""Writes the geometry fuzz seed corpus (deterministic; committed output).

Byte layout read by fuzz/geometry_fuzz.cpp: per primitive a kind byte, then
values (a tag byte and an int16 on a 1/4096 m grid, or, for tag % 8 == 7, a
raw double), then the threshold byte, the cell exponent byte and three int16
cell coordinates.
"""
import os, random, struct, sys

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "fuzz", "corpus", "geometry")
os.makedirs(out, exist_ok=True)

def val(x):  # dyadic value on the 1/4096 grid
    return bytes([0]) + struct.pack("<h", int(round(x * 4096)))

def raw(x):
    return bytes([7]) + struct.pack("<d", x)

def pt(x, y, z):
    return val(x) + val(y) + val(z)

seeds = {
    # sphere vs sphere touching
    "sphere_touch": bytes([0]) + pt(0, 0, 0) + val(0.5) + bytes([1]) + bytes([0]) + pt(1, 0, 0) + val(0.5) + bytes([1]) + bytes([0, 0]) + struct.pack("<hhh", 0, 0, 0),
    # capsule over a box face (FCL #568 shape)
    "capsule_box": bytes([1]) + pt(-1, 0, 0.5) + val(0.02) + bytes([1]) + pt(1, 0, 0.5) + bytes([2]) + pt(0, 0, 0) + val(0) + bytes([1]) + pt(0.5, 0.5, 0.5) + bytes([1, 1, 1]) + bytes([127, 0, 0, 0, 1, 1]) + bytes([16, 2]) + struct.pack("<hhh", 0, 0, 0),
    # box vs box edge to edge
    "box_box_edge": bytes([2]) + pt(0, 0, 0) + val(0) + bytes([1]) + pt(1, 1, 1) + bytes([1, 1, 1]) + bytes([127, 0, 0, 0, 1, 1]) + bytes([2]) + pt(2, 2, 0) + val(0) + bytes([1]) + pt(1, 1, 1) + bytes([1, 1, 1]) + bytes([90, 0, 0, 90, 1, 1]) + bytes([0, 1]) + struct.pack("<hhh", 1, 1, 0),
    # NaN centre: must be rejected
    "nan_centre": bytes([0]) + raw(float("nan")) + val(0) + val(0) + val(1) + bytes([1]) + bytes([0]) + pt(0, 0, 0) + val(1) + bytes([1]) + bytes([0, 0]) + struct.pack("<hhh", 0, 0, 0),
    # infinite capsule end
    "inf_end": bytes([1]) + pt(0, 0, 0) + val(0.1) + bytes([1]) + raw(float("inf")) + val(0) + val(0) + bytes([0]) + pt(0, 0, 0) + val(1) + bytes([1]) + bytes([0, 0]) + struct.pack("<hhh", 0, 0, 0),
}
rng = random.Random(20261212)
for i in range(24):
    seeds["random_%02d" % i] = bytes(rng.randrange(256) for _ in range(rng.randrange(24, 160)))
for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
print("wrote %d seeds to %s" % (len(seeds), out))
