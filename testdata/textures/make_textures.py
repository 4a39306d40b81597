#!/usr/bin/python3
"""Writes the recordings of the tiny texture model (README.md): two textures felt as a
3 Hz ("low") and an 11 Hz ("high") vibration on two channels a and b, 100 Hz, 1.6 s each,
with a small seeded uniform noise on a. Series CSV (t,a,b; doc/formats.md).

  /usr/bin/python3 make_textures.py OUT_DIR
writes OUT_DIR/{low,high}_{1..4}.csv (training) and OUT_DIR/{low,high}_test.csv (held out,
other phase and noise).
"""
import math
import random
import sys

out = sys.argv[1]


def write(path, hz, phase, seed):
    rng = random.Random(seed)
    with open(path, "w") as f:
        f.write("t,a,b\n")
        for i in range(160):
            t = i / 100.0
            w = 2 * math.pi * hz * t + phase
            f.write(f"{t:.2f},{math.sin(w) + 0.05 * rng.random():.6f},{math.cos(w):.6f}\n")


for k in range(1, 5):
    write(f"{out}/low_{k}.csv", 3.0, 0.3 * k, k)
    write(f"{out}/high_{k}.csv", 11.0, 0.3 * k, 10 + k)
write(f"{out}/low_test.csv", 3.0, 2.0, 101)
write(f"{out}/high_test.csv", 11.0, 2.0, 102)
