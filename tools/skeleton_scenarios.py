#!/usr/bin/env python3
"""Writes scenarios/skeleton/*.toml: the skeleton-accuracy scenarios (docs/perception.md,
"Skeleton accuracy against the truth body"). One scripted person, alone in the paper's cell
(config/sim.toml's Kinect), at 1, 2 or 3 m horizontal distance from the camera, in four
situations, at two statures:

  stand  facing the camera, arms hanging, 9 s
  walk   to and fro along the camera's line of sight, d - 0.3 m to d + 0.3 m at 0.8 m/s: half
         the time facing the camera, half the time with the back to it
  turn   on the spot, a quarter turn every 1.5 s: facing, profile, back, other profile, facing
  reach  facing the camera: right arm forward, left arm forward, right arm out to the side,
         left arm out to the side, 1.5 s each (out, hold, back)

The person enters at 1.5 s (the first 30 frames learn the empty cell's background); the run
lasts 11 s. At 1 m he stands on the camera's axis, at 2 and 3 m 20 degrees to its side, away
from the arm's working path (the arm is then never between the camera and him).
Usage: tools/skeleton_scenarios.py [OUT_DIR]   (default scenarios/skeleton)
"""
import math
import os
import sys

CAMERA = (2.1, 1.6)  # config/sim.toml [camera.mount] position_base_m (x, y)
CAMERA_YAW_DEG = -142.7  # ... rpy_deg yaw: the optical axis on the floor
STATURES = (1.60, 1.90)
DISTANCES = (1, 2, 3)
ENTER_S = 1.5
DURATION_S = 11.0


def unit(deg):
    return (math.cos(math.radians(deg)), math.sin(math.radians(deg)))


def place(d):
    az = CAMERA_YAW_DEG + (0.0 if d == 1 else -20.0)
    u = unit(az)  # from the camera outwards
    return (CAMERA[0] + d * u[0], CAMERA[1] + d * u[1]), u


def fmt(p):
    return "[%.3f, %.3f]" % p


def add(p, u, s):
    return (p[0] + s * u[0], p[1] + s * u[1])


def waypoint(to, speed, pause=0.0):
    w = "  [[human.waypoint]]\n  to_base_m = %s\n  speed_mps = %.2f\n" % (fmt(to), speed)
    if pause > 0:
        w += "  pause_s = %.2f\n" % pause
    return w


def reach(start, target, arm):
    return ("  [[human.reach]]\n  start_s = %.2f\n  duration_s = 1.5\n"
            "  target_base_m = [%.3f, %.3f, %.3f]\n  arm = \"%s\"\n" %
            (start, target[0], target[1], target[2], arm))


def scenario(situation, d, stature):
    p, u = place(d)
    toward = (-u[0], -u[1])  # towards the camera
    left_of_facing = (-toward[1], toward[0])
    start = p
    body = ""
    if situation == "stand":
        body += waypoint(add(p, toward, 0.01), 0.05, DURATION_S)
    elif situation == "walk":
        start = add(p, u, -0.3)
        far, near = add(p, u, 0.3), add(p, u, -0.3)
        for k in range(12):
            body += waypoint(far if k % 2 == 0 else near, 0.8)
    elif situation == "turn":
        # Each 1 cm step turns him a quarter to its direction (scripted_human: over 0.5 s).
        q = p
        for direction in (toward, left_of_facing, u, (-left_of_facing[0], -left_of_facing[1]),
                          toward):
            q = add(q, direction, 0.01)
            body += waypoint(q, 0.05, 1.3)
    elif situation == "reach":
        body += waypoint(add(p, toward, 0.01), 0.05, DURATION_S)
        shoulder_z = 0.80 * stature
        right = (-left_of_facing[0], -left_of_facing[1])
        t = ENTER_S + 1.0
        for target, arm in ((add(add(p, toward, 0.6), right, 0.2), "right"),
                            (add(add(p, toward, 0.6), left_of_facing, 0.2), "left"),
                            (add(p, right, 0.8), "right"), (add(p, left_of_facing, 0.8), "left")):
            body += reach(t, (target[0], target[1], shoulder_z), arm)
            t += 1.75
    name = "skeleton_%s_%dm_%03d" % (situation, d, round(stature * 100))
    return (
        "# Skeleton accuracy (tools/skeleton_scenarios.py writes this file; docs/perception.md,\n"
        "# \"Skeleton accuracy against the truth body\"): %s at %d m from the Kinect, %.2f m tall.\n"
        "name = \"%s\"\nduration_s = %.1f\nseed = 1\nconfig = \"../../config/sim.toml\"\n\n"
        "[sensor]\ncamera = \"depth\"\n\n"
        "[[human]]\nkind = \"scripted\"\nstart_base_m = %s\nenter_s = %.1f\nheight_m = %.2f\n"
        "girth = 1.0\n%s" % (situation, d, stature, name, DURATION_S, fmt(start), ENTER_S,
                             stature, body)), name


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(__file__), "..", "scenarios", "skeleton")
    os.makedirs(out, exist_ok=True)
    for situation in ("stand", "walk", "turn", "reach"):
        for d in DISTANCES:
            for stature in STATURES:
                text, name = scenario(situation, d, stature)
                with open(os.path.join(out, name + ".toml"), "w") as f:
                    f.write(text)


if __name__ == "__main__":
    main()
