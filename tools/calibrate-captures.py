#!/usr/bin/env python3
"""roadside-calibrate on every real capture in $RT_DATA_DIR, by default ../shared/data (read in place).

One line per recording: the fitted mounting and the residuals, or why it was
not levelled (the tool's reason). The decoder parameters are those of the
ingest tests (each folder's SOURCE.txt). No roll hint is given: these sensors'
mountings are not documented, so the tool takes the best-supported plane below
the sensor. --full prints every fragment.

  tools/calibrate-captures.py --build build/release [--data ../shared/data] [--full]
"""
import argparse, os, subprocess, sys

import yaml

OUSTER = [
    ("ouster-sdk/OS-0-128-U1_v2.3.0_1024x10.pcap", "ouster-sdk/OS-0-128-U1_v2.3.0_1024x10.json"),
    ("ouster-sdk/OS-0-32-U1_v2.2.0_1024x10.pcap", "ouster-sdk/OS-0-32-U1_v2.2.0_1024x10.json"),
    ("ouster-sdk/OS-1-128_v2.3.0_1024x10_lb_n3.pcap", "ouster-sdk/OS-1-128_v2.3.0_1024x10.json"),
    ("ouster-sdk/OS-1-32-G_v2.1.1_1024x10.pcap", "ouster-sdk/OS-1-32-G_v2.1.1_1024x10.json"),
    ("ouster-sdk/OS-1-64_1024x10_fw20.pcap", "ouster-sdk/OS-1-64_sensor_config_reduced.json"),
    ("ouster-sdk/OS-2-128-U1_v2.3.0_1024x10.pcap", "ouster-sdk/OS-2-128-U1_v2.3.0_1024x10.json"),
    ("ouster-sdk/OS-2-32-U0_v2.0.0_1024x10.pcap", "ouster-sdk/OS-2-32-U0_v2.0.0_1024x10.json"),
    ("rust-lidar-utils/ouster_example.pcap", "rust-lidar-utils/ouster_example.json"),
]
VELODYNE = [  # pcap, calibration, model, extra arguments
    ("rust-lidar-utils/velodyne_vlp16.pcap", "velodyne-calibration-ros-drivers/VLP16db.yaml", "VLP16", ["--cut-azimuth", "260"]),
    ("rust-lidar-utils/velodyne_vlp32.pcap", "velodyne-calibration-ros-drivers/32db.yaml", "HDL32E", []),
    ("nebula/velodyne_vlp16/DERIVED_velodyne_vlp16_from_bag.pcap", "nebula/velodyne_vlp16/VLP16.yaml", "VLP16",
     ["--min-range", "0.3", "--max-range", "300"]),
    ("nebula/velodyne_vlp32c/DERIVED_velodyne_vlp32c_from_bag.pcap", "nebula/velodyne_vlp32c/VLP32.yaml", "VLP32C", ["--cut-azimuth", "180"]),
    ("nebula/velodyne_vls128/DERIVED_velodyne_vls128_from_bag.pcap", "nebula/velodyne_vls128/VLS128.yaml", "VLS128",
     ["--min-range", "0.3", "--max-range", "300"]),
]
HESAI = [  # folder, model, calibration, min range, max range
    ("hesai_pandar40p", "Pandar40P", "Pandar40P.csv", 0.3, 200),
    ("hesai_pandar64", "Pandar64", "Pandar64.csv", 0.3, 200),
    ("hesai_pandarqt64", "PandarQT64", "PandarQT64.csv", 0.1, 60),
    ("hesai_pandarqt128", "PandarQT128", "PandarQT128.csv", 0.3, 300),
    ("hesai_pandarxt16", "PandarXT16", "PandarXT16.csv", 0.05, 120),
    ("hesai_pandarxt32", "PandarXT32", "PandarXT32.csv", 0.05, 120),
    ("hesai_pandarxt32m", "PandarXT32M", "PandarXT32M.csv", 0.5, 300),
]


def recordings(data):
    for pcap, meta in OUSTER:
        yield pcap, ["--family", "ouster", "--pcap", os.path.join(data, pcap), "--metadata", os.path.join(data, meta)]
    for pcap, cal, model, extra in VELODYNE:
        yield pcap, ["--family", "velodyne", "--velodyne-model", model, "--pcap", os.path.join(data, pcap),
                     "--metadata", os.path.join(data, cal)] + extra
    for folder, model, cal, lo, hi in HESAI:
        pcap = f"nebula/{folder}/DERIVED_{folder}_from_bag.pcap"
        yield pcap, ["--family", "hesai", "--hesai-model", model, "--pcap", os.path.join(data, pcap),
                     "--metadata", os.path.join(data, "nebula", folder, cal), "--min-range", str(lo), "--max-range", str(hi)]
    d = os.path.join(data, "velocity-report-hesai40p")
    yield "velocity-report-hesai40p/sample_packet.pcapng", ["--family", "hesai", "--hesai-model", "Pandar40P", "--port", "2369",
                                                            "--pcap", os.path.join(d, "sample_packet.pcapng"),
                                                            "--metadata", os.path.join(d, "Pandar40P_Angle Correction File.csv")]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/release")
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--data", default=os.environ.get("RT_DATA_DIR") or os.path.join(root, "..", "shared", "data"))
    ap.add_argument("--full", action="store_true", help="print every fragment")
    a = ap.parse_args()
    if not os.path.isdir(a.data):
        print(f"SKIPPED: no shared data at {a.data}")
        return 0
    cal = os.path.join(os.path.abspath(a.build), "tools/calibrate/roadside-calibrate")
    levelled = 0
    for name, args in recordings(a.data):
        if not os.path.exists(args[args.index("--pcap") + 1]):
            print(f"{name}: absent, skipped")
            continue
        p = subprocess.run([cal] + args, capture_output=True, text=True)
        if a.full:
            print(p.stdout, end="")
        if p.returncode != 0:
            print(f"{name}: NOT LEVELLED ({p.stderr.strip()})")
            continue
        levelled += 1
        m = yaml.safe_load(p.stdout)["mounting"]
        lv = yaml.safe_load("\n".join(l[2:] for l in p.stdout.splitlines() if l.startswith("# levelling") or l.startswith("#   ")))["levelling"]
        frames = next(l for l in p.stdout.splitlines() if l.startswith("# frames"))
        sect = [l for l in p.stdout.splitlines() if l.startswith("#     - ")]
        few = sum("too few" in l for l in sect)
        worst = max((abs(yaml.safe_load(l[8:])["mean_m"]) for l in sect if "too few" not in l), default=float("nan"))
        for w in [l for l in p.stdout.splitlines() if l.startswith("# WARNING")]:
            print(f"{name}: {w[2:]}")
        print(f"{name}: height {m['height']:.3f} m, roll {m['roll_deg']:.2f}, pitch {m['pitch_deg']:.2f} deg; "
              f"ground rms {lv['ground_rms_m']:.4f} m over {lv['ground_points']} points, span {lv['ground_azimuth_span_deg']} deg, r50/r90 {lv['ground_extent_m']['r50']}/{lv['ground_extent_m']['r90']} m; {len(sect) - few} sectors "
              f"(worst mean offset {worst:.3f} m), {few} with too few points; {frames[2:]}")
    print(f"levelled {levelled} recordings")
    return 0


if __name__ == "__main__":
    sys.exit(main())
