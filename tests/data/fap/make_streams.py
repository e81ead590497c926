#!/usr/bin/env python3
"""Writes the FAP stream fixtures of this folder (issue 14): streams in the shapes other MPEG-4
tools write (reference/mpeg4.md §4.3 dialects, §6.3 stream shapes). The values are made up here
from smooth curves; nothing is copied. Run it from anywhere: it writes beside itself.

  speech_25fps.fap      text-to-animation style: 25 fps, 100 frames, CRLF, 68-wide masks, three
                        masks; speech lips (3-18, 51-60) with blinks reaching 1024 (19/20), gaze
                        (23-26) and head (48-50) in the thousands, cheeks and brows
  expression_10fps.fap  a short expression clip: 10 fps, 20 frames, brows 31-38 with lips 51-60
  headerless.fap        mask and value lines only, frames numbered from 0 (50 frames)
  greta_stub.fap        Greta's one-frame stub: 69-wide mask, FAP 1 as a single value
  xface_blink.fap       Xface style: a Windows path as the name, decimals in values, a blink
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def bump(t, centre, width):
    """A raised-cosine bump: 1 at centre, 0 beyond +-width."""
    x = (t - centre) / width
    return 0.5 * (1 + math.cos(math.pi * x)) if abs(x) < 1 else 0.0


def frame_lines(number, values, width=68, fap1_single=False):
    mask = ["0"] * width
    out = [str(number)]
    for fap in sorted(values):
        mask[fap - 1] = "1"
    for fap in sorted(values):
        v = values[fap]
        if fap == 1 and not fap1_single:
            out += ["0", "0", "0", "0"]
        elif isinstance(v, float) and not v.is_integer():
            out.append(f"{v:.2f}")
        else:
            out.append(str(int(round(v))))
    return " ".join(mask), " ".join(out)


def write(name, header, frames, newline="\n", **kw):
    lines = [] if header is None else [header]
    for number, values in frames:
        lines += list(frame_lines(number, values, **kw))
    with open(os.path.join(HERE, name), "w", newline="") as f:
        f.write(newline.join(lines) + newline)


def speech():
    frames = []
    for i in range(100):
        t = i / 25.0
        syll = max(0.0, math.sin(2 * math.pi * 3.1 * t)) * (0.6 + 0.4 * math.sin(2 * math.pi * 0.7 * t))
        round_ = max(0.0, math.sin(2 * math.pi * 1.3 * t + 1.0))
        v = {3: 420 * syll, 4: -60 * syll, 5: -180 * syll + 90 * round_, 10: -160 * syll,
             11: -150 * syll, 8: -40 * syll, 9: -40 * syll, 6: -90 * round_, 7: -90 * round_,
             12: 40 * (1 - round_), 13: 40 * (1 - round_), 16: 120 * round_, 17: 100 * round_,
             51: -50 * syll, 52: -220 * syll + 80 * round_, 53: -100 * round_,
             54: -100 * round_, 55: -30 * syll, 56: -30 * syll, 57: -200 * syll,
             58: -190 * syll, 59: 50 * (1 - round_), 60: 50 * (1 - round_)}
        # Blinks: two, reaching the closed lid (1024 IRISD).
        blink = max(bump(i, 30, 4), bump(i, 78, 4))
        if i >= 20:  # a second mask from frame 20: lids, gaze, head, cheeks and brows join
            v.update({19: 1024 * blink, 20: 1024 * blink, 21: 80 * blink, 22: 80 * blink,
                      23: 18000 * math.sin(2 * math.pi * 0.4 * t), 24: 18000 * math.sin(2 * math.pi * 0.4 * t),
                      25: -6000 * math.cos(2 * math.pi * 0.3 * t), 26: -6000 * math.cos(2 * math.pi * 0.3 * t),
                      48: 4000 * math.sin(2 * math.pi * 0.5 * t), 49: 6000 * math.sin(2 * math.pi * 0.25 * t),
                      50: 2500 * math.sin(2 * math.pi * 0.35 * t),
                      41: 120 * round_, 42: 120 * round_, 39: 40 * syll, 40: 40 * syll})
        if i >= 60:  # a third mask: the brows rise with emphasis
            b = 160 * bump(i, 70, 10)
            v.update({31: b, 32: b, 33: b, 34: b, 35: 0.8 * b, 36: 0.8 * b, 37: 30 * bump(i, 70, 10),
                      38: 30 * bump(i, 70, 10)})
        frames.append((i, {k: round(x) for k, x in v.items()}))
    write("speech_25fps.fap", "2.1 speech_25fps 25 100", frames, newline="\r\n")


def expression():
    frames = []
    for i in range(20):
        a = math.sin(0.5 * math.pi * min(1.0, i / 8.0))  # rise, then hold
        v = {31: 320 * a, 32: 320 * a, 33: 280 * a, 34: 280 * a, 35: 240 * a, 36: 240 * a,
             37: -40 * a, 38: -40 * a, 51: -40 * a, 52: -380 * a, 53: -60 * a, 54: -60 * a,
             55: -30 * a, 56: -30 * a, 57: -330 * a, 58: -330 * a, 59: -50 * a, 60: -50 * a}
        frames.append((i, {k: round(x) for k, x in v.items()}))
    write("expression_10fps.fap", "2.1 surprise_clip 10 20", frames)


def headerless():
    frames = []
    for i in range(50):
        a = bump(i, 25, 25)
        v = {12: 200 * a, 13: 200 * a, 59: 260 * a, 60: 260 * a, 53: 120 * a, 54: 120 * a,
             41: 250 * a, 42: 250 * a, 21: 150 * a, 22: 150 * a, 6: 80 * a, 7: 80 * a}
        frames.append((i, {k: round(x) for k, x in v.items()}))
    write("headerless.fap", None, frames)


def greta_stub():
    v = {1: 0, 3: 150, 5: -100, 31: 120, 32: 120, 59: 180, 60: 180}
    write("greta_stub.fap", "2.1 greta_stub 25 1", [(0, v)], width=69, fap1_single=True)


def xface_blink():
    frames = []
    for i in range(15):
        c = bump(i, 7, 7)
        frames.append((i, {19: 1024.0 * c + 0.25, 20: 1024.0 * c + 0.25, 21: 0.0, 22: 0.0,
                           31: -40.5 * c, 32: -40.5 * c}))
    write("xface_blink.fap", "2.1 C:\\Xface\\fap\\blink.fap 25 15", frames)


if __name__ == "__main__":
    speech()
    expression()
    headerless()
    greta_stub()
    xface_blink()
