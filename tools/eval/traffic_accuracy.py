#!/usr/bin/env python3
"""Traffic measures over a set of scenes: simulator -> daemon -> roadside-eval --traffic.

For each scene the simulator writes a capture and its ground truth, the
daemon replays it and records its object lists (as tools/accuracy.py does),
and roadside-eval scores the traffic measures of the recorded tracks against
those of the simulator's exact boxes (src/eval/traffic_eval.hpp): counts and
turning movements, speeds, occupancy, queues, headways, and the events.

The zones: a scene's own `site.traffic` section when it has one (the traffic
scenes of the library); otherwise they are made from its `site.tracking.lanes`:
per lane, a directed lane zone 16 m long and a count line across it, placed on
the lane's centre line where it passes nearest to a point 12 m ahead of the
sensor (inside every sensor's view).

  tools/eval/traffic_accuracy.py                       # the library (tests/scenarios and tests/scenarios/traffic)
  tools/eval/traffic_accuracy.py --scenes test         # the random test scenes (seeds 101-112)
  tools/eval/traffic_accuracy.py tests/scenarios/traffic/red_light.yaml --out /tmp/tr
  tools/eval/traffic_accuracy.py --reuse --out /tmp/tr # score the outputs already in --out again
"""
import argparse, json, math, os, subprocess, sys, tempfile

import yaml

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import accuracy  # noqa: E402
import scenegen  # noqa: E402

VIEW_POINT = (12.0, 0.0)  # [m] base frame
ZONE_HALF = 8.0           # [m] half the length of a made lane zone


def zones_from_lanes(lanes):
    """A traffic section from tracking.lanes: a lane zone and a count line per lane."""
    lines, zones = [], []
    for k, lane in enumerate(lanes or []):
        v = lane["vertices"]
        h = math.radians(lane.get("heading_deg", 0.0))
        ux, uy = math.cos(h), math.sin(h)
        nx, ny = -uy, ux
        cx = sum(p[0] for p in v) / len(v)
        cy = sum(p[1] for p in v) / len(v)
        along = [(p[0] - cx) * ux + (p[1] - cy) * uy for p in v]
        across = [(p[0] - cx) * nx + (p[1] - cy) * ny for p in v]
        a0, a1 = min(along), max(along)
        n0, n1 = min(across), max(across)
        if a1 - a0 < 2 * ZONE_HALF:
            continue
        s = (VIEW_POINT[0] - cx) * ux + (VIEW_POINT[1] - cy) * uy
        s = min(max(s, a0 + ZONE_HALF), a1 - ZONE_HALF)
        px, py = cx + s * ux, cy + s * uy
        corner = lambda a, n: [round(px + a * ux + n * nx, 3), round(py + a * uy + n * ny, 3)]
        zones.append({"name": f"lane_{k}", "kind": "lane", "directed": True, "heading_deg": lane.get("heading_deg", 0.0),
                      "vertices": [corner(-ZONE_HALF, n0), corner(ZONE_HALF, n0), corner(ZONE_HALF, n1),
                                   corner(-ZONE_HALF, n1)]})
        lines.append({"name": f"line_{k}", "from": corner(0.0, n0), "to": corner(0.0, n1),
                      "heading_deg": lane.get("heading_deg", 0.0)})
    return {"intervals_s": [60], "lines": lines, "zones": zones}


def traffic_section(scenario):
    site = scenario.get("site") or {}
    if site.get("traffic"):
        return site["traffic"]
    return zones_from_lanes((site.get("tracking") or {}).get("lanes"))


def score(build, path, out, min_hits):
    name = os.path.splitext(os.path.basename(path))[0]
    d = os.path.join(out, name)
    section = traffic_section(yaml.safe_load(open(path)))
    if not section["zones"] and not section.get("lines"):
        return name, None
    cfg = os.path.join(d, "traffic.yaml")
    with open(cfg, "w") as f:
        yaml.safe_dump({"traffic": section}, f)
    js = os.path.join(d, "traffic.json")
    table = subprocess.run([f"{build}/tools/eval/roadside-eval", "--tracks", os.path.join(d, "tracks.jsonl"), "--truth",
                            os.path.join(d, "ground_truth.jsonl"), "--min-hits", str(min_hits), "--traffic", cfg,
                            "--traffic-json", js], check=True, capture_output=True, text=True).stdout
    with open(os.path.join(d, "traffic.txt"), "w") as f:
        f.write(table)
    return name, json.load(open(js))


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenarios", nargs="*", help="scenario files (instead of a set)")
    ap.add_argument("--scenes", choices=["library", "train", "test"], default="library")
    ap.add_argument("--build", default=os.path.join(root, "build/release"))
    ap.add_argument("--out", default=None, help="keep every output here (default: a temporary folder)")
    ap.add_argument("--min-hits", type=int, default=10)
    ap.add_argument("--reuse", action="store_true", help="score the captures and recordings already in --out")
    ap.add_argument("--verbose", action="store_true", help="print every scene's full table")
    a = ap.parse_args()
    scratch = None if a.out else tempfile.TemporaryDirectory(prefix="rt-traffic-")
    out = a.out or scratch.name
    if a.scenarios:
        scenarios = a.scenarios
    elif a.scenes == "library":  # the tracking scenes, then the traffic scenes
        scenarios = []
        for sub in ("tests/scenarios", "tests/scenarios/traffic"):
            lib = os.path.join(root, sub)
            scenarios += sorted(os.path.join(lib, f) for f in os.listdir(lib) if f.endswith(".yaml"))
    else:
        scen_dir = os.path.join(out, "scenes", a.scenes)
        if a.reuse and os.path.isdir(scen_dir):
            scenarios = sorted(os.path.join(scen_dir, f) for f in os.listdir(scen_dir) if f.endswith(".yaml"))
        else:
            scenarios = scenegen.write_scenes(scenegen.SETS[a.scenes], scen_dir,
                                              os.path.join(a.build, "tools/sim/roadside-sim"))
    domain = 171 + os.getpid() % 30
    totals = {"checked": 0, "met": 0, "events_true": 0, "events_missed": 0, "events_false": 0}
    for path in scenarios:
        if not a.reuse:
            accuracy.run_one(a.build, path, out, domain, a.min_hits)
        name, s = score(a.build, path, out, a.min_hits)
        if s is None:
            print(f"{name:28s} no lanes and no traffic section: not scored")
            continue
        for k in totals:
            totals[k] += s[k]
        missed = [r for r in s["rows"] if r["tolerance"] is not None and not r["ok"]]
        print(f"{name:28s} targets met {s['met']:3d} of {s['checked']:3d}; events {s['events_true']} true, "
              f"{s['events_missed']} missed, {s['events_false']} false")
        for r in missed:
            m = "none" if r["measured"] is None else f"{r['measured']:.2f}"
            print(f"    MISSED {r['zone']} {r['measure']} {r['class']}: truth {r['truth']:.2f}, measured {m} "
                  f"(target ±{r['tolerance']:g})")
        for e in s["events"]:
            if not e["ok"]:
                f = lambda v: "none" if v is None else f"{v:.2f}"
                print(f"    EVENT {e['kind']}: truth t={f(e['truth_t'])} value={f(e['truth_value'])}, measured "
                      f"t={f(e['measured_t'])} value={f(e['measured_value'])} at ({e['x']:.1f}, {e['y']:.1f})")
        if a.verbose:
            print(open(os.path.join(out, name, "traffic.txt")).read())
    print(f"\nover {len(scenarios)} scenes: targets met {totals['met']} of {totals['checked']}; events "
          f"{totals['events_true']} true, {totals['events_missed']} missed, {totals['events_false']} false")


if __name__ == "__main__":
    main()
