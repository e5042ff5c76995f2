"""Seeds fuzz/corpus/<target>/ from real files (the corpus folder is ignored by git):

- import_osim: the .osim models of ../shared/models (when that folder is there);
- scenario: assets/scenarios/*.ron and assets/serve.ron;
- storage_mot: the OpenSim-checked cases of crates/sinew-input/tests/data/mot/ and
  ../shared/reference/*.mot;
- kinect_json: a 3-frame offline_processor recording (the k4abt joint names, one body, the
  layout of the Azure Kinect SDK's offline_processor output; no real recording ships);
- stream_datagram: every example datagram of crates/sinew-input/STREAMS.md;
- trc and c3d: the marker IK trials of crates/sinew-ik/tests/data/marker_ik/ and the ezc3d-written
  sample of crates/sinew-input/tests/data/c3d/ (real C3D files, where there are some, can be added
  to fuzz/corpus/c3d/ by hand).

    python3 fuzz/seed_corpus.py
"""

import json
import pathlib
import re
import shutil

ROOT = pathlib.Path(__file__).resolve().parent.parent
CORPUS = ROOT / "fuzz" / "corpus"
SHARED = ROOT.parent / "shared"

JOINTS = ("PELVIS SPINE_NAVEL SPINE_CHEST NECK CLAVICLE_LEFT SHOULDER_LEFT ELBOW_LEFT WRIST_LEFT HAND_LEFT "
          "HANDTIP_LEFT THUMB_LEFT CLAVICLE_RIGHT SHOULDER_RIGHT ELBOW_RIGHT WRIST_RIGHT HAND_RIGHT HANDTIP_RIGHT "
          "THUMB_RIGHT HIP_LEFT KNEE_LEFT ANKLE_LEFT FOOT_LEFT HIP_RIGHT KNEE_RIGHT ANKLE_RIGHT FOOT_RIGHT HEAD NOSE "
          "EYE_LEFT EAR_LEFT EYE_RIGHT EAR_RIGHT").split()


def copy(target, files):
    folder = CORPUS / target
    folder.mkdir(parents=True, exist_ok=True)
    n = 0
    for f in files:
        shutil.copy(f, folder / f.name)
        n += 1
    return n


def main():
    counts = {}
    counts["import_osim"] = copy("import_osim", sorted(SHARED.glob("models/**/*.osim")))
    counts["scenario"] = copy("scenario", sorted((ROOT / "assets" / "scenarios").glob("*.ron")) + [ROOT / "assets" / "serve.ron"])
    ik_data = ROOT / "crates" / "sinew-ik" / "tests" / "data" / "marker_ik"
    counts["trc"] = copy("trc", sorted(ik_data.glob("*.trc")))
    counts["c3d"] = copy("c3d", sorted((ROOT / "crates" / "sinew-input" / "tests" / "data" / "c3d").glob("*.c3d")) + sorted(ik_data.glob("*.c3d")))
    counts["storage_mot"] = copy("storage_mot", sorted((ROOT / "crates" / "sinew-input" / "tests" / "data" / "mot").glob("*.mot")) + sorted(SHARED.glob("reference/*.mot")))
    frames = []
    for k in range(3):
        positions = [[10.0 * j + k, -100.0 * j, 2000.0] for j in range(32)]
        body = {"body_id": 1, "joint_positions": positions, "joint_orientations": [[1, 0, 0, 0]] * 32, "confidence_level": [2] * 32}
        frames.append({"timestamp_usec": 33333 * k, "frame_id": k, "num_bodies": 1, "bodies": [body]})
    recording = {"k4abt_sdk_version": "1.1.2", "source_file": "take.mkv", "joint_names": [f"K4ABT_JOINT_{j}" for j in JOINTS], "bone_list": [], "frames": frames}
    (CORPUS / "kinect_json").mkdir(parents=True, exist_ok=True)
    (CORPUS / "kinect_json" / "three_frames.json").write_text(json.dumps(recording))
    counts["kinect_json"] = 1
    streams = (ROOT / "crates" / "sinew-input" / "STREAMS.md").read_text()
    (CORPUS / "stream_datagram").mkdir(parents=True, exist_ok=True)
    n = 0
    # Each example is a JSON object starting a line with {"type": ..., up to its balancing brace.
    for match in re.finditer(r'^\{"type"', streams, flags=re.M):
        depth, end = 0, match.start()
        for end in range(match.start(), len(streams)):
            depth += {"{": 1, "}": -1}.get(streams[end], 0)
            if depth == 0:
                break
        text = streams[match.start():end + 1]
        try:
            json.loads(text)
        except ValueError:
            continue  # an elided example ("...")
        (CORPUS / "stream_datagram" / f"example_{n}.json").write_text(text)
        n += 1
    counts["stream_datagram"] = n
    print(counts)


if __name__ == "__main__":
    main()
