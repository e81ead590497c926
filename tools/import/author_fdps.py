#!/usr/bin/env python3
"""Authors scenes/heads/<name>/fdp.json: MPEG-4 feature points as vertex indices.

How each point is found (run on a bare import: quadface import KIND -o DIR --no-fdp):
  ict        lips, brows, eye corners and lid margins, jaw, chin, nose base and bridge come from
             ICT-FaceKit's 68 Multi-PIE landmarks (its README.md, "Facial Landmarks"); the rest by
             geometry as for MakeHuman.
  makehuman  the ICT head's points are carried over by proportions (x scaled by the pupil
             distance; y piecewise linear through the levels chin, mouth line, nose base, pupils;
             snapped to the front-most skin vertex), except the points found directly by geometry.
  both       pupils 3.5/3.6: the front-most eyeball vertex (the iris centre; the eyes look
             along +z in the neutral pose). Lid margins: skin vertices next to the eyeball.
             Ears 10.x, nape 7.1, teeth 9.8-9.11 by extreme points (see the functions below).
Check the result with: quadface info DIR --overlay out.png (front and profile, labelled).
Usage: author_fdps.py ict ICT_DIR OUT.json
       author_fdps.py makehuman MH_DIR ICT_DIR ICT_FDP.json OUT.json
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from glb_mesh import read_head_glb  # noqa: E402

# ICT-FaceKit README.md, "Multi-PIE 68 point facial landmarks indices" (0-indexed vertex ids).
ICT_LANDMARKS = [1225, 1888, 1052, 367, 1719, 1722, 2199, 1447, 966, 3661, 4390, 3927, 3924, 2608,
                 3272, 4088, 3443, 268, 493, 1914, 2044, 1401, 3615, 4240, 4114, 2734, 2509, 978,
                 4527, 4942, 4857, 1140, 2075, 1147, 4269, 3360, 1507, 1542, 1537, 1528, 1518,
                 1511, 3742, 3751, 3756, 3721, 3725, 3732, 5708, 5695, 2081, 0, 4275, 6200, 6213,
                 6346, 6461, 5518, 5957, 5841, 5702, 5711, 5533, 6216, 6207, 6470, 5517, 5966]
# Multi-PIE landmark -> FDP. Landmark 0 is on the subject's right (x < 0); MPEG-4 odd = left.
ICT_FROM_LANDMARK = {
    "2.1": 8, "2.11": 9, "2.12": 7, "2.13": 12, "2.14": 4,
    "4.1": 22, "4.2": 21, "4.3": 24, "4.4": 19, "4.5": 26, "4.6": 17,
    "3.7": 45, "3.11": 42, "3.8": 39, "3.12": 36,
    "9.3": 30, "9.15": 33, "9.5": 35, "9.4": 31, "9.12": 29,
    "8.1": 51, "8.2": 57, "8.3": 54, "8.4": 48, "8.5": 53, "8.6": 49, "8.7": 56, "8.8": 58,
    "8.9": 50, "8.10": 52,
    "2.2": 62, "2.3": 66, "2.4": 64, "2.5": 60, "2.6": 63, "2.7": 61, "2.8": 65, "2.9": 67,
}


class Head:
    def __init__(self, directory):
        self.pos, self.tris, self.parts = read_head_glb(os.path.join(directory, "head.glb"))
        self.skin = [i for i, p in enumerate(self.parts) if p == "skin"]
        self.neighbours = [set() for _ in self.pos]
        for a, b, c in self.tris:
            for u, v in ((a, b), (b, c), (c, a)):
                self.neighbours[u].add(v)
                self.neighbours[v].add(u)

    def geodesic(self, seed):
        import heapq
        dist = {seed: 0.0}
        queue = [(0.0, seed)]
        while queue:
            d, v = heapq.heappop(queue)
            if d > dist[v]:
                continue
            for u in self.neighbours[v]:
                if self.parts[u] != "skin":
                    continue
                nd = d + math.dist(self.pos[u], self.pos[v])
                if nd < dist.get(u, 1e30):
                    dist[u] = nd
                    heapq.heappush(queue, (nd, u))
        return [dist.get(v, 1e30) for v in range(len(self.pos))]

    def part(self, name):
        return [i for i, p in enumerate(self.parts) if p == name]

    def front(self, x, y, radius=0.35, among=None):
        """The front-most (max z) skin vertex within `radius` of (x, y) in the xy-plane."""
        cand = [v for v in (among or self.skin)
                if (self.pos[v][0] - x) ** 2 + (self.pos[v][1] - y) ** 2 < radius ** 2]
        if not cand:
            return self.front(x, y, radius * 1.5, among)
        return max(cand, key=lambda v: self.pos[v][2])

    def nearest(self, p, among=None):
        return min(among or self.skin, key=lambda v: sum((a - b) ** 2 for a, b in zip(self.pos[v], p)))


def sphere(head, verts):
    c = [sum(head.pos[v][k] for v in verts) / len(verts) for k in range(3)]
    r = sum(math.dist(head.pos[v], c) for v in verts) / len(verts)
    return c, r


def eye_points(head, fdp, names, eye_part, sign):
    """Pupil, lid margins and outer lid points of one eye."""
    eye = head.part(eye_part)
    pupil = max(eye, key=lambda v: head.pos[v][2])
    fdp[names["pupil"]] = pupil
    centre, r = sphere(head, eye)
    px, py, _ = head.pos[pupil]
    # Lid margin: skin within a thin shell around the eyeball, in front of its centre.
    margin = [v for v in head.skin
              if math.dist(head.pos[v], centre) < r * 1.12 and head.pos[v][2] > centre[2]]
    above = [v for v in margin if head.pos[v][1] > py and abs(head.pos[v][0] - px) < 0.3 * r]
    below = [v for v in margin if head.pos[v][1] < py and abs(head.pos[v][0] - px) < 0.3 * r]
    up = min(above, key=lambda v: head.pos[v][1])
    lo = max(below, key=lambda v: head.pos[v][1])
    fdp[names["upper"]] = up
    fdp[names["lower"]] = lo
    if "inner" in names:
        band = [v for v in margin if abs(head.pos[v][1] - py) < 0.6 * r]
        fdp[names["outer"]] = max(band, key=lambda v: sign * head.pos[v][0])
        fdp[names["inner"]] = min(band, key=lambda v: sign * head.pos[v][0])
    # "Outer" eyelid points: on the lid surface, 0.45 r beyond the margin.
    fdp[names["upper_outer"]] = head.front(px, head.pos[up][1] + 0.45 * r, 0.25)
    fdp[names["lower_outer"]] = head.front(px, head.pos[lo][1] - 0.45 * r, 0.25)


def ear_points(head, fdp, sign, es0):
    """10.x of one ear (sign +1 = the face's left, odd numbers)."""
    o = 1 if sign > 0 else 2
    # The ear is the outermost skin between the nose base and the brows, behind the eyes.
    y_lo = head.pos[fdp["9.15"]][1] - 0.3 * es0
    y_hi = head.pos[fdp["4.3"]][1]
    z_eye = head.pos[fdp["3.7"]][2]
    side = [v for v in head.skin if sign * head.pos[v][0] > 0 and y_lo < head.pos[v][1] < y_hi
            and head.pos[v][2] < z_eye - 0.5 * es0]
    tip = max(side, key=lambda v: sign * head.pos[v][0])
    tx, ty, tz = head.pos[tip]
    # The ear: skin near the outermost point that stands out from the skull (|x| within 2 cm of
    # the tip), grown over the mesh so that the cheek is not included.
    ear, todo = {tip}, [tip]
    while todo:
        v = todo.pop()
        for u in head.neighbours[v]:
            if u not in ear and head.parts[u] == "skin" and sign * head.pos[u][0] > sign * tx - 1.3 \
                    and math.dist(head.pos[u], head.pos[tip]) < 5.0:
                ear.add(u)
                todo.append(u)
    ear = list(ear)
    top = max(ear, key=lambda v: head.pos[v][1])
    bottom = min(ear, key=lambda v: head.pos[v][1])
    fdp["10.%d" % o] = top
    fdp["10.%d" % (o + 4)] = bottom
    fdp["10.%d" % (o + 2)] = min(ear, key=lambda v: head.pos[v][2] - 0.3 * sign * head.pos[v][0])
    ytop, ybot = head.pos[top][1], head.pos[bottom][1]
    h = ytop - ybot
    front = [v for v in ear if head.pos[v][2] > tz]
    low = [v for v in front if head.pos[v][1] < ybot + 0.3 * h] or front
    high = [v for v in front if head.pos[v][1] > ytop - 0.35 * h] or front
    # Contact points: the ear's vertices closest to the midline (where it joins the head).
    fdp["10.%d" % (o + 6)] = min(low, key=lambda v: sign * head.pos[v][0])
    fdp["10.%d" % (o + 8)] = min(high, key=lambda v: sign * head.pos[v][0])


def common_points(head, fdp, es0):
    p = lambda k: head.pos[fdp[k]]  # noqa: E731
    # Cheeks: 5.1/5.2 below the pupil at the nose-base/mouth-corner midpoint height; cheekbones
    # 5.3/5.4 below the outer eye corners.
    for c, pupil, corner, eye_corner in (("5.1", "3.5", "8.3", "3.7"), ("5.2", "3.6", "8.4", "3.12")):
        fdp[c] = head.front(p(pupil)[0] * 1.05, 0.5 * (p("9.15")[1] + p(corner)[1]))
    for c, eye_corner in (("5.3", "3.7"), ("5.4", "3.12")):
        fdp[c] = head.front(p(eye_corner)[0] * 0.95, p(eye_corner)[1] - 0.25 * es0)
    # Hairline 11.1-11.3 (neither head has hair): 0.85 ES0 above the brows' top, on the forehead.
    brow_y = 0.5 * (p("4.3")[1] + p("4.4")[1])
    fdp["11.1"] = head.front(0.0, brow_y + 0.85 * es0, 0.3)
    fdp["11.3"] = head.front(p("4.3")[0] * 1.1, brow_y + 0.72 * es0, 0.3)
    fdp["11.2"] = head.front(p("4.4")[0] * 1.1, brow_y + 0.72 * es0, 0.3)
    # Nape 7.1: the back-most midline skin vertex at the height of the nose base.
    back = [v for v in head.skin if abs(head.pos[v][0]) < 0.4 and abs(head.pos[v][1] - p("9.15")[1]) < 0.6]
    fdp["7.1"] = min(back, key=lambda v: head.pos[v][2])
    ear_points(head, fdp, +1, es0)
    ear_points(head, fdp, -1, es0)


def nose_points(head, fdp, es0):
    p = lambda k: head.pos[fdp[k]]  # noqa: E731
    tip, base = p("9.3"), p("9.15")
    # Alar wings 9.1/9.2: the widest nose point at the height just above the nose base, found as
    # the outermost vertex of the nose that is still in front of the cheek (z drop < 0.35 ES0).
    y = base[1] + 0.3 * (tip[1] - base[1]) + 0.25
    for name, sign in (("9.1", 1), ("9.2", -1)):
        row = [v for v in head.skin if abs(head.pos[v][1] - y) < 0.25 and sign * head.pos[v][0] > 0
               and sign * head.pos[v][0] < 0.33 * es0 and head.pos[v][2] > tip[2] - 0.35 * es0 - 0.6]
        fdp[name] = max(row, key=lambda v: sign * head.pos[v][0])
    # Nose bone: 9.12 on the bridge a third of the way down from the eyes, 9.13/9.14 its sides,
    # 9.6/9.7 the sides at the inner eye corners' height.
    eye_y = 0.5 * (p("3.11")[1] + p("3.8")[1])
    if "9.12" not in fdp:
        fdp["9.12"] = head.front(0.0, eye_y + 0.55 * (tip[1] - eye_y), 0.3)
    y12 = p("9.12")[1]
    fdp["9.13"] = head.front(0.07 * es0, y12, 0.25)
    fdp["9.14"] = head.front(-0.07 * es0, y12, 0.25)
    fdp["9.7"] = head.front(0.09 * es0, eye_y, 0.25)
    fdp["9.6"] = head.front(-0.09 * es0, eye_y, 0.25)


def teeth_points(head, fdp):
    upper, lower = head.part("teeth"), head.part("teeth_lower")
    if upper and lower:
        # Central incisors: the teeth vertices nearest the midline at the front.
        def incisors(vs):
            zmax = max(head.pos[v][2] for v in vs)
            return [v for v in vs if abs(head.pos[v][0]) < 0.45 and head.pos[v][2] > zmax - 0.35]
        up, lo = incisors(upper), incisors(lower)
        fdp["9.8"] = max(up, key=lambda v: head.pos[v][1])
        fdp["9.10"] = min(up, key=lambda v: head.pos[v][1])
        fdp["9.11"] = max(lo, key=lambda v: head.pos[v][1])
        fdp["9.9"] = min(lo, key=lambda v: head.pos[v][1])
        return
    # No teeth (MakeHuman): where they would be, just inside the closed lips on the mouth's inner
    # surface (the nearest skin vertex to points 0.9 cm behind the lip contact).
    st = [0.5 * (a + b) for a, b in zip(head.pos[fdp["2.2"]], head.pos[fdp["2.3"]])]
    inside = [v for v in head.skin if head.pos[v][2] < st[2] - 0.3 and abs(head.pos[v][0]) < 0.5]
    for name, dy in (("9.8", 0.9), ("9.10", 0.1), ("9.11", -0.1), ("9.9", -0.9)):
        fdp[name] = head.nearest((0.0, st[1] + dy, st[2] - 0.9), inside)


def author_ict(ict_dir):
    head = Head(ict_dir)
    fdp = {k: ICT_LANDMARKS[i] for k, i in ICT_FROM_LANDMARK.items()}
    eye_points(head, fdp, {"pupil": "3.5", "upper": "3.1", "lower": "3.3",
                           "upper_outer": "3.13", "lower_outer": "3.9"}, "eye_left", 1)
    eye_points(head, fdp, {"pupil": "3.6", "upper": "3.2", "lower": "3.4",
                           "upper_outer": "3.14", "lower_outer": "3.10"}, "eye_right", -1)
    es0 = head.pos[fdp["3.5"]][0] - head.pos[fdp["3.6"]][0]
    # 2.10 chin boss: the front-most midline vertex between the lower lip and the chin bottom.
    y_lo, y_hi = head.pos[fdp["2.1"]][1], head.pos[fdp["8.2"]][1]
    chin = [v for v in head.skin if abs(head.pos[v][0]) < 0.3 and y_lo < head.pos[v][1] < y_lo + 0.5 * (y_hi - y_lo)]
    fdp["2.10"] = max(chin, key=lambda v: head.pos[v][2])
    nose_points(head, fdp, es0)
    common_points(head, fdp, es0)
    teeth_points(head, fdp)
    return head, fdp


def author_makehuman(mh_dir, ict_dir, ict_fdp):
    ict = Head(ict_dir)
    head = Head(mh_dir)
    fdp = {}
    eye_points(head, fdp, {"pupil": "3.5", "upper": "3.1", "lower": "3.3", "inner": "3.11",
                           "outer": "3.7", "upper_outer": "3.13", "lower_outer": "3.9"},
               "eye_left", 1)
    eye_points(head, fdp, {"pupil": "3.6", "upper": "3.2", "lower": "3.4", "inner": "3.8",
                           "outer": "3.12", "upper_outer": "3.14", "lower_outer": "3.10"},
               "eye_right", -1)
    es0 = head.pos[fdp["3.5"]][0] - head.pos[fdp["3.6"]][0]
    # Midline profile: midline skin vertices with nothing more than 3 mm in front of them within
    # 1.5 mm of height (drops the nostrils' and the mouth's insides), top to bottom.
    mid = [v for v in head.skin if abs(head.pos[v][0]) < 0.05]
    py = head.pos[fdp["3.5"]][1]
    face = [v for v in mid if py - 1.8 * es0 < head.pos[v][1] < py and head.pos[v][2] > 0]
    prof = [v for v in face if not any(abs(head.pos[u][1] - head.pos[v][1]) < 0.15 and
                                       head.pos[u][2] > head.pos[v][2] + 0.3 for u in face)]
    prof.sort(key=lambda v: -head.pos[v][1])
    zs = [head.pos[v][2] for v in prof]
    i_tip = max(range(len(prof)), key=lambda i: zs[i] if head.pos[prof[i]][1] > py - 0.9 * es0 else -1e9)
    tip = prof[i_tip]
    fdp["9.3"] = tip
    # Going down from the tip: subnasale (first local minimum of z), the upper lip's front, the
    # mouth line (next minimum), the lower lip's front (next maximum).
    i_sub = next(i for i in range(i_tip + 1, len(zs) - 1) if zs[i] <= zs[i + 1])
    i_ul = next(i for i in range(i_sub + 1, len(zs) - 1) if zs[i] >= zs[i + 1])
    i_st = next(i for i in range(i_ul + 1, len(zs) - 1) if zs[i] <= zs[i + 1])
    i_ll = next(i for i in range(i_st + 1, len(zs) - 1) if zs[i] >= zs[i + 1])
    fdp["9.15"] = prof[i_sub]
    # The lips' inner midpoints: the mouth-line minimum and whichever profile neighbour is deeper.
    other = i_st - 1 if zs[i_st - 1] < zs[i_st + 1] else i_st + 1
    upper_i, lower_i = min(i_st, other), max(i_st, other)
    y_st = 0.5 * (head.pos[prof[upper_i]][1] + head.pos[prof[lower_i]][1])
    # Chin bottom: below the chin's most forward point, the lowest profile vertex still within
    # 0.25 ES0 of its depth (further down the profile turns back under the jaw).
    below = [v for v in prof if head.pos[v][1] < y_st - 0.2 * es0]
    boss = max(below, key=lambda v: head.pos[v][2])
    chin_bottom = min((v for v in below if head.pos[v][1] < head.pos[boss][1] and
                       head.pos[v][2] > head.pos[boss][2] - 0.25 * es0),
                      key=lambda v: head.pos[v][1])
    # Transfer the ICT points by proportions between matching levels.
    q = lambda k: ict.pos[ict_fdp[k]]  # noqa: E731
    ict_st = 0.5 * (q("2.2")[1] + q("2.3")[1])
    levels_ict = [q("2.1")[1], ict_st, q("9.15")[1], q("3.5")[1], q("4.3")[1]]
    levels_mh = [head.pos[chin_bottom][1], y_st, head.pos[fdp["9.15"]][1], py,
                 py + (q("4.3")[1] - q("3.5")[1]) * es0 / (q("3.5")[0] - q("3.6")[0])]
    sx = es0 / (q("3.5")[0] - q("3.6")[0])

    def map_y(y):
        for i in range(len(levels_ict) - 1):
            a, b = levels_ict[i], levels_ict[i + 1]
            if y <= b or i == len(levels_ict) - 2:
                t = (y - a) / (b - a)
                return levels_mh[i] + t * (levels_mh[i + 1] - levels_mh[i])
        return y

    for k in ict_fdp:
        if k in fdp or k.startswith("10.") or k in ("7.1", "9.8", "9.9", "9.10", "9.11"):
            continue
        x, y, _ = q(k)
        fdp[k] = head.front(x * sx, map_y(y), 0.2)
    # Points at the lip contact: the upper/lower inner midpoints lie on either side of it.
    fdp["2.1"] = chin_bottom
    fdp["2.2"] = prof[upper_i]
    fdp["2.3"] = prof[lower_i]
    fdp["8.1"] = prof[i_ul]
    fdp["8.2"] = prof[i_ll]
    # Inner lip contour: skin is on the upper lip when it is geodesically closer to 8.1 than to
    # 8.2; the contour point at a given x is the upper lip's lowest (lower lip's highest) vertex.
    d_up, d_lo = head.geodesic(fdp["8.1"]), head.geodesic(fdp["8.2"])
    near_mouth = [v for v in head.skin if abs(head.pos[v][1] - y_st) < 0.6 and
                  head.pos[v][2] > head.pos[fdp["2.2"]][2] - 0.6]
    for name, upper in (("2.6", True), ("2.7", True), ("2.8", False), ("2.9", False)):
        x = head.pos[fdp[name]][0]
        side = [v for v in near_mouth if abs(head.pos[v][0] - x) < 0.2 and
                ((d_up[v] < d_lo[v]) == upper)]
        fdp[name] = (min if upper else max)(side, key=lambda v: head.pos[v][1])
    nose_points(head, fdp, es0)
    common_points(head, fdp, es0)
    teeth_points(head, fdp)
    return head, fdp


def write(path, name, fdp, method):
    order = sorted(fdp, key=lambda k: tuple(int(t) for t in k.split(".")))
    doc = {"schema": "quadface.fdp", "version": 1, "head": name, "ears": True,
           "method": method, "fdp": {k: fdp[k] for k in order}}
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    if sys.argv[1] == "ict":
        _, fdp = author_ict(sys.argv[2])
        write(sys.argv[3], "ict", fdp, "ICT-FaceKit 68 landmarks (README.md) for lips, brows, "
              "eye corners, jaw, chin, nose base; geometry (tools/import/author_fdps.py) for the rest")
    else:
        with open(sys.argv[4]) as f:
            ict_fdp = json.load(f)["fdp"]
        _, fdp = author_makehuman(sys.argv[2], sys.argv[3], ict_fdp)
        write(sys.argv[5], "makehuman", fdp, "geometry and proportions from the ICT points "
              "(tools/import/author_fdps.py); checked on the overlay")
