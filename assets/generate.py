"""Write snell's committed glTF scenes (procedural, deterministic, standard library only) as .glb files."""
# Conventions (see shared/docs/scene-format.md): metres, Z up, σ in 1/m, medium boundaries closed and
# outward (counter-clockwise seen from outside), lights and camera outside every medium.
# Usage: python3 assets/generate.py [--out DIR]     (default DIR: the folder of this script)

import argparse
import json
import math
import os
import random
import struct

GENERATOR = "snell assets/generate.py"
SPHERE_LIGHT_FRACTION = 0.12  # sphere-light radius as a fraction of the light's distance to the centre


# ----------------------------------------------------------------------------------------------------
# small vector helpers (tuples of floats)

def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def mul(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def length(a):
    return math.sqrt(dot(a, a))


def unit(a):
    n = length(a)
    return (a[0] / n, a[1] / n, a[2] / n)


def lerp(a, b, t):
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t)


def rnd(x, digits=12):
    """Round a computed JSON scalar so the file does not depend on the last bits of libm (and no -0.0)."""
    return float(f"{x:.{digits}g}") + 0.0


def smoothstep(t):
    t = min(1.0, max(0.0, t))
    return t * t * (3.0 - 2.0 * t)


# ----------------------------------------------------------------------------------------------------
# meshes

class Mesh:
    """Indexed triangle mesh: positions, triangles (index triples) and optional per-vertex normals."""

    def __init__(self, positions=None, triangles=None, normals=None):
        self.positions = positions if positions is not None else []
        self.triangles = triangles if triangles is not None else []
        self.normals = normals

    def extend(self, other):
        if self.positions and (self.normals is None) != (other.normals is None):
            raise ValueError("cannot merge meshes with and without normals")
        if not self.positions:
            self.normals = [] if other.normals is not None else None
        base = len(self.positions)
        self.positions += other.positions
        self.triangles += [(a + base, b + base, c + base) for a, b, c in other.triangles]
        if other.normals is not None:
            self.normals += other.normals
        return self

    def translate(self, d):
        self.positions = [add(p, d) for p in self.positions]
        return self

    def flip(self):
        self.triangles = [(a, c, b) for a, b, c in self.triangles]
        if self.normals is not None:
            self.normals = [mul(n, -1.0) for n in self.normals]
        return self

    def bbox(self):
        lo = tuple(min(p[k] for p in self.positions) for k in range(3))
        hi = tuple(max(p[k] for p in self.positions) for k in range(3))
        return lo, hi

    def signed_volume(self):
        v = 0.0
        for a, b, c in self.triangles:
            v += dot(self.positions[a], cross(self.positions[b], self.positions[c]))
        return v / 6.0

    def orient_closed(self):
        """Flip a closed mesh that came out inside-out (normals are recomputed by the caller if needed)."""
        if self.signed_volume() < 0.0:
            self.triangles = [(a, c, b) for a, b, c in self.triangles]
        return self

    def orient_away_from(self, centre_of):
        """Flip an open mesh whose faces point on average towards centre_of(p) (an axis or a curve)."""
        s = 0.0
        for a, b, c in self.triangles:
            pa, pb, pc = self.positions[a], self.positions[b], self.positions[c]
            g = mul(add(add(pa, pb), pc), 1.0 / 3.0)
            s += dot(cross(sub(pb, pa), sub(pc, pa)), sub(g, centre_of(g)))
        if s < 0.0:
            self.triangles = [(a, c, b) for a, b, c in self.triangles]
        return self

    def with_smooth_normals(self):
        self.normals = smooth_normals(self.positions, self.triangles)
        return self


def smooth_normals(positions, triangles):
    """Area-weighted vertex normals (sum of unnormalised face normals), unit length."""
    acc = [(0.0, 0.0, 0.0)] * len(positions)
    for a, b, c in triangles:
        n = cross(sub(positions[b], positions[a]), sub(positions[c], positions[a]))
        acc[a] = add(acc[a], n)
        acc[b] = add(acc[b], n)
        acc[c] = add(acc[c], n)
    return [unit(n) for n in acc]


def orient_convex_faces(positions, triangles, centre=(0.0, 0.0, 0.0)):
    """Wind each face of a convex (or star-shaped) polytope counter-clockwise seen from outside."""
    out = []
    for a, b, c in triangles:
        pa, pb, pc = positions[a], positions[b], positions[c]
        n = cross(sub(pb, pa), sub(pc, pa))
        out.append((a, b, c) if dot(n, sub(pa, centre)) > 0.0 else (a, c, b))
    return out


def box_mesh(lo, hi):
    """Axis-aligned box, 8 welded corners, 12 outward triangles, no normals (flat facets)."""
    pos = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for a, b, c, d in quads:
        tris += [(a, b, c), (a, c, d)]
    centre = lerp(lo, hi, 0.5)
    return Mesh(pos, orient_convex_faces(pos, tris, centre))


def grid_quad(origin, u, v, nu, nv):
    """Opaque flat rectangle origin + s*u + t*v, nu x nv cells, facing u x v, with flat normals."""
    n = unit(cross(u, v))
    pos = [add(origin, add(mul(u, i / nu), mul(v, j / nv))) for j in range(nv + 1) for i in range(nu + 1)]
    tris = []
    for j in range(nv):
        for i in range(nu):
            a = j * (nu + 1) + i
            tris += [(a, a + 1, a + nu + 2), (a, a + nu + 2, a + nu + 1)]
    return Mesh(pos, tris, [n] * len(pos))


def heightfield_slab(x0, x1, y0, y1, z_bottom, z_edge, nx, ny, height):
    """Closed slab over [x0,x1]x[y0,y1]: smooth heightfield top with area-weighted shading normals
    (nx*ny grid, 2*nx*ny triangles), planar side walls (n+1 triangles each) and a flat bottom (2).
    The top is held at z_edge on the perimeter so every side wall is a planar polygon with a straight
    top edge; vertices are split along the crease so sides and bottom carry their geometric normal."""
    xs = [x0 + (x1 - x0) * i / nx for i in range(nx + 1)]
    ys = [y0 + (y1 - y0) * j / ny for j in range(ny + 1)]
    top = []
    for j in range(ny + 1):
        row = []
        for i in range(nx + 1):
            on_edge = i in (0, nx) or j in (0, ny)
            z = z_edge if on_edge else height(xs[i], ys[j])
            assert z > z_bottom
            row.append((xs[i], ys[j], z))
        top.append(row)
    pos = [p for row in top for p in row]
    tris = []
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            b, c, d = a + 1, a + nx + 2, a + nx + 1
            tris += [(a, b, c), (a, c, d)]
    mesh = Mesh(pos, tris, smooth_normals(pos, tris))

    c00, c10 = (x0, y0, z_bottom), (x1, y0, z_bottom)
    c11, c01 = (x1, y1, z_bottom), (x0, y1, z_bottom)
    # each wall: outward normal, top points left-to-right as seen from outside, bottom-left, bottom-right
    walls = [
        ((0.0, -1.0, 0.0), [top[0][i] for i in range(nx + 1)], c00, c10),
        ((1.0, 0.0, 0.0), [top[j][nx] for j in range(ny + 1)], c10, c11),
        ((0.0, 1.0, 0.0), [top[ny][i] for i in range(nx, -1, -1)], c11, c01),
        ((-1.0, 0.0, 0.0), [top[j][0] for j in range(ny, -1, -1)], c01, c00),
    ]
    for normal, pts, bl, br in walls:
        n = len(pts) - 1
        m = n // 2
        base = len(mesh.positions)
        wall_pos = pts + [bl, br]
        ibl, ibr = base + n + 1, base + n + 2
        wall_tris = [(ibl, ibr, base + m)]
        wall_tris += [(ibl, base + i + 1, base + i) for i in range(m)]
        wall_tris += [(ibr, base + i + 1, base + i) for i in range(m, n)]
        mesh.extend(Mesh(wall_pos, [(a - base, b - base, c - base) for a, b, c in wall_tris],
                         [normal] * len(wall_pos)))
        for a, b, c in wall_tris:
            pa, pb, pc = mesh.positions[a], mesh.positions[b], mesh.positions[c]
            assert dot(cross(sub(pb, pa), sub(pc, pa)), normal) > 0.0
    mesh.extend(Mesh([c00, c10, c11, c01], [(0, 2, 1), (0, 3, 2)], [(0.0, 0.0, -1.0)] * 4))
    return mesh


def lathe(profile, n_around):
    """Surface of revolution about +Z from a profile [(r, z), ...]; r == 0 at an end makes a pole."""
    pos, rings = [], []
    for r, z in profile:
        if r == 0.0:
            rings.append([len(pos)] * n_around)
            pos.append((0.0, 0.0, z))
        else:
            ring = []
            for k in range(n_around):
                phi = 2.0 * math.pi * k / n_around
                ring.append(len(pos))
                pos.append((r * math.cos(phi), r * math.sin(phi), z))
            rings.append(ring)
    tris = band_triangles(rings)
    return Mesh(pos, tris).orient_away_from(lambda g: (0.0, 0.0, g[2]))


def band_triangles(rings):
    """Triangles joining consecutive rings of equal length (wrapping around); collapsed rings are poles."""
    tris = []
    for r0, r1 in zip(rings[:-1], rings[1:]):
        n = len(r0)
        for k in range(n):
            a, b, c, d = r0[k], r0[(k + 1) % n], r1[(k + 1) % n], r1[k]
            if a != b:
                tris.append((a, b, c))
            if c != d:
                tris.append((a, c, d))
    return tris


def ellipsoid(centre, axes, n_around, n_rings):
    """Closed ellipsoid centre + x*axes[0] + y*axes[1] + z*axes[2]; 2*n_around*n_rings triangles."""
    pos = [add(centre, axes[2])]
    rings = [[0] * n_around]
    for j in range(1, n_rings + 1):
        theta = math.pi * j / (n_rings + 1)
        ring = []
        for k in range(n_around):
            phi = 2.0 * math.pi * k / n_around
            x, y, z = math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)
            ring.append(len(pos))
            pos.append(add(centre, add(add(mul(axes[0], x), mul(axes[1], y)), mul(axes[2], z))))
        rings.append(ring)
    rings.append([len(pos)] * n_around)
    pos.append(sub(centre, axes[2]))
    return Mesh(pos, band_triangles(rings)).orient_closed().with_smooth_normals()


def tube(points, radii, n_around, caps):
    """Tube around a polyline (parallel-transport frames); caps=True closes both ends with a pole."""
    tangents = []
    for i in range(len(points)):
        a, b = points[max(i - 1, 0)], points[min(i + 1, len(points) - 1)]
        tangents.append(unit(sub(b, a)))
    t0 = tangents[0]
    ref = (0.0, 0.0, 1.0) if abs(t0[2]) < 0.9 else (1.0, 0.0, 0.0)
    normal = unit(cross(cross(t0, ref), t0))
    pos, rings = [], []
    if caps:
        rings.append([0] * n_around)
        pos.append(sub(points[0], mul(t0, 0.6 * radii[0])))
    for p, t, r in zip(points, tangents, radii):
        normal = unit(sub(normal, mul(t, dot(normal, t))))
        binormal = cross(t, normal)
        ring = []
        for k in range(n_around):
            phi = 2.0 * math.pi * k / n_around
            ring.append(len(pos))
            pos.append(add(p, mul(add(mul(normal, math.cos(phi)), mul(binormal, math.sin(phi))), r)))
        rings.append(ring)
    if caps:
        rings.append([len(pos)] * n_around)
        pos.append(add(points[-1], mul(tangents[-1], 0.6 * radii[-1])))
    mesh = Mesh(pos, band_triangles(rings))
    if caps:
        mesh.orient_closed()
    else:
        def nearest_centre(g):
            return min(points, key=lambda p: dot(sub(g, p), sub(g, p)))
        mesh.orient_away_from(nearest_centre)
    return mesh.with_smooth_normals()


def bezier(p0, p1, p2, p3, n):
    """n+1 points of a cubic Bezier curve."""
    out = []
    for i in range(n + 1):
        t = i / n
        s = 1.0 - t
        w = (s * s * s, 3 * s * s * t, 3 * s * t * t, t * t * t)
        out.append(add(add(mul(p0, w[0]), mul(p1, w[1])), add(mul(p2, w[2]), mul(p3, w[3]))))
    return out


def icosahedron():
    """Unit icosahedron: 12 vertices, 20 outward faces."""
    t = (1.0 + math.sqrt(5.0)) / 2.0
    raw = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
           (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    pos = [unit((float(x), float(y), float(z))) for x, y, z in raw]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
             (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    return pos, orient_convex_faces(pos, faces)


def icosphere_midpoint(level):
    """Unit icosphere by `level` rounds of midpoint subdivision: 20*4^level triangles."""
    pos, faces = icosahedron()
    for _ in range(level):
        cache = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                cache[key] = len(pos)
                pos.append(unit(lerp(pos[a], pos[b], 0.5)))
            return cache[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return pos, faces


def icosphere_grid(n):
    """Unit geodesic sphere: each icosahedron face split into an n x n triangular grid (20*n^2 triangles).
    Shared edge points are keyed by their integer barycentric weights on the icosahedron vertices, so
    welding is exact."""
    ico, faces = icosahedron()
    pos, index = [], {}

    def vertex(weights):
        key = tuple(sorted((v, w) for v, w in weights if w > 0))
        if key not in index:
            p = (0.0, 0.0, 0.0)
            for v, w in key:
                p = add(p, mul(ico[v], float(w)))
            index[key] = len(pos)
            pos.append(unit(p))
        return index[key]

    tris = []
    for a, b, c in faces:
        grid = {}
        for i in range(n + 1):
            for j in range(n + 1 - i):
                grid[i, j] = vertex(((a, n - i - j), (b, i), (c, j)))
        for i in range(n):
            for j in range(n - i):
                tris.append((grid[i, j], grid[i + 1, j], grid[i, j + 1]))
                if i + j + 1 < n:
                    tris.append((grid[i + 1, j], grid[i + 1, j + 1], grid[i, j + 1]))
    return pos, tris


def wave_field(rng, components):
    """Sum of plane sinusoids [(wavelength, amplitude)] with random directions and phases: h(x, y)."""
    waves = []
    for wavelength, amplitude in components:
        theta = rng.uniform(0.0, 2.0 * math.pi)
        k = 2.0 * math.pi / wavelength
        waves.append((k * math.cos(theta), k * math.sin(theta), rng.uniform(0.0, 2.0 * math.pi), amplitude))

    def height(x, y):
        return sum(a * math.sin(kx * x + ky * y + phase) for kx, ky, phase, a in waves)
    return height


# ----------------------------------------------------------------------------------------------------
# camera helpers

def look_at_quaternion(eye, target, up=(0.0, 0.0, 1.0)):
    """Rotation [x, y, z, w] that turns the glTF camera (looking along -Z, +Y up) towards target."""
    f = unit(sub(target, eye))
    r = unit(cross(f, up))
    u = cross(r, f)
    m = ((r[0], u[0], -f[0]), (r[1], u[1], -f[1]), (r[2], u[2], -f[2]))  # columns: right, up, back
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0.0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = ((m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, 0.25 * s)
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2])
        q = (0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s)
    elif m[1][1] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2])
        q = ((m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1])
        q = ((m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s, (m[1][0] - m[0][1]) / s)
    return q


def fit_yfov(eye, target, points, fill, aspect=1.0, up=(0.0, 0.0, 1.0)):
    """Vertical field of view (radians) at which `points` span `fill` of the frame (rounded to 1e-4)."""
    f = unit(sub(target, eye))
    r = unit(cross(f, up))
    u = cross(r, f)
    need = 0.0
    for p in points:
        d = sub(p, eye)
        z = dot(d, f)
        need = max(need, abs(dot(d, u)) / z, abs(dot(d, r)) / (z * aspect))
    return round(2.0 * math.atan(need / fill), 4)


# ----------------------------------------------------------------------------------------------------
# glTF / GLB writer

class Scene:
    """One snell scene: materials, meshes (one node each), one light (a point light, or a sun: a directional
    light) and one perspective camera."""

    def __init__(self, centre):
        self.centre = centre          # object centre (for the sphere-light radius)
        self.materials = []
        self.meshes = []              # (name, [(Mesh, material index)])
        self.light = None
        self.sun = None               # (direction of travel, irradiance in W/m^2): replaces the point light
        self.camera = None

    def medium(self, name, ior, sigma_s, sigma_a, g):
        sigma_t = [s + a for s, a in zip(sigma_s, sigma_a)]
        volume = {"thicknessFactor": 1.0}
        if max(sigma_t) > 0.0:
            d = 1.0 / max(sigma_t)
            volume["attenuationDistance"] = rnd(d)
            volume["attenuationColor"] = [rnd(min(1.0, math.exp(-t * d))) for t in sigma_t]
        self.materials.append({
            "name": name,
            "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0,
                                     "roughnessFactor": 0.0},
            "extensions": {
                "KHR_materials_ior": {"ior": float(ior)},
                "KHR_materials_transmission": {"transmissionFactor": 1.0},
                "KHR_materials_volume": volume,
                "SNELL_medium": {"sigmaS": [float(s) for s in sigma_s], "sigmaA": [float(a) for a in sigma_a],
                                 "g": float(g)},
            },
        })
        return len(self.materials) - 1

    def opaque(self, name, albedo):
        self.materials.append({
            "name": name,
            "pbrMetallicRoughness": {"baseColorFactor": [float(c) for c in albedo] + [1.0],
                                     "metallicFactor": 0.0, "roughnessFactor": 1.0},
            "doubleSided": True,
        })
        return len(self.materials) - 1

    def add_mesh(self, name, primitives):
        self.meshes.append((name, primitives))

    def set_light(self, position, intensity, color=(1.0, 1.0, 1.0)):
        self.light = (position, intensity, color)

    def set_sun(self, elevation_deg, azimuth_deg, irradiance):
        """A directional light from `elevation_deg` above the horizon, from the compass direction `azimuth_deg`
        (0 = from +y, 90 = from +x), with `irradiance` W/m^2 on a surface facing it (KHR_lights_punctual's lux)."""
        e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
        towards_sun = (math.cos(e) * math.sin(a), math.cos(e) * math.cos(a), math.sin(e))
        self.sun = (mul(towards_sun, -1.0), irradiance)

    def set_camera(self, eye, target, yfov, aspect=1.0):
        self.camera = (eye, target, yfov, aspect)

    def sphere_light_radius(self):
        d = length(sub(self.light[0], self.centre))
        return float(f"{SPHERE_LIGHT_FRACTION * d:.3g}")

    def to_glb(self, light_radius=None):
        blob = bytearray()
        views, accessors, gl_meshes, nodes = [], [], [], []

        def add_view(data, target):
            while len(blob) % 4:
                blob.append(0)
            views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
            blob.extend(data)
            return len(views) - 1

        def add_vec3(values, with_bounds):
            flat = [c for v in values for c in v]
            data = struct.pack("<%df" % len(flat), *flat)
            acc = {"bufferView": add_view(data, 34962), "componentType": 5126, "count": len(values),
                   "type": "VEC3"}
            if with_bounds:
                f32 = struct.unpack("<%df" % len(flat), data)
                acc["min"] = [min(f32[k::3]) for k in range(3)]
                acc["max"] = [max(f32[k::3]) for k in range(3)]
            accessors.append(acc)
            return len(accessors) - 1

        def add_indices(triangles, n_vertices):
            flat = [i for t in triangles for i in t]
            small = n_vertices < 65535
            data = struct.pack("<%d%s" % (len(flat), "H" if small else "I"), *flat)
            accessors.append({"bufferView": add_view(data, 34963), "componentType": 5123 if small else 5125,
                              "count": len(flat), "type": "SCALAR"})
            return len(accessors) - 1

        for name, primitives in self.meshes:
            prims = []
            for mesh, material in primitives:
                attributes = {"POSITION": add_vec3(mesh.positions, True)}
                if mesh.normals is not None:
                    attributes["NORMAL"] = add_vec3(mesh.normals, False)
                indices = add_indices(mesh.triangles, len(mesh.positions))
                prims.append({"attributes": attributes, "indices": indices, "material": material, "mode": 4})
            gl_meshes.append({"name": name, "primitives": prims})
            nodes.append({"name": name, "mesh": len(gl_meshes) - 1})

        position, intensity, color = self.light
        light = {"type": "point", "color": [float(c) for c in color], "intensity": float(intensity)}
        if light_radius is not None:
            light["extensions"] = {"SNELL_light_sphere": {"radius": light_radius}}
        if self.sun is not None:
            # The node's -Z is the direction of travel (a camera's look_at turns -Z the same way); the node sits
            # where the point light was, which a light at infinity ignores.
            direction, irradiance = self.sun
            light = {"name": "sun", "type": "directional", "color": [float(c) for c in color],
                     "intensity": float(irradiance)}
            nodes.append({"name": "sun", "translation": [rnd(c) for c in position],
                          "rotation": [rnd(c) for c in look_at_quaternion(position, add(position, direction))],
                          "extensions": {"KHR_lights_punctual": {"light": 0}}})
        else:
            nodes.append({"name": "light0", "translation": [rnd(c) for c in position],
                          "extensions": {"KHR_lights_punctual": {"light": 0}}})
        eye, target, yfov, aspect = self.camera
        znear = float(f"{1e-3 * length(sub(target, eye)):.2g}")
        nodes.append({"name": "camera", "camera": 0, "translation": [rnd(c) for c in eye],
                      "rotation": [rnd(c) for c in look_at_quaternion(eye, target)]})

        used = ["KHR_materials_ior", "KHR_materials_transmission", "KHR_materials_volume",
                "KHR_lights_punctual", "SNELL_medium"]
        if light_radius is not None:
            used.append("SNELL_light_sphere")
        gltf = {
            "asset": {"version": "2.0", "generator": GENERATOR},
            "extensionsUsed": used,
            "scene": 0,
            "scenes": [{"nodes": list(range(len(nodes)))}],
            "nodes": nodes,
            "meshes": gl_meshes,
            "materials": self.materials,
            "cameras": [{"name": "camera", "type": "perspective",
                         "perspective": {"yfov": rnd(yfov), "aspectRatio": float(aspect), "znear": znear}}],
            "extensions": {"KHR_lights_punctual": {"lights": [light]}},
            "accessors": accessors,
            "bufferViews": views,
            "buffers": [{"byteLength": len(blob)}],
        }
        js = json.dumps(gltf, separators=(",", ":"), ensure_ascii=True).encode("ascii")
        js += b" " * (-len(js) % 4)
        bin_chunk = bytes(blob) + b"\0" * (-len(blob) % 4)
        total = 12 + 8 + len(js) + 8 + len(bin_chunk)
        return (struct.pack("<III", 0x46546C67, 2, total) + struct.pack("<II", len(js), 0x4E4F534A) + js
                + struct.pack("<II", len(bin_chunk), 0x004E4942) + bin_chunk)


# ----------------------------------------------------------------------------------------------------
# scenes

def teapot_mesh():
    """Opaque teapot-like object, base at z = 0 on the Z axis: exactly 4096 smooth-shaded triangles.
    The open ends of spout base and handle sit inside the body; the lid overhangs the open rim."""
    n = 32
    # body: bottom pole, 3 rings on the base disc, 26 rings up the bulging wall to the open rim
    body = [(0.0, 0.0)] + [(0.21 * k / 4.0, 0.0) for k in (1, 2, 3)]
    for i in range(26):
        t = i / 25.0
        z = 0.42 * t
        body.append((0.21 + 0.09 * math.sin(math.pi * t ** 0.8), z))
    # lid: 12 rings from just outside the rim over a dome to a knob, closed by a top pole
    lid = [(0.215, 0.42), (0.2, 0.445), (0.17, 0.47), (0.13, 0.49), (0.09, 0.503), (0.05, 0.51),
           (0.03, 0.518), (0.028, 0.53), (0.045, 0.545), (0.05, 0.56), (0.04, 0.575), (0.02, 0.585),
           (0.0, 0.588)]
    mesh = lathe(body, n).with_smooth_normals()                              # 32 + 2*32*28 = 1824
    mesh.extend(lathe(lid, n).with_smooth_normals())                         # 2*32*11 + 32 = 736
    spout = bezier((0.17, 0.0, 0.12), (0.36, 0.0, 0.10), (0.38, 0.0, 0.30), (0.52, 0.0, 0.40), 24)
    radii = [0.065 - 0.032 * i / 24.0 for i in range(25)]
    mesh.extend(tube(spout, radii, 16, caps=False))                          # 2*16*24 = 768
    handle = bezier((-0.2, 0.0, 0.36), (-0.5, 0.0, 0.42), (-0.5, 0.0, 0.06), (-0.24, 0.0, 0.1), 24)
    mesh.extend(tube(handle, [0.028] * 25, 16, caps=False))                  # 2*16*24 = 768
    assert len(mesh.triangles) == 4096
    return mesh


def scene_teapot():
    """12-triangle glass box of scattering medium around an opaque 4096-triangle teapot (W09 'teapot')."""
    IOR, SIGMA_S, SIGMA_A, G = 1.5, (0.8, 0.9, 1.0), (0.04, 0.04, 0.05), 0.2
    MARGIN = 0.05                                   # teapot-to-wall clearance (m)
    LIGHT, INTENSITY = (1.6, -1.2, 2.4), 43.9  # I/d^2 = 4.5 W/m^2 at the object centre
    EYE, TARGET = (0.9, -3.0, 1.4), (0.0, 0.0, -0.03)
    ALBEDO = (0.75, 0.55, 0.35)

    pot = teapot_mesh()
    lo, hi = pot.bbox()
    pot.translate(mul(lerp(lo, hi, 0.5), -1.0))
    lo, hi = pot.bbox()
    box = box_mesh(sub(lo, (MARGIN,) * 3), add(hi, (MARGIN,) * 3))
    s = Scene(centre=(0.0, 0.0, 0.0))
    s.add_mesh("glass_box", [(box, s.medium("smoky_glass", IOR, SIGMA_S, SIGMA_A, G))])
    s.add_mesh("teapot", [(pot, s.opaque("teapot", ALBEDO))])
    s.set_light(LIGHT, INTENSITY)
    s.set_camera(EYE, TARGET, fit_yfov(EYE, TARGET, box.positions, 0.85))
    return s


def scene_cuboctahedron():
    """20 flat triangles of medium (W09 'cuboctahedron'); values as in shared/peer-reference."""
    IOR, SIGMA_S, SIGMA_A, G = 1.5, (0.6, 0.8, 1.0), (0.05, 0.04, 0.02), 0.3
    LIGHT, INTENSITY = (1.3, 1.0, 2.4), 20.0
    EYE, TARGET, YFOV = (0.0, -4.2, 1.3), (0.0, 0.0, 0.0), math.radians(32.0)

    a = math.sqrt(0.5)  # edge length 1
    pos = []
    for axis in range(3):              # (±a, ±a, 0) and its cyclic permutations
        for s1 in (-a, a):
            for s2 in (-a, a):
                p = [0.0, 0.0, 0.0]
                p[axis], p[(axis + 1) % 3] = s1, s2
                pos.append(tuple(p))
    index = {p: i for i, p in enumerate(pos)}
    tris = []
    for sx in (-a, a):                 # one triangle per octant
        for sy in (-a, a):
            for sz in (-a, a):
                tris.append((index[(sx, sy, 0.0)], index[(sx, 0.0, sz)], index[(0.0, sy, sz)]))
    for axis in range(3):              # one square per axis direction, split in two
        for s0 in (-a, a):
            ring = []
            for e1, e2 in ((a, 0.0), (0.0, a), (-a, 0.0), (0.0, -a)):
                p = [0.0, 0.0, 0.0]
                p[axis], p[(axis + 1) % 3], p[(axis + 2) % 3] = s0, e1, e2
                ring.append(index[tuple(p)])
            tris += [(ring[0], ring[1], ring[2]), (ring[0], ring[2], ring[3])]
    mesh = Mesh(pos, orient_convex_faces(pos, tris))
    s = Scene(centre=(0.0, 0.0, 0.0))
    s.add_mesh("cuboctahedron", [(mesh, s.medium("glass", IOR, SIGMA_S, SIGMA_A, G))])
    s.set_light(LIGHT, INTENSITY)
    s.set_camera(EYE, TARGET, YFOV)
    return s


def insect_meshes():
    """Opaque insect-like inclusion: (body of ellipsoids with tube legs and antennae, two flat wings)."""
    m = Mesh()
    m.extend(ellipsoid((-0.012, 0.0, 0.0), ((0.013, 0, 0), (0, 0.0065, 0), (0, 0, 0.0055)), 48, 32))
    m.extend(ellipsoid((0.006, 0.0, 0.0005), ((0.0065, 0, 0), (0, 0.0048, 0), (0, 0, 0.0045)), 40, 28))
    m.extend(ellipsoid((0.0155, 0.0, 0.001), ((0.0035, 0, 0), (0, 0.0038, 0), (0, 0, 0.0033)), 32, 24))
    for side in (-1.0, 1.0):
        m.extend(ellipsoid((0.0175, side * 0.0028, 0.0018), ((0.0015, 0, 0), (0, 0.0015, 0), (0, 0, 0.0015)),
                           16, 12))
    legs = Mesh()
    for side in (-1.0, 1.0):
        for x, dx in ((0.002, -0.010), (0.006, -0.001), (0.010, 0.009)):
            path = bezier((x, side * 0.003, -0.003), (x + 0.3 * dx, side * 0.011, 0.004),
                          (x + 0.8 * dx, side * 0.016, 0.0), (x + dx, side * 0.018, -0.010), 16)
            radii = [0.0008 - 0.0004 * i / 16.0 for i in range(17)]
            legs.extend(tube(path, radii, 10, caps=True))
        path = bezier((0.0175, side * 0.0012, 0.003), (0.022, side * 0.002, 0.008),
                      (0.026, side * 0.006, 0.010), (0.029, side * 0.009, 0.009), 16)
        legs.extend(tube(path, [0.0003] * 17, 8, caps=True))
    m.extend(legs)
    wings = Mesh()
    for side in (-1.0, 1.0):
        yaw, pitch = math.radians(22.0), math.radians(8.0)
        long_axis = (-math.cos(yaw) * math.cos(pitch), side * math.sin(yaw) * math.cos(pitch), math.sin(pitch))
        cross_axis = unit(cross((0.0, 0.0, 1.0), long_axis))
        wings.extend(ellipsoid((-0.006, side * 0.005, 0.0065),
                               (mul(long_axis, 0.012), mul(cross_axis, 0.0042), (0.0, 0.0, 0.0004)), 24, 12))
    return m, wings


def scene_amber():
    """36-triangle faceted amber nugget (20 vertices) with an opaque insect inside (W09 'amber')."""
    IOR, SIGMA_S, SIGMA_A, G = 1.54, (20.0, 12.0, 5.0), (1.0, 5.0, 15.0), 0.3
    SEED = 36
    LIGHT, INTENSITY = (-0.1, 0.05, 0.2), 0.236  # I/d^2 = 4.5 W/m^2 at the object centre
    EYE, TARGET = (0.06, -0.2, 0.11), (0.0, 0.0, 0.0)
    INSECT_ALBEDO, WING_ALBEDO = (0.45, 0.32, 0.3), (0.7, 0.68, 0.6)

    rng = random.Random(SEED)
    rings = [(0.017, 0.040, 0.030, 0.5), (0.0, 0.050, 0.037, 0.0), (-0.016, 0.040, 0.030, 0.5)]
    pos = [(rng.uniform(-0.004, 0.004), rng.uniform(-0.003, 0.003), 0.032)]
    for z, rx, ry, offset in rings:
        for k in range(6):
            phi = 2.0 * math.pi * (k + offset + rng.uniform(-0.08, 0.08)) / 6.0
            f = rng.uniform(0.92, 1.08)
            pos.append((f * rx * math.cos(phi), f * ry * math.sin(phi), z + rng.uniform(-0.003, 0.003)))
    pos.append((rng.uniform(-0.004, 0.004), rng.uniform(-0.003, 0.003), -0.03))
    # counter-clockwise seen from outside; ring k-th vertex angles: ring1 (k+.5), ring2 k, ring3 (k+.5)
    top, bottom = 0, 19
    r1, r2, r3 = ([1 + 6 * r + k for k in range(6)] for r in range(3))
    tris = []
    for k in range(6):
        j = (k + 1) % 6
        tris.append((r1[k], r1[j], top))
        tris += [(r1[k], r2[k], r2[j]), (r1[k], r2[j], r1[j])]
        tris += [(r3[k], r2[j], r2[k]), (r3[k], r3[j], r2[j])]
        tris.append((bottom, r3[j], r3[k]))
    amber = Mesh(pos, tris)
    assert len(amber.triangles) == 36 and len(amber.positions) == 20 and amber.signed_volume() > 0.0
    s = Scene(centre=(0.0, 0.0, 0.0))
    s.add_mesh("amber", [(amber, s.medium("amber", IOR, SIGMA_S, SIGMA_A, G))])
    body, wings = insect_meshes()
    s.add_mesh("insect", [(body, s.opaque("insect", INSECT_ALBEDO)), (wings, s.opaque("wings", WING_ALBEDO))])
    s.set_light(LIGHT, INTENSITY)
    s.set_camera(EYE, TARGET, fit_yfov(EYE, TARGET, amber.positions, 0.85))
    return s


def scene_glass_tile():
    """One glass tile with a smooth wavy top (shading normals) 1 mm above an opaque floor (W09 'glass tile')."""
    IOR, SIGMA_S, SIGMA_A, G = 1.5, (60.0, 60.0, 60.0), (0.5, 0.4, 0.3), 0.2
    SIZE, THICKNESS, DOME, N = 0.12, 0.025, 0.003, 19       # 2*19*19 = 722 top triangles
    # (wavelength, amplitude) in m: curvature ~ 100/m, so the top focuses light ~3 cm deep (near the bottom)
    WAVES = [(0.045, 0.0015), (0.035, 0.0012), (0.028, 0.0008)]
    GAP, SEED = 0.001, 798
    LIGHT, INTENSITY = (0.165, 0.105, 0.225), 0.375  # I/d^2 = 4.5 W/m^2 at the object centre
    EYE, TARGET = (0.015, -0.225, 0.18), (0.0, 0.0, 0.0)
    FLOOR_ALBEDO = (0.6, 0.6, 0.6)

    wave = wave_field(random.Random(SEED), WAVES)
    half = 0.5 * SIZE

    def height(x, y):
        window = math.sin(math.pi * (x + half) / SIZE) * math.sin(math.pi * (y + half) / SIZE)
        return THICKNESS + window * (DOME + wave(x, y))
    tile = heightfield_slab(-half, half, -half, half, 0.0, THICKNESS, N, N, height)
    floor = grid_quad((-0.45, -0.3, -GAP), (0.9, 0.0, 0.0), (0.0, 0.75, 0.0), 6, 5)   # 60 triangles
    s = Scene(centre=(0.0, 0.0, 0.5 * THICKNESS))
    s.add_mesh("tile", [(tile, s.medium("glass", IOR, SIGMA_S, SIGMA_A, G))])
    s.add_mesh("floor", [(floor, s.opaque("floor", FLOOR_ALBEDO))])
    s.set_light(LIGHT, INTENSITY)
    s.set_camera(EYE, TARGET, fit_yfov(EYE, TARGET, tile.positions, 0.75))
    return s


def scene_glass_mosaic():
    """8 x 8 small glass tiles (domed wavy tops, 4 tints) over an opaque grout floor (W09 'glass mosaic')."""
    IOR, SIGMA_S, G = 1.5, (80.0, 80.0, 80.0), 0.2
    TINTS = [("clear", (0.5, 0.5, 0.5)), ("blue", (40.0, 15.0, 3.0)),
             ("green", (30.0, 4.0, 25.0)), ("amber", (3.0, 12.0, 35.0))]   # σ_a per tint (1/m)
    N_TILES, TILE, GAP, THICKNESS = 8, 0.05, 0.006, 0.008
    NX, NY = 12, 11                                       # 2*12*11 + 13 + 13 + 12 + 12 + 2 = 316 per tile
    FLOOR_GAP, SEED = 0.001, 20813
    LIGHT, INTENSITY = (-0.35, 0.25, 0.55), 2.17  # I/d^2 = 4.5 W/m^2 at the object centre
    EYE, TARGET = (0.08, -0.5, 0.85), (0.0, 0.0, 0.0)
    GROUT_ALBEDO = (0.55, 0.55, 0.5)

    rng = random.Random(SEED)
    pitch = TILE + GAP
    start = -0.5 * (N_TILES * pitch - GAP)
    tinted = [Mesh(normals=[]) for _ in TINTS]
    for ty in range(N_TILES):
        for tx in range(N_TILES):
            x0, y0 = start + tx * pitch, start + ty * pitch
            dome = rng.uniform(0.002, 0.0035)
            wave = wave_field(rng, [(rng.uniform(0.016, 0.026), rng.uniform(0.0005, 0.0008)) for _ in range(2)])

            def height(x, y, x0=x0, y0=y0, dome=dome, wave=wave):
                window = math.sin(math.pi * (x - x0) / TILE) * math.sin(math.pi * (y - y0) / TILE)
                return THICKNESS + window * (dome + wave(x, y))
            tile = heightfield_slab(x0, x0 + TILE, y0, y0 + TILE, 0.0, THICKNESS, NX, NY, height)
            tinted[int(rng.random() * len(TINTS))].extend(tile)
    s = Scene(centre=(0.0, 0.0, 0.5 * THICKNESS))
    prims = [(mesh, s.medium("glass_" + name, IOR, SIGMA_S, sigma_a, G))
             for (name, sigma_a), mesh in zip(TINTS, tinted) if mesh.triangles]
    s.add_mesh("tiles", prims)
    floor = grid_quad((-0.5, -0.45, -FLOOR_GAP), (1.0, 0.0, 0.0), (0.0, 1.16, 0.0), 25, 29)  # 1450 triangles
    s.add_mesh("grout", [(floor, s.opaque("grout", GROUT_ALBEDO))])
    s.set_light(LIGHT, INTENSITY)
    s.set_camera(EYE, TARGET, fit_yfov(EYE, TARGET, [p for m, _ in prims for p in m.positions], 0.85))
    return s


def scene_pool():
    """Closed water volume with a wavy top over an immersed opaque basin, caustics on the floor (W09 'pool')."""
    IOR, SIGMA_S, SIGMA_A, G = 1.33, (0.1, 0.1, 0.12), (0.25, 0.06, 0.03), 0.3
    WIDTH, LENGTH, DEPTH = 3.0, 4.0, 1.2             # x, y, z extents (m)
    NX, NY = 28, 47                                 # 2*28*47 = 2632 wavy top triangles (as in W09)
    BAND = 0.3                                      # the waves fade out over this distance from the walls
    WAVES = [(0.9, 0.012), (0.7, 0.010), (0.55, 0.008), (0.45, 0.006)]   # (wavelength, amplitude) in m
    SEED = 2632
    MARGIN = 0.01                                   # basin surfaces sit this far inside the water
    BASIN_NX, BASIN_NY, BASIN_NZ = 22, 41, 10       # 2*(22*41 + 2*10*22 + 2*10*41) = 4324 triangles
    LIGHT, INTENSITY = (1.0, 1.5, 4.0), 110.0  # I/d^2 = 4.5 W/m^2 at the object centre
    EYE, TARGET, YFOV = (0.0, -2.2, 2.6), (0.0, 0.6, -1.2), math.radians(36.0)  # sees only the water top
    BASIN_ALBEDO = (0.55, 0.7, 0.75)

    wave = wave_field(random.Random(SEED), WAVES)
    x0, x1, y0, y1 = -0.5 * WIDTH, 0.5 * WIDTH, -0.5 * LENGTH, 0.5 * LENGTH

    def height(x, y):
        window = smoothstep(min(x - x0, x1 - x) / BAND) * smoothstep(min(y - y0, y1 - y) / BAND)
        return window * wave(x, y)
    water = heightfield_slab(x0, x1, y0, y1, -DEPTH, 0.0, NX, NY, height)
    # the basin walls stop MARGIN below the lowest water-surface vertex of the outermost cell ring
    near_wall = [p[2] for p in water.positions[:(NX + 1) * (NY + 1)]
                 if min(p[0] - x0, x1 - p[0]) < 1.5 * WIDTH / NX or min(p[1] - y0, y1 - p[1]) < 1.5 * LENGTH / NY]
    wall_top = min(0.0, min(near_wall)) - MARGIN
    bx0, bx1, by0, by1, bz = x0 + MARGIN, x1 - MARGIN, y0 + MARGIN, y1 - MARGIN, -DEPTH + MARGIN
    lx, ly, h = bx1 - bx0, by1 - by0, wall_top - bz
    basin = grid_quad((bx0, by0, bz), (lx, 0.0, 0.0), (0.0, ly, 0.0), BASIN_NX, BASIN_NY)        # faces +z
    basin.extend(grid_quad((bx0, by0, bz), (0.0, 0.0, h), (lx, 0.0, 0.0), BASIN_NZ, BASIN_NX))   # faces +y
    basin.extend(grid_quad((bx0, by1, bz), (lx, 0.0, 0.0), (0.0, 0.0, h), BASIN_NX, BASIN_NZ))   # faces -y
    basin.extend(grid_quad((bx0, by0, bz), (0.0, ly, 0.0), (0.0, 0.0, h), BASIN_NY, BASIN_NZ))   # faces +x
    basin.extend(grid_quad((bx1, by0, bz), (0.0, 0.0, h), (0.0, ly, 0.0), BASIN_NZ, BASIN_NY))   # faces -x
    s = Scene(centre=(0.0, 0.0, -0.5 * DEPTH))
    s.add_mesh("water", [(water, s.medium("water", IOR, SIGMA_S, SIGMA_A, G))])
    s.add_mesh("basin", [(basin, s.opaque("basin", BASIN_ALBEDO))])
    s.set_light(LIGHT, INTENSITY)
    s.set_camera(EYE, TARGET, YFOV)
    return s


def scene_pool_sun():
    """The pool under a low sun: a directional light 25 degrees above the horizon behind the pool's right corner,
    with the irradiance the point light gives at the centre (4.5 W/m^2): the waves focus the collimated beam into
    caustics on the basin floor, with no 1/d^2 falloff across the water."""
    s = scene_pool()
    s.set_sun(25.0, 35.0, 4.5)
    return s


def scene_bumpy_sphere():
    """W09 'bumpy sphere': 9680-triangle geodesic sphere with smooth radial bumps, radius 9.33 to 10.62."""
    IOR, SIGMA_S, SIGMA_A, G = 1.5, (0.21, 0.21, 0.21), (0.01, 0.1, 0.25), 0.0
    R_MIN, R_MAX, N, SEED = 9.33, 10.62, 22, 9680   # 20 * 22 * 22 = 9680 triangles
    N_BUMPS, K_MIN, K_MAX = 10, 5.0, 10.0            # spherical sinusoids sin(k d.u + phase)
    LIGHT, INTENSITY = (157.0, -2.585, 90.35), 2.0e6
    YFOV, FILL = 0.3707, 0.8                        # 21.24 degrees; the sphere spans 80% of the frame
    VIEW = unit((0.0, -1.0, 0.2))                   # direction from the origin to the camera

    rng = random.Random(SEED)
    bumps = []
    for _ in range(N_BUMPS):
        z, phi = rng.uniform(-1.0, 1.0), rng.uniform(0.0, 2.0 * math.pi)
        rho = math.sqrt(1.0 - z * z)
        bumps.append(((rho * math.cos(phi), rho * math.sin(phi), z), rng.uniform(K_MIN, K_MAX),
                      rng.uniform(0.0, 2.0 * math.pi), rng.uniform(0.5, 1.0)))
    dirs, tris = icosphere_grid(N)
    f = [sum(a * math.sin(k * dot(d, u) + phase) for u, k, phase, a in bumps) for d in dirs]
    lo, hi = min(f), max(f)
    pos = [mul(d, R_MIN + (R_MAX - R_MIN) * (v - lo) / (hi - lo)) for d, v in zip(dirs, f)]
    sphere = Mesh(pos, tris).with_smooth_normals()
    s = Scene(centre=(0.0, 0.0, 0.0))
    s.add_mesh("bumpy_sphere", [(sphere, s.medium("glass", IOR, SIGMA_S, SIGMA_A, G))])
    s.set_light(LIGHT, INTENSITY)
    distance = round(R_MAX / math.sin(0.5 * FILL * YFOV), 1)
    s.set_camera(mul(VIEW, distance), (0.0, 0.0, 0.0), YFOV)
    return s


def scene_index_matched_box():
    """Unit box with η = 1 and a scattering medium: plain single scattering, checked by 1-D quadrature."""
    IOR, SIGMA_S, SIGMA_A, G = 1.0, (1.0, 1.0, 1.0), (0.1, 0.1, 0.1), 0.3
    LIGHT, INTENSITY = (1.6, -0.9, 2.0), 33.2  # I/d^2 = 4.5 W/m^2 at the object centre
    EYE, TARGET = (0.6, -3.6, 1.6), (0.0, 0.0, 0.0)

    box = box_mesh((-0.5, -0.5, -0.5), (0.5, 0.5, 0.5))
    s = Scene(centre=(0.0, 0.0, 0.0))
    s.add_mesh("box", [(box, s.medium("index_matched", IOR, SIGMA_S, SIGMA_A, G))])
    s.set_light(LIGHT, INTENSITY)
    s.set_camera(EYE, TARGET, fit_yfov(EYE, TARGET, box.positions, 0.85))
    return s


def scene_flat_slab():
    """40 x 40 x 1 slab seen from above: the camera only sees its flat top face (closed-form check)."""
    IOR, SIGMA_S, SIGMA_A, G = 1.5, (0.5, 0.5, 0.5), (0.05, 0.05, 0.05), 0.2
    LIGHT, INTENSITY = (-2.0, 1.0, 5.0), 135.0  # I/d^2 = 4.5 W/m^2 at the object centre
    EYE, TARGET, YFOV = (0.0, -8.0, 6.0), (0.0, 0.0, 0.0), math.radians(30.0)

    slab = box_mesh((-20.0, -20.0, -1.0), (20.0, 20.0, 0.0))
    s = Scene(centre=(0.0, 0.0, 0.0))
    s.add_mesh("slab", [(slab, s.medium("glass", IOR, SIGMA_S, SIGMA_A, G))])
    s.set_light(LIGHT, INTENSITY)
    s.set_camera(EYE, TARGET, YFOV)
    return s


def scene_sphere(rounds):
    """Smooth unit icosphere (20*4^rounds triangles, analytic normals), η 1.5, scattering medium."""
    IOR, SIGMA_S, SIGMA_A, G = 1.5, (1.0, 1.0, 1.0), (0.05, 0.05, 0.05), 0.2
    LIGHT, INTENSITY = (2.4, -1.6, 3.0), 77.9  # I/d^2 = 4.5 W/m^2 at the object centre
    EYE, TARGET = (0.0, -5.0, 1.8), (0.0, 0.0, 0.0)

    pos, tris = icosphere_midpoint(rounds)
    sphere = Mesh(pos, tris, list(pos))
    s = Scene(centre=(0.0, 0.0, 0.0))
    s.add_mesh("sphere", [(sphere, s.medium("glass", IOR, SIGMA_S, SIGMA_A, G))])
    s.set_light(LIGHT, INTENSITY)
    s.set_camera(EYE, TARGET, fit_yfov(EYE, TARGET, icosphere_midpoint(3)[0], 0.8))
    return s


# (file name, builder, also write a <name>_sphere_light.glb variant)
SCENES = [
    ("teapot", scene_teapot, True),
    ("cuboctahedron", scene_cuboctahedron, True),
    ("amber", scene_amber, False),
    ("glass_tile", scene_glass_tile, True),
    ("glass_mosaic", scene_glass_mosaic, False),
    ("pool", scene_pool, True),
    ("pool_sun", scene_pool_sun, False),
    ("bumpy_sphere", scene_bumpy_sphere, True),
    ("index_matched_box", scene_index_matched_box, True),
    ("flat_slab", scene_flat_slab, True),
    ("sphere_80", lambda: scene_sphere(1), False),       # subdivision levels 2, 4, 6 counting the
    ("sphere_1280", lambda: scene_sphere(3), True),      # icosahedron as level 1 (1, 3, 5 rounds of
    ("sphere_20480", lambda: scene_sphere(5), False),    # midpoint subdivision)
]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)),
                        help="output folder (default: the folder of this script)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name, build, sphere_variant in SCENES:
        scene = build()
        outputs = [(name, None)]
        if sphere_variant:
            outputs.append((name + "_sphere_light", scene.sphere_light_radius()))
        for file_name, radius in outputs:
            data = scene.to_glb(radius)
            with open(os.path.join(args.out, file_name + ".glb"), "wb") as f:
                f.write(data)
            print(f"{file_name + '.glb':32s} {len(data):8d} bytes")


if __name__ == "__main__":
    main()
