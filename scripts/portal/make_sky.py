#!/usr/bin/env python3
"""Writes sky.exr beside this script's room.pbrt: a 64² equal-area map, pale blue with a 3×3
sun 400× brighter, which the room sees only through its skylight (a pbrt portal).

    ../peers/venv/bin/python scripts/portal/make_sky.py    # needs numpy and OpenEXR
"""
import os

import numpy as np
import OpenEXR

img = np.zeros((64, 64, 3), np.float32) + np.array([0.4, 0.5, 0.8], np.float32)
img[20:23, 40:43] = [200, 180, 150]
with OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION}, {"RGB": img}) as f:
    f.write(os.path.join(os.path.dirname(os.path.abspath(__file__)), "sky.exr"))
