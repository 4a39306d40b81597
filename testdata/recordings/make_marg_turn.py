#!/usr/bin/python3
"""Writes marg_turn.csv: a MARG sensor lying flat that turns about the vertical at
0.5 rad/s for 2 s, then holds still for 2 s (100 Hz, 400 samples, no noise).

Earth frame NWU (x north, z up); orientation sensor -> Earth is a yaw of 0.5 t (t <= 2 s),
1 rad afterwards. In the sensor frame: gravity reaction (0, 0, 9.81) m/s^2, gyroscope
(0, 0, yaw rate) rad/s, and the Earth field (20, 0, -40) uT (north, dipping down) rotated
by the inverse yaw. Used by examples/03_orientation.cpp and its test.
Run: /usr/bin/python3 testdata/recordings/make_marg_turn.py > testdata/recordings/marg_turn.csv
"""
import math

print("t,ax,ay,az,gx,gy,gz,mx,my,mz")
for i in range(400):
    t = i / 100.0
    rate = 0.5 if t < 2.0 else 0.0
    yaw = 0.5 * min(t, 2.0)
    mx, my = 20.0 * math.cos(yaw), -20.0 * math.sin(yaw)
    print(f"{t:.2f},0,0,9.81,0,0,{rate:g},{mx:.9f},{my:.9f},-40")
