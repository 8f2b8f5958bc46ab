#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# Where the handles of a union are (issue 13): reads a labelled ASCII PLY written by
# `cgal_tubes mesh IN -o OUT.ply --ascii` (face properties link, node, kind), splits the surface
# into pieces of faces with one label (a link's side wall, a junction, a cap), and prints the genus
# of each piece that has one, (2 - chi - boundary loops) / 2, with its bounding box and, given the
# input SWC, the input samples in that box. A link's wall is a cylinder (genus 0); a piece with a
# genus has handles of its own: the tube folded onto itself there. Boundary loops are counted as
# connected sets of boundary edges, so a piece whose boundary touches itself shows a half genus.
# usage: scripts/union_pieces.py OUT.ply [IN.swc]
import collections
import sys


def read_ply(fn):
    with open(fn) as f:
        nv = nf = 0
        while True:
            words = f.readline().split()
            if words[:2] == ['element', 'vertex']:
                nv = int(words[2])
            if words[:2] == ['element', 'face']:
                nf = int(words[2])
            if words[:1] == ['end_header']:
                break
        points = [tuple(map(float, f.readline().split()[:3])) for _ in range(nv)]
        faces, labels = [], []
        for _ in range(nf):
            a = f.readline().split()
            faces.append((int(a[1]), int(a[2]), int(a[3])))
            link, node, kind = int(a[4]), int(a[5]), int(a[6])
            labels.append(('link', link) if kind == 0 else ('node', node) if kind == 1 else ('cap', link, node))
    return points, faces, labels


def components(n, pairs):
    parent = list(range(n))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x
    for a, b in pairs:
        parent[find(a)] = find(b)
    return [find(i) for i in range(n)]


def loops(edges):
    ids = {}
    for a, b in edges:
        ids.setdefault(a, len(ids))
        ids.setdefault(b, len(ids))
    return len(set(components(len(ids), [(ids[a], ids[b]) for a, b in edges])))


points, faces, labels = read_ply(sys.argv[1])
edge_faces = collections.defaultdict(list)
for fi, t in enumerate(faces):
    for i in range(3):
        a, b = t[i], t[(i + 1) % 3]
        edge_faces[(min(a, b), max(a, b))].append(fi)
piece = components(len(faces), [fs for fs in edge_faces.values() if len(fs) == 2 and labels[fs[0]] == labels[fs[1]]])
verts, n_edges, n_faces, border = (collections.defaultdict(set), collections.Counter(), collections.Counter(),
                                   collections.defaultdict(list))
for fi, t in enumerate(faces):
    verts[piece[fi]].update(t)
    n_faces[piece[fi]] += 1
for e, fs in edge_faces.items():
    ps = {piece[f] for f in fs}
    for p in ps:
        n_edges[p] += 1
        if len(ps) > 1:
            border[p].append(e)
chi = len(points) - len(edge_faces) + len(faces)
print('mesh genus', (2 - chi) / 2, 'pieces', len(n_faces))
samples = []
if len(sys.argv) > 2:
    for line in open(sys.argv[2]):
        w = line.split()
        if w and not w[0].startswith('#'):
            samples.append((int(w[0]), float(w[2]), float(w[3]), float(w[4])))
total = 0
label_of = {piece[fi]: labels[fi] for fi in range(len(faces))}
for p in sorted(n_faces, key=lambda p: label_of[p]):
    g = (2 - (len(verts[p]) - n_edges[p] + n_faces[p]) - loops(border[p])) / 2
    if g == 0:
        continue
    total += g
    box = [[min(points[v][k] for v in verts[p]) for k in range(3)], [max(points[v][k] for v in verts[p]) for k in range(3)]]
    inside = [s[0] for s in samples if all(box[0][k] <= s[1 + k] <= box[1][k] for k in range(3))]
    print(label_of[p], 'genus', g, 'faces', n_faces[p], 'box', [round(x, 1) for x in box[0]], [round(x, 1) for x in box[1]],
          'input samples in the box:', (min(inside), max(inside), len(inside)) if inside else None)
print('sum of the pieces\' genera', total)
