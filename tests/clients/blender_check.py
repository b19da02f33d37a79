# blender_check.py: loads a temos-viz export into Blender (headless) and reports how faithfully
# the motion arrives, against the NPY export of the same motion.
#
# Run (Debian 12: apt-get install blender, 3.4.1):
#   blender -b --factory-startup --python tests/clients/blender_check.py -- \
#       --glb F.glb | --bvh F.bvh  --npy F.npy --units-per-metre U [--times 0,1.5,3]
#       [--scene-fps 25] [--bvh-update-scene]
# F.npy is the NPY export of the same motion (same --seed); U is the MMM units per metre of the
# binary that wrote the files, 1 / kDisplayScale in motion/display_transform.h (640 for 1/640 m,
# 588.2352941 for 1.7 mm). A wrong U shows up as a large error: the fit has no scale. --scene-fps sets the scene rate before importing (12.5 becomes
# fps 25 / fps_base 2), to see what the importers do with it; --bvh-update-scene ticks the BVH
# importer's "Update Scene FPS" and "Update Scene Duration".
#
# What it checks: the 21 joints (bone heads of the imported armature in pose, Blender Z-up turned
# back into the export's Y-up: glTF (x, y, z) = Blender (x, z, -y)) against the NPY joints
# (mirror fixed, x -> -x, and divided by U) at the same times, after ONE rigid fit (rotation about
# the vertical + translation, no scale) over all compared frames, because the export turns and
# moves the motion (face +Z, first root above the origin, floor at 0). Two clocks:
#   pose_error      time t evaluated at the frame where the client put the file's key of time t
#                   (first key + t * key span in frames / key span in the file): geometry only;
#   playback_error  time t evaluated where Blender plays it (first key + t * scene fps):
#                   geometry plus key timing; this is what a user sees.
# Also: floor (lowest joint over all keys), height (highest vertex of the armature-deformed mesh at
# t = 0 above that floor; the rest mesh's top and extent; for BVH, which has no mesh, the highest bone
# head and tail), facing at t = 0 (as display_facing in motion/export_frame.h; should be +Z),
# key range, duration and scene rate as Blender plays them.
# Output: one line "CLIENT_RESULT {json}", exit 0; any failure prints a message and exits 1.
#
# Blender 3.4.1 bugs worked around below (see the comments there):
#   1. glTF import with the default shading ("NORMALS") uses numpy.bool, removed in numpy 1.24
#      (Debian 12's): "module 'numpy' has no attribute 'bool'". Users: pick Shading "Smooth" or
#      "Flat" in the import dialog.
#   2. The BVH importer opens files with mode 'rU', which Python 3.11 rejects: "invalid mode: 'rU'".
#      Every BVH import fails; users have no workaround inside Blender 3.4.1.
#   3. The glTF importer puts key time t at frame t * scene.render.fps (fps_base ignored), starting
#      at frame 0, and leaves the scene range (1..250) alone. Not patched: measured and reported
#      (scene_*, *_key_frame, speed). Measured: any whole scene rate with fps_base 1 plays at the
#      right speed (24: keys of a 12.5 fps file at 1.92 k); 12.5 = 25 / 2 plays at half speed.
#   The BVH importer (once patched) keys BVH frame k at frame 1 + k whatever the rates, so the
#   scene rate must be the file's: --bvh-update-scene (12.5 becomes fps 12 / fps_base 0.96), or
#   --scene-fps 25 for a --fps-out 25 file; at the default 24 a 12.5 fps file plays 1.92x fast.
import argparse
import builtins
import json
import math
import os
import sys
import traceback

import bpy
import numpy

JOINTS = ["Pelvis", "Spine", "Chest", "Neck", "Head", "Shoulder.L", "Elbow.L", "Wrist.L",
          "Shoulder.R", "Elbow.R", "Wrist.R", "Hip.L", "Knee.L", "Ankle.L", "Heel.L", "Toe.L",
          "Hip.R", "Knee.R", "Ankle.R", "Heel.R", "Toe.R"]  # MMM order, motion/skeleton.cpp
LH, RH, LS, RS = 11, 16, 5, 8
NPY_FPS = 100.0


class CheckError(Exception):
    pass


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="blender_check.py")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--glb")
    src.add_argument("--bvh")
    p.add_argument("--npy", required=True)
    p.add_argument("--units-per-metre", type=float, required=True)
    p.add_argument("--times", help="comma-separated seconds (default: 9 over the motion)")
    p.add_argument("--scene-fps", type=float, help="scene rate to set before importing")
    p.add_argument("--bvh-update-scene", action="store_true")
    return p.parse_args(argv)


# ---- NPY reference (same maths as three_check.mjs) ----

def load_npy_metres(path, units_per_metre):
    a = numpy.load(path)
    if a.ndim == 4:  # [N,T,21,3]: the glTF plays its first animation, sample 0
        a = a[0]
    if a.ndim != 3 or a.shape[1:] != (21, 3):
        raise CheckError(f"{path}: expected [T,21,3] joints, got {list(a.shape)}")
    m = a.astype(numpy.float64) / units_per_metre
    m[:, :, 0] *= -1.0  # the TEMOS frame is a mirror image: display = (-x, y, z) * scale
    return m


def npy_at(npy, t):
    f = min(max(t * NPY_FPS, 0.0), len(npy) - 1.0)
    i = min(int(math.floor(f)), len(npy) - 2)
    w = f - i
    return (1.0 - w) * npy[i] + w * npy[i + 1]


def default_times(duration):
    # 9 times over the motion, on the 0.08 s grid of the 12.5 fps source (keys of 12.5 and 25 fps
    # exports, so the check measures the keys rather than the client's in-between interpolation).
    ts = sorted({min(round(duration * i / 8 / 0.08) * 0.08, duration) for i in range(9)})
    return [round(t, 6) for t in ts]


def rigid_fit(ref, got):
    """Rotation about Y + translation mapping ref (n,3) onto got (n,3), least squares."""
    ca, cb = ref.mean(axis=0), got.mean(axis=0)
    a, b = ref - ca, got - cb
    # R_y(yaw): x' = c x + s z, z' = -s x + c z; maximise sum b . R a.
    yaw = math.atan2(numpy.sum(b[:, 0] * a[:, 2] - b[:, 2] * a[:, 0]), numpy.sum(b[:, 0] * a[:, 0] + b[:, 2] * a[:, 2]))
    c, s = math.cos(yaw), math.sin(yaw)
    R = numpy.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    tr = cb - R @ ca
    return R, tr, yaw


def errors(ref_frames, got_frames, times):
    ref = numpy.concatenate(ref_frames)
    got = numpy.concatenate(got_frames)
    R, tr, yaw = rigid_fit(ref, got)
    d = numpy.linalg.norm(ref @ R.T + tr - got, axis=1)
    worst = int(numpy.argmax(d))
    return {"max_m": float(d.max()), "mean_m": float(d.mean()),
            "worst_joint": JOINTS[worst % 21], "worst_time_s": times[worst // 21],
            "fit_yaw_deg": math.degrees(yaw), "fit_translation_m": [float(v) for v in tr]}


def facing(j):
    across = (j[LH] - j[RH]) + (j[LS] - j[RS])
    f = numpy.array([-across[2], 0.0, across[0]])  # across x up
    f /= numpy.linalg.norm(f)
    return [float(v) for v in f], math.degrees(math.atan2(f[0], f[2]))


# ---- Blender side ----

def blender_to_gltf(v):
    return numpy.array([v.x, v.z, -v.y])  # Blender Z-up -> glTF Y-up: glTF (x, y, z) = (x, z, -y)


def set_scene_fps(scene, fps):
    # Blender stores an integer rate and a divisor: 12.5 = 25 / 2.
    for base in range(1, 1001):
        if abs(fps * base - round(fps * base)) < 1e-6:
            scene.render.fps, scene.render.fps_base = int(round(fps * base)), float(base)
            return
    raise CheckError(f"--scene-fps {fps}: not a ratio Blender can store")


def import_glb(path):
    # Bug 1: Blender 3.4.1's glTF importer calls numpy.bool (removed in numpy 1.24) when shading
    # is "NORMALS", the default. Aliasing it back keeps the default import (import_shading='SMOOTH'
    # also avoids that code path, but changes what is imported).
    if "bool" not in vars(numpy):  # (hasattr would trigger numpy's FutureWarning)
        numpy.bool = bool
    result = bpy.ops.import_scene.gltf(filepath=path)
    if "FINISHED" not in result:
        raise CheckError(f"glTF import of {path} returned {result}")


def import_bvh(path, update_scene):
    # Bug 2: io_anim_bvh 1.0.1 (Blender 3.4.1) opens the file with open(path, 'rU'); Python 3.11
    # removed the 'U' mode, so every import fails with "invalid mode: 'rU'". Give the importer's
    # module an open() that drops the 'U' (universal newlines are the default anyway).
    from io_anim_bvh import import_bvh as bvh_module

    def open_without_u(file, mode="r", *args, **kwargs):
        return builtins.open(file, mode.replace("U", ""), *args, **kwargs)

    bvh_module.open = open_without_u
    # The file is in centimetres (motion/bvh_export.h); axes: Y up, -Z forward (the defaults).
    result = bpy.ops.import_anim.bvh(filepath=path, global_scale=0.01,
                                     update_scene_fps=update_scene, update_scene_duration=update_scene)
    if "FINISHED" not in result:
        raise CheckError(f"BVH import of {path} returned {result}")


def file_key_span(path):
    """Seconds from the first to the last key as the file states them."""
    if path.lower().endswith(".bvh"):
        with open(path) as f:
            text = f.read()
        frames = int(text.split("Frames:")[1].split()[0])
        return (frames - 1) * float(text.split("Frame Time:")[1].split()[0])
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] == b"glTF":  # GLB: 12-byte header, then the JSON chunk (length, type, bytes)
        doc = json.loads(data[20:20 + int.from_bytes(data[12:16], "little")])
    else:
        doc = json.loads(data)
    anim = doc["animations"][0]
    inputs = [doc["accessors"][s["input"]] for s in anim["samplers"]]
    return max(a["max"][0] for a in inputs) - min(a["min"][0] for a in inputs)


def the_one(objects, kind):
    found = [o for o in objects if o.type == kind]
    if len(found) != 1:
        raise CheckError(f"expected one {kind} object after import, found {[o.name for o in found]}")
    return found[0]


def key_frames(arm):
    if not arm.animation_data or not arm.animation_data.action:
        raise CheckError(f"armature {arm.name} has no active action")
    frames = sorted({round(k.co.x, 6) for fc in arm.animation_data.action.fcurves for k in fc.keyframe_points})
    if len(frames) < 2:
        raise CheckError("the action has fewer than two keys")
    return frames


def goto(scene, frame):
    whole = math.floor(frame)
    scene.frame_set(int(whole), subframe=frame - whole)
    return bpy.context.evaluated_depsgraph_get()


def joints_now(arm, depsgraph):
    ev = arm.evaluated_get(depsgraph)
    missing = [n for n in JOINTS if n not in ev.pose.bones]
    if missing:
        raise CheckError(f"armature lacks bones {missing}; has {[b.name for b in ev.pose.bones]}")
    return numpy.array([blender_to_gltf(ev.matrix_world @ ev.pose.bones[n].head) for n in JOINTS])


def tails_now(arm, depsgraph):
    ev = arm.evaluated_get(depsgraph)
    return numpy.array([blender_to_gltf(ev.matrix_world @ b.tail) for b in ev.pose.bones])


def mesh_heights(mesh_obj, depsgraph):
    ev = mesh_obj.evaluated_get(depsgraph)
    m = ev.to_mesh()  # armature-deformed
    posed = max(blender_to_gltf(ev.matrix_world @ v.co)[1] for v in m.vertices)
    ev.to_mesh_clear()
    rest = [blender_to_gltf(mesh_obj.matrix_world @ v.co)[1] for v in mesh_obj.data.vertices]
    return posed, min(rest), max(rest)


def main():
    args = parse_args()
    for path in (args.glb or args.bvh, args.npy):
        if not os.path.isfile(path):  # the importers' own message is "Please select a file"
            raise CheckError(f"{path}: no such file")
    npy = load_npy_metres(args.npy, args.units_per_metre)
    npy_duration = (len(npy) - 1) / NPY_FPS
    times = [float(t) for t in args.times.split(",")] if args.times else default_times(npy_duration)
    if any(t < 0 or t > npy_duration + 1e-9 for t in times):
        raise CheckError(f"--times must lie in 0..{npy_duration} s")

    bpy.ops.wm.read_factory_settings(use_empty=True)  # empty scene: 24 fps, frames 1..250
    scene = bpy.context.scene
    if args.scene_fps:
        set_scene_fps(scene, args.scene_fps)
    if args.glb:
        import_glb(args.glb)
    else:
        import_bvh(args.bvh, args.bvh_update_scene)
    arm = the_one(scene.objects, "ARMATURE")
    meshes = [o for o in scene.objects if o.type == "MESH"]

    rate = scene.render.fps / scene.render.fps_base
    keys = key_frames(arm)
    first, last = keys[0], keys[-1]

    span = file_key_span(args.glb or args.bvh)

    def key_clock(t):  # where the client put the file's key of time t
        return first + t * (last - first) / span

    def play_clock(t):  # where Blender shows time t of the motion when playing the scene
        return first + t * rate

    ref = [npy_at(npy, t) for t in times]
    pose = [joints_now(arm, goto(scene, key_clock(t))) for t in times]
    play = [joints_now(arm, goto(scene, play_clock(t))) for t in times]

    floor = min(joints_now(arm, goto(scene, f))[:, 1].min() for f in keys)
    dg = goto(scene, first)
    j0 = joints_now(arm, dg)
    face, face_yaw = facing(j0)
    if args.glb:
        if len(meshes) != 1:
            raise CheckError(f"expected one mesh, found {[o.name for o in meshes]}")
        posed, rest_min, rest_max = mesh_heights(meshes[0], dg)
        height = {"mesh_t0_m": posed - floor, "joints_t0_m": j0[:, 1].max() - floor,
                  "rest_mesh_extent_m": rest_max - rest_min,
                  "rest_mesh_max_y_m": rest_max, "rest_mesh_min_y_m": rest_min}
    else:
        height = {"joints_t0_m": float(j0[:, 1].max() - floor),
                  "bone_tails_t0_m": float(tails_now(arm, dg)[:, 1].max() - floor)}

    result = {
        "client": f"blender {bpy.app.version_string}",
        "file": args.glb or args.bvh,
        "times_s": times,
        "pose_error": errors(ref, pose, times),
        "playback_error": errors(ref, play, times),
        "floor_m": float(floor),
        "height": {k: float(v) for k, v in height.items()},
        "facing_t0": face, "facing_yaw_deg": face_yaw,
        "keys": len(keys), "first_key_s": first / rate, "last_key_s": last / rate,
        "key_rate": (len(keys) - 1) / ((last - first) / rate),
        "first_key_frame": first, "last_key_frame": last,
        "keys_on_whole_frames": all(abs(f - round(f)) < 1e-4 for f in keys),
        "scene_fps": scene.render.fps, "scene_fps_base": scene.render.fps_base, "scene_rate": rate,
        "scene_frame_start": scene.frame_start, "scene_frame_end": scene.frame_end,
        "duration_played_s": (last - first) / rate,
        "file_key_span_s": span, "npy_duration_s": npy_duration,
        "speed": span / ((last - first) / rate),  # file seconds per played second
    }
    print("CLIENT_RESULT " + json.dumps(result))


# Blender -b --python exits 0 when the script raises; only sys.exit() sets the exit code.
try:
    main()
except SystemExit:
    raise
except BaseException as e:
    traceback.print_exc()
    print(f"blender_check.py: FAILED: {e}", file=sys.stderr)
    sys.stdout.flush()
    sys.exit(1)
sys.stdout.flush()
sys.exit(0)
