#!/usr/bin/env python3
"""tools/scenegen.py: the fixed train and test sets are disjoint and the same
on every run; every scene loads in the simulator and holds what the protocol
asks (15-30 s, the mounting's ranges, at least MIN_TRACKS actors seen, the
sensor's view and the lanes in its site section); the sets draw both windows,
both mounts, every layout and a Velodyne or Hesai in some scenes; an actor the simulator names as overlapping is
the one dropped.

  python3 tests/accuracy/test_scenegen.py --build build/release
"""
import argparse, os, subprocess, sys, tempfile, unittest

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import scenegen  # noqa: E402

BUILD = os.path.join(ROOT, "build/release")


def read(path):
    with open(path) as f:
        return f.read()


class SceneSets(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sim = os.path.join(BUILD, "tools/sim/roadside-sim")
        cls.tmp = tempfile.TemporaryDirectory(prefix="rt-test-scenegen-")
        cls.paths = {s: scenegen.write_scenes(scenegen.SETS[s], os.path.join(cls.tmp.name, s), cls.sim)
                     for s in ("train", "test")}
        cls.docs = {s: [yaml.safe_load(read(p)) for p in ps] for s, ps in cls.paths.items()}

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_sets_are_fixed_and_disjoint(self):
        self.assertEqual(scenegen.SETS["train"], list(range(1, 13)))
        self.assertEqual(scenegen.SETS["test"], list(range(101, 113)))
        self.assertFalse(set(scenegen.SETS["train"]) & set(scenegen.SETS["test"]))

    def test_same_seed_same_file(self):
        again = scenegen.write_scenes([3, 104], os.path.join(self.tmp.name, "again"), self.sim)
        for path in again:
            first = os.path.join(self.tmp.name, "train" if "seed003" in path else "test", os.path.basename(path))
            self.assertEqual(read(path), read(first), path)

    def test_every_scene_loads_in_the_simulator(self):
        for s, paths in self.paths.items():
            for p in paths:
                r = subprocess.run([self.sim, "--check", p], capture_output=True, text=True)
                self.assertEqual(r.returncode, 0, f"{p}: {r.stderr}")

    def test_every_scene_holds_the_protocol(self):
        for s, docs in self.docs.items():
            for seed, d in zip(scenegen.SETS[s], docs):
                with self.subTest(scene=d["name"]):
                    self.assertRegex(d["name"], rf"^seed{seed:03d}_(straight|junction|parking)$")
                    self.assertEqual(d["seed"], seed)
                    self.assertTrue(15 <= d["duration_s"] <= 30)
                    m = d["mounting"]
                    self.assertTrue(3.0 <= m["height"] <= 10.0)
                    self.assertTrue(0.0 <= m["pitch_deg"] <= 30.0)
                    self.assertIn(m["roll_deg"], (0, 180))
                    self.assertIn(d["sensor"]["preset"], scenegen.PRESETS)
                    self.assertGreaterEqual(scenegen.tracks_seen(d), scenegen.MIN_TRACKS)
                    pre = d["site"]["preprocess"]
                    window = float(d["sensor"].get("window_deg", 120))
                    spread = scenegen.OUSTER_AZIMUTH_SPREAD_DEG if window < 360 and d["sensor"]["preset"].startswith("os") else 0.0
                    self.assertEqual(pre["fov_deg"], window + spread)
                    _, lo, hi = scenegen.PRESETS[d["sensor"]["preset"]]
                    self.assertEqual((pre["min_elevation_deg"], pre["max_elevation_deg"]), (lo, hi))
                    if d["sensor"]["preset"] in scenegen.SPINNING:
                        self.assertEqual(d["sensor"]["window_deg"], 360)
                        self.assertEqual(pre["beam_spacing_deg"], scenegen.SPINNING[d["sensor"]["preset"]][3])
                    self.assertGreaterEqual(len(d["site"]["tracking"]["lanes"]), 2)
                    shake = d["effects"]["shake"]["peak_accel"]
                    self.assertIn(shake, (0.0, 2.0))

    def test_an_actor_the_simulator_names_as_overlapping_is_dropped(self):
        car = {"class": "car", "speed": 8.0, "waypoints": [[-10.0, -1.75], [40.0, -1.75]]}
        doc = {"name": "overlap", "seed": 1, "duration_s": 5, "actors": [
            dict(car, id=1), dict(car, id=2, start_s=0.2),  # the second drives into the first
            {"id": 3, "class": "pedestrian", "speed": 1.2, "waypoints": [[5.0, 8.0], [15.0, 8.0]]}]}
        path = os.path.join(self.tmp.name, "overlap.yaml")
        with open(path, "w") as f:
            yaml.safe_dump(doc, f)
        r = subprocess.run([self.sim, "--check", path], capture_output=True, text=True)
        self.assertEqual(r.returncode, 1)
        self.assertRegex(r.stderr, scenegen.OVERLAP)
        kept = scenegen.checked(doc, self.sim, 1)
        self.assertEqual([a["id"] for a in kept["actors"]], [1, 3])

    def test_the_spinning_draw_changes_only_the_sensor(self):
        """The sensor's own stream: the scene's stream is drawn from the same
        way whether the seed's sensor is spinning or not (the other draws of
        the seed stay); about a third of the seeds get a spinning sensor."""
        import random
        presets = [scenegen.spinning_preset(seed) for seed in range(1, 301)]
        self.assertTrue(80 <= sum(p is not None for p in presets) <= 120)
        self.assertEqual({p for p in presets if p}, set(scenegen.SPINNING))
        for seed in (1, 5, 101):
            a, b = random.Random(f"roadside-scene-{seed}"), random.Random(f"roadside-scene-{seed}")
            spin, _ = scenegen.draw_sensor(a, "vlp-16")
            ouster, _ = scenegen.draw_sensor(b)
            self.assertEqual(spin, {"preset": "vlp-16", "window_deg": 360})
            self.assertNotIn(ouster["preset"], scenegen.SPINNING)
            self.assertEqual(a.getstate(), b.getstate())

    def test_the_sets_draw_every_kind(self):
        for s, docs in self.docs.items():
            with self.subTest(set=s):
                self.assertEqual({d["sensor"].get("window_deg", 120) for d in docs}, {120, 360})
                self.assertEqual({d["name"].split("_")[1] for d in docs}, {"straight", "junction", "parking"})
                self.assertIn(2.0, {d["effects"]["shake"]["peak_accel"] for d in docs})
                self.assertGreater(len({d["sensor"]["preset"] for d in docs}), 2)
                # a Velodyne or Hesai in some scenes, an Ouster or e1r in most
                spinning = sum(d["sensor"]["preset"] in scenegen.SPINNING for d in docs)
                self.assertTrue(1 <= spinning <= len(docs) // 2, spinning)
                # the mount is told in the file's first line: "... deg x 2048, pole 5.7 m pitch ..."
                mounts = {read(p).split("\n")[0].split(": ", 1)[1].split(", ")[1].split()[0] for p in self.paths[s]}
                self.assertEqual(mounts, {"pole", "gantry"})


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=BUILD)
    a, rest = ap.parse_known_args()
    BUILD = a.build
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
