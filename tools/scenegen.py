#!/usr/bin/env python3
"""Random scenes for the generalisation protocol: one seed, one scenario YAML.

Every draw comes from the seed (random.Random of "roadside-scene-SEED"), so a
seed gives the same file on any machine. A scene is drawn in this order:

  sensor    os1-32, os1-64, os1-128 (45 deg vertical), os0-128 (90 deg) with a
            120 deg window or the full 360 deg at 1024 or 2048 columns; or e1r
            (120 x 90 deg). Then, in a third of the scenes, a Velodyne vlp-16
            (+-15 deg), vlp-32c (-25..+15 deg) or a Hesai pandar64
            (-25..+15 deg) instead, spinning a full turn: chosen per seed from
            a stream of its own (random.Random(seed * 7919 + 17)), the
            Ouster's draws still made, so every other draw of the scene is
            what it is with the Ouster (the road's placement and the traffic
            still follow the view). 10 Hz, 30 m.
  mounting  on a pole beside the road (its foot beyond the sidewalk, height
            3-10 m) or, in a third of the scenes, on a gantry over it (its foot
            between the outer lanes, 5.5-10 m: the trucks pass below); pitch
            0-30 deg, roll 0 or 180 deg, yaw -40..40 deg.
  layout    straight: one road at a random angle and offset, 1 or 2 lanes each
            way, driving on the right; junction: a second road (one lane each
            way) crossing it at right angles; parking: a row of parked cars
            (parallel or perpendicular) between the bike lane and the sidewalk
            of one side. Every road has a bike lane and a sidewalk each side.
            The offset is chosen so that each lane runs 12 m or more through
            the view (View, Road.seen_span); where no offset does, the mounting is
            drawn anew.
  traffic   2-4 vehicles a lane (one more in scenes over 22 s): cars, trucks
            and motorcycles (7 : 1.5 : 1.5) at 6-15 m/s; 0-2 cyclists in each
            bike lane; 2-5 pedestrians on the sidewalks of each road; with
            probability 0.6 a group of 3-5 walking together whose 1-2 inner
            members turn and cross the road; where the road has two lanes each
            way, and in half of the other scenes, a truck in the lane nearest
            the sensor passes a car in a farther lane (of its direction where
            there is one) in the middle of the view: the truck hides it.
  props     0-3 poles and 0-3 trees on the verges and, in half of the scenes,
            a wall behind a sidewalk, each where the sensor sees its foot.
  shake     2 m/s^2 pole shake in a quarter of the scenes, none in the others.
  duration  15-30 s.

Actors are placed one after another: each is tried at up to 12 start times
(vehicles) and kept at the first where its footprint, widened by MARGIN, never
meets one already placed (sampled every 0.05 s as the simulator does), or
dropped. The simulator's own loader then checks the file (roadside-sim
--check); when it still finds two actors overlapping it names them, the later
of the first pair named is dropped and the file checked again. A scene whose
traffic is seen for TRACK_MIN_SEEN_S by fewer than MIN_TRACKS actors is drawn
anew: its traffic up to five times, then its sensor, mounting and layout (a
view too thin for traffic: a 9.7 m pole pitched 2 deg with a 45 deg sensor
sees a ring 21-29 m away).

The site section holds what an operator configures for the sensor and the
road: preprocess (horizontal field of view, elevation limits, beam spacing
-- a spinning preset's as the daemon derives it from the calibration file,
the median gap between elevations --, range) and tracking.lanes (the lanes with their direction; a junction's box is
not mapped). Coordinates are drawn in the sensor's view (x along its yaw) and
rotated by the yaw into the base frame.

  tools/scenegen.py --set train --out DIR     # seeds 1-12 (the training set)
  tools/scenegen.py --set test --out DIR      # seeds 101-112 (never tuned on)
  tools/scenegen.py --seed 7 --out DIR        # one scene
"""
import argparse, math, os, random, re, subprocess, sys, tempfile

import yaml

SETS = {"train": list(range(1, 13)), "test": list(range(101, 113))}

PRESETS = {  # beams, lowest and highest elevation [deg]
    "os1-32": (32, -22.5, 22.5), "os1-64": (64, -22.5, 22.5), "os1-128": (128, -22.5, 22.5), "os0-128": (128, -45.0, 45.0),
    "e1r": (128, -45.0, 45.0),
    "vlp-16": (16, -15.0, 15.0), "vlp-32c": (32, -25.0, 15.0), "pandar64": (64, -24.879, 14.9),
}
# The Velodyne and Hesai presets: the daemon's source family and model, the
# sensor file roadside-sim writes next to the capture, and the beam spacing
# the daemon derives from it (the median gap between distinct elevations,
# ingest/sensor_view.cpp) [deg].
SPINNING = {
    "vlp-16": ("velodyne", "VLP16", "calibration.yaml", 2.0),
    "vlp-32c": ("velodyne", "VLP32C", "calibration.yaml", 0.334),
    "pandar64": ("hesai", "Pandar64", "angle_correction.csv", 0.171),
}
SPINNING_SHARE = 1.0 / 3.0  # of the sensor draws
# roadside-sim's Ouster presets look each beam up to 4.2 deg off its column's
# azimuth (sim/sensor_model.cpp, as the metadata's beam_azimuth_angles say):
# the rays of a window span this much more than the window.
OUSTER_AZIMUTH_SPREAD_DEG = 8.4
RANGE_M = 30.0
GANTRY_MIN_HEIGHT_M = 5.5  # a gantry clears the trucks (3.8 m) below it
LANE_W, BIKE_W, SIDEWALK_W, VERGE_W = 3.5, 1.5, 2.5, 1.2
PARALLEL_W, PERPENDICULAR_W = 2.4, 5.4
MIN_LANE_SEEN_M = 12.0  # each lane runs at least this far through the view
ENTRY_M = 8.0           # vehicles enter and leave this far outside the view
DT = 0.05               # [s] the simulator's collision sampling
MARGIN = 0.2            # [m] footprints widened by this on each side when placing
MIN_TRACKS = 10         # actors seen for TRACK_MIN_SEEN_S or more
TRACK_MIN_SEEN_S = 2.0
SIZES = {"car": (4.6, 1.85, 1.5), "truck": (10.0, 2.5, 3.6), "motorcycle": (2.2, 0.8, 1.5),
         "cyclist": (1.8, 0.6, 1.75), "pedestrian": (0.6, 0.6, 1.75)}


class View:
    """What the sensor sees, in the view frame (the base frame turned by -yaw)."""

    def __init__(self, height, pitch_deg, roll_deg, window_deg, min_el_deg, max_el_deg):
        p, r = math.radians(pitch_deg), math.radians(roll_deg)
        self.h, self.cp, self.sp, self.cr, self.sr = height, math.cos(p), math.sin(p), math.cos(r), math.sin(r)
        self.half_win = math.radians(window_deg / 2 - 2.0) if window_deg < 360 else None
        self.el_lo, self.el_hi = math.radians(min_el_deg + 0.3), math.radians(max_el_deg - 0.3)

    def sees(self, x, y, z):
        vx, vy, vz = x, y, z - self.h
        # p_sensor = (Ry(pitch) Rx(roll))^T (p - t), core/mounting.hpp
        xs = self.cp * vx - self.sp * vz
        ys = self.sp * self.sr * vx + self.cr * vy + self.cp * self.sr * vz
        zs = self.sp * self.cr * vx - self.sr * vy + self.cp * self.cr * vz
        rh = math.hypot(xs, ys)
        rng = math.hypot(rh, zs)
        if rng < 1.0 or rng > RANGE_M - 1.0:
            return False
        if self.half_win is not None and abs(math.atan2(ys, xs)) > self.half_win:
            return False
        return self.el_lo <= math.atan2(zs, rh) <= self.el_hi


class Road:
    """A straight road: centre line c + t d, lanes at offsets along the left normal n."""

    def __init__(self, c, angle, per_dir):
        self.c, self.angle = c, angle
        self.d = (math.cos(angle), math.sin(angle))
        self.n = (-self.d[1], self.d[0])
        # (offset, direction): +1 along d on the right, -1 on the left
        self.lanes = [(-(k + 0.5) * LANE_W, 1) for k in range(per_dir)] + [((k + 0.5) * LANE_W, -1) for k in range(per_dir)]
        self.half = per_dir * LANE_W
        self.parking = {1: 0.0, -1: 0.0}  # width of the parking strip on each side (side +1 = left)
        self.seen = (0.0, 0.0)     # first and last t the sensor sees on any lane (set by place_road / cross_road)
        self.extent = (-40.0, 40.0)  # t where the traffic enters and leaves
        self.gap = None  # (t0, t1) of a junction box on this road

    def at(self, t, off):
        return (self.c[0] + t * self.d[0] + off * self.n[0], self.c[1] + t * self.d[1] + off * self.n[1])

    def bike(self, side):
        return side * (self.half + BIKE_W / 2)

    def parking_mid(self, side):
        return side * (self.half + BIKE_W + self.parking[side] / 2)

    def sidewalk(self, side, k):  # k = 0 inner walking line, 1 outer
        return side * (self.half + BIKE_W + self.parking[side] + (0.6 if k == 0 else 1.9))

    def verge(self, side):
        return side * (self.half + BIKE_W + self.parking[side] + SIDEWALK_W + VERGE_W / 2)

    def outer(self, side):
        return side * (self.half + BIKE_W + self.parking[side] + SIDEWALK_W + VERGE_W)

    def seen_span(self, view, off, z, lo=-45.0, hi=45.0):
        """First and last t along the line at offset off (height z) the sensor sees, or None."""
        ts = [t * 0.5 for t in range(int(lo * 2), int(hi * 2) + 1)]
        seen = [t for t in ts if view.sees(*self.at(t, off), z)]
        return (seen[0], seen[-1]) if seen else None

    def heading_deg(self, direction):
        return math.degrees(self.angle + (0.0 if direction > 0 else math.pi))


# ---------------------------------------------------------------- motion model

def poses(wps, speed, start):
    """Sampled poses (k0, [(x, y, yaw)]) of a moving actor along straight legs
    at constant speed, from its start to its last waypoint: pose i at time
    (k0 + i) DT."""
    out = []
    k0 = int(math.ceil(start / DT - 1e-9))
    legs = []
    for (x0, y0), (x1, y1) in zip(wps, wps[1:]):
        L = math.hypot(x1 - x0, y1 - y0)
        if L > 1e-9:
            legs.append((x0, y0, (x1 - x0) / L, (y1 - y0) / L, L))
    total = sum(l[4] for l in legs)
    k = k0
    while True:
        s = (k * DT - start) * speed
        if s > total:
            break
        for x0, y0, ux, uy, L in legs:
            if s <= L:
                out.append((x0 + s * ux, y0 + s * uy, math.atan2(uy, ux)))
                break
            s -= L
        k += 1
    return k0, out


def overlap(a, b):
    """Do two rectangles (x, y, yaw, l, w) overlap (separating axis test)?"""
    def corners(r):
        x, y, yaw, l, w = r
        c, s = math.cos(yaw), math.sin(yaw)
        return [(x + c * u - s * v, y + s * u + c * v) for u, v in ((l / 2, w / 2), (l / 2, -w / 2), (-l / 2, -w / 2), (-l / 2, w / 2))]
    ca, cb = corners(a), corners(b)
    for r in (a, b):
        for ax in ((math.cos(r[2]), math.sin(r[2])), (-math.sin(r[2]), math.cos(r[2]))):
            pa = [p[0] * ax[0] + p[1] * ax[1] for p in ca]
            pb = [p[0] * ax[0] + p[1] * ax[1] for p in cb]
            if max(pa) <= min(pb) or max(pb) <= min(pa):
                return False
    return True


class Placed:
    def __init__(self, actor, k0, samples, parked_pose):
        self.actor, self.k0, self.samples, self.parked = actor, k0, samples, parked_pose
        l, w, _ = actor["size"]
        self.l, self.w = l + 2 * MARGIN, w + 2 * MARGIN
        self.radius = 0.5 * math.hypot(self.l, self.w)

    def pose(self, k):
        if self.parked is not None:
            return self.parked
        i = k - self.k0
        return self.samples[i] if 0 <= i < len(self.samples) else None

    def span(self, n_samples):
        if self.parked is not None:
            return 0, n_samples
        return self.k0, self.k0 + len(self.samples)


def clashes(p, placed, n_samples):
    a0, a1 = p.span(n_samples)
    for q in placed:
        b0, b1 = q.span(n_samples)
        if p.parked is not None and q.parked is not None:
            b1 = b0 + 1  # both parked: one pose each
        for k in range(max(a0, b0), min(a1, b1)):
            pa, pb = p.pose(k), q.pose(k)
            if math.hypot(pa[0] - pb[0], pa[1] - pb[1]) > p.radius + q.radius:
                continue
            if overlap((*pa, p.l, p.w), (*pb, q.l, q.w)):
                return True
    return False


def make_placed(actor):
    wps = [tuple(w) for w in actor["waypoints"]]
    if len(wps) == 1:
        return Placed(actor, 0, None, (wps[0][0], wps[0][1], math.radians(actor["yaw_deg"])))
    k0, samples = poses(wps, actor["speed"], actor["start_s"])
    return Placed(actor, k0, samples, None)


def seen_seconds(p, view, n_samples):
    z = p.actor["size"][2] / 2
    seen = sum(1 for k in range(*p.span(n_samples)) if view.sees(p.pose(k)[0], p.pose(k)[1], z))
    return seen * DT


# ---------------------------------------------------------------- the draws

def spinning_preset(seed):
    """The Velodyne or Hesai preset of a seed's scene (in SPINNING_SHARE of the
    seeds), else None: from the sensor's own stream, so the scene's stream
    and every other draw stay those of the seed."""
    srng = random.Random(seed * 7919 + 17)
    spin = srng.random() < SPINNING_SHARE
    preset = srng.choice(sorted(SPINNING))
    return preset if spin else None


def draw_sensor(rng, spinning=None):
    """An Ouster or e1r from the scene's stream rng, or the seed's spinning
    preset instead (spinning_preset). rng is drawn from the same way either
    way, so the rest of the scene draws as it does with the Ouster."""
    preset = rng.choice(["os1-32", "os1-64", "os1-128", "os0-128", "e1r"])
    sensor = {"preset": preset}
    window = 120
    if preset != "e1r":
        window = rng.choice([120, 360])
        sensor["window_deg"] = window
        sensor["columns"] = rng.choice([1024, 2048])
    if spinning:
        return {"preset": spinning, "window_deg": 360}, 360
    return sensor, window


def ray_span_deg(sensor, window):
    """The azimuth the sensor's rays span: a windowed Ouster's window plus its
    beams' azimuth spread (the site's preprocess.fov_deg: what the sensor sends)."""
    if window < 360 and sensor["preset"].startswith("os"):
        return float(window) + OUSTER_AZIMUTH_SPREAD_DEG
    return float(window)


def draw_mounting(rng):
    mount = rng.choice(["pole", "pole", "gantry"])
    low = GANTRY_MIN_HEIGHT_M if mount == "gantry" else 3.0
    return {"height": round(rng.uniform(low, 10.0), 1), "pitch_deg": round(rng.uniform(0.0, 30.0), 1),
            "roll_deg": rng.choice([0, 180]), "yaw_deg": round(rng.uniform(-40.0, 40.0), 1)}, mount


def place_road(rng, view, per_dir, mount, parking_side=None, parking_w=0.0):
    """A road at a random angle whose every lane runs MIN_LANE_SEEN_M through the
    view, with the mount's foot beside it (pole) or under it (gantry); None if
    twenty angles give none."""
    for _ in range(20):
        angle = rng.uniform(0.0, math.pi)
        road = Road((0.0, 0.0), angle, per_dir)
        if parking_side:
            road.parking[parking_side] = parking_w
        if mount == "gantry":
            offsets = [o * 0.5 for o in range(-int(2 * (road.half - 1.0)), int(2 * (road.half - 1.0)) + 1)]
        else:
            offsets = []
            for side in (1, -1):
                # the pole's foot 0.3-4 m beyond the verge of that side (the road's centre is at -offset)
                start = abs(road.outer(side)) + 0.3
                offsets += [-side * (start + 0.5 * k) for k in range(8)]
        good = []
        for o in offsets:
            road.c = (o * road.n[0], o * road.n[1])
            spans = [road.seen_span(view, off, 0.8) for off, _ in road.lanes]
            if all(s is not None and s[1] - s[0] >= MIN_LANE_SEEN_M for s in spans):
                good.append((o, spans))
        if good:
            o, spans = rng.choice(good)
            road.c = (o * road.n[0], o * road.n[1])
            lo, hi = min(s[0] for s in spans), max(s[1] for s in spans)
            road.seen = (lo, hi)
            road.extent = (lo - ENTRY_M, hi + ENTRY_M)
            return road
    return None


def cross_road(rng, view, main):
    """A one-lane-each-way road crossing `main` at right angles inside its seen span; None if none is seen."""
    lo, hi = main.seen
    for _ in range(10):
        tx = rng.uniform(lo + 6.0, hi - 6.0) if hi - lo > 12.0 else (lo + hi) / 2
        c = main.at(tx, 0.0)
        road = Road(c, main.angle + math.pi / 2, 1)
        spans = [road.seen_span(view, off, 0.8) for off, _ in road.lanes]
        if all(s is not None and s[1] - s[0] >= MIN_LANE_SEEN_M for s in spans):
            road.seen = (min(s[0] for s in spans), max(s[1] for s in spans))
            road.extent = (min(road.seen[0], -main.half - 4) - ENTRY_M, max(road.seen[1], main.half + 4) + ENTRY_M)
            main.gap = (tx - road.half - BIKE_W, tx + road.half + BIKE_W)
            road.gap = (-main.half - BIKE_W, main.half + BIKE_W)
            return road
    return None


def lanes_site(road):
    """The road's lanes as tracking.lanes polygons (outer lanes with their bike lane), the junction box left out."""
    out = []
    pieces = [road.extent] if road.gap is None else [(road.extent[0], road.gap[0]), (road.gap[1], road.extent[1])]
    for off, direction in road.lanes:
        a, b = off - LANE_W / 2, off + LANE_W / 2
        if abs(off) + LANE_W / 2 >= road.half - 1e-9:  # outermost: the bike lane beside it too
            a, b = (a - BIKE_W, b) if off < 0 else (a, b + BIKE_W)
        for t0, t1 in pieces:
            if t1 - t0 < 2.0:
                continue
            v = [road.at(t0, a), road.at(t1, a), road.at(t1, b), road.at(t0, b)]
            out.append({"vertices": [list(p) for p in v], "heading_deg": road.heading_deg(direction)})
    return out


class Scene:
    def __init__(self, duration, view):
        self.duration, self.view = duration, view
        self.n = int(duration / DT) + 1
        self.placed = []
        self.next_id = 1

    def try_add(self, actor, starts):
        """Adds the actor at the first start time that meets nobody; False if none does."""
        for s in starts:
            a = dict(actor, start_s=round(s, 2), id=self.next_id)
            p = make_placed(a)
            if p.parked is None and not p.samples:
                continue
            if not clashes(p, self.placed, self.n):
                self.placed.append(p)
                self.next_id += 1
                return True
        return False

    def try_add_group(self, actors, starts):
        """Adds walkers together (one start time for all) at the first start that meets nobody."""
        for s in starts:
            ps = [make_placed(dict(a, start_s=round(s, 2), id=self.next_id + i)) for i, a in enumerate(actors)]
            if all(p.samples for p in ps) and not any(clashes(p, self.placed, self.n) for p in ps):
                self.placed += ps
                self.next_id += len(ps)
                return True
        return False


def actor(cls, wps, speed, size=None, **extra):
    l, w, h = size or SIZES[cls]
    a = {"class": cls, "size": [round(l, 2), round(w, 2), round(h, 2)], "speed": round(speed, 2),
         "waypoints": [[round(x, 2), round(y, 2)] for x, y in wps]}
    a.update(extra)
    return a


def vehicle_starts(rng, duration, to_mid, speed, tries=12):
    """Start times at which a vehicle that enters to_mid metres before the middle of the view reaches it before the end."""
    latest = max(0.0, duration - to_mid / speed - 1.0)
    s0 = rng.uniform(0.0, latest)
    step = max(0.8, 6.0 / speed)
    return [(s0 + k * step) % (latest + 1e-9) if latest > 0 else 0.0 for k in range(tries)]


def add_lane_traffic(rng, scene, road):
    mid = 0.5 * (road.seen[0] + road.seen[1])
    for off, direction in road.lanes:
        count = rng.randint(2, 4) + (1 if scene.duration > 22 else 0)
        for _ in range(count):
            cls = rng.choices(["car", "truck", "motorcycle"], weights=[7, 1.5, 1.5])[0]
            size = None
            if cls == "car":
                size = (rng.uniform(4.2, 4.9), rng.uniform(1.75, 1.9), rng.uniform(1.4, 1.6))
            elif cls == "truck":
                size = (rng.uniform(7.0, 12.0), 2.5, rng.uniform(3.0, 3.8))
            speed = {"car": rng.uniform(7.0, 14.0), "truck": rng.uniform(6.0, 10.0), "motorcycle": rng.uniform(9.0, 15.0)}[cls]
            t0, t1 = road.extent if direction > 0 else road.extent[::-1]
            wps = [road.at(t0, off), road.at(t1, off)]
            starts = vehicle_starts(rng, scene.duration, abs(mid - t0), speed)
            scene.try_add(actor(cls, wps, speed, size), starts)


def add_truck_hides(rng, scene, road):
    """A truck in the lane nearest the sensor passes a car in a farther lane of the
    same direction (or the other one) in the middle of the view."""
    dist = lambda off: abs(road.c[0] * road.n[0] + road.c[1] * road.n[1] + off)
    lanes = sorted(road.lanes, key=lambda l: dist(l[0]))
    near = lanes[0]
    same = [l for l in lanes[1:] if l[1] == near[1]]
    far = same[0] if same else lanes[-1]
    mid = 0.5 * (road.seen[0] + road.seen[1])
    v_car = rng.uniform(5.0, 8.0)
    v_truck = v_car + rng.uniform(1.0, 3.0) if far[1] == near[1] else rng.uniform(6.0, 9.0)
    size = (rng.uniform(10.0, 12.0), 2.5, rng.uniform(3.5, 3.8))
    meet = rng.uniform(0.35, 0.55) * scene.duration
    def path(lane, v):
        t0, t1 = road.extent if lane[1] > 0 else road.extent[::-1]
        return [road.at(t0, lane[0]), road.at(t1, lane[0])], meet - abs(mid - t0) / v
    wc, sc = path(far, v_car)
    wt, st = path(near, v_truck)
    if sc < 0 or st < 0:
        shift = -min(sc, st)
        sc, st = sc + shift, st + shift
    if scene.try_add(actor("truck", wt, v_truck, size), [st]):
        scene.try_add(actor("car", wc, v_car), [sc, sc + 0.5, sc + 1.0])


def add_cyclists(rng, scene, road):
    mid = 0.5 * (road.seen[0] + road.seen[1])
    for side in (1, -1):
        for _ in range(rng.randint(0, 2)):
            v = rng.uniform(3.5, 6.0)
            direction = -1 if side > 0 else 1
            t0, t1 = road.extent if direction > 0 else road.extent[::-1]
            off = road.bike(side)
            starts = vehicle_starts(rng, scene.duration, abs(mid - t0), v)
            scene.try_add(actor("cyclist", [road.at(t0, off), road.at(t1, off)], v), starts)


def walk_path(rng, road, line, direction):
    """A walk along the sidewalk line from a random point of the seen span to
    the end of the road that way (at least 4 m)."""
    lo, hi = road.seen
    t0 = rng.uniform(lo, hi)
    t1 = (road.extent[1] if direction > 0 else road.extent[0]) + direction * 3.0
    if abs(t1 - t0) < 4.0:
        t0 = t1 - direction * 4.0
    return [road.at(t0, line), road.at(t1, line)]


def add_pedestrians(rng, scene, road):
    for _ in range(rng.randint(2, 5)):
        side, k = rng.choice([1, -1]), rng.choice([0, 1])
        direction = 1 if k == 0 else -1  # one direction per walking line
        wps = walk_path(rng, road, road.sidewalk(side, k), direction)
        scene.try_add(actor("pedestrian", wps, rng.uniform(1.0, 1.6)), [0.0, 1.0, 2.0, 4.0, 6.0])


def add_group(rng, scene, road):
    """3-5 walkers in rows of two on a sidewalk; 1-2 of the inner row turn and cross the road."""
    n = rng.randint(3, 5)
    side = rng.choice([1, -1])
    direction = rng.choice([1, -1])
    v = rng.uniform(1.1, 1.4)
    lo, hi = road.seen
    span = hi - lo
    inner, outer = road.sidewalk(side, 0), road.sidewalk(side, 0) + side * 1.2
    t_start = lo + 0.15 * span if direction > 0 else hi - 0.15 * span
    t_split = t_start + direction * max(4.0, min(0.45 * span, v * scene.duration * 0.4))
    t_end = t_start + direction * v * scene.duration * 0.9
    crossing = min(2, n // 2 if n > 3 else 1)
    other = road.sidewalk(-side, 0)
    members = []
    for i in range(n):
        row, col = divmod(i, 2)
        line = inner if col == 0 else outer
        back = -direction * 1.2 * row
        ts, tsplit = t_start + back, t_split + back
        if col == 0 and row < crossing:
            wps = [road.at(ts, line), road.at(tsplit, line), road.at(tsplit, other), road.at(tsplit + direction * 5, other)]
        else:
            wps = [road.at(ts, line), road.at(t_end + back, line)]
        members.append(actor("pedestrian", wps, v, turn_radius=0.8))
    scene.try_add_group(members, [0.0, 1.5, 3.0, 4.5, 6.0, 8.0])


def add_parking(rng, scene, road, side, kind):
    lo, hi = road.seen
    t = lo - 2.0
    mid = road.parking_mid(side)
    direction = -1 if side > 0 else 1
    count = 0
    while t < hi + 2.0 and count < 8:
        if kind == "parallel":
            l = rng.uniform(4.2, 4.9)
            t += l / 2
            yaw = road.heading_deg(direction)
            pos = road.at(t, mid)
            gap = rng.uniform(1.0, 3.0)
            step = l / 2 + gap
        else:
            l = rng.uniform(4.2, 4.8)
            t += 1.3
            yaw = math.degrees(road.angle + math.pi / 2) + rng.choice([0.0, 180.0])
            pos = road.at(t, mid)
            step = 1.3 + rng.uniform(0.5, 2.0)
        inside_gap = road.gap is not None and road.gap[0] - 4 < t < road.gap[1] + 4
        if not inside_gap and scene.view.sees(pos[0], pos[1], 0.75):
            a = actor("car", [pos], 0.0, (l, rng.uniform(1.75, 1.9), rng.uniform(1.4, 1.6)), yaw_deg=round(yaw, 1))
            del a["speed"]
            if scene.try_add(a, [0.0]):
                count += 1
        t += step


def add_props(rng, static, scene, road):
    lo, hi = road.seen
    def free(t):
        return road.gap is None or not (road.gap[0] - 5 < t < road.gap[1] + 5)
    for _ in range(rng.randint(0, 3)):
        t, side = rng.uniform(lo, hi), rng.choice([1, -1])
        x, y = road.at(t, road.verge(side))
        if free(t) and scene.view.sees(x, y, 1.0):
            static.setdefault("poles", []).append({"x": round(x, 2), "y": round(y, 2), "radius": 0.12, "height": round(rng.uniform(4.0, 8.0), 1)})
    for _ in range(rng.randint(0, 3)):
        t, side = rng.uniform(lo, hi), rng.choice([1, -1])
        crown = rng.uniform(1.2, 2.0)
        sway = rng.uniform(0.1, 0.4)
        # the crop box around the crown (tools/accuracy.py) must stay off the sidewalk
        off = road.outer(side) + side * (crown + sway + 0.5)
        x, y = road.at(t, off)
        if free(t) and scene.view.sees(x, y, 1.0):
            static.setdefault("trees", []).append({"x": round(x, 2), "y": round(y, 2), "crown_radius": round(crown, 2),
                                                   "sway_amplitude": round(sway, 2), "sway_hz": round(rng.uniform(0.3, 0.7), 2)})
    if rng.random() < 0.5:
        side = rng.choice([1, -1])
        t0 = rng.uniform(lo, hi - 8.0) if hi - lo > 8 else lo
        t1 = min(hi + 5.0, t0 + rng.uniform(8.0, 20.0))
        off = road.outer(side) + side * 5.0
        if road.gap is not None and t0 < road.gap[1] + 5 and t1 > road.gap[0] - 5:
            t1 = road.gap[0] - 5
        if t1 - t0 > 4.0 and scene.view.sees(*road.at(0.5 * (t0 + t1), off), 1.0):
            a, b = road.at(t0, off), road.at(t1, off)
            static.setdefault("walls", []).append({"from": [round(a[0], 2), round(a[1], 2)], "to": [round(b[0], 2), round(b[1], 2)],
                                                   "height": round(rng.uniform(2.5, 6.0), 1), "thickness": 0.3})


def rotate(doc, yaw_deg):
    """View frame -> base frame: every position and heading turned by the mounting's yaw."""
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    rot = lambda p: [round(c * p[0] - s * p[1], 2), round(s * p[0] + c * p[1], 2)]
    for a in doc["actors"]:
        a["waypoints"] = [rot(w) for w in a["waypoints"]]
        if "yaw_deg" in a:
            a["yaw_deg"] = round((a["yaw_deg"] + yaw_deg + 180.0) % 360.0 - 180.0, 1)
    st = doc.get("static", {})
    for p in st.get("poles", []) + st.get("trees", []):
        p["x"], p["y"] = rot((p["x"], p["y"]))
    for w in st.get("walls", []):
        w["from"], w["to"] = rot(w["from"]), rot(w["to"])
    for lane in doc["site"]["tracking"]["lanes"]:
        lane["vertices"] = [rot(v) for v in lane["vertices"]]
        lane["heading_deg"] = round((lane["heading_deg"] + yaw_deg + 180.0) % 360.0 - 180.0, 1)


def draw(seed, layout_try=0, attempt=0):
    """The scene of a seed (before the simulator's check): the YAML document
    and a summary. layout_try > 0
    draws the sensor, mounting and layout anew, attempt > 0 the traffic."""
    rng = random.Random(f"roadside-scene-{seed}" + (f"-layout-{layout_try}" if layout_try else ""))
    spinning = spinning_preset(seed)
    for _ in range(100):
        sensor, window = draw_sensor(rng, spinning)
        mounting, mount = draw_mounting(rng)
        beams, min_el, max_el = PRESETS[sensor["preset"]]
        view = View(mounting["height"], mounting["pitch_deg"], mounting["roll_deg"], window, min_el, max_el)
        layout = rng.choice(["straight", "junction", "parking"])
        per_dir = rng.choice([1, 2])
        parking = (rng.choice([1, -1]), rng.choice(["parallel", "perpendicular"])) if layout == "parking" else None
        road = place_road(rng, view, per_dir, mount, parking[0] if parking else None,
                          (PARALLEL_W if parking[1] == "parallel" else PERPENDICULAR_W) if parking else 0.0)
        if road is None:
            continue
        roads = [road]
        if layout == "junction":
            second = cross_road(rng, view, road)
            if second is None:
                layout = "straight"
            else:
                roads.append(second)
        break
    else:
        raise RuntimeError(f"seed {seed}: no road fits the view in 100 mountings")
    duration = rng.randint(15, 30)
    shake = 2.0 if rng.random() < 0.25 else 0.0
    trng = random.Random(f"roadside-scene-{seed}-traffic-{attempt}" + (f"-layout-{layout_try}" if layout_try else ""))
    scene = Scene(duration, view)
    static = {}
    if parking:
        add_parking(trng, scene, road, *parking)
    if trng.random() < 0.6:
        add_group(trng, scene, road)
    if per_dir == 2 or trng.random() < 0.5:
        add_truck_hides(trng, scene, road)
    for r in roads:
        add_lane_traffic(trng, scene, r)
        add_cyclists(trng, scene, r)
        add_pedestrians(trng, scene, r)
    for r in roads:
        add_props(trng, static, scene, r)
    lanes = [l for r in roads for l in lanes_site(r)]
    doc = {
        "name": f"seed{seed:03d}_{layout}",
        "seed": seed,
        "duration_s": duration,
        "sensor": dict(sensor, max_range_m=RANGE_M),
        "mounting": mounting,
        "structure": mount,
        "effects": {"range_noise_m": 0.02, "dropout": 0.005, "rolling_shutter": True,
                    "shake": {"peak_accel": shake, "pitch_hz": 1.3, "roll_hz": 1.7}},
        "static": static,
        "site": {
            "preprocess": {"max_range": RANGE_M, "fov_deg": ray_span_deg(sensor, window), "min_elevation_deg": min_el,
                           "max_elevation_deg": max_el,
                           "beam_spacing_deg": SPINNING[sensor["preset"]][3] if sensor["preset"] in SPINNING else
                           round((max_el - min_el) / (beams - 1), 4)},
            "tracking": {"lanes": lanes},
        },
        "actors": [dict(p.actor) for p in scene.placed],
    }
    rotate(doc, mounting["yaw_deg"])
    summary = (f"{sensor['preset']} {window} deg{' x ' + str(sensor['columns']) if 'columns' in sensor else ''}, "
               f"{mount} {mounting['height']} m pitch {mounting['pitch_deg']} roll {mounting['roll_deg']} "
               f"yaw {mounting['yaw_deg']}, {per_dir} lane(s) each way, {duration} s, shake {shake}")
    return doc, summary


OVERLAP = re.compile(r"actors (\d+) \(\w+\) and (\d+) \(\w+\) overlap")


def tracks_seen(doc):
    """Actors of a scene document that the sensor sees for TRACK_MIN_SEEN_S or more (by View, at half their height)."""
    m, sensor = doc["mounting"], doc["sensor"]
    _, min_el, max_el = PRESETS[sensor["preset"]]
    view = View(m["height"], m["pitch_deg"], m["roll_deg"], sensor.get("window_deg", 120), min_el, max_el)
    c, s = math.cos(math.radians(m["yaw_deg"])), math.sin(math.radians(m["yaw_deg"]))
    n = int(doc["duration_s"] / DT) + 1
    count = 0
    for a in doc["actors"]:
        a = dict(a, waypoints=[(c * x + s * y, -s * x + c * y) for x, y in a["waypoints"]])  # base -> view frame
        if "yaw_deg" in a:
            a["yaw_deg"] -= m["yaw_deg"]
        count += seen_seconds(make_placed(a), view, n) >= TRACK_MIN_SEEN_S
    return count


# RT_EMULATOR: the command that runs the build's programs when they are for
# another ISA than the host's (tools/arm64/run.sh: qemu-aarch64 -L SYSROOT).
EMULATOR = os.environ.get("RT_EMULATOR", "").split()


def checked(doc, sim, seed):
    """The document as the simulator's loader accepts it: an actor it names as
    overlapping another is dropped (the later of the first pair) until it loads."""
    with tempfile.TemporaryDirectory(prefix="rt-scenegen-") as tmp:
        path = os.path.join(tmp, "scene.yaml")
        for _ in range(30):
            with open(path, "w") as f:
                yaml.safe_dump(doc, f, sort_keys=False, default_flow_style=None, width=200)
            r = subprocess.run([*EMULATOR, sim, "--check", path], capture_output=True, text=True)
            if r.returncode == 0:
                return doc
            m = OVERLAP.search(r.stderr)
            if not m:
                raise RuntimeError(f"seed {seed}: the simulator refuses the scene: {r.stderr.strip()}")
            drop = max(int(m.group(1)), int(m.group(2)))
            doc["actors"] = [a for a in doc["actors"] if a["id"] != drop]
    raise RuntimeError(f"seed {seed}: still overlapping after 30 actors dropped")


def generate(seed, sim):
    """The checked scene of a seed: (YAML document, summary). Raises if the
    simulator refuses it for another reason than an overlap, or if no draw
    has MIN_TRACKS actors seen."""
    for k in range(50):
        doc, summary = draw(seed, k // 5, k % 5)
        if tracks_seen(doc) < MIN_TRACKS:
            continue
        actors = len(doc["actors"])
        doc = checked(doc, sim, seed)
        seen = tracks_seen(doc)
        if seen >= MIN_TRACKS:
            dropped = actors - len(doc["actors"])
            return doc, summary + f", {len(doc['actors'])} actors ({seen} seen >= {TRACK_MIN_SEEN_S:.0f} s" + \
                (f"; {dropped} dropped: overlap)" if dropped else ")")
    raise RuntimeError(f"seed {seed}: fewer than {MIN_TRACKS} actors seen in every draw")


def write_scenes(seeds, out, sim):
    """Writes one YAML per seed into out; returns their paths."""
    os.makedirs(out, exist_ok=True)
    paths = []
    for seed in seeds:
        doc, summary = generate(seed, sim)
        path = os.path.join(out, doc["name"] + ".yaml")
        with open(path, "w") as f:
            f.write(f"# tools/scenegen.py --seed {seed}: {summary}\n")
            yaml.safe_dump(doc, f, sort_keys=False, default_flow_style=None, width=200)
        paths.append(path)
    return paths


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--set", choices=sorted(SETS), help="the fixed set of seeds")
    g.add_argument("--seed", type=int, action="append", help="one seed (repeatable)")
    ap.add_argument("--out", required=True, help="folder for the YAML files")
    ap.add_argument("--build", default=os.path.join(root, "build/release"), help="build folder with tools/sim/roadside-sim")
    a = ap.parse_args()
    sim = os.path.join(a.build, "tools/sim/roadside-sim")
    for p in write_scenes(SETS[a.set] if a.set else a.seed, a.out, sim):
        with open(p) as f:
            print(f.readline().strip()[2:], "->", p)


if __name__ == "__main__":
    sys.exit(main())
