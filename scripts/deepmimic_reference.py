"""Reference joint positions from pybullet's own DeepMimic humanoid, for Burst's FK test.

Loads pybullet_data/humanoid/humanoid.urdf the way pybullet's DeepMimic code does
(pybullet_envs/deep_mimic/env/humanoid_stable_pd.py: globalScaling=0.25, URDF_MAINTAIN_LINK_ORDER),
sets a few frames of a few clips exactly as that code sets a pose (base position and orientation,
then resetJointStateMultiDof per joint), and records pybullet's forward kinematics: the world
position of every link frame (the URDF link origin, which is the joint pivot).

Output: JSON, each frame's time in seconds (the sum of the durations before it), positions in pybullet's frame for this humanoid (Y up, facing +X, right side +Z),
metres, together with the raw DeepMimic frame (44 numbers) each was computed from.

usage: python3 deepmimic_reference.py MOTIONS_DIR OUT.json CLIP:FRAME...
"""
import json
import math
import os
import sys

import pybullet
import pybullet_data

# DeepMimic frame layout after the duration: offsets of each joint's data and its DOF count.
# (humanoid_pose_interpolator.py: root pos 1..3, root rot 4..7 (w x y z), then the joints.)
JOINTS = [
    # name in the URDF, offset in the frame, count (4 = quaternion w x y z, 1 = revolute angle)
    ("chest", 8, 4),
    ("neck", 12, 4),
    ("right_hip", 16, 4),
    ("right_knee", 20, 1),
    ("right_ankle", 21, 4),
    ("right_shoulder", 25, 4),
    ("right_elbow", 29, 1),
    ("left_hip", 30, 4),
    ("left_knee", 34, 1),
    ("left_ankle", 35, 4),
    ("left_shoulder", 39, 4),
    ("left_elbow", 43, 1),
]


def main(argv):
    if len(argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    motions_dir, out_path, selections = argv[1], argv[2], argv[3:]
    client = pybullet.connect(pybullet.DIRECT)
    pybullet.setAdditionalSearchPath(pybullet_data.getDataPath())
    model = pybullet.loadURDF(
        "humanoid/humanoid.urdf",
        [0, 0, 0],
        globalScaling=0.25,
        useFixedBase=True,
        flags=pybullet.URDF_MAINTAIN_LINK_ORDER,
    )
    index = {}
    for j in range(pybullet.getNumJoints(model)):
        info = pybullet.getJointInfo(model, j)
        index[info[1].decode()] = j
    records = []
    for sel in selections:
        clip, frame_text = sel.rsplit(":", 1)
        frame_index = int(frame_text)
        with open(os.path.join(motions_dir, clip + ".txt")) as f:
            frames = json.load(f)["Frames"]
        raw = frames[frame_index]
        if len(raw) != 44:
            raise SystemExit(f"deepmimic_reference: {clip}: frame {frame_index}: expected 44 numbers, got {len(raw)}")
        pybullet.resetBasePositionAndOrientation(model, raw[1:4], [raw[5], raw[6], raw[7], raw[4]])
        for name, off, count in JOINTS:
            if count == 4:
                q = [raw[off + 1], raw[off + 2], raw[off + 3], raw[off]]
                n = math.sqrt(sum(c * c for c in q))
                pybullet.resetJointStateMultiDof(model, index[name], [c / n for c in q])
            else:
                pybullet.resetJointStateMultiDof(model, index[name], [raw[off]])
        joints = {"root": list(pybullet.getBasePositionAndOrientation(model)[0])}
        for name, j in index.items():
            state = pybullet.getLinkState(model, j, computeForwardKinematics=True)
            joints[name] = [float(c) for c in state[4]]
        # The frame's time on the clip's own timeline: the durations of the frames before it.
        time = sum(f[0] for f in frames[:frame_index])
        records.append({"clip": clip, "frame": frame_index, "time": time, "raw": raw, "joints": joints})
    pybullet.disconnect(client)
    doc = {
        "about": "pybullet forward kinematics of DeepMimic frames on pybullet_data/humanoid/humanoid.urdf "
        "(globalScaling 0.25, as pybullet_envs/deep_mimic loads it); joint pivots (URDF link frames), "
        "pybullet's frame: Y up, facing +X, right side +Z, metres. Written by scripts/deepmimic_reference.py.",
        "pybullet": "3.2.7",
        "globalScaling": 0.25,
        "frames": records,
    }
    with open(out_path, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
