#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Renders a mesh (OFF) to a PNG for the documentation: orthographic view, z-buffer, Lambert shading.

    python3 doc/render_mesh.py MESH.off OUT.png [--size=W,H] [--view=AZIMUTH,ELEVATION] [--colour=R,G,B] [--edges]

Python's standard library only (zlib for the PNG), so that the picture of the README can be made
again on any machine with the repository: `doc/make_picture.sh` runs it on the command line's output.
Polygons are fanned from their first vertex (`--edges` draws the polygons' edges, not the fans'); the image is rendered at twice its size and averaged
down (anti-aliasing). It is a picture, not a check: validity is what `cgal_tubes mesh` reports.
"""
import math
import struct
import sys
import zlib


def read_off(path):
    with open(path) as f:
        lines = [l.split('#', 1)[0].split() for l in f]
    lines = [l for l in lines if l]
    if not lines or not lines[0][0].endswith('OFF'):
        sys.exit('%s: not an OFF file (no OFF header)' % path)
    head = lines[0][1:] if len(lines[0]) > 1 else lines[1]
    first = 1 if len(lines[0]) > 1 else 2
    nv, nf = int(head[0]), int(head[1])
    if len(lines) < first + nv + nf:
        sys.exit('%s: %d vertices and %d faces announced, fewer lines' % (path, nv, nf))
    points = [tuple(float(w) for w in lines[first + i][:3]) for i in range(nv)]
    triangles = []
    for k in range(nf):
        words = lines[first + nv + k]
        n = int(words[0])
        ids = [int(w) for w in words[1:1 + n]]  # a colour may follow the indices
        if len(ids) != n or any(v < 0 or v >= nv for v in ids):
            sys.exit('%s: face %d: bad vertex index' % (path, k))
        # Each fan triangle with the polygon edges among its own (opposite its 1st, 2nd, 3rd corner).
        triangles.extend((ids[0], ids[j], ids[j + 1], (True, j == n - 2, j == 1)) for j in range(1, n - 1))
    return points, triangles


def view_transform(points, azimuth, elevation):
    a, e = math.radians(azimuth), math.radians(elevation)
    ca, sa, ce, se = math.cos(a), math.sin(a), math.cos(e), math.sin(e)
    out = []
    for x, y, z in points:
        # Turn about z by the azimuth, then tilt about the screen's x axis by the elevation.
        x1, y1 = ca * x - sa * y, sa * x + ca * y
        out.append((x1, ce * z - se * y1, se * z + ce * y1))  # (screen x, screen y, depth towards the viewer)
    return out


def render(points, triangles, width, height, colour, azimuth, elevation, edges):
    ss = 2
    w, h = width * ss, height * ss
    p = view_transform(points, azimuth, elevation)
    xs, ys = [q[0] for q in p], [q[1] for q in p]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    scale = 0.92 * min(w / max(x1 - x0, 1e-12), h / max(y1 - y0, 1e-12))
    ox, oy = (w - scale * (x1 - x0)) / 2, (h - scale * (y1 - y0)) / 2
    sp = [((q[0] - x0) * scale + ox, h - ((q[1] - y0) * scale + oy), q[2] * scale) for q in p]
    light = (-0.4, 0.5, 0.77)
    ln = math.sqrt(sum(c * c for c in light))
    light = tuple(c / ln for c in light)
    zbuf = [-math.inf] * (w * h)
    shade = [None] * (w * h)
    for ia, ib, ic, polygon_edges in triangles:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = sp[ia], sp[ib], sp[ic]
        # Normal in view space: screen y points down, so its y component changes sign; either side
        # of a face is lit alike (abs below), so the orientation does not matter.
        ux, uy, uz = bx - ax, by - ay, bz - az
        vx, vy, vz = cx - ax, cy - ay, cz - az
        nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
        nn = math.sqrt(nx * nx + ny * ny + nz * nz)
        if nn == 0:
            continue
        nx, ny, nz = nx / nn, -ny / nn, nz / nn
        lam = abs(nx * light[0] + ny * light[1] + nz * light[2])
        s = 0.25 + 0.75 * lam
        area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
        if area == 0:
            continue
        xmin, xmax = max(int(min(ax, bx, cx)), 0), min(int(max(ax, bx, cx)) + 1, w - 1)
        ymin, ymax = max(int(min(ay, by, cy)), 0), min(int(max(ay, by, cy)) + 1, h - 1)
        inv = 1.0 / area
        # A pixel is on a drawn edge when its distance to it (barycentric x height) is below a pixel.
        widths = [abs(area) / max(math.hypot(qx - px_, qy - py_), 1e-12) if on and edges else math.inf
                  for on, (qx, qy), (px_, py_) in zip(polygon_edges, ((bx, by), (cx, cy), (ax, ay)),
                                                      ((cx, cy), (ax, ay), (bx, by)))]
        for y in range(ymin, ymax + 1):
            py = y + 0.5
            row = y * w
            for x in range(xmin, xmax + 1):
                px = x + 0.5
                l0 = ((bx - px) * (cy - py) - (by - py) * (cx - px)) * inv
                l1 = ((cx - px) * (ay - py) - (cy - py) * (ax - px)) * inv
                l2 = 1.0 - l0 - l1
                if l0 < 0 or l1 < 0 or l2 < 0:
                    continue
                z = l0 * az + l1 * bz + l2 * cz
                if z > zbuf[row + x]:
                    zbuf[row + x] = z
                    on_edge = l0 * widths[0] < 1.0 or l1 * widths[1] < 1.0 or l2 * widths[2] < 1.0
                    shade[row + x] = s * 0.45 if on_edge else s
    rows = []
    for y in range(height):
        row = bytearray([0])  # PNG filter type 0
        for x in range(width):
            acc = [0.0, 0.0, 0.0]
            for dy in range(ss):
                for dx in range(ss):
                    s = shade[(y * ss + dy) * w + x * ss + dx]
                    for k in range(3):
                        acc[k] += 255.0 if s is None else colour[k] * s
            row.extend(int(min(255, a / (ss * ss))) for a in acc)
        rows.append(bytes(row))
    return b''.join(rows)


def write_png(path, width, height, raw):
    def chunk(kind, data):
        return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data) & 0xffffffff)
    png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', width, height, 8, 2, 0, 0, 0))
    png += chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b'')
    tmp = path + '.tmp'
    with open(tmp, 'wb') as f:
        f.write(png)
    import os
    os.replace(tmp, path)


def main(argv):
    args = [a for a in argv[1:] if not a.startswith('--')]
    opts = dict(a[2:].split('=', 1) for a in argv[1:] if a.startswith('--') and '=' in a)
    if len(args) != 2:
        sys.exit(__doc__)
    width, height = (int(v) for v in opts.get('size', '800,450').split(','))
    azimuth, elevation = (float(v) for v in opts.get('view', '30,25').split(','))
    colour = tuple(float(v) for v in opts.get('colour', '205,92,92').split(','))
    edges = '--edges' in argv
    points, triangles = read_off(args[0])
    write_png(args[1], width, height, render(points, triangles, width, height, colour, azimuth, elevation, edges))


if __name__ == '__main__':
    main(sys.argv)
