#!/usr/bin/env python3
"""Seed corpus for the fuzz targets, cut at fuzz time from the shared captures
($RT_DATA_DIR, by default ../shared/data) -- nothing is copied into the repository.

usage: make-seeds.py OUT_DIR [DATA_DIR]
Each seed starts with the selector byte its target reads (profile / model),
followed by a few real packets; pcap seeds are the first records of captures.
"""
import os
import struct
import sys


def udp_payloads(path, limit):
    """UDP payloads of an Ethernet/IPv4 classic pcap (stdlib only)."""
    out = []
    with open(path, "rb") as f:
        data = f.read()
    magic = struct.unpack("<I", data[:4])[0]
    if magic not in (0xA1B2C3D4, 0xA1B23C4D):
        return out
    off = 24
    while off + 16 <= len(data) and len(out) < limit:
        incl = struct.unpack("<I", data[off + 8:off + 12])[0]
        pkt = data[off + 16:off + 16 + incl]
        off += 16 + incl
        if len(pkt) < 42 or pkt[12:14] != b"\x08\x00" or pkt[23] != 17:
            continue
        ihl = (pkt[14] & 0x0F) * 4
        out.append(pkt[14 + ihl + 8:])
    return out


def pcap_head(path, records):
    """The global header and the first records of a capture."""
    with open(path, "rb") as f:
        data = f.read()
    off = 24
    for _ in range(records):
        if off + 16 > len(data):
            break
        off += 16 + struct.unpack("<I", data[off + 8:off + 12])[0]
    return data[:off]


def main():
    out = sys.argv[1]
    root = sys.argv[2] if len(sys.argv) > 2 else os.environ.get("RT_DATA_DIR") or os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data")
    if not os.path.isdir(root):
        print(f"make-seeds: no shared data at {root}; targets start from an empty corpus")
        return
    seeds = {"fuzz_ouster": [], "fuzz_velodyne": [], "fuzz_hesai": [], "fuzz_pcap": [], "fuzz_metadata": []}
    # Ouster: selector = profile index (0 LEGACY, 1 RNG19, 2 RNG19 DUAL, 3 RNG15).
    ouster = [("ouster-sdk/OS-1-32-G_v2.1.1_1024x10.pcap", 0), ("ouster-sdk/OS-2-128-U1_v2.3.0_1024x10.pcap", 1),
              ("ouster-sdk/OS-0-32-U1_v2.2.0_1024x10.pcap", 2), ("ouster-sdk/OS-0-128-U1_v2.3.0_1024x10.pcap", 3)]
    for rel, sel in ouster:
        p = os.path.join(root, rel)
        if os.path.exists(p):
            pk = [x for x in udp_payloads(p, 4) if len(x) > 100]
            # The fuzz decoder has 16 beams: keep the packet size but real bytes.
            seeds["fuzz_ouster"].append(bytes([sel]) + b"".join(pk[:2]))
    velo = [("nebula/velodyne_vlp16/DERIVED_velodyne_vlp16_from_bag.pcap", 0),
            ("nebula/velodyne_vlp32c/DERIVED_velodyne_vlp32c_from_bag.pcap", 1),
            ("rust-lidar-utils/velodyne_vlp32.pcap", 2), ("nebula/velodyne_vls128/DERIVED_velodyne_vls128_from_bag.pcap", 3)]
    for rel, sel in velo:
        p = os.path.join(root, rel)
        if os.path.exists(p):
            pk = [x for x in udp_payloads(p, 8) if len(x) == 1206]
            seeds["fuzz_velodyne"].append(bytes([sel]) + b"".join(pk[:3]))
    hesai = ["hesai_pandar40p", "hesai_pandar64", "hesai_pandarqt64", "hesai_pandarqt128", "hesai_pandarxt16",
             "hesai_pandarxt32", "hesai_pandarxt32m"]
    for sel, name in enumerate(hesai):
        p = os.path.join(root, "nebula", name, f"DERIVED_{name}_from_bag.pcap")
        if os.path.exists(p):
            seeds["fuzz_hesai"].append(bytes([sel]) + b"".join(udp_payloads(p, 3)))
    for rel in ["rust-lidar-utils/velodyne_vlp16.pcap", "nebula/velodyne_vlp16/DERIVED_velodyne_vlp16_from_bag.pcap"]:
        p = os.path.join(root, rel)
        if os.path.exists(p):
            seeds["fuzz_pcap"].append(pcap_head(p, 4))
    ng = os.path.join(root, "velocity-report-hesai40p/sample_packet.pcapng")
    if os.path.exists(ng):
        seeds["fuzz_pcap"].append(open(ng, "rb").read())
    for sel, rel in [(0, "ouster-sdk/OS-0-32-U1_v2.2.0_1024x10.json"), (0, "rust-lidar-utils/ouster_example.json"),
                     (1, "nebula/velodyne_vlp16/VLP16.yaml"), (2, "nebula/hesai_pandarxt16/PandarXT16.csv")]:
        p = os.path.join(root, rel)
        if os.path.exists(p):
            seeds["fuzz_metadata"].append(bytes([sel]) + open(p, "rb").read())
    seeds["fuzz_metadata"].append(b"\x03VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 1\nDATA ascii\n1 2 3\n")
    # The configuration parser: the project's own commented configs.
    config_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config")
    seeds["fuzz_config"] = [open(os.path.join(config_dir, f), "rb").read()
                            for f in sorted(os.listdir(config_dir)) if f.endswith(".yaml")]
    for target, items in seeds.items():
        d = os.path.join(out, target)
        os.makedirs(d, exist_ok=True)
        for i, s in enumerate(items):
            with open(os.path.join(d, f"seed_{i:02d}"), "wb") as f:
                f.write(s)
        print(f"{target}: {len(items)} seeds")


if __name__ == "__main__":
    main()
