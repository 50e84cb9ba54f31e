#!/usr/bin/env python3
"""Levelling over the random scenes: roadside-calibrate against the truth.

For every scene of a set (tools/scenegen.py) the simulator writes the capture,
roadside-calibrate fits the mounting from it, and the fitted height, roll and
pitch are compared with the scene's `mounting:` section (the truth). Prints
one line a scene and the worst errors; --check exits 1 when any scene misses
the tolerance (0.05 m, 0.1 deg by default).

  tools/calibrate-scenes.py --set test --build build/release --check
  tools/calibrate-scenes.py --set train --hint      # with the configured roll as the 0/180 hint
"""
import argparse, os, subprocess, sys, tempfile

import yaml


def wrap(a):
    while a > 180.0:
        a -= 360.0
    while a <= -180.0:
        a += 360.0
    return a


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--set", choices=["train", "test"], required=True)
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--work", help="folder for the scenes and captures (default: a temporary one)")
    ap.add_argument("--hint", action="store_true", help="pass the true roll as --roll-hint (default: no hint)")
    ap.add_argument("--duration", type=float, help="override the scenes' duration [s]")
    ap.add_argument("--tol-height", type=float, default=0.05)
    ap.add_argument("--tol-deg", type=float, default=0.1)
    ap.add_argument("--check", action="store_true", help="exit 1 when a scene misses the tolerance")
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    build = os.path.abspath(a.build)
    sim = os.path.join(build, "tools/sim/roadside-sim")
    cal = os.path.join(build, "tools/calibrate/roadside-calibrate")
    work = a.work or tempfile.mkdtemp(prefix="calibrate-scenes-")
    scenes = os.path.join(work, a.set)
    os.makedirs(scenes, exist_ok=True)
    subprocess.run([sys.executable, os.path.join(root, "tools/scenegen.py"), "--set", a.set, "--out", scenes, "--build", build],
                   check=True, stdout=subprocess.DEVNULL)
    rows, bad = [], 0
    print(f"{'scene':24} {'sensor':14} {'shake':>5} {'height':>7} {'roll':>7} {'pitch':>6} | {'dh [m]':>8} {'droll':>8} {'dpitch':>8} "
          f"{'rms [m]':>7} {'sd p/r [deg]':>13}")
    for name in sorted(f for f in os.listdir(scenes) if f.endswith(".yaml")):
        path = os.path.join(scenes, name)
        doc = yaml.safe_load(open(path))
        m = doc["mounting"]
        out = os.path.join(work, a.set + "-" + name[:-5])
        cmd = [sim, path, out]
        if a.duration:
            cmd += ["--duration", str(a.duration)]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        cmd = [cal, "--pcap", os.path.join(out, "capture.pcap"), "--metadata", os.path.join(out, "metadata.json"),
               "--family", "ouster", "--yaw", str(m.get("yaw_deg", 0.0))]
        if a.hint:
            cmd += ["--roll-hint", str(m.get("roll_deg", 0.0))]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            print(f"{name[:-5]:24} NOT LEVELLED: {p.stderr.strip()}")
            bad += 1
            continue
        frag = yaml.safe_load(p.stdout)["mounting"]
        levelling = yaml.safe_load("\n".join(l[2:] for l in p.stdout.splitlines() if l.startswith("#   ") or l.startswith("# levelling")))
        lv = levelling.get("levelling", {}) if isinstance(levelling, dict) else {}
        dh = frag["height"] - m["height"]
        dr = wrap(frag["roll_deg"] - m.get("roll_deg", 0.0))
        dp = frag["pitch_deg"] - m.get("pitch_deg", 0.0)
        ok = abs(dh) <= a.tol_height and abs(dr) <= a.tol_deg and abs(dp) <= a.tol_deg
        bad += not ok
        shake = doc.get("effects", {}).get("shake", {}).get("peak_accel", 0.0)
        spread = lv.get("frame_spread", {})
        sensor = f"{doc['sensor']['preset']} {doc['sensor'].get('window_deg', '')}"
        print(f"{name[:-5]:24} {sensor:14} {shake:5.1f} {m['height']:7.2f} {m.get('roll_deg', 0):7.1f} {m.get('pitch_deg', 0):6.1f} | "
              f"{dh:+8.4f} {dr:+8.4f} {dp:+8.4f} {lv.get('ground_rms_m', float('nan')):7.4f} "
              f"{spread.get('pitch_deg', float('nan')):6.3f}/{spread.get('roll_deg', float('nan')):6.3f}{'' if ok else '  MISSED'}")
        rows.append((abs(dh), abs(dr), abs(dp)))
    if rows:
        print(f"worst: height {max(r[0] for r in rows):.4f} m, roll {max(r[1] for r in rows):.4f} deg, pitch {max(r[2] for r in rows):.4f} deg "
              f"over {len(rows)} scenes; {bad} missed the tolerance ({a.tol_height} m, {a.tol_deg} deg)")
    return 1 if (a.check and bad) else 0


if __name__ == "__main__":
    sys.exit(main())
