"""Copies the bone meshes the viewer draws for MoBL-ARMS into assets/meshes/mobl_arms/: every
mesh a body of assets/models/mobl_arms.json names (as .vtp; the STL copy of the same name), and
thorax (the trunk), from ../shared/models/mujoco/uitb_mobl_arms/assets/ (STL copies of the
model's own .vtp bones, from aikkala/user-in-the-box; see README.md there). Writes SHA256SUMS.

    python3 tools/reference/copy_mobl_arms_meshes.py [SOURCE_DIR]
"""
import hashlib
import json
import os
import shutil
import sys

source = sys.argv[1] if len(sys.argv) > 1 else "../shared/models/mujoco/uitb_mobl_arms/assets"
target = "assets/meshes/mobl_arms"
model = json.load(open("assets/models/mobl_arms.json"))
names = {"thorax"}
for body in model["bodies"]:
    names |= {os.path.splitext(m)[0] for m in body.get("meshes") or []}
os.makedirs(target, exist_ok=True)
sums = []
for name in sorted(names):
    shutil.copyfile(os.path.join(source, name + ".stl"), os.path.join(target, name + ".stl"))
    sums.append(f"{hashlib.sha256(open(os.path.join(target, name + '.stl'), 'rb').read()).hexdigest()}  {name}.stl\n")
open(os.path.join(target, "SHA256SUMS"), "w").write("".join(sums))
print(f"{len(names)} meshes copied to {target}")
