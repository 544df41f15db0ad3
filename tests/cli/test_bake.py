#!/usr/bin/env python3
"""pbrt-bake, through the real executables: closed forms (the floor of an open box, a V-groove,
a convex solid, a vertex under a polygonal disk) with the exact method to machine precision and
with Embree within the weight of the texels the exact maps find partly covered; round trips of
PLY (ascii and binary), OBJ and glTF (.gltf and .glb, with node transforms and a mesh placed
twice) that keep every input value, read back with Python's struct and json and with assimp (pbrt
through Shape "meshfile"); the bunny through pbrt-bake against pbrt + pbrt-vismap ply; the errors.

Run by ctest with PBRT, PBRT_BAKE, PBRT_VISMAP, PBRT_SOURCE_DIR and PBRT_SHARED_SCENES_DIR set."""
import base64
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

import numpy as np

PBRT = os.environ["PBRT"]
BAKE = os.environ["PBRT_BAKE"]
VISMAP = os.environ["PBRT_VISMAP"]
SOURCE = os.environ["PBRT_SOURCE_DIR"]
SHARED = os.environ["PBRT_SHARED_SCENES_DIR"]
sys.path.insert(0, os.path.join(SOURCE, "python"))
import pbrt_vismap  # noqa: E402


def run(args, cwd, timeout=600):
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=timeout)


# ---- writing and reading the meshes ------------------------------------------------------------

def write_ply(path, positions, faces, normals=None, extra=None, binary=True):
    """extra: {name: per-vertex float list}, written after the normals."""
    extra = extra or {}
    header = "ply\nformat %s 1.0\ncomment a test mesh\nelement vertex %d\n" % (
        "binary_little_endian" if binary else "ascii", len(positions))
    header += "property float x\nproperty float y\nproperty float z\n"
    if normals is not None:
        header += "property float nx\nproperty float ny\nproperty float nz\n"
    for name in extra:
        header += "property float %s\n" % name
    header += "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(faces)
    with open(path, "wb") as f:
        f.write(header.encode())
        for v, p in enumerate(positions):
            row = list(p) + (list(normals[v]) if normals is not None else []) + \
                [extra[k][v] for k in extra]
            if binary:
                f.write(struct.pack("<%df" % len(row), *row))
            else:
                f.write((" ".join(repr(float(np.float32(x))) for x in row) + "\n").encode())
        for face in faces:
            if binary:
                f.write(struct.pack("<B%di" % len(face), len(face), *face))
            else:
                f.write((" ".join(str(x) for x in [len(face)] + list(face)) + "\n").encode())


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def read_ply(path):
    """(header lines, {element: (properties, rows)}) for ascii and binary little-endian PLY."""
    data = read_bytes(path)
    end = data.index(b"end_header\n") + len(b"end_header\n")
    lines = data[:end].decode().splitlines()
    binary = "format binary_little_endian 1.0" in lines
    elements = []
    for line in lines:
        w = line.split()
        if w[0] == "element":
            elements.append((w[1], int(w[2]), []))
        elif w[0] == "property":
            elements[-1][2].append(w[1:])
    sizes = {"float": ("f", 4), "uchar": ("B", 1), "int": ("i", 4), "double": ("d", 8)}
    out = {}
    pos = end
    tokens = data[end:].split() if not binary else None
    t = 0
    for name, count, props in elements:
        rows = []
        for _ in range(count):
            row = []
            for p in props:
                if p[0] == "list":
                    if binary:
                        n = struct.unpack_from("<" + sizes[p[1]][0], data, pos)[0]
                        pos += sizes[p[1]][1]
                        row.append(list(struct.unpack_from("<%d%s" % (n, sizes[p[2]][0]), data,
                                                           pos)))
                        pos += n * sizes[p[2]][1]
                    else:
                        n = int(tokens[t])
                        row.append([int(x) for x in tokens[t + 1:t + 1 + n]])
                        t += 1 + n
                else:
                    if binary:
                        row.append(struct.unpack_from("<" + sizes[p[0]][0], data, pos)[0])
                        pos += sizes[p[0]][1]
                    else:
                        row.append(float(tokens[t]))
                        t += 1
            rows.append(row)
        out[name] = ([p[-1] for p in props], rows)
    return lines, out


def ply_column(ply, name):
    props, rows = ply["vertex"]
    k = props.index(name)
    return np.array([r[k] for r in rows])


def bake(tmp, model, out, *extra, expect=0):
    r = run([BAKE, "--quiet", model, "-o", out] + list(extra), tmp)
    if r.returncode != expect:
        raise AssertionError("pbrt-bake %s exited %d:\n%s%s" % (" ".join(extra), r.returncode,
                                                                r.stdout, r.stderr))
    return r


def fan(center, ring):
    """Triangles (c, ring[k], ring[k+1]) around a closed ring."""
    return [[center, ring[k], ring[(k + 1) % len(ring)]] for k in range(len(ring))]


# ---- closed forms ------------------------------------------------------------------------------

def corner_form_factor(x, y):
    """Point to an axis-parallel rectangle above it, the point under one corner (X = a/h,
    Y = b/h): the cosine-weighted fraction of the hemisphere that sees the rectangle."""
    px, py = math.sqrt(1 + x * x), math.sqrt(1 + y * y)
    return (x / px * math.atan(y / px) + y / py * math.atan(x / py)) / (2 * math.pi)


def polygon_form_factor(point, normal, vertices):
    """Lambert's contour formula: (1 / 2 pi) sum over edges of the angle the edge subtends times
    the cosine between the normal and the normal of the edge's plane through the point."""
    total = 0.0
    n = len(vertices)
    for k in range(n):
        a = np.asarray(vertices[k], float) - point
        b = np.asarray(vertices[(k + 1) % n], float) - point
        c = np.cross(a, b)
        angle = math.atan2(np.linalg.norm(c), np.dot(a, b))
        total += angle * np.dot(normal, c / np.linalg.norm(c))
    return abs(total) / (2 * math.pi)


def eye_offset(positions):
    """How far sequence_renderer moves a frame off its surface along the normal: its default
    normaloffset, 2^-20 of the largest absolute coordinate of the scene."""
    return 2.0 ** -20 * max(abs(float(np.float32(c))) for p in positions for c in p)


def open_box(a=1.0, h=1.0, n=8):
    """A box of floor [-a, a]^2 at y = 0, walls to y = h, open at the top; the floor is a fan
    around its centre (vertex 0), walls inwards. Normals given (the floor's up)."""
    positions = [(0.0, 0.0, 0.0)]
    ring = []
    for k in range(4 * n):  # the floor's boundary, counter-clockwise seen from above
        side, t = divmod(k, n)
        s = -a + 2 * a * t / n
        p = [(s, 0, -a), (a, 0, s), (-s, 0, a), (-a, 0, -s)][side]
        ring.append(len(positions))
        positions.append(p)
    faces = [[0, ring[(k + 1) % len(ring)], ring[k]] for k in range(len(ring))]  # up: y
    normals = [(0.0, 1.0, 0.0)] * len(positions)
    corners = [(-a, -a), (a, -a), (a, a), (-a, a)]
    for k in range(4):  # walls: quads facing inwards
        (x0, z0), (x1, z1) = corners[k], corners[(k + 1) % 4]
        base = len(positions)
        positions += [(x0, 0.0, z0), (x1, 0.0, z1), (x1, h, z1), (x0, h, z0)]
        inward = (-(z1 - z0), 0.0, (x1 - x0))
        length = math.hypot(inward[0], inward[2])
        normals += [(inward[0] / length, 0.0, inward[2] / length)] * 4
        faces.append([base, base + 3, base + 2, base + 1])
    return positions, faces, normals


class Scratch(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.base = tempfile.mkdtemp(prefix="pbrt-bake-test-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.base, ignore_errors=True)

    def scratch(self):
        return tempfile.mkdtemp(dir=self.base)


class ClosedForms(Scratch):
    def exact_and_embree(self, tmp, positions, faces, normals, vertex, resolution=32):
        write_ply(os.path.join(tmp, "m.ply"), positions, faces, normals)
        bake(tmp, "m.ply", "exact.ply", "--method", "exact", "--resolution", str(resolution),
             "--keep-maps", "exact.vismaps")
        bake(tmp, "m.ply", "embree.ply", "--resolution", str(resolution))
        _, exact = read_ply(os.path.join(tmp, "exact.ply"))
        _, embree = read_ply(os.path.join(tmp, "embree.ply"))
        maps = pbrt_vismap.load(os.path.join(tmp, "exact.vismaps"))
        k = list(maps.frame_index).index(vertex)
        texels = maps.texels[k]
        weights = pbrt_vismap._local_weights(texels.shape[-1])
        partial = sum(float(np.sum(weights[f][1][(texels[f] > 0) & (texels[f] < 1)]))
                      for f in range(5))
        return (ply_column(exact, "ao")[vertex], ply_column(embree, "ao")[vertex], partial,
                exact, embree)

    def test_centre_of_the_floor_of_an_open_box(self):
        tmp = self.scratch()
        a, h = 1.0, 1.5
        positions, faces, normals = open_box(a, h)
        # What the opening's square subtends from the eye (the vertex, moved up by the offset).
        lift = h - eye_offset(positions)
        expected = 4 * corner_form_factor(a / lift, a / lift)
        exact, embree, bound, _, _ = self.exact_and_embree(tmp, positions, faces, normals, 0)
        self.assertAlmostEqual(exact, expected, delta=1e-6)  # float32 in the file
        self.assertLessEqual(abs(embree - exact), bound + 1e-6)
        self.assertGreater(bound, 0)
        # Beyond the AO distance nothing counts: every wall is farther than a / 2 along any ray.
        bake(tmp, "m.ply", "near.ply", "--distance", str(0.5 * a))
        _, near = read_ply(os.path.join(tmp, "near.ply"))
        self.assertEqual(ply_column(near, "ao")[0], 1.0)
        print("open box floor centre: exact %.7f, closed form %.7f, embree %.7f (bound %.2g)"
              % (exact, expected, embree, bound))

    def test_v_groove(self):
        """A groove of two planes meeting at the crease (the z axis) with an opening angle
        alpha, the vertex on the crease, its normal the bisector: of an infinite groove the
        cosine-weighted unoccluded fraction is sin(alpha / 2) (the 2D string rule). Here the
        groove is 60 times as long as it is wide: the directions that leave past its ends lie
        within atan(1/60) of the crease, perpendicular to the normal, and weigh below 1e-5."""
        tmp = self.scratch()
        alpha = math.radians(70)
        half = alpha / 2
        w, length = 1.0, 60.0
        left = (-w * math.sin(half), w * math.cos(half))
        right = (w * math.sin(half), w * math.cos(half))
        # Each plane a fan from the crease vertex 0: (0, c-, r-), (0, r-, r+), (0, r+, c+).
        positions = [(0.0, 0.0, 0.0), (0.0, 0.0, -length), (0.0, 0.0, length)]
        faces = []
        for (x, y) in (left, right):
            base = len(positions)
            positions += [(x, y, -length), (x, y, length)]
            faces += [[0, 1, base], [0, base, base + 1], [0, base + 1, 2]]
        normals = [(0.0, 1.0, 0.0)] * len(positions)
        exact, embree, bound, exact_ply, _ = self.exact_and_embree(tmp, positions, faces,
                                                                   normals, 0)
        # From the eye, the vertex moved up the bisector by the offset, each rim is a little
        # farther from the bisector than alpha / 2.
        eps = eye_offset(positions)
        seen = math.atan2(w * math.sin(half), w * math.cos(half) - eps)
        self.assertAlmostEqual(exact, math.sin(seen), delta=1e-5)
        self.assertLessEqual(abs(embree - exact), bound + 1e-6)
        bent = np.array([ply_column(exact_ply, c)[0] for c in ("bent_nx", "bent_ny", "bent_nz")])
        self.assertAlmostEqual(float(np.linalg.norm(bent)), 1.0, delta=1e-6)
        self.assertGreater(bent[1], 1 - 1e-6)  # along the bisector
        print("V-groove of 70 degrees: exact %.7f, sin(alpha/2) %.7f, embree %.7f, bent %s"
              % (exact, math.sin(half), embree, bent))

    def test_convex_solid(self):
        """Every direction above a vertex of a convex solid escapes: ao 1, the bent normal the
        normal (the five faces of a hemicube are symmetric about it)."""
        tmp = self.scratch()
        s = 0.5
        positions = [(x, y, z) for x in (-s, s) for y in (-s, s) for z in (-s, s)]
        quads = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4],
                 [1, 5, 7, 3]]
        write_ply(os.path.join(tmp, "cube.ply"), positions, quads)
        for method in ("embree", "exact", "gl"):
            bake(tmp, "cube.ply", method + ".ply", "--method", method, "--resolution", "16",
                 "--keep-maps", method + ".vismaps")
            _, out = read_ply(os.path.join(tmp, method + ".ply"))
            ao = ply_column(out, "ao")
            self.assertTrue(np.all(ao == 1.0), (method, ao))
            bent = np.stack([ply_column(out, c) for c in ("bent_nx", "bent_ny", "bent_nz")], 1)
            maps = pbrt_vismap.load(os.path.join(tmp, method + ".vismaps"))
            self.assertEqual(list(maps.frame_index), list(range(8)))
            normal = maps.view / np.linalg.norm(maps.view, axis=1)[:, None]  # the frames' own
            self.assertLess(float(np.max(np.abs(bent - normal))), 1e-6, method)

    def test_vertex_under_a_disk(self):
        """A vertex on a small floor under a 64-gon of radius r at height h: ao = 1 minus the
        polygon's form factor (Lambert's formula)."""
        tmp = self.scratch()
        r, h, n = 0.8, 0.5, 64
        positions = [(0.0, 0.0, 0.0), (-0.01, 0.0, -0.01), (0.01, 0.0, -0.01), (0.01, 0.0, 0.01),
                     (-0.01, 0.0, 0.01)]
        faces = [[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 1, 4]]
        ring = []
        for k in range(n):
            t = 2 * math.pi * k / n
            ring.append(len(positions))
            positions.append((r * math.cos(t), h, r * math.sin(t)))
        centre = len(positions)
        positions.append((0.0, h, 0.0))
        faces += fan(centre, ring)
        normals = [(0.0, 1.0, 0.0)] * len(positions)
        disk = [np.float32(positions[i]) for i in ring]
        eye = np.array([0, eye_offset(positions), 0])
        expected = 1 - polygon_form_factor(eye, np.array([0, 1.0, 0]), disk)
        exact, embree, bound, _, _ = self.exact_and_embree(tmp, positions, faces, normals, 0)
        self.assertAlmostEqual(exact, expected, delta=1e-6)
        self.assertLessEqual(abs(embree - exact), bound + 1e-6)
        print("under a disk: exact %.7f, Lambert %.7f, embree %.7f" % (exact, expected, embree))


class RoundTrips(Scratch):
    def test_ply_keeps_everything_and_adds_the_values(self):
        tmp = self.scratch()
        positions, faces, normals = open_box()
        quality = [0.25 * i for i in range(len(positions))]
        for binary in (True, False):
            name = "b" if binary else "a"
            src = os.path.join(tmp, name + ".ply")
            write_ply(src, positions, faces, normals, {"quality": quality}, binary=binary)
            bake(tmp, src, name + "_ao.ply", "--sh", "2")
            lines_in, before = read_ply(src)
            lines_out, after = read_ply(os.path.join(tmp, name + "_ao.ply"))
            props = after["vertex"][0]
            self.assertEqual(props[:7], before["vertex"][0])
            self.assertEqual(props[7:], ["ao", "bent_nx", "bent_ny", "bent_nz", "sh_0", "sh_1",
                                         "sh_2", "sh_3", "red", "green", "blue"])
            self.assertEqual(len(after["vertex"][1]), len(positions))
            for old, new in zip(before["vertex"][1], after["vertex"][1]):
                self.assertEqual(new[:7], old)
                ao = new[7]
                self.assertTrue(0 <= ao <= 1)
                self.assertEqual(new[-3:], [round(255 * ao)] * 3)
            self.assertEqual(after["face"], before["face"])  # quads stay quads
            self.assertTrue(any("pbrt-bake" in line and "cosine" in line for line in lines_out))
            # assimp reads it: every vertex a frame of pbrt's sequence through Shape "meshfile".
            self.assertEqual(self.assimp_vertices(tmp, name + "_ao.ply"), len(positions))
        # Baking a baked file again is refused, not duplicated.
        r = bake(tmp, "b_ao.ply", "again.ply", expect=1)
        self.assertIn("already has a property 'ao'", r.stderr)

    def assimp_vertices(self, tmp, model):
        with open(os.path.join(tmp, "count.pbrt"), "w") as f:
            f.write('Film "hemicube_vismap" "string filename" "count.vismaps" '
                    '"integer xresolution" 2 "integer yresolution" 2\n'
                    'Sampler "hemicube_sampler" "integer xresolution" 2 "integer yresolution" 2\n'
                    'Camera "hemicube_camera"\n'
                    'SurfaceIntegrator "visibility"\n'
                    'Renderer "sequence_renderer" "integer meshshape" 0\n'
                    'WorldBegin\nShape "meshfile" "string filename" "%s"\nWorldEnd\n' % model)
        shutil.rmtree(os.path.join(tmp, "count.vismaps"), ignore_errors=True)
        r = run([PBRT, "--quiet", "--stats", "count.json", "count.pbrt"], tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(tmp, "count.json")) as f:
            stats = json.load(f)
        return stats["frames"] + stats.get("frames_skipped", 0)

    def test_obj_keeps_every_line_and_colours_the_vertices(self):
        tmp = self.scratch()
        positions, faces, _ = open_box()
        lines = ["# a test model", "mtllib box.mtl", "o box", "g floor"]
        lines += ["v %r %r %r" % p for p in positions]
        lines += ["vt 0.5 0.5", "vn 0 1 0", "usemtl grey", "s off"]
        lines += ["f " + " ".join("%d/1/1" % (i + 1) for i in face) for face in faces]
        with open(os.path.join(tmp, "box.obj"), "w") as f:
            f.write("\n".join(lines) + "\n")
        r = bake(tmp, "box.obj", "box_ao.obj")
        self.assertIn("vertex colours only", r.stderr)
        out = read_bytes(os.path.join(tmp, "box_ao.obj")).decode().splitlines()
        self.assertEqual(len(out), len(lines))
        v = 0
        for old, new in zip(lines, out):
            if old.startswith("v "):
                self.assertTrue(new.startswith(old + " "), (old, new))
                r, g, b = (float(x) for x in new[len(old):].split())
                self.assertTrue(r == g == b and 0 <= r <= 1)
                v += 1
            else:
                self.assertEqual(new, old)
        self.assertEqual(v, len(positions))

    def gltf_model(self):
        """Two meshes: a cube (mesh 0) placed twice, by a rotated, scaled, translated node and by
        its child; and a floor quad (mesh 1, two primitives) untransformed."""
        s = 0.5
        cube = [(x, y, z) for x in (-s, s) for y in (-s, s) for z in (-s, s)]
        quads = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4],
                 [1, 5, 7, 3]]
        cube_idx = [i for q in quads for i in (q[0], q[1], q[2], q[0], q[2], q[3])]
        cube_n = [tuple(np.array(p) / np.linalg.norm(p)) for p in cube]
        # Far below: the cube's top corners do not see it (it lies below their horizons).
        floor1 = [(-3.0, -50.0, -3.0), (3.0, -50.0, -3.0), (3.0, -50.0, 0.0), (-3.0, -50.0, 0.0)]
        floor2 = [(-3.0, -50.0, 0.0), (3.0, -50.0, 0.0), (3.0, -50.0, 3.0), (-3.0, -50.0, 3.0)]
        up = [(0.0, 1.0, 0.0)] * 4
        blob = b""
        views, accessors = [], []

        def add(values, fmt, type_, component, target):
            nonlocal blob
            while len(blob) % 4:
                blob += b"\0"
            data = b"".join(struct.pack("<" + fmt, *v) if isinstance(v, tuple) else
                            struct.pack("<" + fmt, v) for v in values)
            views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data),
                          "target": target})
            blob += data
            a = {"bufferView": len(views) - 1, "componentType": component, "count": len(values),
                 "type": type_}
            if type_ == "VEC3" and fmt == "fff" and target == 34962:
                arr = np.array(values)
                a["min"], a["max"] = arr.min(0).tolist(), arr.max(0).tolist()
            accessors.append(a)
            return len(accessors) - 1

        cube_p = add(cube, "fff", "VEC3", 5126, 34962)
        cube_nn = add(cube_n, "fff", "VEC3", 5126, 34962)
        cube_i = add(cube_idx, "H", "SCALAR", 5123, 34963)
        prims = []
        for fl in (floor1, floor2):
            p = add(fl, "fff", "VEC3", 5126, 34962)
            n = add(up, "fff", "VEC3", 5126, 34962)
            i = add([0, 2, 1, 0, 3, 2], "I", "SCALAR", 5125, 34963)
            prims.append({"attributes": {"POSITION": p, "NORMAL": n}, "indices": i,
                          "material": 0})
        doc = {
            "asset": {"version": "2.0", "generator": "test_bake.py"},
            "scene": 0,
            "scenes": [{"nodes": [0, 2], "name": "the scene"}],
            "nodes": [{"name": "cube", "mesh": 0, "translation": [0.5, 0.25, -0.5],
                       "rotation": [0.0, math.sin(0.3), 0.0, math.cos(0.3)],
                       "scale": [1.5, 1.5, 1.5], "children": [1]},
                      {"name": "cube again", "mesh": 0, "translation": [1.2, 0.0, 0.0]},
                      {"name": "floor", "mesh": 1}],
            "meshes": [{"name": "cube", "primitives": [
                {"attributes": {"POSITION": cube_p, "NORMAL": cube_nn}, "indices": cube_i}]},
                {"name": "floor", "primitives": prims}],
            "materials": [{"name": "grey", "pbrMetallicRoughness": {"baseColorFactor":
                                                                    [0.5, 0.5, 0.5, 1.0]}}],
            "accessors": accessors, "bufferViews": views,
            "buffers": [{"byteLength": len(blob)}],
        }
        return doc, blob, cube_n

    def write_gltf(self, path, doc, blob):
        if path.endswith(".glb"):
            text = json.dumps(doc).encode()
            text += b" " * (-len(text) % 4)
            bin_ = blob + b"\0" * (-len(blob) % 4)
            with open(path, "wb") as f:
                f.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(bin_)))
                f.write(struct.pack("<II", len(text), 0x4E4F534A) + text)
                f.write(struct.pack("<II", len(bin_), 0x004E4942) + bin_)
        else:
            doc = json.loads(json.dumps(doc))
            doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + \
                base64.b64encode(blob).decode()
            with open(path, "w") as f:
                json.dump(doc, f, indent=1)

    def read_gltf(self, path):
        data = read_bytes(path)
        if path.endswith(".glb"):
            magic, version, length = struct.unpack_from("<III", data, 0)
            self.assertEqual((magic, version, length), (0x46546C67, 2, len(data)))
            n, t = struct.unpack_from("<II", data, 12)
            doc = json.loads(data[20:20 + n])
            m, t2 = struct.unpack_from("<II", data, 20 + n)
            self.assertEqual(t2, 0x004E4942)
            buffers = [data[28 + n:28 + n + m]]
        else:
            doc = json.loads(data)
            buffers = []
            for b in doc["buffers"]:
                uri = b["uri"]
                if uri.startswith("data:"):
                    buffers.append(base64.b64decode(uri.split(",", 1)[1]))
                else:
                    buffers.append(read_bytes(os.path.join(os.path.dirname(path), uri)))
        return doc, buffers

    def accessor(self, doc, buffers, index):
        a = doc["accessors"][index]
        v = doc["bufferViews"][a["bufferView"]]
        width = {"SCALAR": 1, "VEC3": 3}[a["type"]]
        self.assertEqual(a["componentType"], 5126)
        raw = buffers[v["buffer"]][v.get("byteOffset", 0) + a.get("byteOffset", 0):]
        return np.frombuffer(raw, "<f4", a["count"] * width).reshape(a["count"], width)

    def test_gltf_and_glb_keep_the_document_and_add_the_attributes(self):
        tmp = self.scratch()
        doc, blob, cube_n = self.gltf_model()
        for name in ("model.gltf", "model.glb"):
            src = os.path.join(tmp, name)
            self.write_gltf(src, doc, blob)
            out_name = name.replace("model", "model_ao")
            r = bake(tmp, src, out_name, "--sh", "2")
            self.assertEqual(r.returncode, 0, r.stderr)
            # The cube's second placement occludes and is not baked: said, not silent.
            self.assertIn("1 further placement(s) of meshes that several nodes use", r.stderr)
            before, bbuf = self.read_gltf(src)
            after, abuf = self.read_gltf(os.path.join(tmp, out_name))
            for key in before:
                if key in ("accessors", "bufferViews", "buffers", "meshes", "asset"):
                    continue
                self.assertEqual(after[key], before[key], key)
            self.assertEqual(after["accessors"][:len(before["accessors"])], before["accessors"])
            self.assertEqual(after["bufferViews"][:len(before["bufferViews"])],
                             before["bufferViews"])
            self.assertIn("pbrt-bake", after["asset"]["generator"])
            # The input's data is untouched (the new data follows it, or is in a new buffer).
            self.assertEqual(abuf[0][:len(bbuf[0])], bbuf[0])
            for m, (mb, ma) in enumerate(zip(before["meshes"], after["meshes"])):
                self.assertEqual(ma["name"], mb["name"])
                for pb, pa in zip(mb["primitives"], ma["primitives"]):
                    for k, v in pb["attributes"].items():
                        self.assertEqual(pa["attributes"][k], v)
                    self.assertEqual({k: v for k, v in pa.items() if k != "attributes"},
                                     {k: v for k, v in pb.items() if k != "attributes"})
                    count = before["accessors"][pb["attributes"]["POSITION"]]["count"]
                    ao = self.accessor(after, abuf, pa["attributes"]["_AO"])[:, 0]
                    colour = self.accessor(after, abuf, pa["attributes"]["COLOR_0"])
                    bent = self.accessor(after, abuf, pa["attributes"]["_BENT_NORMAL"])
                    self.assertEqual(len(ao), count)
                    self.assertTrue(np.all(colour == ao[:, None]))
                    for k in range(4):
                        self.assertEqual(len(self.accessor(after, abuf,
                                                           pa["attributes"]["_SH_%d" % k])),
                                         count)
                    if m == 0:
                        self.assertGreater(int(np.sum(ao == 1.0)), 0)
                        # The cube is convex and its second placement is beside it, not over
                        # it: ao 1 except where it faces the other cube; the bent normal of a
                        # vertex that sees everything is its normal, in the mesh's own space.
                        for v in range(count):
                            if ao[v] == 1.0:
                                self.assertLess(float(np.max(np.abs(bent[v] - cube_n[v]))),
                                                1e-5)
                    else:
                        self.assertTrue(np.all((ao > 0) & (ao <= 1)))
            # assimp reads the result: the vertices of its meshes as placed (the cube twice).
            self.assertEqual(self.assimp_vertices(tmp, out_name), 8 + 8 + 4 + 4)

    def test_meshfile_places_meshes_by_their_nodes(self):
        tmp = self.scratch()
        doc, blob, _ = self.gltf_model()
        self.write_gltf(os.path.join(tmp, "m.glb"), doc, blob)
        self.assimp_vertices(tmp, "m.glb")
        r = run([VISMAP, "stats", "--json", "count.vismaps"], tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        frames = [json.loads(line) for line in r.stdout.splitlines()]
        # Vertex 0 of the cube: scale, rotate about y, translate (and the eye offset).
        p = np.array([-0.5, -0.5, -0.5]) * 1.5
        c, s = math.cos(0.6), math.sin(0.6)
        p = np.array([c * p[0] + s * p[2], p[1], -s * p[0] + c * p[2]]) + [0.5, 0.25, -0.5]
        self.assertLess(float(np.max(np.abs(np.array(frames[0]["position"]) - p))), 1e-4)


class Resume(Scratch):
    def test_a_kept_bundle_is_resumed_to_the_same_result(self):
        tmp = self.scratch()
        positions, faces, normals = open_box()
        write_ply(os.path.join(tmp, "m.ply"), positions, faces, normals)
        bake(tmp, "m.ply", "first.ply", "--keep-maps", "maps.vismaps")
        # Every frame is there: the second run renders none and writes the same file.
        bake(tmp, "m.ply", "second.ply", "--keep-maps", "maps.vismaps", "--stats", "s.json")
        with open(os.path.join(tmp, "s.json")) as f:
            stats = json.load(f)
        self.assertEqual(stats["pbrt"]["rays_traced"], 0)
        self.assertEqual(stats["bake"]["vertices"], len(positions))
        self.assertEqual(read_bytes(os.path.join(tmp, "first.ply")),
                         read_bytes(os.path.join(tmp, "second.ply")))
        # A bundle that lost its frames is rendered again.
        for name in os.listdir(os.path.join(tmp, "maps.vismaps")):
            os.remove(os.path.join(tmp, "maps.vismaps", name))
        bake(tmp, "m.ply", "third.ply", "--keep-maps", "maps.vismaps")
        self.assertEqual(read_bytes(os.path.join(tmp, "first.ply")),
                         read_bytes(os.path.join(tmp, "third.ply")))


    def test_ctrl_c_stops_the_bake_and_the_same_command_resumes_it(self):
        """SIGINT to the process group (as Ctrl-C sends it): pbrt stops after the frames in
        flight, pbrt-bake writes nothing and says how to resume; the same command then renders
        the rest and writes the bytes of an uninterrupted bake."""
        import signal
        import time
        tmp = self.scratch()
        grid = []
        n = 60
        for j in range(n):
            for i in range(n):
                x, z = -1 + 2 * i / (n - 1), -1 + 2 * j / (n - 1)
                grid.append((x, 0.2 * math.sin(6 * x) * math.cos(5 * z), z))
        faces = []
        for j in range(n - 1):
            for i in range(n - 1):
                a = j * n + i
                faces += [[a, a + n, a + 1], [a + 1, a + n, a + n + 1]]
        write_ply(os.path.join(tmp, "g.ply"), grid, faces)
        bake(tmp, "g.ply", "whole.ply", "--threads", "1")
        args = [BAKE, "--quiet", "--threads", "1", "--keep-maps",
                "g.vismaps", "g.ply", "-o", "resumed.ply"]
        proc = subprocess.Popen(args, cwd=tmp, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, start_new_session=True)
        # Stop it once the first chunk is on disk: a partial bundle to resume from.
        bundle = os.path.join(tmp, "g.vismaps")
        deadline = time.time() + 120
        while time.time() < deadline and proc.poll() is None:
            if os.path.isdir(bundle) and any(f.endswith(".chunk") for f in os.listdir(bundle)):
                break
            time.sleep(0.02)
        os.killpg(proc.pid, signal.SIGINT)
        out, err = proc.communicate(timeout=120)
        self.assertEqual(proc.returncode, 130, err)
        self.assertIn("the same command resumes from g.vismaps", err)
        self.assertFalse(os.path.exists(os.path.join(tmp, "resumed.ply")))
        r = run(args, tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(read_bytes(os.path.join(tmp, "whole.ply")),
                         read_bytes(os.path.join(tmp, "resumed.ply")))


class Bunny(Scratch):
    def test_the_bunny_through_pbrt_bake_equals_pbrt_and_pbrt_vismap_ply(self):
        tmp = self.scratch()
        with open(os.path.join(tmp, "bunny.pbrt"), "w") as f:
            f.write('Film "hemicube_vismap" "string filename" "bunny.vismaps" '
                    '"integer xresolution" 8 "integer yresolution" 8\n'
                    'Sampler "hemicube_sampler" "integer xresolution" 8 '
                    '"integer yresolution" 8\nCamera "hemicube_camera"\n'
                    'SurfaceIntegrator "visibility"\n'
                    'Renderer "sequence_renderer" "integer meshshape" 0\n'
                    'WorldBegin\nInclude "%s"\nWorldEnd\n'
                    % os.path.join(SHARED, "pbrt-v2", "geometry", "bunny.pbrt"))
        r = run([PBRT, "--quiet", "bunny.pbrt"], tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run([VISMAP, "ply", "bunny.pbrt", "0", "bunny.vismaps", "bunny_ref.ply"], tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = bake(tmp, "bunny_ref.ply", "bunny_ao.ply", "--resolution", "8")
        _, ref = read_ply(os.path.join(tmp, "bunny_ref.ply"))
        _, out = read_ply(os.path.join(tmp, "bunny_ao.ply"))
        expected = ply_column(ref, "cosine_weighted_visible_fraction")
        ao = ply_column(out, "ao")
        framed = ~np.isnan(expected)
        self.assertEqual(int(np.sum(~framed)), 1113)  # vertices of no triangle
        self.assertTrue(np.array_equal(ao[framed], expected[framed]))
        self.assertTrue(np.all(ao[~framed] == 1.0))
        self.assertIn("1113 of 35947 vertices got no frame", r.stderr)
        # pbrt-vismap ply writes 0 0 0 as the normal of those: the file's normals are not used.
        self.assertIn("the normal of vertex 8 is zero or not finite", r.stderr)


class Errors(Scratch):
    def test_what_cannot_be_done_is_an_error(self):
        tmp = self.scratch()
        positions, faces, normals = open_box()
        write_ply(os.path.join(tmp, "m.ply"), positions, faces, normals)
        with open(os.path.join(tmp, "m.stl"), "w") as f:
            f.write("solid x\nendsolid x\n")
        cases = [
            (["m.stl", "-o", "o.stl"], 1, "reads .ply, .obj, .gltf and .glb"),
            (["m.ply", "-o", "o.glb"], 2, "is written as .ply"),
            (["m.ply", "-o", "o.ply", "--method", "gl", "--distance", "1"], 2,
             "--distance needs --method embree"),
            (["m.ply", "-o", "o.ply", "--resolution", "7"], 2, "must be even"),
            (["m.ply", "-o", "o.ply", "--method", "raster"], 2, "embree, gl or exact"),
            (["missing.ply", "-o", "o.ply"], 1, "missing.ply: cannot open"),
            (["m.ply"], 2, "no output given"),
        ]
        for args, status, message in cases:
            r = run([BAKE, "--quiet"] + args, tmp)
            self.assertEqual(r.returncode, status, (args, r.stderr))
            self.assertIn(message, r.stderr, args)
            self.assertFalse(os.path.exists(os.path.join(tmp, "o.ply")))
        with open(os.path.join(tmp, "bad.glb"), "wb") as f:
            f.write(struct.pack("<III", 0x46546C67, 2, 4000) + b"\0" * 20)
        r = run([BAKE, "bad.glb", "-o", "o.glb"], tmp)
        self.assertEqual(r.returncode, 1)
        self.assertIn("bad.glb: truncated glb", r.stderr)

    def test_meshfile_errors_name_the_file_and_the_scene_line(self):
        tmp = self.scratch()
        with open(os.path.join(tmp, "broken.obj"), "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nf 1 2 7\n")
        for model, message in (("missing.glb", "cannot read mesh file './missing.glb': no such file"),
                               ("broken.obj", "broken.obj")):
            with open(os.path.join(tmp, "s.pbrt"), "w") as f:
                f.write('Camera "perspective"\nWorldBegin\n\nShape "meshfile" "string filename" '
                        '"%s"\nWorldEnd\n' % model)
            r = run([PBRT, "--check", "s.pbrt"], tmp)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("s.pbrt:4:", r.stderr)
            self.assertIn(message, r.stderr)

    def test_a_vertex_without_a_frame_is_named_and_gets_the_documented_value(self):
        tmp = self.scratch()
        positions, faces, normals = open_box()
        positions.append((5.0, 5.0, 5.0))  # on no face
        normals.append((0.0, 1.0, 0.0))
        write_ply(os.path.join(tmp, "m.ply"), positions, faces, None)
        r = bake(tmp, "m.ply", "o.ply")
        last = len(positions) - 1
        self.assertIn("1 of %d vertices got no frame" % len(positions), r.stderr)
        self.assertIn("vertex %d" % last, r.stderr)
        _, out = read_ply(os.path.join(tmp, "o.ply"))
        self.assertEqual(ply_column(out, "ao")[last], 1.0)
        self.assertEqual([ply_column(out, c)[last] for c in ("bent_nx", "bent_ny", "bent_nz")],
                         [0.0, 0.0, 0.0])
        self.assertFalse(np.any(np.isnan(ply_column(out, "ao"))))


if __name__ == "__main__":
    unittest.main(verbosity=2)
