"""Parse every assets/*.glb back and check the scene rules of shared/docs/scene-format.md (stdlib only)."""
# Checks: GLB/glTF structure (chunks, alignment, accessors, min/max, extensions); medium materials and their
# ratified attenuation values; every medium boundary closed (welded positions, each edge used exactly twice,
# once in each direction), outward (positive volume per component), free of zero-area triangles and of
# self-intersections, not nested in another medium; shading normals unit and on the outer side; opaque
# inclusions inside (or floors outside) the media and not crossing them; lights and camera outside every
# medium, sphere lights a few radii away from the boundary and out of view; framing; counts against
# README.md; byte-for-byte reproducibility of generate.py.
# Usage: python3 assets/check_assets.py [--no-regen] [FILE.glb ...]

import argparse
import glob
import json
import math
import os
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

# Per scene (variants share the entry of their base name): where each opaque mesh must be, and extras.
EXPECT = {
    "teapot": {"inside": ["teapot"], "min_clearance_of_box": 0.02},
    "cuboctahedron": {},
    "amber": {"inside": ["insect"]},
    "glass_tile": {"outside": ["floor"], "gap": 0.001, "corners_hit": "floor"},
    "glass_mosaic": {"outside": ["grout"], "gap": 0.001, "corners_hit": "grout"},
    "pool": {"inside": ["basin"], "partial_view": True, "corners_hit": "water"},
    "bumpy_sphere": {"radius_range": (9.33, 10.62)},
    "index_matched_box": {},
    "flat_slab": {"view_only_top_face": True, "partial_view": True},
    "sphere_80": {},
    "sphere_1280": {},
    "sphere_20480": {},
}
SPHERE_VARIANTS = ["cuboctahedron", "teapot", "glass_tile", "pool", "bumpy_sphere", "index_matched_box",
                   "flat_slab", "sphere_1280"]
MIN_LIGHT_RADII = 3.0       # a sphere light stays at least this many radii from every boundary


# ----------------------------------------------------------------------------------------------------
# vectors

def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def mul(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def length(a):
    return math.sqrt(dot(a, a))


def rotate(q, v):
    """Rotate v by the unit quaternion q = [x, y, z, w]."""
    u, w = (q[0], q[1], q[2]), q[3]
    t = mul(cross(u, v), 2.0)
    return add(add(v, mul(t, w)), cross(u, t))


# ----------------------------------------------------------------------------------------------------
# GLB parsing with structural checks

class Fail(Exception):
    pass


def require(cond, msg):
    if not cond:
        raise Fail(msg)


def parse_glb(path):
    data = open(path, "rb").read()
    require(len(data) >= 20, "file too short")
    magic, version, total = struct.unpack_from("<III", data, 0)
    require(magic == 0x46546C67 and version == 2 and total == len(data), "bad GLB header")
    jlen, jtype = struct.unpack_from("<II", data, 12)
    require(jtype == 0x4E4F534A and jlen % 4 == 0, "bad JSON chunk")
    js = data[20:20 + jlen]
    require(set(js[js.rindex(b"}") + 1:]) <= {0x20}, "JSON chunk must be padded with spaces")
    gltf = json.loads(js)
    off = 20 + jlen
    blen, btype = struct.unpack_from("<II", data, off)
    require(btype == 0x004E4942 and blen % 4 == 0 and off + 8 + blen == len(data), "bad BIN chunk")
    binary = data[off + 8:off + 8 + blen]
    buf = gltf["buffers"]
    require(len(buf) == 1 and "uri" not in buf[0], "expected one GLB-stored buffer")
    require(blen - 3 <= buf[0]["byteLength"] <= blen, "buffer byteLength does not match the BIN chunk")
    require(all(b == 0 for b in binary[buf[0]["byteLength"]:]), "BIN chunk must be padded with zeros")
    require(gltf["asset"].get("version") == "2.0", "asset.version")
    require(gltf["asset"].get("generator") == "snell assets/generate.py", "asset.generator")
    require("extensionsRequired" not in gltf, "extensionsRequired must not be present")
    for v in gltf["bufferViews"]:
        require(v["byteOffset"] % 4 == 0, "bufferView not 4-byte aligned")
        require(v["byteOffset"] + v["byteLength"] <= buf[0]["byteLength"], "bufferView out of range")
        require(v.get("target") in (34962, 34963), "bufferView target")
    return gltf, binary


def read_accessor(gltf, binary, index, kind):
    acc = gltf["accessors"][index]
    view = gltf["bufferViews"][acc["bufferView"]]
    start = view["byteOffset"] + acc.get("byteOffset", 0)
    n = acc["count"]
    if kind == "vec3":
        require(acc["componentType"] == 5126 and acc["type"] == "VEC3", "VEC3 accessor must be FLOAT")
        require(view["target"] == 34962 and "byteStride" not in view, "vertex bufferView")
        require(12 * n <= view["byteLength"] - acc.get("byteOffset", 0), "accessor out of range")
        flat = struct.unpack_from("<%df" % (3 * n), binary, start)
        require(all(math.isfinite(x) for x in flat), "non-finite float")
        return [tuple(flat[3 * i:3 * i + 3]) for i in range(n)], acc
    require(acc["type"] == "SCALAR" and acc["componentType"] in (5123, 5125), "index accessor type")
    require(view["target"] == 34963, "index bufferView target")
    size, code = (2, "H") if acc["componentType"] == 5123 else (4, "I")
    require(size * n <= view["byteLength"] - acc.get("byteOffset", 0), "accessor out of range")
    return list(struct.unpack_from("<%d%s" % (n, code), binary, start)), acc


class Primitive:
    def __init__(self, mesh_name, material, positions, triangles, normals):
        self.mesh_name, self.material = mesh_name, material
        self.positions, self.triangles, self.normals = positions, triangles, normals

    def is_boundary(self):
        ext = self.material.get("extensions", {})
        return (ext.get("KHR_materials_transmission", {}).get("transmissionFactor", 0) > 0
                and ext.get("KHR_materials_volume", {}).get("thicknessFactor", 0) > 0)

    def tri_points(self):
        p = self.positions
        return [(p[a], p[b], p[c]) for a, b, c in self.triangles]


def load_scene(path):
    gltf, binary = parse_glb(path)
    used = set(gltf.get("extensionsUsed", []))
    seen = set()
    prims = []
    for node in gltf["nodes"]:
        for ext in node.get("extensions", {}):
            seen.add(ext)
        if "mesh" not in node:
            continue
        require(not any(k in node for k in ("translation", "rotation", "scale", "matrix", "children")),
                "mesh nodes are expected to carry no transform")
        mesh = gltf["meshes"][node["mesh"]]
        for prim in mesh["primitives"]:
            require(prim.get("mode", 4) == 4, "mode must be TRIANGLES")
            material = gltf["materials"][prim["material"]]
            seen.update(material.get("extensions", {}).keys())
            pos, pacc = read_accessor(gltf, binary, prim["attributes"]["POSITION"], "vec3")
            require(pacc["min"] == [min(p[k] for p in pos) for k in range(3)], "POSITION min")
            require(pacc["max"] == [max(p[k] for p in pos) for k in range(3)], "POSITION max")
            normals = None
            if "NORMAL" in prim["attributes"]:
                normals, _ = read_accessor(gltf, binary, prim["attributes"]["NORMAL"], "vec3")
                require(len(normals) == len(pos), "NORMAL count")
            idx, _ = read_accessor(gltf, binary, prim["indices"], "indices")
            require(len(idx) % 3 == 0 and all(i < len(pos) for i in idx), "indices out of range")
            tris = [tuple(idx[i:i + 3]) for i in range(0, len(idx), 3)]
            prims.append(Primitive(mesh["name"], material, pos, tris, normals))
    lights = gltf.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    if lights:
        seen.add("KHR_lights_punctual")
    for light in lights:
        seen.update(light.get("extensions", {}).keys())
    require(seen == used, "extensionsUsed %s != used %s" % (sorted(used), sorted(seen)))
    light_nodes = [n for n in gltf["nodes"] if "KHR_lights_punctual" in n.get("extensions", {})]
    require(len(lights) == 1 and len(light_nodes) == 1, "expected exactly one light")
    light = lights[0]
    require(light["type"] in ("point", "directional") and light["intensity"] > 0,
            "light must be a point light or a directional light (a sun)")
    radius = light.get("extensions", {}).get("SNELL_light_sphere", {}).get("radius", 0.0)
    require(light["type"] == "point" or radius == 0.0, "a sun has no sphere")
    cam_nodes = [n for n in gltf["nodes"] if "camera" in n]
    require(len(cam_nodes) == 1 and len(gltf["cameras"]) == 1, "expected exactly one camera")
    cam = gltf["cameras"][0]
    require(cam["type"] == "perspective", "camera must be perspective")
    q = cam_nodes[0]["rotation"]
    require(abs(math.sqrt(sum(c * c for c in q)) - 1.0) < 1e-9, "camera rotation not a unit quaternion")
    camera = {"eye": tuple(cam_nodes[0]["translation"]), "q": q, **cam["perspective"]}
    return {"prims": prims, "light": (tuple(light_nodes[0]["translation"]), light["intensity"], radius),
            "sun": light["type"] == "directional",
            "camera": camera, "gltf": gltf}


def check_material(prim):
    m = prim.material
    if prim.is_boundary():
        ext = m["extensions"]
        require(ext["KHR_materials_transmission"]["transmissionFactor"] == 1.0, "transmissionFactor != 1")
        vol = ext["KHR_materials_volume"]
        require(vol["thicknessFactor"] == 1.0, "thicknessFactor != 1")
        ior = ext["KHR_materials_ior"]["ior"]
        require(ior >= 1.0, "ior < 1 for a boundary")
        med = ext["SNELL_medium"]
        ss, sa, g = med["sigmaS"], med["sigmaA"], med["g"]
        require(len(ss) == 3 and len(sa) == 3 and min(ss + sa) >= 0 and -1 < g < 1, "SNELL_medium values")
        st = [a + b for a, b in zip(ss, sa)]
        if max(st) > 0:
            d = 1.0 / max(st)
            require(abs(vol["attenuationDistance"] - d) <= 1e-9 * d, "attenuationDistance != 1/max(σ_t)")
            for c, t in zip(vol["attenuationColor"], st):
                require(abs(c - math.exp(-t * d)) < 1e-9 and 0 < c <= 1, "attenuationColor != exp(-σ_t d)")
        else:
            require("attenuationDistance" not in vol, "attenuationDistance present with σ_t = 0")
        return ior
    require("KHR_materials_transmission" not in m.get("extensions", {}), "opaque with transmission")
    pbr = m["pbrMetallicRoughness"]
    c = pbr["baseColorFactor"]
    require(all(0.3 <= x <= 0.8 for x in c[:3]) and c[3] == 1.0, "opaque albedo outside [0.3, 0.8]")
    require(pbr.get("metallicFactor") == 0, "opaque metallicFactor must be 0")
    return None


# ----------------------------------------------------------------------------------------------------
# closedness, orientation, normals

def check_boundary(prim):
    """Return (number of components, min corner dot(N_g, N_s) or None) or raise Fail."""
    weld, wid = {}, []
    for p in prim.positions:
        wid.append(weld.setdefault(p, len(weld)))
    directed = {}
    for t, (a, b, c) in enumerate(prim.triangles):
        pa, pb, pc = prim.positions[a], prim.positions[b], prim.positions[c]
        require(length(cross(sub(pb, pa), sub(pc, pa))) > 0.0, "zero-area triangle %d" % t)
        wa, wb, wc = wid[a], wid[b], wid[c]
        require(len({wa, wb, wc}) == 3, "triangle %d collapses after welding" % t)
        for e in ((wa, wb), (wb, wc), (wc, wa)):
            directed[e] = directed.get(e, 0) + 1
    for (a, b), n in directed.items():
        require(n == 1, "directed edge used %d times (non-manifold or inconsistent winding)" % n)
        require((b, a) in directed, "open boundary: edge with one triangle")
    # connected components over welded vertices (union-find)
    parent = list(range(len(weld)))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x
    for a, b, c in prim.triangles:
        ra, rb, rc = find(wid[a]), find(wid[b]), find(wid[c])
        parent[rb] = ra
        parent[find(rc)] = ra
    volume = {}
    for a, b, c in prim.triangles:
        r = find(wid[a])
        volume[r] = volume.get(r, 0.0) + dot(prim.positions[a], cross(prim.positions[b], prim.positions[c])) / 6
    require(all(v > 0 for v in volume.values()), "inside-out component (negative signed volume)")
    prim.component = [find(wid[a]) for a, _, _ in prim.triangles]
    prim.weld_id = wid
    min_dot = None
    if prim.normals is not None:
        for n in prim.normals:
            require(abs(length(n) - 1.0) < 1e-5, "NORMAL not unit length")
        min_dot = 1.0
        for a, b, c in prim.triangles:
            pa, pb, pc = prim.positions[a], prim.positions[b], prim.positions[c]
            ng = cross(sub(pb, pa), sub(pc, pa))
            ng = mul(ng, 1.0 / length(ng))
            for i in (a, b, c):
                min_dot = min(min_dot, dot(ng, prim.normals[i]))
        require(min_dot > 0.0, "a shading normal points inwards relative to its facet")
    return len(volume), min_dot


# ----------------------------------------------------------------------------------------------------
# a small BVH over triangles: ray parity, segment crossing, point distance

class BVH:
    LEAF = 6

    def __init__(self, tris, tags=None):
        self.tris = tris
        self.tags = tags if tags is not None else [None] * len(tris)
        self.boxes = [(tuple(min(p[k] for p in t) for k in range(3)),
                       tuple(max(p[k] for p in t) for k in range(3))) for t in tris]
        self.root = self.build(list(range(len(tris)))) if tris else None

    def build(self, ids):
        lo = tuple(min(self.boxes[i][0][k] for i in ids) for k in range(3))
        hi = tuple(max(self.boxes[i][1][k] for i in ids) for k in range(3))
        if len(ids) <= self.LEAF:
            return (lo, hi, ids, None)
        axis = max(range(3), key=lambda k: hi[k] - lo[k])
        ids.sort(key=lambda i: self.boxes[i][0][axis] + self.boxes[i][1][axis])
        mid = len(ids) // 2
        return (lo, hi, self.build(ids[:mid]), self.build(ids[mid:]))

    def _walk(self, box_test):
        stack = [self.root] if self.root else []
        while stack:
            lo, hi, a, b = stack.pop()
            if not box_test(lo, hi):
                continue
            if b is None:
                yield from a
            else:
                stack += [a, b]

    def ray_hits(self, o, d, t_max=math.inf):
        inv = tuple(1.0 / c if c != 0 else math.inf for c in d)

        def box_test(lo, hi):
            t0, t1 = 0.0, t_max
            for k in range(3):
                ta, tb = (lo[k] - o[k]) * inv[k], (hi[k] - o[k]) * inv[k]
                if ta > tb:
                    ta, tb = tb, ta
                t0, t1 = max(t0, ta), min(t1, tb)
            return t0 <= t1 * (1 + 1e-9) + 1e-12
        for i in self._walk(box_test):
            hit = ray_triangle(o, d, self.tris[i])
            if hit is not None and 0.0 < hit[0] < t_max:
                yield i, hit

    def distance(self, p):
        best = [math.inf]
        stack = [self.root] if self.root else []
        while stack:
            lo, hi, a, b = stack.pop()
            dx = [max(lo[k] - p[k], 0.0, p[k] - hi[k]) for k in range(3)]
            if dx[0] ** 2 + dx[1] ** 2 + dx[2] ** 2 >= best[0] ** 2:
                continue
            if b is None:
                for i in a:
                    best[0] = min(best[0], point_triangle_distance(p, self.tris[i]))
            else:
                stack += [a, b]
        return best[0]


def ray_triangle(o, d, tri, eps=1e-12):
    """Möller–Trumbore: (t, u, v) or None."""
    p0, p1, p2 = tri
    e1, e2 = sub(p1, p0), sub(p2, p0)
    h = cross(d, e2)
    det = dot(e1, h)
    if abs(det) < eps * length(e1) * length(e2) * length(d):
        return None
    s = sub(o, p0)
    u = dot(s, h) / det
    if u < 0.0 or u > 1.0:
        return None
    q = cross(s, e1)
    v = dot(d, q) / det
    if v < 0.0 or u + v > 1.0:
        return None
    return dot(e2, q) / det, u, v


def point_triangle_distance(p, tri):
    """Distance from p to a triangle (closest-point regions, Ericson 5.1.5)."""
    a, b, c = tri
    ab, ac, ap = sub(b, a), sub(c, a), sub(p, a)
    d1, d2 = dot(ab, ap), dot(ac, ap)
    if d1 <= 0 and d2 <= 0:
        return length(ap)
    bp = sub(p, b)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    if d3 >= 0 and d4 <= d3:
        return length(bp)
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        return length(sub(p, add(a, mul(ab, d1 / (d1 - d3)))))
    cp = sub(p, c)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    if d6 >= 0 and d5 <= d6:
        return length(cp)
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        return length(sub(p, add(a, mul(ac, d2 / (d2 - d6)))))
    va = d3 * d6 - d5 * d4
    if va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return length(sub(p, add(b, mul(sub(c, b), w))))
    denom = 1.0 / (va + vb + vc)
    v, w = vb * denom, vc * denom
    return length(sub(p, add(a, add(mul(ab, v), mul(ac, w)))))


RAY_DIRS = [(0.5773, 0.5774, 0.5775), (-0.3011, 0.8123, 0.4996), (0.7071, -0.3333, -0.6236)]


def inside(bvh, p, skip_tag=None):
    """Ray-parity point-in-mesh test along three directions, which must agree."""
    votes = []
    for d in RAY_DIRS:
        n = sum(1 for i, _ in bvh.ray_hits(p, d) if skip_tag is None or bvh.tags[i] != skip_tag)
        votes.append(n % 2 == 1)
    require(len(set(votes)) == 1, "ambiguous point-in-mesh test at %s" % (p,))
    return votes[0]


def edges_of(prim):
    seen, out = set(), []
    for a, b, c in prim.triangles:
        for u, v in ((a, b), (b, c), (c, a)):
            key = (min(u, v), max(u, v))
            if key not in seen:
                seen.add(key)
                out.append((prim.positions[u], prim.positions[v]))
    return out


def crossings(edges, bvh, margin=1e-9):
    """Number of segments that pierce a triangle of bvh strictly inside (both in t and barycentrics)."""
    n = 0
    for p, q in edges:
        d = sub(q, p)
        for _, (t, u, v) in bvh.ray_hits(p, d, 1.0):
            if margin < t < 1 - margin and u > margin and v > margin and u + v < 1 - margin:
                n += 1
                break
    return n


def self_crossings(prims, bvh):
    """Boundary edges that pierce another boundary triangle not sharing one of the edge's vertices."""
    n = 0
    for pi, prim in enumerate(prims):
        seen = set()
        for a, b, c in prim.triangles:
            for u, v in ((a, b), (b, c), (c, a)):
                wu, wv = prim.weld_id[u], prim.weld_id[v]
                key = (min(wu, wv), max(wu, wv))
                if key in seen:
                    continue
                seen.add(key)
                p, q = prim.positions[u], prim.positions[v]
                for i, (t, bu, bv) in bvh.ray_hits(p, sub(q, p), 1.0):
                    tri = bvh.tris[i]
                    if p in tri or q in tri:
                        continue
                    if 1e-9 < t < 1 - 1e-9 and bu > 1e-9 and bv > 1e-9 and bu + bv < 1 - 1e-9:
                        n += 1
    return n


# ----------------------------------------------------------------------------------------------------
# camera

def camera_frame(cam):
    q = cam["q"]
    return rotate(q, (1.0, 0.0, 0.0)), rotate(q, (0.0, 1.0, 0.0)), rotate(q, (0.0, 0.0, -1.0))


def project(cam, p):
    """NDC (x, y) in [-1, 1] inside the frame, or None behind the camera."""
    r, u, f = camera_frame(cam)
    d = sub(p, cam["eye"])
    z = dot(d, f)
    if z <= 0:
        return None
    ty = math.tan(0.5 * cam["yfov"])
    return dot(d, r) / (z * ty * cam["aspectRatio"]), dot(d, u) / (z * ty)


def sphere_out_of_view(cam, c, radius):
    r, u, f = camera_frame(cam)
    d = sub(c, cam["eye"])
    x, y, z = dot(d, r), dot(d, u), dot(d, f)
    ty = math.tan(0.5 * cam["yfov"])
    tx = ty * cam["aspectRatio"]
    dists = [-z, (x - tx * z) / math.hypot(1, tx), (-x - tx * z) / math.hypot(1, tx),
             (y - ty * z) / math.hypot(1, ty), (-y - ty * z) / math.hypot(1, ty)]
    return max(dists) > radius


def corner_rays(cam):
    r, u, f = camera_frame(cam)
    ty = math.tan(0.5 * cam["yfov"])
    tx = ty * cam["aspectRatio"]
    return [add(f, add(mul(r, sx * tx), mul(u, sy * ty))) for sx in (-1, 1) for sy in (-1, 1)]


# ----------------------------------------------------------------------------------------------------
# one file

def check_file(path):
    name = os.path.basename(path)[:-4]
    base = name[:-len("_sphere_light")] if name.endswith("_sphere_light") else name
    base = base[:-len("_sun")] if base.endswith("_sun") else base
    require(base in EXPECT, "no expectations for scene %s" % base)
    expect = EXPECT[base]
    sc = load_scene(path)
    prims = sc["prims"]
    bounds = [p for p in prims if p.is_boundary()]
    others = [p for p in prims if not p.is_boundary()]
    require(bounds, "no medium boundary")
    iors = sorted({check_material(p) for p in bounds})
    for p in others:
        check_material(p)
    n_comp, min_dot = 0, None
    for p in bounds:
        c, d = check_boundary(p)
        n_comp += c
        if d is not None:
            min_dot = d if min_dot is None else min(min_dot, d)
    normals = sorted({"yes" if p.normals is not None else "no" for p in bounds})

    tris, tags = [], []
    for k, p in enumerate(bounds):
        tris += p.tri_points()
        tags += [(k, c) for c in p.component]
    bvh = BVH(tris, tags)
    require(self_crossings(bounds, bvh) == 0, "boundary self-intersection or overlapping media")
    for k, p in enumerate(bounds):       # no component inside another one (no nested media)
        first = {}
        for t, c in enumerate(p.component):
            first.setdefault(c, p.positions[p.triangles[t][0]])
        for c, v in first.items():
            require(not inside(bvh, v, skip_tag=(k, c)), "a boundary component lies inside another medium")
    lo = tuple(min(q[i] for p in bounds for q in p.positions) for i in range(3))
    hi = tuple(max(q[i] for p in bounds for q in p.positions) for i in range(3))
    size = max(h - l for l, h in zip(lo, hi))

    notes = []
    placement = expect.get("inside", []) + expect.get("outside", [])
    for p in others:
        require(p.mesh_name in placement, "opaque mesh %s has no expected placement" % p.mesh_name)
    for p in others:
        want_inside = p.mesh_name in expect.get("inside", [])
        verts = p.positions
        for v in verts:
            require(inside(bvh, v) == want_inside,
                    "%s vertex %s is %s a medium" % (p.mesh_name, v, "outside" if want_inside else "inside"))
        require(crossings(edges_of(p), bvh) == 0, "%s crosses a medium boundary" % p.mesh_name)
        obvh = BVH(p.tri_points())
        require(crossings([e for b in bounds for e in edges_of(b)], obvh) == 0,
                "a boundary edge crosses %s" % p.mesh_name)
        gap = min(min(bvh.distance(v) for v in verts), min(obvh.distance(v) for b in bounds for v in b.positions))
        notes.append("%s %s, clearance %.4g m" % (p.mesh_name, "inside" if want_inside else "outside", gap))
        if "min_clearance_of_box" in expect and want_inside:
            require(gap >= expect["min_clearance_of_box"] * size, "inclusion too close to the boundary")
        if "gap" in expect and not want_inside:
            require(gap >= 0.999 * expect["gap"], "gap to the medium below %g" % expect["gap"])
    if "radius_range" in expect:
        radii = [length(q) for q in bounds[0].positions]
        r0, r1 = expect["radius_range"]
        require(abs(min(radii) - r0) < 1e-4 and abs(max(radii) - r1) < 1e-4, "bumpy radius range")
        notes.append("radius %.3f..%.3f" % (min(radii), max(radii)))

    # light
    lpos, intensity, lrad = sc["light"]
    centre = tuple(0.5 * (l + h) for l, h in zip(lo, hi))
    if sc["sun"]:   # a light at infinity: no position to check; its intensity is the irradiance
        dl, e_centre = float("inf"), intensity
        notes.append("sun (directional light)")
    else:
        require(not inside(bvh, lpos), "light inside a medium")
        dl = bvh.distance(lpos)
        e_centre = intensity / dot(sub(lpos, centre), sub(lpos, centre))
    if lrad > 0:
        require(dl >= MIN_LIGHT_RADII * lrad, "sphere light closer than %g radii to a boundary" % MIN_LIGHT_RADII)
        frac = lrad / length(sub(lpos, centre))
        require(0.09 <= frac <= 0.16, "sphere-light radius %.3f of the light distance" % frac)
        for p in others:
            require(BVH(p.tri_points()).distance(lpos) > 1.5 * lrad, "sphere light touches %s" % p.mesh_name)
    # camera
    cam = sc["camera"]
    require(not inside(bvh, cam["eye"]), "camera inside a medium")
    require(bvh.distance(cam["eye"]) > 10 * cam["znear"], "camera too close to a boundary")
    require(sc["sun"] or sphere_out_of_view(cam, lpos, lrad), "light visible in the frame")
    proj = [project(cam, q) for p in bounds for q in p.positions]
    if expect.get("partial_view"):
        fill = "partial"
    else:
        require(all(q is not None and abs(q[0]) <= 1 and abs(q[1]) <= 1 for q in proj), "object leaves the frame")
        span = max(max(q[k] for q in proj) - min(q[k] for q in proj) for k in (0, 1))
        require(span >= 1.0, "object fills less than half of the frame")
        fill = "%.0f%%" % (50 * span)
    if "corners_hit" in expect:       # no empty background in the frame corners
        all_tris, names = [], []
        for p in prims:
            all_tris += p.tri_points()
            names += [p.mesh_name] * len(p.triangles)
        scene_bvh = BVH(all_tris, names)
        for d in corner_rays(cam):
            hits = sorted(scene_bvh.ray_hits(cam["eye"], d), key=lambda h: h[1][0])
            require(hits and names[hits[0][0]] == expect["corners_hit"],
                    "a frame corner does not see %s first" % expect["corners_hit"])
        notes.append("frame corners all see %s first" % expect["corners_hit"])
    if expect.get("view_only_top_face"):
        top = max(q[2] for q in bounds[0].positions)
        for d in corner_rays(cam):
            require(d[2] < 0, "a frame corner looks above the horizon")
            t = (top - cam["eye"][2]) / d[2]
            hit = add(cam["eye"], mul(d, t))
            require(lo[0] < hit[0] < hi[0] and lo[1] < hit[1] < hi[1], "frame corner misses the top face")
        notes.append("frame corners all on the top face")
    return {
        "file": os.path.basename(path), "boundary": sum(len(p.triangles) for p in bounds),
        "other": sum(len(p.triangles) for p in others), "components": n_comp, "normals": "/".join(normals),
        "min_dot": min_dot, "ior": "/".join("%g" % i for i in iors), "radius": lrad,
        "E": e_centre, "light_gap": dl / lrad if lrad > 0 else dl, "fill": fill, "notes": notes,
    }


def readme_counts():
    counts = {}
    path = os.path.join(HERE, "README.md")
    if not os.path.exists(path):
        return counts
    for line in open(path, encoding="utf-8"):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 3 and cells[0].startswith("`") and cells[0].endswith(".glb`"):
            try:
                counts[cells[0].strip("`")] = (int(cells[1].replace(",", "")), int(cells[2].replace(",", "")))
            except ValueError:
                pass
    return counts


def check_regeneration(files):
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, os.path.join(HERE, "generate.py"), "--out", tmp], check=True,
                       stdout=subprocess.DEVNULL)
        fresh = sorted(os.listdir(tmp))
        committed = sorted(os.path.basename(f) for f in files)
        problems = []
        if fresh != committed:
            problems.append("generated set %s differs from committed set %s" % (fresh, committed))
        for f in fresh:
            a = open(os.path.join(tmp, f), "rb").read()
            b_path = os.path.join(HERE, f)
            if not os.path.exists(b_path) or open(b_path, "rb").read() != a:
                problems.append("%s differs from a fresh generate.py run" % f)
        return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("files", nargs="*")
    parser.add_argument("--no-regen", action="store_true", help="skip the byte-for-byte regeneration check")
    args = parser.parse_args()
    files = args.files or sorted(glob.glob(os.path.join(HERE, "*.glb")))
    readme = readme_counts()
    failures = 0
    header = "%-36s %8s %6s %5s %4s %5s %5s %8s %6s %7s %7s  %s" % (
        "file", "boundary", "other", "comp", "nrm", "ior", "minN", "r_light", "E_c", "gap", "fill", "result")
    print(header)
    print("-" * len(header))
    for f in files:
        try:
            row = check_file(f)
            key = row["file"]
            gap = ("%.1fr" % row["light_gap"]) if row["radius"] > 0 else ("%.3g" % row["light_gap"])
            print("%-36s %8d %6d %5d %4s %5s %5s %8.4g %6.2f %7s %7s  ok" % (
                key, row["boundary"], row["other"], row["components"], row["normals"], row["ior"],
                "-" if row["min_dot"] is None else "%.2f" % row["min_dot"], row["radius"], row["E"], gap,
                row["fill"]))
            for n in row["notes"]:
                print("%-36s   %s" % ("", n))
            if readme.get(key) != (row["boundary"], row["other"]):
                failures += 1
                print("%-36s FAIL: README.md says %s" % (key, readme.get(key, "nothing")))
        except (Fail, KeyError, ValueError, struct.error) as e:
            failures += 1
            print("%-36s FAIL: %s" % (os.path.basename(f), e))
    for name in SPHERE_VARIANTS:
        if not args.files and not os.path.exists(os.path.join(HERE, name + "_sphere_light.glb")):
            failures += 1
            print("missing %s_sphere_light.glb" % name)
    if not args.files:
        extra = set(readme) - {os.path.basename(f) for f in files}
        for e in sorted(extra):
            failures += 1
            print("README lists %s, which does not exist" % e)
    if not args.no_regen and not args.files:
        for p in check_regeneration(files):
            failures += 1
            print("FAIL:", p)
        if failures == 0:
            print("generate.py reproduces every committed .glb byte for byte")
    print("columns: comp = closed components; nrm = boundary has NORMAL; minN = min dot(N_g, N_s) over corners;"
          " r_light = sphere-light radius; E_c = I/d^2 at the boundary-box centre; gap = light-to-boundary"
          " distance (in light radii for sphere lights, else m); fill = object span / frame")
    print("%d file(s), %d failure(s)" % (len(files), failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
