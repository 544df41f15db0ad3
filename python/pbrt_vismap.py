"""Read vismaps from Python: a bundle (a directory such as bunny.vismaps, or one of its chunk
files), a directory of per-frame vismap files, or one vismap file, as numpy arrays.

    import pbrt_vismap
    maps = pbrt_vismap.load("bunny.vismaps")
    maps.texels.shape          # (frames, faces, R, R): uint8 0/1, or float32 fractions
    maps.frame_index[17], maps.view[17], maps.visible_fraction()[17]

Only numpy (Debian's python3-numpy) is needed. Every file is checked as pbrt-vismap checks it:
the magic, the version and texel encoding, the sizes, the canonical run-length streams and the
CRC-32 of each frame and of each bundle chunk; a bad file raises VismapError naming the file
and the byte offset. docs/formats.md describes the bytes.
"""
import os
import re
import struct
import zlib

import numpy as np

__all__ = ["VismapError", "Vismaps", "load", "read_vismap"]

MAGIC = b"\x89VISMAP\n"
CHUNK_MAGIC = b"PBRTVMBN"
CHUNK_NAME = re.compile(r"^frames-(\d{12})-(\d{12})\.chunk$")
FRAME_TYPES = {0: "image", 1: "local", 2: "global"}
FACE_COUNTS = {0: 1, 1: 5, 2: 6}
BINARY, COVERAGE = 0, 2


class VismapError(ValueError):
    """A file that is not a whole, valid vismap (or bundle chunk): `name: byte N: reason`."""

    def __init__(self, name, offset, reason):
        where = "%s: byte %d: " % (name, offset) if offset is not None else "%s: " % name
        super().__init__(where + reason)


def _varint(data, at, end, name):
    value, shift, start = 0, 0, at
    while True:
        if at >= end:
            raise VismapError(name, at, "run-length stream ends inside a varint")
        byte = data[at]
        at += 1
        value |= (byte & 0x7F) << shift
        if not byte & 0x80:
            break
        shift += 7
        if at - start >= 5:
            raise VismapError(name, start, "varint longer than 5 bytes")
    if at - start > 1 and data[at - 1] == 0:
        raise VismapError(name, start, "varint not minimal")
    if value >= 1 << 32:
        raise VismapError(name, start, "varint above 32 bits")
    return value, at


def _binary_face(data, at, end, count, name):
    runs, value, first = [], 1, True
    while at < end:
        n, at = _varint(data, at, end, name)
        if n == 0 and not first:
            raise VismapError(name, at, "empty run after the first")
        runs.append((n, value))
        value ^= 1
        first = False
    lengths = np.array([n for n, _ in runs], dtype=np.int64)
    if lengths.sum() != count:
        raise VismapError(name, at, "runs sum to %d texels, not %d" % (lengths.sum(), count))
    values = np.array([v for _, v in runs], dtype=np.uint8)
    return np.repeat(values, lengths)


def _coverage_face(data, at, end, count, name):
    lengths, values = [], []
    previous = None
    while at < end:
        n, at = _varint(data, at, end, name)
        if n == 0:
            raise VismapError(name, at, "empty coverage run")
        if at + 4 > end:
            raise VismapError(name, at, "coverage run without its value")
        raw = bytes(data[at:at + 4])
        v = struct.unpack("<f", raw)[0]
        if not (0.0 <= v <= 1.0) or raw == b"\x00\x00\x00\x80":
            raise VismapError(name, at, "coverage value %r outside [0, 1]" % v)
        if raw == previous:
            raise VismapError(name, at, "two neighbouring runs hold the same value")
        previous = raw
        at += 4
        lengths.append(n)
        values.append(v)
    if sum(lengths) != count:
        raise VismapError(name, at, "runs sum to %d texels, not %d" % (sum(lengths), count))
    return np.repeat(np.array(values, dtype=np.float32), np.array(lengths, dtype=np.int64))


def _parse(data, name):
    """Checks a vismap file's bytes: -> (header dict, [(offset, length) of each face stream])."""
    data = memoryview(data)
    if len(data) < 124 or bytes(data[:8]) != MAGIC:
        raise VismapError(name, 0, "not a vismap (bad magic or too short)")
    version, flags, size = struct.unpack_from("<IIQ", data, 8)
    if size != len(data):
        raise VismapError(name, 16, "file size %d, the header says %d" % (len(data), size))
    crc = struct.unpack_from("<I", data, len(data) - 4)[0]
    if zlib.crc32(data[:len(data) - 4]) != crc:
        raise VismapError(name, len(data) - 4, "CRC mismatch (truncated or corrupt)")
    frame_type, layout, order, encoding = struct.unpack_from("<BBBB", data, 24)
    width, height, faces, frame = struct.unpack_from("<IIIq", data, 28)
    if (version, encoding) not in ((1, BINARY), (2, COVERAGE)):
        raise VismapError(name, 8, "version %d with texel encoding %d" % (version, encoding))
    if frame_type not in FACE_COUNTS or faces != FACE_COUNTS[frame_type]:
        raise VismapError(name, 24, "frame type %d with %d faces" % (frame_type, faces))
    if flags & 0xFFFF:
        raise VismapError(name, 12, "reserved flags set")
    header = {"version": version, "frame_type": FRAME_TYPES[frame_type], "width": width,
              "height": height, "faces": faces, "frame_index": frame,
              "position": struct.unpack_from("<3d", data, 48),
              "view": struct.unpack_from("<3d", data, 72),
              "up": struct.unpack_from("<3d", data, 96),
              "texel_encoding": "binary-rle" if encoding == BINARY else "coverage-float",
              "exact_visible": float("nan"), "exact_cosine_weighted": float("nan")}
    at = 120
    if version == 2:
        header["exact_visible"], header["exact_cosine_weighted"] = struct.unpack_from(
            "<2d", data, 120)
        at = 136
    streams = []
    for f in range(faces):
        if at + 4 > len(data) - 4:
            raise VismapError(name, at, "truncated before face %d" % f)
        n = struct.unpack_from("<I", data, at)[0]
        at += 4
        if at + n > len(data) - 4:
            raise VismapError(name, at, "face %d runs past the end" % f)
        streams.append((at, n))
        at += n
    if at != len(data) - 4:
        raise VismapError(name, at, "bytes after the last face")
    return header, streams


def read_vismap(data, name="vismap"):
    """One vismap file's bytes -> (header dict, texels array faces x H x W)."""
    header, streams = _parse(data, name)
    data = memoryview(data)
    w, h = header["width"], header["height"]
    binary = header["texel_encoding"] == "binary-rle"
    out = np.empty((header["faces"], h, w), dtype=np.uint8 if binary else np.float32)
    for f, (at, n) in enumerate(streams):
        decode = _binary_face if binary else _coverage_face
        out[f] = decode(data, at, at + n, w * h, name).reshape(h, w)
    return header, out


def _binary_frames(items, count):
    """Many binary frames at once: items [(bytes, [(offset, length)] per face, name, buffer,
    offset in it)], each face `count` texels -> uint8 array (frames * faces * count,)."""
    buffers, groups = {}, []
    for data, streams, _, base, offset in items:
        key = id(base)
        if key not in buffers:
            buffers[key] = (np.frombuffer(base, dtype=np.uint8), [], [])
            groups.append(key)
        _, starts_list, lengths_list = buffers[key]
        for at, n in streams:
            starts_list.append(offset + at)
            lengths_list.append(n)
    streams = [(buffers[key][0], np.array(buffers[key][1], dtype=np.int64),
                np.array(buffers[key][2], dtype=np.int64)) for key in groups]

    def fail(reason):  # re-decoded one by one, to name the frame and the byte offset
        for data, face_streams, name, _, _ in items:
            for at, n in face_streams:
                _binary_face(memoryview(data), at, at + n, count, name)
        raise VismapError(items[0][2], None, reason)

    return _binary_streams(streams, count, fail)


def _binary_streams(streams, count, fail):
    """The texels of binary face streams [(buffer, starts, lengths)] (each face `count`
    texels), decoded together with numpy (varints, run checks and all), for speed; fail(reason)
    is called on anything invalid."""
    parts, face_bytes = [], []
    for buf, st, ln in streams:
        out_start = np.cumsum(ln) - ln
        parts.append(buf[np.arange(int(ln.sum())) + np.repeat(st - out_start, ln)])
        face_bytes.append(ln)
    arr = np.concatenate(parts) if parts else np.zeros(0, np.uint8)
    face_bytes = np.concatenate(face_bytes) if face_bytes else np.zeros(0, np.int64)
    face_end = np.cumsum(face_bytes)
    face_start = face_end - face_bytes

    if np.any(face_bytes == 0):
        fail("an empty face stream")
    last = arr < 0x80
    if not np.all(last[face_end - 1]):
        fail("a face stream ends inside a varint")
    ends = np.flatnonzero(last)
    starts = np.r_[0, ends[:-1] + 1]
    lengths = ends - starts + 1
    if lengths.max(initial=1) > 5 or np.any(arr[ends[lengths > 1]] == 0):
        fail("a varint longer than 5 bytes or not minimal")
    group = np.repeat(np.arange(len(ends)), lengths)
    shift = (7 * (np.arange(len(arr)) - starts[group])).astype(np.uint64)
    runs = np.add.reduceat((arr & 0x7F).astype(np.uint64) << shift, starts)
    if np.any(runs >= 1 << 32):
        fail("a varint above 32 bits")
    first_run = np.searchsorted(ends, face_start)
    run_face = np.searchsorted(face_start, starts, side="right") - 1
    index_in_face = np.arange(len(runs)) - first_run[run_face]
    if np.any((runs == 0) & (index_in_face > 0)):
        fail("an empty run after the first")
    if np.any(np.add.reduceat(runs, first_run) != count):
        fail("a face's runs do not sum to its texels")
    # Texels from the runs without expanding each run: +1 where a run of 1s starts, -1 where
    # it ends, summed along (runs alternate 1s, 0s from each face's start).
    position = np.cumsum(runs.astype(np.int64)) - runs.astype(np.int64)
    ones = (index_in_face % 2 == 0) & (runs > 0)  # empty runs would repeat an edge
    edges = np.zeros(len(face_bytes) * count + 1, np.int8)
    edges[position[ones]] += 1
    edges[(position + runs.astype(np.int64))[ones]] -= 1
    return np.cumsum(edges[:-1], dtype=np.int8).view(np.uint8)


def _read_chunk(path):
    """A bundle chunk file -> [(frame index, vismap bytes (a view), the chunk's bytes, offset)]."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 36 or data[:8] != CHUNK_MAGIC:
        raise VismapError(path, 0, "not a vismap bundle chunk (bad magic or too short)")
    if zlib.crc32(data[:-4]) != struct.unpack_from("<I", data, len(data) - 4)[0]:
        raise VismapError(path, len(data) - 4, "bundle chunk CRC mismatch (corrupt)")
    version, count, begin, end = struct.unpack_from("<IIqq", data, 8)
    if version != 1:
        raise VismapError(path, 8, "bundle chunk version %d (this reader reads 1)" % version)
    frames = []
    for k in range(count):
        index, offset, size = struct.unpack_from("<qQQ", data, 32 + 24 * k)
        if not begin <= index < end or offset + size > len(data) - 4:
            raise VismapError(path, 32 + 24 * k, "bundle chunk index entry %d out of range" % k)
        frames.append((index, memoryview(data)[offset:offset + size], data, offset))
    return frames


def _chunk_binary(path):
    """A chunk's frames decoded at once, when all are binary maps of one shape: -> (headers as
    arrays, texels (frames, faces, H, W)); None for anything else (the caller then reads the
    frames one by one, which also names a bad one exactly)."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 36 or data[:8] != CHUNK_MAGIC:
        return None
    if zlib.crc32(memoryview(data)[:-4]) != struct.unpack_from("<I", data, len(data) - 4)[0]:
        return None
    version, count, begin, end = struct.unpack_from("<IIqq", data, 8)
    if version != 1 or count == 0 or 32 + 24 * count > len(data) - 4:
        return None
    buf = np.frombuffer(data, dtype=np.uint8)
    index = np.frombuffer(data, dtype=np.dtype([("i", "<i8"), ("o", "<u8"), ("s", "<u8")]),
                          count=count, offset=32)
    off, size = index["o"].astype(np.int64), index["s"].astype(np.int64)
    if np.any(index["i"] < begin) or np.any(index["i"] >= end) or \
            np.any(np.diff(index["i"]) <= 0) or np.any(size < 124) or \
            np.any(off + size > len(data) - 4):
        return None

    def field(at, n):
        return buf[(off + at)[:, None] + np.arange(n)]

    def u32(at):
        return field(at, 4).view("<u4")[:, 0].astype(np.int64)

    if np.any(field(0, 8) != np.frombuffer(MAGIC, np.uint8)):
        return None
    if np.any(u32(8) != 1) or np.any(field(16, 8).view("<u8")[:, 0].astype(np.int64) != size):
        return None
    kind = field(24, 4)
    frame_type, encoding = kind[:, 0], kind[:, 3]
    width, height, faces = u32(28), u32(32), u32(36)
    if np.any(encoding != BINARY) or np.any(u32(12) & 0xFFFF) or \
            len(set(frame_type)) != 1 or len(set(width)) != 1 or len(set(height)) != 1 or \
            FACE_COUNTS.get(int(frame_type[0])) != int(faces[0]) or np.any(faces != faces[0]):
        return None
    mv = memoryview(data)
    for o, n in zip(off.tolist(), size.tolist()):
        if zlib.crc32(mv[o:o + n - 4]) != struct.unpack_from("<I", data, o + n - 4)[0]:
            return None
    at = off + 120
    starts, lengths = [], []
    for _ in range(int(faces[0])):
        if np.any(at + 4 > off + size - 4):
            return None
        n = buf[at[:, None] + np.arange(4)].view("<u4")[:, 0].astype(np.int64)
        starts.append(at + 4)
        lengths.append(n)
        at = at + 4 + n
    if np.any(at != off + size - 4):
        return None
    # Face streams in file order: frame by frame, face by face.
    st = np.stack(starts, 1).ravel()
    ln = np.stack(lengths, 1).ravel()
    w, h, nf = int(width[0]), int(height[0]), int(faces[0])

    def fail(reason):
        raise VismapError(path, None, reason)

    texels = _binary_streams([(buf, st, ln)], w * h, fail).reshape(count, nf, h, w)
    headers = {"frame_index": index["i"].astype(np.int64),
               "position": field(48, 24).view("<f8").reshape(count, 3),
               "view": field(72, 24).view("<f8").reshape(count, 3),
               "up": field(96, 24).view("<f8").reshape(count, 3),
               "frame_type": FRAME_TYPES[int(frame_type[0])]}
    return headers, texels


class Vismaps:
    """Frames of one resolution and encoding, sorted by frame index.

    texels        (frames, faces, height, width): uint8 0/1 (binary) or float32 fractions
    frame_index   (frames,) int64
    position, view, up   (frames, 3) float64
    exact_visible, exact_cosine_weighted   (frames,) float64, NaN where not recorded
    frame_type ("local", "global" or "image"), texel_encoding, names (where each frame was read)
    """

    def __init__(self, frames, texels=None):
        if not frames:
            raise VismapError("vismaps", None, "no vismap found")
        order = sorted(range(len(frames)), key=lambda k: frames[k][0]["frame_index"])
        if texels is not None:
            texels = texels if order == list(range(len(frames))) else texels[order]
        frames = [frames[k] for k in order]
        first = frames[0][0]
        for header, _, name in frames:
            for key in ("frame_type", "width", "height", "faces", "texel_encoding"):
                if header[key] != first[key]:
                    raise VismapError(name, None, "%s %r differs from the first frame's %r"
                                      % (key, header[key], first[key]))
        self.frame_type = first["frame_type"]
        self.texel_encoding = first["texel_encoding"]
        self.texels = texels if texels is not None else np.stack([t for _, t, _ in frames])
        self.names = [n for _, _, n in frames]
        self.frame_index = np.array([h["frame_index"] for h, _, _ in frames], dtype=np.int64)
        for key in ("position", "view", "up"):
            setattr(self, key, np.array([h[key] for h, _, _ in frames], dtype=np.float64))
        self.exact_visible = np.array([h["exact_visible"] for h, _, _ in frames])
        self.exact_cosine_weighted = np.array(
            [h["exact_cosine_weighted"] for h, _, _ in frames])

    @classmethod
    def _from_arrays(cls, path, chunks):
        """From decoded binary chunks (_chunk_binary), sorted by frame index."""
        self = cls.__new__(cls)
        index = np.concatenate([c[0]["frame_index"] for c in chunks])
        order = np.argsort(index, kind="stable")
        sorted_ = bool(np.all(order == np.arange(len(order))))

        def join(key):
            a = np.concatenate([c[0][key] for c in chunks])
            return a if sorted_ else a[order]
        self.frame_type = chunks[0][0]["frame_type"]
        self.texel_encoding = "binary-rle"
        texels = np.concatenate([c[1] for c in chunks]) if len(chunks) > 1 else chunks[0][1]
        self.texels = texels if sorted_ else texels[order]
        self.frame_index = join("frame_index")
        self.position, self.view, self.up = join("position"), join("view"), join("up")
        self.names = ["%s[%d]" % (path, k) for k in self.frame_index]
        self.exact_visible = np.full(len(self.frame_index), np.nan)
        self.exact_cosine_weighted = np.full(len(self.frame_index), np.nan)
        return self

    def __len__(self):
        return len(self.frame_index)

    def values(self):
        """The texels as float64 visible fractions (a binary map is 0s and 1s)."""
        return self.texels.astype(np.float64)

    def visible_fraction(self):
        """Per frame, the solid-angle weighted visible fraction (as pbrt-vismap stats)."""
        return _fractions(self)[0]

    def cosine_weighted_visible_fraction(self):
        """Per frame, the cosine-weighted visible fraction (local: about the normal; global:
        about the view; image: about the pole), as pbrt-vismap stats."""
        return _fractions(self)[1]


def load(path):
    """A bundle directory, a bundle chunk file, a directory of vismap files, or one vismap."""
    items = []  # (bytes, name, the buffer holding them, their offset in it)
    if os.path.isdir(path):
        names = sorted(os.listdir(path))
        chunks = [n for n in names if CHUNK_NAME.match(n)]
        if chunks or path.rstrip("/").endswith(".vismaps"):
            fast = [_chunk_binary(os.path.join(path, n)) for n in chunks]
            if chunks and all(f is not None for f in fast) and \
                    len({f[1].shape[1:] for f in fast}) == 1 and \
                    len({f[0]["frame_type"] for f in fast}) == 1:
                index = np.concatenate([f[0]["frame_index"] for f in fast])
                if len(np.unique(index)) == len(index):
                    return Vismaps._from_arrays(path, fast)
            seen = {}
            for n in chunks:
                for index, data, base, offset in _read_chunk(os.path.join(path, n)):
                    if index in seen:
                        if bytes(seen[index]) != bytes(data):
                            raise VismapError(os.path.join(path, n), None,
                                              "frame %d differs from another chunk's" % index)
                        continue
                    seen[index] = data
                    items.append((data, "%s[%d]" % (path, index), base, offset))
        else:
            for n in names:
                p = os.path.join(path, n)
                if n.startswith(".") or not os.path.isfile(p):
                    continue
                with open(p, "rb") as f:
                    data = f.read()
                if data[:8] == MAGIC:
                    items.append((data, p, data, 0))
    elif CHUNK_NAME.match(os.path.basename(path)):
        items = [(data, "%s[%d]" % (path, index), base, offset)
                 for index, data, base, offset in _read_chunk(path)]
    else:
        with open(path, "rb") as f:
            data = f.read()
        items = [(data, path, data, 0)]
    parsed = [(_parse(data, name), data, name, base, offset)
              for data, name, base, offset in items]
    binary = [p for p in parsed if p[0][0]["texel_encoding"] == "binary-rle"]
    shapes = {(h["faces"], h["height"], h["width"]) for (h, _), _, _, _, _ in binary}
    if binary and len(binary) == len(parsed) and len(shapes) == 1:
        faces, h, w = shapes.pop()
        texels = _binary_frames(
            [(data, streams, name, base, offset)
             for (_, streams), data, name, base, offset in binary],
            h * w).reshape(len(binary), faces, h, w)
        return Vismaps([(header, None, name) for (header, _), _, name, _, _ in binary], texels)
    return Vismaps([read_vismap(data, name) + (name,) for _, data, name, _, _ in parsed])


# ---------------------------------------------------------------------------------------------
# Visible fractions: the closed-form texel weights of src/core/hemicube (docs/hemicube.md).

def _corners(r):
    return (2.0 * np.arange(r + 1) - r) / r


def _rect(f):
    """Per texel of an (R+1)^2 corner grid f[b, a]: (f11 - f01) - (f10 - f00)."""
    return (f[1:, 1:] - f[1:, :-1]) - (f[:-1, 1:] - f[:-1, :-1])


def _solid_angles(r):
    c = _corners(r)
    x, y = np.meshgrid(c, c)
    return _rect(np.arctan2(x * y, np.sqrt(x * x + y * y + 1.0)))


def _local_weights(r):
    """Per local face (+X -X +Y -Y +Z), the above-horizon solid angles and the cosine weights
    about +z over pi."""
    c = _corners(r)
    solid = _solid_angles(r)
    x, y = np.meshgrid(c, c)
    px, py = np.sqrt(1 + x * x), np.sqrt(1 + y * y)
    top = _rect(0.5 * (x / px * np.arctan(y / px) + y / py * np.arctan(x / py))) / np.pi
    h = r // 2
    # The side layout: u along +z (k from the horizon), a across; sideCosineBand per (k, m).
    u0, u1 = c[h:h + h][:, None], c[h + 1:h + h + 1][:, None]
    a = c[None, :]
    p0, p1 = np.sqrt(1 + u0 * u0), np.sqrt(1 + u1 * u1)
    dp = (u1 - u0) * (u1 + u0) / (p0 + p1)
    p01 = p0 * p1
    band = np.arctan(a * dp / (p01 + a * a)) / p0 + np.arctan(a / p1) * dp / p01
    side = 0.5 * (band[:, 1:] - band[:, :-1]) / np.pi  # (k, m)
    jj, ii = np.meshgrid(np.arange(r), np.arange(r), indexing="ij")
    weights = []
    for face in range(5):
        if face == 4:
            weights.append((solid, top))
            continue
        # (k, m) of texel (i, j) and whether it is above the horizon, per face (hemicube.cpp).
        if face == 0:    # +X: u = -sc, a = -tc
            k, m, above = h - 1 - ii, r - 1 - jj, ii < h
        elif face == 1:  # -X: u = sc, a = -tc
            k, m, above = ii - h, r - 1 - jj, ii >= h
        elif face == 2:  # +Y: u = tc, a = sc
            k, m, above = jj - h, ii, jj >= h
        else:            # -Y: u = -tc, a = sc
            k, m, above = h - 1 - jj, ii, jj < h
        w = np.zeros((r, r))
        w[above] = side[k[above], m[above]]
        weights.append((np.where(above, solid, 0.0), w))
    return weights


def _face_direction(face, s, t):
    sc, tc = 2 * s - 1, 2 * t - 1
    one = np.ones_like(sc)
    return {0: (one, -tc, -sc), 1: (-one, -tc, sc), 2: (sc, one, tc), 3: (sc, -one, -tc),
            4: (sc, -tc, one), 5: (-sc, -tc, -one)}[face]


def _clamped_cosine(face, s0, t0, s1, t1, axis, depth):
    """The clamped cosine integral about `axis` of each texel [s0, s1] x [t0, t1] (1-D arrays):
    exact where a texel lies on one side of the plane normal to the axis; a texel that straddles
    it is split into 8 x 8 sub-texels, `depth` times (as src/core/vismap/vismap_stats.cpp)."""
    corners = [np.stack(_face_direction(face, s, t), -1) for s, t in
               ((s0, t0), (s1, t0), (s1, t1), (s0, t1))]
    corners = [c / np.linalg.norm(c, axis=-1, keepdims=True) for c in corners]
    positive = sum((c @ axis > 0).astype(int) for c in corners)
    integral = np.zeros(corners[0].shape)
    for e in range(4):
        u, v = corners[e], corners[(e + 1) % 4]
        n = np.cross(u, v)
        length = np.linalg.norm(n, axis=-1)
        angle = np.arctan2(length, np.sum(u * v, -1))
        scale = np.divide(angle, length, out=np.zeros_like(angle), where=length > 0)
        integral += scale[..., None] * n
    integral *= 0.5
    value = integral @ axis
    centre = np.stack(_face_direction(face, (s0 + s1) / 2, (t0 + t1) / 2), -1)
    value = np.where(np.sum(integral * centre, -1) < 0, -value, value)
    out = np.where(positive == 4, value, 0.0)
    straddle = (positive > 0) & (positive < 4)
    if depth == 0:
        return np.where(straddle, np.maximum(value, 0.0), out)
    idx = np.nonzero(straddle)[0]
    if len(idx):
        # Every straddling texel's 8 x 8 sub-texels at once, summed row by row as the C++ does.
        k = np.arange(8)
        a0, b0 = s0[idx][:, None, None], t0[idx][:, None, None]
        da, db = (s1[idx] - s0[idx])[:, None, None], (t1[idx] - t0[idx])[:, None, None]
        i, j = k[None, None, :], k[:, None][None]
        shape = (len(idx), 8, 8)

        def grid(x):
            return np.broadcast_to(x, shape).ravel()
        sub = _clamped_cosine(face, grid(a0 + da * i / 8), grid(b0 + db * j / 8),
                              grid(a0 + da * (i + 1) / 8), grid(b0 + db * (j + 1) / 8),
                              axis, depth - 1)
        out[idx] = sub.reshape(len(idx), 64).sum(axis=1)
    return out


def _fractions(maps):
    v = maps.values()
    n, faces, h, w = v.shape
    if maps.frame_type == "image":
        theta0 = (np.pi / 2) * np.arange(h) / h
        theta1 = (np.pi / 2) * (np.arange(h) + 1) / h
        dphi = 2 * np.pi / w
        row_solid = (np.cos(theta0) - np.cos(theta1)) * dphi
        row_cos = 0.5 * (np.sin(theta1) ** 2 - np.sin(theta0) ** 2) * dphi
        rows = v[:, 0].sum(axis=2)
        return rows @ row_solid / (2 * np.pi), rows @ row_cos / np.pi
    if maps.frame_type == "local":
        weights = _local_weights(h)
        solid = sum(np.tensordot(v[:, f], weights[f][0], axes=2) for f in range(5))
        cosine = sum(np.tensordot(v[:, f], weights[f][1], axes=2) for f in range(5))
        return solid / (2 * np.pi), cosine
    solid_w = _solid_angles(h)
    solid = np.tensordot(v, np.broadcast_to(solid_w, (6, h, h)), axes=3) / (4 * np.pi)
    jj, ii = np.meshgrid(np.arange(h), np.arange(h), indexing="ij")
    ii, jj = ii.ravel().astype(np.float64), jj.ravel().astype(np.float64)
    cosine = np.zeros(n)
    for k in range(n):
        axis = maps.view[k] / np.linalg.norm(maps.view[k])
        for f in range(6):
            c = _clamped_cosine(f, ii / h, jj / h, (ii + 1) / h, (jj + 1) / h, axis, 2)
            cosine[k] += np.sum(v[k, f].ravel() * c)
    return solid, cosine / np.pi
