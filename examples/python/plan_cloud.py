#!/usr/bin/env python3
"""Plans grasps on a depth cloud held as a numpy array, as a robot program would: the cloud
(H,W,3 or N,3, metres, camera optical frame, NaN for no return) goes to primgrasp.plan(), and
each object's best grasps come back with 4x4 numpy poses of the palm, the TCP and the flange.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plan_cloud.py [CLOUD.pcd]
"""
import os
import sys

import numpy as np

import primgrasp

here = os.path.dirname(os.path.abspath(__file__))
cloud_file = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "clouds", "bottle.pcd")

cloud = primgrasp.load_cloud(cloud_file)  # or any (N,3) / (H,W,3) float array from a sensor
result = primgrasp.plan(cloud, hand=primgrasp.Hand.barrett(), top_k=3, threads=0)

print(f"poses in the {result.frame} frame (+z forward, +x right, +y down)")
for obj in result.objects:
    if not obj.grasps:
        print(f"{obj.name}: no grasp: {obj.no_grasp_reason}")
        continue
    for grasp in obj.grasps:
        tcp = grasp.tcp_pose[:3, 3]
        print(f"{grasp.id}: {grasp.pregrasp:11s} epsilon {grasp.epsilon:.4f} "
              f"approach {np.round(grasp.approach, 3)} tcp {np.round(tcp, 4)}")
