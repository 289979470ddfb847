#!/usr/bin/env python3
"""Writes pickup.gltf: the example's own vehicle model, a pickup truck of boxes and octagonal wheels.

Clearway's vehicle convention (assets/vehicles/*.json): metres, +y up, +z forward, +x to the car's left,
the origin on the ground under the car's centre. The model has a root node, a "body" node and one node per
wheel ("wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr") placed at the wheel centres that pickup.json names.
Run it again after changing the shape: python3 make_pickup.py > pickup.gltf
"""
import base64
import json
import math
import struct

WHEEL_RADIUS = 0.36
WHEEL_WIDTH = 0.28
WHEELS = {"wheel_fl": (0.86, 1.6), "wheel_fr": (-0.86, 1.6), "wheel_rl": (0.86, -1.55), "wheel_rr": (-0.86, -1.55)}


def box(lo, hi):
    """24 vertices with flat normals and 36 indices for an axis-aligned box."""
    positions, normals, indices = [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            u, v = [a for a in range(3) if a != axis]
            corners = []
            for cu, cv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                p = [0.0, 0.0, 0.0]
                p[axis] = hi[axis] if sign > 0 else lo[axis]
                p[u] = hi[u] if cu else lo[u]
                p[v] = hi[v] if cv else lo[v]
                corners.append(p)
            n = [0.0, 0.0, 0.0]
            n[axis] = sign
            base = len(positions)
            positions += corners
            normals += [n] * 4
            # Counter-clockwise seen from outside: flip the winding on faces whose (u, v, n) frame is left-handed.
            cross = [0.0] * 3
            cross[axis] = 1.0 if (u, v) in ((1, 2), (2, 0), (0, 1)) else -1.0
            if cross[axis] * sign > 0:
                indices += [base, base + 1, base + 2, base, base + 2, base + 3]
            else:
                indices += [base, base + 2, base + 1, base, base + 3, base + 2]
    return positions, normals, indices


def wheel(segments=8):
    """An octagonal prism about the x axis (the axle), centred on the origin."""
    positions, normals, indices = [], [], []
    half = WHEEL_WIDTH / 2
    ring = [(WHEEL_RADIUS * math.cos(2 * math.pi * k / segments), WHEEL_RADIUS * math.sin(2 * math.pi * k / segments))
            for k in range(segments)]
    for k in range(segments):  # the tread: one quad per segment
        (y0, z0), (y1, z1) = ring[k], ring[(k + 1) % segments]
        mid = 2 * math.pi * (k + 0.5) / segments
        n = [0.0, math.cos(mid), math.sin(mid)]
        base = len(positions)
        positions += [[-half, y0, z0], [half, y0, z0], [half, y1, z1], [-half, y1, z1]]
        normals += [n] * 4
        indices += [base, base + 2, base + 1, base, base + 3, base + 2]
    for sign in (-1.0, 1.0):  # the two sides: a fan around the hub
        base = len(positions)
        positions += [[sign * half, 0.0, 0.0]] + [[sign * half, y, z] for y, z in ring]
        normals += [[sign, 0.0, 0.0]] * (segments + 1)
        for k in range(segments):
            a, b = base + 1 + k, base + 1 + (k + 1) % segments
            indices += [base, a, b] if sign > 0 else [base, b, a]
    return positions, normals, indices


def merge(*parts):
    positions, normals, indices = [], [], []
    for p, n, i in parts:
        indices += [len(positions) + k for k in i]
        positions += p
        normals += n
    return positions, normals, indices


body = merge(box((-0.95, 0.45, -2.6), (0.95, 1.05, 2.6)),   # chassis and bed
             box((-0.9, 1.05, -0.1), (0.9, 1.85, 1.7)),     # cab
             box((-0.95, 1.05, -2.6), (0.95, 1.3, -0.2)))   # the bed's sides, as one low box
meshes = [("pickup_body", body, 0), ("pickup_wheel", wheel(), 1)]

blob = bytearray()
accessors, views, gltf_meshes = [], [], []
for name, (positions, normals, indices), material in meshes:
    attributes = {}
    for key, data in (("POSITION", positions), ("NORMAL", normals)):
        offset = len(blob)
        for v in data:
            blob += struct.pack("<3f", *v)
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(blob) - offset, "target": 34962})
        acc = {"bufferView": len(views) - 1, "componentType": 5126, "count": len(data), "type": "VEC3"}
        if key == "POSITION":
            acc["min"] = [min(v[a] for v in data) for a in range(3)]
            acc["max"] = [max(v[a] for v in data) for a in range(3)]
        accessors.append(acc)
        attributes[key] = len(accessors) - 1
    offset = len(blob)
    for i in indices:
        blob += struct.pack("<H", i)
    while len(blob) % 4:
        blob += b"\0"
    views.append({"buffer": 0, "byteOffset": offset, "byteLength": 2 * len(indices), "target": 34963})
    accessors.append({"bufferView": len(views) - 1, "componentType": 5123, "count": len(indices), "type": "SCALAR"})
    gltf_meshes.append({"name": name, "primitives": [{"attributes": attributes, "indices": len(accessors) - 1,
                                                      "material": material}]})

nodes = [{"name": "pickup", "children": [1, 2, 3, 4, 5]}, {"name": "body", "mesh": 0}]
for name, (x, z) in WHEELS.items():
    nodes.append({"name": name, "mesh": 1, "translation": [x, WHEEL_RADIUS, z]})

gltf = {
    "asset": {"version": "2.0", "generator": "examples/consumer/vehicles/make_pickup.py"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": nodes,
    "meshes": gltf_meshes,
    "materials": [
        {"name": "paint", "pbrMetallicRoughness": {"baseColorFactor": [0.15, 0.45, 0.25, 1.0], "metallicFactor": 0.0}},
        {"name": "tyre", "pbrMetallicRoughness": {"baseColorFactor": [0.06, 0.06, 0.06, 1.0], "metallicFactor": 0.0}},
    ],
    "accessors": accessors,
    "bufferViews": views,
    "buffers": [{"byteLength": len(blob),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}],
}
print(json.dumps(gltf, indent=1))
