#!/usr/bin/env python3
"""Accuracy over a set of scenes: simulator -> daemon (capture replay) -> evaluator.

For each scenario: roadside-sim writes a capture and ground truth; the daemon
replays it as fast as possible with no frame shed and records its object
lists; roadside-eval scores them. The static scene (poles, walls, tree trunks
and crowns) becomes the site's crop boxes, as a site engineer would configure
them. Each scene's figures are printed, then the figures pooled over the set
(RMSEs by matched pairs, MOTA over all ground-truth object-frames).

The sets (--scenes): library, the hand-written scenarios in tests/scenarios;
train and test, the random scenes of tools/scenegen.py (train = seeds 1-12,
the scenes to tune on; test = seeds 101-112, never used for tuning: a change
that helps train and hurts test is not kept; docs/accuracy.md).

--check asserts the pooled TARGETS (those in OPEN excepted) and, for each
scene, the PER_SCENE targets (those in PER_SCENE_OPEN excepted). The per-scene
targets are looser than the pooled ones where one scene's figure rests on few
objects (a scene's RMSE on two or three cars): MOTA >= 0.90, no object missed
(every ground-truth track scored is tracked at some time), classes >= 0.95,
pose RMSE <= 0.40 m, dimension RMSE <= 0.45 m, orientation RMSE <= 8 deg.

  tools/accuracy.py                          # every scenario in tests/scenarios
  tools/accuracy.py --check                  # exit 1 if a target of the observer issue is missed
  tools/accuracy.py --scenes train           # the random training scenes (generated into --out or a temporary folder)
  tools/accuracy.py --scenes test --out /tmp/acc-test   # the test scenes, outputs kept
  tools/accuracy.py --json out.json tests/scenarios/straight_road.yaml
  tools/accuracy.py --check --strict tests/scenarios/pedestrian_group_split.yaml
                                             # every target asserted, OPEN and PER_SCENE_OPEN ignored
  tools/accuracy.py --seeds 4                # each scenario with 4 seeds, pooled (to compare changes)
  tools/accuracy.py --long 6                 # the long versions: each scenario 6 times over (see long_version)
"""
import argparse, json, math, os, re, subprocess, sys, tempfile

import yaml

import scenegen

TARGETS = {  # the observer issue's targets, pooled over a set
    "pose_rmse_m": ("<=", 0.30),
    "dimension_rmse_m": ("<=", 0.30),
    "orientation_rmse_deg": ("<=", 5.0),
    "mota": (">=", 0.90),
    "id_switches_per_50_gt_tracks": ("<=", 1.0),
    "class_accuracy": (">=", 0.98),
    "missed_objects": ("<=", 0),
    "existence_false_mean": ("<", 0.35),
    "existence_true_mean": (">", 0.5),
}

# Targets the observer does not meet yet: --check reports them as MISSED but
# does not fail on them (every other target is asserted). Each entry names
# the figure it had when it was listed; remove it as soon as the target is met.
OPEN = {  # empty: every pooled target is met by the library with one seed
}

# The targets of the observer's generalisation (on the test set; reported
# for every set, asserted by none yet): MOTA over everything published and
# over the confirmed tracks, frames from an object's first frame with >= 20
# returns to confirmed (median, both counted), orientation of vehicles and of
# pedestrians and cyclists moving > 0.5 m/s, and the share of the frames of
# vehicles in gantry scenes (from their first confirmed frame, 20-40 m from
# the sensor's foot) with a box of BEV IoU >= 0.5.
GENERALISATION = {
    "mota": (">=", 0.95),
    "mota_confirmed": (">=", 0.95),
    "confirm_frames_median": ("<=", 2),
    "pose_rmse_m": ("<=", 0.25),
    "dimension_rmse_m": ("<=", 0.25),
    "orientation_vehicle_rmse_deg": ("<=", 3.0),
    "orientation_vru_moving_rmse_deg": ("<=", 8.0),
    "id_switches_per_50_gt_tracks": ("<=", 1.0),
    "class_accuracy": (">=", 0.98),
    "false_tracks_confirmed": ("<=", 0),
    "vehicle_box_iou_share_gantry": (">=", 0.90),
}

PER_SCENE = {  # every scene of the set (see the docstring)
    "mota": (">=", 0.90),
    "missed_objects": ("<=", 0),
    "class_accuracy": (">=", 0.95),
    "pose_rmse_m": ("<=", 0.40),
    "dimension_rmse_m": ("<=", 0.45),
    "orientation_rmse_deg": ("<=", 8.0),
}

# Per-scene targets a library scene does not meet yet: (scene, figure) ->
# the figure it had when it was listed. --check prints them as MISSED but does
# not fail on them; remove an entry as soon as its target is met.
PER_SCENE_OPEN = {
    ("straight_road", "mota"): "0.790 on 2026-12-22",
    ("straight_road", "pose_rmse_m"): "0.427 on 2026-12-22",
    ("straight_road", "dimension_rmse_m"): "0.466 on 2026-12-22",
    ("truck_hides_car", "mota"): "0.871 on 2026-12-22",
    ("truck_hides_car", "dimension_rmse_m"): "0.551 on 2026-12-22",
}


def crop_boxes(scenario):
    """Axis-aligned boxes (base frame) around the scenario's static objects."""
    boxes = []
    static = scenario.get("static", {}) or {}
    m = 0.3  # margin [m]
    for p in static.get("poles", []) or []:
        r = p.get("radius", 0.1) + m
        boxes.append({"min": [p["x"] - r, p["y"] - r, -1.0], "max": [p["x"] + r, p["y"] + r, p.get("height", 6) + 1]})
    for w in static.get("walls", []) or []:
        (x0, y0), (x1, y1) = w["from"], w["to"]
        t = w.get("thickness", 0.3) / 2 + m
        boxes.append({"min": [min(x0, x1) - t, min(y0, y1) - t, -1.0],
                      "max": [max(x0, x1) + t, max(y0, y1) + t, w.get("height", 3) + 1]})
    for tr in static.get("trees", []) or []:
        r = max(tr.get("trunk_radius", 0.15), tr.get("crown_radius", 2.0) + tr.get("sway_amplitude", 0.3)) + m
        boxes.append({"min": [tr["x"] - r, tr["y"] - r, -1.0], "max": [tr["x"] + r, tr["y"] + r, 30.0]})
    return boxes


def merge(config, site):
    """The scenario's `site` sections (its lanes, ...) into the daemon's config."""
    for k, v in (site or {}).items():
        if isinstance(v, dict) and isinstance(config.get(k), dict):
            merge(config[k], v)
        else:
            config[k] = v


def apply_overrides(config, overrides):
    """--set section.key=value (value parsed as YAML), for experiments."""
    for o in overrides or []:
        key, value = o.split("=", 1)
        node = config
        *parents, leaf = key.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = yaml.safe_load(value)


def actor_end(a):
    """When a moving actor leaves its last waypoint, at the latest: its path at
    the slowest speed it is given, its stops, and a start and a stop at each
    (a generous bound: the cycles of a long version must not meet)."""
    wps = [w if isinstance(w, dict) else {"x": w[0], "y": w[1]} for w in a.get("waypoints") or []]
    if len(wps) < 2:
        return 0.0
    speeds = [float(a.get("speed", 10))] + [float(w["speed"]) for w in wps if "speed" in w]
    v = max(0.3, min(s for s in speeds if s > 0))
    path = sum(math.hypot(wps[i + 1]["x"] - wps[i]["x"], wps[i + 1]["y"] - wps[i]["y"]) for i in range(len(wps) - 1))
    stops = sum(float(w.get("stop_s", 0)) for w in wps)
    ramps = 2.0 * max(speeds) / min(float(a.get("accel", 1.5)), float(a.get("decel", 2.5))) * (1 + len(wps))
    return float(a.get("start_s", 0.0)) + path / v + stops + ramps


def long_version(sc, cycles):
    """The scenario `cycles` times over: its moving actors (two or more
    waypoints) enter again every period, with ids offset by 1000 per cycle and
    the start times shifted; parked actors (one waypoint) stay once. The period
    is duration_s, or longer where an actor is still on its way then
    (actor_end). The simulator still refuses any overlap of footprints."""
    sc = dict(sc)
    period = float(sc.get("duration_s", 10))
    for a in sc.get("actors") or []:
        period = max(period, actor_end(a) + 1.0)
    period = float(math.ceil(period))  # whole seconds: each cycle sampled as the first one is
    actors = []
    for i, a in enumerate(sc.get("actors") or []):
        base = int(a.get("id", i + 1))
        actors.append(dict(a, id=base))
        if len(a.get("waypoints") or []) < 2:
            continue
        for k in range(1, cycles):
            actors.append(dict(a, id=base + 1000 * k, start_s=float(a.get("start_s", 0.0)) + k * period))
    sc["actors"] = actors
    sc["duration_s"] = period * cycles
    sc["name"] = f"{sc.get('name', 'scenario')}_x{cycles}"
    return sc


def learned_site(site):
    """The scenario's site section for --site learned: its sensor settings
    (preprocess) only, without lanes and areas."""
    site = json.loads(json.dumps(site or {}))
    tracking = site.get("tracking") or {}
    for k in ("lanes", "areas"):
        tracking.pop(k, None)
    if not tracking:
        site.pop("tracking", None)
    return site


def run_one(build, path, out, domain, min_hits, overrides=None, mode="boxes"):
    """mode: boxes, the scene's static objects as crop boxes (the background
    model off) and its site section (lanes, ...); lanes, the crop boxes but no
    lanes and areas, the directions of travel learned from traffic instead;
    learned, no crop boxes, areas or lanes, the learned background and learned
    lanes on. Both learning modes make a learning run first (the same scene
    with other noise, dropout and shake draws: seed + 1000; traffic passes
    during it) that saves the models to the scene's state folder, and the
    scored run starts from them."""
    name = os.path.splitext(os.path.basename(path))[0]
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    scenario = yaml.safe_load(open(path))
    subprocess.run([f"{build}/tools/sim/roadside-sim", path, d], check=True, stdout=subprocess.DEVNULL)
    tracks = os.path.join(d, "tracks.jsonl")
    if os.path.exists(tracks):
        os.remove(tracks)
    config = replay_config(scenario, d, tracks, domain, mode, overrides)
    if mode in ("lanes", "learned"):
        state = os.path.join(d, "state")
        os.makedirs(state, exist_ok=True)
        for f in os.listdir(state):
            os.remove(os.path.join(state, f))
        learn = dict(scenario, seed=int(scenario.get("seed", 0)) + 1000)
        ld = os.path.join(d, "learn")
        os.makedirs(ld, exist_ok=True)
        lpath = os.path.join(ld, "scenario.yaml")
        with open(lpath, "w") as f:
            yaml.safe_dump(learn, f)
        subprocess.run([f"{build}/tools/sim/roadside-sim", lpath, ld], check=True, stdout=subprocess.DEVNULL)
        lconfig = replay_config(learn, ld, os.path.join(ld, "tracks.jsonl"), domain, mode, overrides)
        lcfg = os.path.join(ld, "replay.yaml")
        with open(lcfg, "w") as f:
            yaml.safe_dump(lconfig, f)
        subprocess.run([f"{build}/src/daemon/roadside-tracker", "--config", lcfg], check=True)
    cfg = os.path.join(d, "replay.yaml")
    with open(cfg, "w") as f:
        yaml.safe_dump(config, f)
    subprocess.run([f"{build}/src/daemon/roadside-tracker", "--config", cfg], check=True)
    ev = os.path.join(d, "eval.json")
    subprocess.run([f"{build}/tools/eval/roadside-eval", "--tracks", tracks, "--truth",
                    os.path.join(d, "ground_truth.jsonl"), "--json", ev, "--min-hits", str(min_hits)],
                   check=True, stdout=subprocess.DEVNULL)
    result = json.load(open(ev))
    result["structure"] = scenario.get("structure", "")
    return name, result


def replay_source(scenario, d):
    """The source section replaying the capture in d: an Ouster with the
    simulator's metadata.json, or a Velodyne or Hesai preset's family and
    model with the calibration file the simulator writes next to the capture
    (scenegen.SPINNING), its frames cut behind the sensor where the simulated
    turns start."""
    source = {"type": "pcap", "family": "ouster", "metadata": os.path.join(d, "metadata.json"),
              "pcap": os.path.join(d, "capture.pcap"), "replay_speed": 0}
    preset = (scenario.get("sensor") or {}).get("preset", "e1r")
    if preset in scenegen.SPINNING:
        family, model, calibration, _ = scenegen.SPINNING[preset]
        # frames cut behind the sensor, where the simulated turns start (sim/sensor_model.hpp)
        source.update({"family": family, f"{family}_model": model, "metadata": os.path.join(d, calibration), "port": 2368,
                       "cut_azimuth_deg": 180.0})
    return source


def replay_config(scenario, d, tracks, domain, mode, overrides):
    """The daemon's config replaying the capture in d (see run_one for the modes)."""
    m = scenario.get("mounting", {}) or {}
    state = os.path.join(d, "..", "state") if os.path.basename(d) == "learn" else os.path.join(d, "state")
    config = {
        "source": replay_source(scenario, d),
        "mounting": {"height": m.get("height", 5.9), "pitch_deg": m.get("pitch_deg", 20.0),
                     "roll_deg": m.get("roll_deg", 180.0), "yaw_deg": m.get("yaw_deg", 0.0)},
        "preprocess": ({"static_boxes": crop_boxes(scenario), "background": {"enabled": False}} if mode != "learned" else
                       {"static_boxes": [], "background": {"enabled": True, "state_dir": state}}),
        # Tentative tracks are recorded too (marked): the figures are over
        # everything published, the *_confirmed ones over the confirmed tracks.
        "tracking": {"publish_tentative": True},
        "pipeline": {"shedding": "none"},
        "output": {"jsonl": tracks},
        "dds": {"domain_id": domain},
        "log": {"level": "warn"},
    }
    if mode != "boxes":
        config["tracking"]["learned_lanes"] = {"enabled": True, "file": os.path.join(state, "learned-lanes.yaml")}
    merge(config, scenario.get("site") if mode == "boxes" else learned_site(scenario.get("site")))
    apply_overrides(config, overrides)
    return config


def median(v):
    """The median of a sorted list (NaN when empty)."""
    if not v:
        return float("nan")
    k = len(v) // 2
    return float(v[k]) if len(v) % 2 else 0.5 * (v[k - 1] + v[k])


def pooled(results):
    def rmse(key, nkey):
        num = den = 0.0
        for _, r in results:
            n = r["errors"][nkey]["n"]
            if n == 0 or r["errors"][key] is None:
                continue
            num += r["errors"][key] ** 2 * n
            den += n
        return math.sqrt(num / den) if den else float("nan")

    cm = [r["clear_mot"] for _, r in results]
    cc = [r["clear_mot_confirmed"] for _, r in results]
    confirm_frames = sorted(f for _, r in results for f in r["confirmation"]["frames"])
    gt = sum(c["gt"] for c in cm)
    gt_objects = sum(c["gt_objects"] for c in cm)
    cls = [r["classification"] for _, r in results]
    ex = [r["existence"] for _, r in results]
    def reversed_share():  # over the never-moving vehicles' matched frames of every scene
        n = sum(r["errors"]["orientation_vehicle_unmoved_axis_deg"]["n"] for _, r in results)
        k = sum(r["errors"]["vehicle_unmoved_reversed_share"] * r["errors"]["orientation_vehicle_unmoved_axis_deg"]["n"]
                for _, r in results if r["errors"]["vehicle_unmoved_reversed_share"] is not None)
        return k / n if n else float("nan")
    def wmean(key, nkey):
        n = sum(e[nkey] for e in ex)
        return sum(e[key] * e[nkey] for e in ex if e[nkey]) / n if n else float("nan")
    return {
        "pose_rmse_m": rmse("pose_rmse_m", "forward_m"),
        "dimension_rmse_m": rmse("dimension_rmse_m", "length_m"),
        "orientation_rmse_deg": rmse("orientation_rmse_deg", "orientation_deg"),
        "mota": 1.0 - sum(c["fn"] + c["fp"] + c["id_switches"] for c in cm) / gt if gt else float("nan"),
        "mota_confirmed": 1.0 - sum(c["fn"] + c["fp"] + c["id_switches"] for c in cc) / gt if gt else float("nan"),
        "confirm_frames_median": median(confirm_frames),
        "orientation_vehicle_rmse_deg": rmse("orientation_vehicle_rmse_deg", "orientation_vehicle_deg"),
        "orientation_vru_moving_rmse_deg": rmse("orientation_vru_moving_rmse_deg", "orientation_vru_moving_deg"),
        "orientation_vehicle_moved_rmse_deg": rmse("orientation_vehicle_moved_rmse_deg", "orientation_vehicle_moved_deg"),
        "orientation_vehicle_unmoved_axis_rmse_deg": rmse("orientation_vehicle_unmoved_axis_rmse_deg",
                                                          "orientation_vehicle_unmoved_axis_deg"),
        "vehicle_unmoved_reversed_share": reversed_share(),
        "id_switches_per_50_gt_tracks": 50.0 * sum(c["id_switches"] for c in cm) / gt_objects if gt_objects else 0,
        "class_accuracy": sum(c["correct"] for c in cls) / max(1, sum(c["tracks"] for c in cls)),
        "missed_objects": sum(r["objects"]["missed"] for _, r in results),
        "existence_true_mean": wmean("mean_true", "true_tracks"),
        "existence_false_mean": wmean("mean_false", "false_tracks"),
        "false_tracks_confirmed": sum(e.get("false_confirmed", 0) for e in ex),
        # Vehicles' boxes from their first confirmed frame (roadside-eval's
        # box_overlap: 20-40 m from the sensor's foot, BEV IoU >= 0.5), over
        # every scene and over the gantry scenes.
        "vehicle_box_iou_share": box_share(results, lambda r: True),
        "vehicle_box_iou_share_gantry": box_share(results, lambda r: r.get("structure") == "gantry"),
    }


def box_share(results, keep):
    """Good frames over frames of roadside-eval's box_overlap, pooled over the results `keep` selects (NaN without frames)."""
    frames = sum(r["box_overlap"]["frames"] for _, r in results if keep(r))
    good = sum(r["box_overlap"]["good"] for _, r in results if keep(r))
    return good / frames if frames else float("nan")


def meets(v, op, target):
    """A figure against its target; NaN (nothing to score: no false track, no matched pair) meets it."""
    return math.isnan(v) or {"<=": v <= target, ">=": v >= target, "<": v < target, ">": v > target}[op]


def library_name(name):
    """The scenario a run's name comes from: without its '@seed' (--seeds) and '_xN' (--long)."""
    return re.sub(r"(_x\d+)?(@\d+)?$", "", name)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenarios", nargs="*", help="scenario files (instead of a set)")
    ap.add_argument("--scenes", choices=["library", "train", "test"], default="library",
                    help="library: tests/scenarios; train, test: the random scenes of tools/scenegen.py, generated "
                         "into OUT/scenes/SET")
    ap.add_argument("--build", default=os.path.join(root, "build/release"))
    ap.add_argument("--out", default=None,
                    help="keep the outputs (captures, tracks, evaluations) here; by default they go to a temporary "
                         "folder that is removed at the end (a 4-seed run writes about 1.4 GB)")
    ap.add_argument("--json", default=None, help="write the per-scenario and pooled figures here")
    ap.add_argument("--min-hits", type=int, default=10, help="ground truth with fewer lidar returns is not scored")
    ap.add_argument("--check", action="store_true",
                    help="exit 1 if a pooled figure misses its target or a scene's figure its per-scene target")
    ap.add_argument("--strict", action="store_true",
                    help="with --check: assert every target, including those listed in OPEN and PER_SCENE_OPEN")
    ap.add_argument("--seeds", type=int, default=1,
                    help="run each scenario with this many seeds (its own, then +1, +2, ...): the noise, dropouts "
                         "and shake drawn anew, the scene the same; pooled, to tell a change from chance")
    ap.add_argument("--long", type=int, default=1, metavar="CYCLES",
                    help="the long versions: each scenario's moving actors CYCLES times over, one cycle every "
                         "period (duration_s, or longer while an actor is still on its way; see long_version)")
    ap.add_argument("--site", choices=["boxes", "lanes", "learned"], default="boxes",
                    help="boxes: the scene's static objects as crop boxes, its lanes, the background model off; "
                         "lanes: the crop boxes, no lanes or areas, the lanes learned from traffic; "
                         "learned: no crop boxes, areas or lanes, the learned background and lanes on; "
                         "both learn first on a run of the same scene with other noise draws (see run_one)")
    ap.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="override a daemon config key, e.g. tracking.publish_min_existence=0.4 (repeatable)")
    a = ap.parse_args()
    open_targets = {} if a.strict else OPEN
    scene_open = {} if a.strict else PER_SCENE_OPEN
    scratch = None if a.out else tempfile.TemporaryDirectory(prefix="rt-accuracy-")
    out = a.out or scratch.name
    set_name = "the given scenarios" if a.scenarios else f"the {a.scenes} set"
    if a.scenarios:
        scenarios = a.scenarios
    elif a.scenes == "library":
        scenarios = sorted(os.path.join(root, "tests/scenarios", f) for f in os.listdir(os.path.join(root, "tests/scenarios"))
                           if f.endswith(".yaml"))
    else:
        scenarios = scenegen.write_scenes(scenegen.SETS[a.scenes], os.path.join(out, "scenes", a.scenes),
                                          os.path.join(a.build, "tools/sim/roadside-sim"))
    domain = 171 + os.getpid() % 30  # tests use 1-170, tools/soak.sh 201-230
    runs = []
    if a.long > 1:
        os.makedirs(os.path.join(out, "long"), exist_ok=True)
        longs = []
        for path in scenarios:
            sc = long_version(yaml.safe_load(open(path)), a.long)
            copy = os.path.join(out, "long", os.path.splitext(os.path.basename(path))[0] + f"_x{a.long}.yaml")
            with open(copy, "w") as f:
                yaml.safe_dump(sc, f)
            longs.append(copy)
        scenarios = longs
    for path in scenarios:
        runs.append(path)
        for k in range(1, max(1, a.seeds)):
            sc = yaml.safe_load(open(path))
            sc["seed"] = int(sc.get("seed", 0)) + k
            name = os.path.splitext(os.path.basename(path))[0] + f"@{sc['seed']}"
            sc["name"] = name
            os.makedirs(os.path.join(out, "seeds"), exist_ok=True)
            copy = os.path.join(out, "seeds", name + ".yaml")
            with open(copy, "w") as f:
                yaml.safe_dump(sc, f)
            runs.append(copy)
    results = [run_one(a.build, s, out, domain, a.min_hits, a.set, a.site) for s in runs]

    cols = ["pose_rmse_m", "dimension_rmse_m", "orientation_rmse_deg", "mota", "id_switches", "class_accuracy",
            "missed", "ex_true", "ex_false", "mota_conf", "confirm_fr", "box_iou"]
    print(f"{'scenario':24s} " + " ".join(f"{c:>12s}" for c in cols))
    scene_failed, scene_open_missed, per_scene = [], [], {}
    for name, r in results:
        p = pooled([(name, r)])
        vals = [p["pose_rmse_m"], p["dimension_rmse_m"], p["orientation_rmse_deg"], p["mota"],
                r["clear_mot"]["id_switches"], p["class_accuracy"], p["missed_objects"], p["existence_true_mean"],
                p["existence_false_mean"], p["mota_confirmed"], p["confirm_frames_median"], p["vehicle_box_iou_share"]]
        missed = []
        for k, (op, target) in PER_SCENE.items():
            if not meets(p[k], op, target):
                missed.append(k)
                if (library_name(name), k) in scene_open:
                    scene_open_missed.append(f"{name} {k} {p[k]:.3f} (listed at {scene_open[(library_name(name), k)]})")
                else:
                    scene_failed.append(f"{name} {k} {p[k]:.3f}")
        per_scene[name] = dict(p, per_scene_missed=missed)
        print(f"{name:24s} " + " ".join(f"{v:12.3f}" for v in vals) + ("   MISSED: " + ", ".join(missed) if missed else ""))
    total = pooled(results)
    print(f"\npooled over {set_name} ({len(results)} scenes):")
    failed = []
    for k, (op, target) in TARGETS.items():
        v = total[k]
        vacuous = k == "existence_false_mean" and math.isnan(v)  # no false track at all
        ok = vacuous or (not math.isnan(v) and meets(v, op, target))
        failed += [] if ok or k in open_targets else [k]
        status = ("ok (no false track)" if vacuous else "ok") if ok else ("MISSED (open, not asserted: " + OPEN[k] + ")" if k in open_targets else "MISSED")
        print(f"  {k:32s} {v:10.3f}   target {op} {target}   {status}")
    print("the observer's generalisation targets (reported, not asserted):")
    for k, (op, target) in GENERALISATION.items():
        v = total[k]
        status = "no such scene in the set" if math.isnan(v) else ("ok" if meets(v, op, target) else "MISSED")
        print(f"  {k:32s} {v:10.3f}   target {op} {target}   {status}")
    print("vehicle headings split (reported): that move at some time "
          f"{total['orientation_vehicle_moved_rmse_deg']:.2f} deg; never moving (a box shows no front): axis "
          f"{total['orientation_vehicle_unmoved_axis_rmse_deg']:.2f} deg, facing the wrong way in "
          f"{100 * total['vehicle_unmoved_reversed_share']:.1f} % of their frames")
    print("per-scene targets: " + ", ".join(f"{k} {op} {t}" for k, (op, t) in PER_SCENE.items()) +
          f"; met by {sum(1 for v in per_scene.values() if not v['per_scene_missed'])} of {len(per_scene)} scenes")
    if a.json:
        json.dump({"scenarios": dict(results), "per_scene": per_scene, "pooled": total}, open(a.json, "w"), indent=1)
    print(f"outputs in {out}" if a.out else "outputs removed (--out DIR keeps them)")
    open_missed = [k for k in open_targets if k in total and k not in failed]
    if a.check and open_missed:
        print("accuracy: NOT asserted (open, see OPEN in tools/accuracy.py): " + ", ".join(open_missed))
    if a.check and scene_open_missed:
        print("accuracy: per-scene targets NOT asserted (open, see PER_SCENE_OPEN in tools/accuracy.py): " +
              "; ".join(scene_open_missed))
    if a.check and (failed or scene_failed):
        print("accuracy: targets missed: " + ", ".join(failed + scene_failed))
        sys.exit(1)


if __name__ == "__main__":
    main()
