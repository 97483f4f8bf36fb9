#!/usr/bin/env python3
"""Compare facsimile's Action Units with an independent landmark detector's face.

facsimile's closed loop (`facsimile demo`) scores the AUs against the truth it
rendered; on a real person there is no truth, so this tool compares what `track`
wrote with what another detector saw, frame by frame:

  python3 scripts/eval/evaluate.py TRACK_DIR/aus.csv VIDEO.landmarks.csv \
      [--closures VIDEO.closures.txt] [--widenings VIDEO.widenings.txt] [--json OUT.json]

Inputs
  aus.csv        what `facsimile track` wrote (OpenFace's layout).
  landmarks      68 iBUG points a frame in OpenFace FeatureExtraction's layout
                 (frame, ..., success, x_0..x_67, y_0..y_67), e.g. from
                 scripts/eval/face_api_landmarks.mjs or from OpenFace itself.
  closures       eye closures counted by eye: one "first last" line each,
                 1-based frames as in aus.csv, '#' starts a comment.
  widenings      stretches where the eyes are opened wider than the person's
                 neutral (upper lids raised, AU05), counted by eye, in the same
                 format. The 68-point outlines do not follow the lids (face-api's
                 keeps an open eye's shape over shut lids), so the landmarks'
                 eye opening cannot tell a widening from rest: with this file,
                 AU05's resting frames leave out those stretches (and 2 frames
                 either side), and their recall is printed.

For every AU the landmarks have a matching measure, taken in the face's own
frame (origin between the eyes, x along the eye line, lengths in inter-ocular
distances, IOD), so that a head's translation, roll and scale do not move it:
brow heights over the eyes for AU01/02/04, the eyes' opening for AU05, the lip
corners' height under the eyes for AU12/15, the mouth's width for AU18/20,
the lips' thickness for AU24, the lips' gap for AU25/26/27.

A jaw that drops lowers the lip corners, narrows the mouth and stretches the lips
thinner: on a talking face each of those measures follows the lips' gap (on
cap13_edit2 the corners' height has r -0.79 with it), and an AU that reads the
opening as AU26, not as AU15 or AU18, would score low against them. So the
mouth's shape measures (AU12/15/18/20/24) are taken with the gap's share out: less
their least-squares line on the gap over the video. --raw-mouth keeps them as
they are.

Printed per AU, over the frames that both tracked:
  r        Pearson correlation of the AU with its measure (signed so that the
           AU's direction is positive; 0 for an AU that never moved while its
           measure did);
  moves    whether the landmarks say the face really makes that movement: the
           measure's 95th percentile above its median by 4 noise levels (the
           noise from the landmarks' frame-to-frame jitter) and 0.02 IOD;
  false    the share of resting frames (measure below median + 1 noise level,
           or 0.01 IOD) where the AU reads 1 or more;
  drift    the AU's mean over the last third of the video less the first, and
           the measure's, in noise levels: an AU that climbs by 1 or more while
           its measure stays within 2 noise levels has drifted.
And for the eyes, against the closures: recall (a closure is found when AU45 or
AU43 reaches 1 within 2 frames of it), false blinks (runs of AU45/AU43 >= 1
on frames more than 2 from every closure, gaps of up to 2 frames bridged) per 30 s, the
open frames read shut, and closed frames that read AU05 >= 1.
Last, issue 19's targets for real video, each met or missed.

With --regions (the regions.json `track` wrote beside aus.csv), the features'
placement too: per region, how far the tracked region's centre lies from the
landmarks' (eye quads against each eye's six points, brow outlines against the
brow's five, the mouth outline's two ends against the lip corners 48 and 54, and
where regions.json has them the tracker's own landmarks against these, the mean over
the inner 51 points, brows to lips), in IOD, on the first frame of each track and
over all frames.

Standard library only: it runs wherever Python 3 does, outside the build and CI.
"""

import argparse
import csv
import json
import math
import statistics
import sys


def fail(message):
    print(f"evaluate.py: {message}", file=sys.stderr)
    sys.exit(2)


def read_rows(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f, skipinitialspace=True))
    except OSError as e:
        fail(f"'{path}': {e.strerror}")
    if not rows:
        fail(f"'{path}': empty")
    header = [h.strip() for h in rows[0]]
    return header, [r for r in rows[1:] if r]


def read_aus(path):
    header, rows = read_rows(path)
    for column in ("frame", "success"):
        if column not in header:
            fail(f"'{path}': no '{column}' column (not an aus.csv)")
    names = [h[:-2] for h in header if h.startswith("AU") and h.endswith("_r")]
    index = {h: i for i, h in enumerate(header)}
    frames = {}
    for n, r in enumerate(rows, start=2):
        try:
            frame = int(r[index["frame"]])
            if int(float(r[index["success"]])) != 1:
                continue
            # An empty cell: an AU the tracker does not read (aus.csv leaves it empty).
            cells = {au: r[index[au + "_r"]].strip() for au in names}
            frames[frame] = {au: float(v) for au, v in cells.items() if v}
        except (ValueError, IndexError):
            fail(f"'{path}': row {n} is malformed")
    names = [au for au in names if frames and all(au in f for f in frames.values())]
    return names, frames


def read_landmarks(path):
    header, rows = read_rows(path)
    index = {h: i for i, h in enumerate(header)}
    needed = ["frame", "success"] + [f"{a}_{i}" for a in "xy" for i in range(68)]
    missing = [c for c in needed if c not in index]
    if missing:
        fail(f"'{path}': no '{missing[0]}' column (expected OpenFace's x_0..x_67, y_0..y_67)")
    frames = {}
    for n, r in enumerate(rows, start=2):
        try:
            if int(float(r[index["success"]])) != 1:
                continue
            frame = int(float(r[index["frame"]]))
            frames[frame] = [(float(r[index[f"x_{i}"]]), float(r[index[f"y_{i}"]])) for i in range(68)]
        except (ValueError, IndexError):
            fail(f"'{path}': row {n} is malformed")
    return frames


def read_closures(path):
    closures = []
    try:
        with open(path) as f:
            lines = f.readlines()
    except OSError as e:
        fail(f"'{path}': {e.strerror}")
    for n, line in enumerate(lines, start=1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        try:
            first, last = int(parts[0]), int(parts[-1])
        except ValueError:
            fail(f"'{path}': line {n} is not 'first last'")
        if last < first:
            fail(f"'{path}': line {n} ends before it starts")
        closures.append((first, last))
    return closures


def mean_point(points, indices):
    return (sum(points[i][0] for i in indices) / len(indices), sum(points[i][1] for i in indices) / len(indices))


def face_measures(p):
    """The landmark measures of one frame, in IOD units, in the face's frame."""
    right_eye = mean_point(p, range(36, 42))  # the subject's right: the image's left
    left_eye = mean_point(p, range(42, 48))
    ox, oy = (right_eye[0] + left_eye[0]) / 2, (right_eye[1] + left_eye[1]) / 2
    dx, dy = left_eye[0] - right_eye[0], left_eye[1] - right_eye[1]
    iod = math.hypot(dx, dy)
    if iod < 1e-6:
        return None
    cx, cy = dx / iod, dy / iod

    def local(i):  # x along the eye line, y down the face, in IOD
        x, y = p[i][0] - ox, p[i][1] - oy
        return ((x * cx + y * cy) / iod, (-x * cy + y * cx) / iod)

    q = [local(i) for i in range(68)]

    def up(indices):  # height above the eye line (y grows downwards)
        return -sum(q[i][1] for i in indices) / len(indices)

    def dist(a, b):
        return math.hypot(q[a][0] - q[b][0], q[a][1] - q[b][1])

    # Each eye's own height under its brow: brow points over the eye's centre line.
    eye_open = (dist(37, 41) + dist(38, 40) + dist(43, 47) + dist(44, 46)) / 4
    # The corners' height under the eyes, a rigid reference: the lips' own middles
    # move with the jaw and with each other as the mouth opens.
    corners_y = (q[48][1] + q[54][1]) / 2
    return {
        "AU01": up([20, 21, 22, 23]),               # inner brows up
        "AU02": up([17, 18, 25, 26]),               # outer brows up
        "AU04": -up(range(17, 27)),                  # brows down
        "AU05": eye_open,                            # lids apart
        "AU12": -corners_y,                          # corners up
        "AU15": corners_y,                           # corners down
        "AU18": -dist(48, 54),                       # mouth narrower
        "AU20": dist(48, 54),                        # mouth wider
        "AU24": -(dist(51, 62) + dist(66, 57)),      # lips thinner
        "AU25": dist(62, 66),                        # lips apart
        "AU26": dist(62, 66),                        # jaw down: the lips' gap
        "AU27": dist(62, 66),                        # stretched open
        "AU43": -eye_open,
        "AU45": -eye_open,
        # One side alone (the subject's left: points 22-26 and 54; right: 17-21 and 48).
        "AU01_L": up([22, 23]), "AU01_R": up([20, 21]),
        "AU02_L": up([25, 26]), "AU02_R": up([17, 18]),
        "AU04_L": -up(range(22, 27)), "AU04_R": -up(range(17, 22)),
        "AU12_L": -q[54][1], "AU12_R": -q[48][1],
        "AU15_L": q[54][1], "AU15_R": q[48][1],
    }


def read_regions(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"'{path}': {e}")
    frames = {}
    for entry in data.get("frames", []):
        if entry.get("regions"):
            frames[int(entry["frame"])] = dict(entry["regions"])
            if entry.get("landmarks"):  # the tracker's own 68 points (track --init auto)
                frames[int(entry["frame"])]["landmarks"] = entry["landmarks"]
    return frames


def placement(regions, landmarks, aus):
    """Per region, the distance of the tracked region from the landmarks', in IOD."""
    def centre(points):
        return (sum(p[0] for p in points) / len(points), sum(p[1] for p in points) / len(points))

    def dist(a, b):
        return math.hypot(a[0] - b[0], a[1] - b[1])

    out = {name: {"first": [], "all": []} for name in ("eye_left", "eye_right", "brow_left", "brow_right",
                                                         "mouth_corners")}
    tracked = sorted(set(regions) & set(landmarks))
    previous = None
    for f in tracked:
        p, r = landmarks[f], regions[f]
        right_eye, left_eye = centre(p[36:42]), centre(p[42:48])
        iod = dist(right_eye, left_eye)
        if iod < 1e-6:
            continue
        first = previous is None or f != previous + 1  # a track's first frame
        previous = f
        errors = {
            "eye_left": dist(centre(r["eye_left"]), left_eye),      # the subject's left: landmarks 42-47
            "eye_right": dist(centre(r["eye_right"]), right_eye),
            "brow_left": dist(centre(r["brow_left"]), centre(p[22:27])),
            "brow_right": dist(centre(r["brow_right"]), centre(p[17:22])),
        }
        mouth = r["mouth"]
        leftmost, rightmost = min(mouth, key=lambda q: q[0]), max(mouth, key=lambda q: q[0])
        errors["mouth_corners"] = (dist(leftmost, p[48]) + dist(rightmost, p[54])) / 2
        if "landmarks" in r:  # the tracker's landmarks against these, the inner 51 (brows to lips)
            ours = r["landmarks"]
            errors["landmarks"] = statistics.fmean(dist(ours[i], p[i]) for i in range(17, 68))
            out.setdefault("landmarks", {"first": [], "all": []})
        for name, e in errors.items():
            out[name]["all"].append(e / iod)
            if first:
                out[name]["first"].append(e / iod)
    return {name: {"first_frames": statistics.fmean(v["first"]) if v["first"] else float("nan"),
                   "median": statistics.median(v["all"]) if v["all"] else float("nan"),
                   "p90": quantile(v["all"], 0.9) if v["all"] else float("nan")}
            for name, v in out.items()}


def pearson(a, b):
    if len(a) < 3:
        return float("nan")
    ma, mb = statistics.fmean(a), statistics.fmean(b)
    sab = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    saa = sum((x - ma) ** 2 for x in a)
    sbb = sum((y - mb) ** 2 for y in b)
    if sbb <= 1e-12:
        return float("nan")  # the landmarks saw no movement: nothing to agree with
    # An AU that never moved while its measure did has missed all of it: r = 0.
    return sab / math.sqrt(saa * sbb) if saa > 1e-12 else 0.0


def quantile(values, q):
    s = sorted(values)
    return s[min(len(s) - 1, max(0, int(round(q * (len(s) - 1)))))]


def runs(frames, active, gap=2):
    """Runs of frames (from `frames`, sorted) where active(frame), one run across
    gaps of up to `gap` frames: a closure that flickers under the threshold for a
    frame or two is one event."""
    out, start, last = [], None, None
    for f in frames:
        if active(f):
            if start is not None and f - last > gap + 1:
                out.append((start, last))
                start = None
            if start is None:
                start = f
            last = f
    if start is not None:
        out.append((start, last))
    return out


# The mouth's shape measures that a dropping jaw moves as well (module docstring).
JAW_PARTIALLED = ("AU12", "AU15", "AU18", "AU20", "AU24", "AU12_L", "AU12_R", "AU15_L", "AU15_R")


def partial_out_gap(measures, frames):
    """Each JAW_PARTIALLED measure less its least-squares line on the lips' gap."""
    gap = [measures[f]["AU25"] for f in frames]
    mean_gap = statistics.fmean(gap)
    spread = sum((g - mean_gap) ** 2 for g in gap)
    if spread <= 0.0:
        return {}
    slopes = {}
    for au in JAW_PARTIALLED:
        values = [measures[f][au] for f in frames]
        mean = statistics.fmean(values)
        slope = sum((g - mean_gap) * (v - mean) for g, v in zip(gap, values)) / spread
        for f, g in zip(frames, gap):
            measures[f][au] -= slope * (g - mean_gap)
        slopes[au] = slope
    return slopes


def evaluate(aus_path, landmarks_path, closures_path, fps, regions_path=None, raw_mouth=False, widenings_path=None):
    names, aus = read_aus(aus_path)
    landmarks = read_landmarks(landmarks_path)
    measures = {f: m for f, p in landmarks.items() if (m := face_measures(p)) is not None}
    frames = sorted(set(aus) & set(measures))
    if len(frames) < 10:
        fail(f"only {len(frames)} frames tracked by both '{aus_path}' and '{landmarks_path}'")
    jaw_slopes = {} if raw_mouth else partial_out_gap(measures, frames)
    report = {"frames": len(frames), "aus": {}, "jaw_slopes": jaw_slopes}
    widenings = read_closures(widenings_path) if widenings_path else []
    widened = {f for w in widenings for f in range(w[0] - 2, w[1] + 3)}
    if widenings:
        found = [w for w in widenings if any(aus.get(f, {}).get("AU05", 0.0) >= 1.0 for f in range(w[0] - 2, w[1] + 3))]
        report["widenings"] = {"count": len(widenings), "found": len(found),
                               "missed": [list(w) for w in widenings if w not in found]}
    third = len(frames) // 3
    for au in names:
        if au not in measures[frames[0]]:
            continue
        a = [aus[f][au] for f in frames]
        m = [measures[f][au] for f in frames]
        median = statistics.median(m)
        # The landmarks' own noise: frame-to-frame jitter, robustly (MAD of the steps).
        steps = [abs(m[i + 1] - m[i]) for i in range(len(m) - 1)]
        noise = max(1e-4, 1.4826 * statistics.median(steps) / math.sqrt(2))
        rest_band = max(noise, 0.01)
        resting = [i for i in range(len(m)) if m[i] - median <= rest_band]
        if au == "AU05" and widened:
            resting = [i for i in resting if frames[i] not in widened]
        moves = quantile(m, 0.95) - median >= max(4 * noise, 0.02)
        false = sum(1 for i in resting if a[i] >= 1.0) / len(resting) if resting else float("nan")
        au_climb = statistics.fmean(a[-third:]) - statistics.fmean(a[:third]) if third else 0.0
        measure_climb = (statistics.fmean(m[-third:]) - statistics.fmean(m[:third])) / noise if third else 0.0
        report["aus"][au] = {
            "r": pearson(a, m),
            "moves": moves,
            "false_activity": false,
            "resting_frames": len(resting),
            "au_climb": au_climb,
            "measure_climb_noise": measure_climb,
            "drifted": au_climb >= 1.0 and abs(measure_climb) < 2.0,
        }
    # The headline over the AUs on both sides, as before the one-sided columns: a side
    # repeats its AU's measure.
    moving = [v["r"] for au, v in report["aus"].items() if v["moves"] and not math.isnan(v["r"]) and "_" not in au]
    report["median_r_moving"] = statistics.median(moving) if moving else float("nan")
    report["min_r_moving"] = min(moving) if moving else float("nan")

    if regions_path:
        report["placement"] = placement(read_regions(regions_path), landmarks, aus)

    if closures_path:
        closures = read_closures(closures_path)
        tracked = sorted(aus)

        def shut(f):
            return f in aus and max(aus[f].get("AU45", 0.0), aus[f].get("AU43", 0.0)) >= 1.0

        found = [c for c in closures if any(shut(f) for f in range(c[0] - 2, c[1] + 3))]
        # A false closure is read on frames more than two from every closure: a run that
        # starts on a closure and reads the eyes shut for a second after it is one too.
        around = {f for c in closures for f in range(c[0] - 2, c[1] + 3)}
        alarms = runs(tracked, lambda f: shut(f) and f not in around)
        open_read_shut = sum(1 for f in tracked if shut(f) and f not in around)
        closed_frames = [f for c in closures for f in range(c[0], c[1] + 1) if f in aus]
        seconds = len(tracked) / fps
        report["eyes"] = {
            "closures": len(closures),
            "found": len(found),
            "missed": [list(c) for c in closures if c not in found],
            "false_blinks": len(alarms),
            "false_blinks_per_30s": 30.0 * len(alarms) / seconds if seconds > 0 else float("nan"),
            "false_blink_runs": [list(r) for r in alarms],
            "open_frames": sum(1 for f in tracked if f not in around),
            "open_frames_read_shut": open_read_shut,
            "closed_frames": len(closed_frames),
            "closed_frames_au05": sum(1 for f in closed_frames if aus[f].get("AU05", 0.0) >= 1.0),
        }
    return report


def print_report(report):
    print(f"{report['frames']} frames tracked by both")
    if report["jaw_slopes"]:
        print("the mouth's shape measures with the lips' gap's share out (slope per IOD of gap): "
              + ", ".join(f"{au} {k:+.2f}" for au, k in report["jaw_slopes"].items()))
    else:
        print("the mouth's shape measures as they are (--raw-mouth)")
    print(f"{'AU':6} {'r':>7} {'moves':>6} {'false':>7} {'AU climb':>9} {'lm climb':>9}  drift")
    for au, v in report["aus"].items():
        r = "-" if math.isnan(v["r"]) else f"{v['r']:.2f}"
        false = "-" if math.isnan(v["false_activity"]) else f"{100 * v['false_activity']:.0f}%"
        print(f"{au:6} {r:>7} {'yes' if v['moves'] else 'no':>6} {false:>7} {v['au_climb']:9.2f} "
              f"{v['measure_climb_noise']:9.1f}  {'DRIFT' if v['drifted'] else ''}")
    print(f"median r over the AUs the face moves: {report['median_r_moving']:.2f} "
          f"(lowest {report['min_r_moving']:.2f})")
    worst = max(report["aus"].items(), key=lambda kv: -1 if math.isnan(kv[1]["false_activity"])
                else kv[1]["false_activity"])
    print(f"highest false activity: {worst[0]} {100 * worst[1]['false_activity']:.0f}% of its resting frames")
    if "placement" in report:
        print("placement, distance from the landmarks' in IOD: first frames of tracks / median / 90th percentile")
        for name, v in report["placement"].items():
            print(f"  {name:14} {v['first_frames']:.2f} / {v['median']:.2f} / {v['p90']:.2f}")
    if "widenings" in report:
        w = report["widenings"]
        print(f"eye widenings counted by eye found (AU05 >= 1): {w['found']} of {w['count']}"
              + (f" (missed {w['missed']})" if w["missed"] else "") + "; AU05's resting frames leave them out")
    if "eyes" in report:
        e = report["eyes"]
        print(f"eye closures found: {e['found']} of {e['closures']}"
              + (f" (missed {e['missed']})" if e["missed"] else ""))
        print(f"false blinks: {e['false_blinks']} ({e['false_blinks_per_30s']:.1f} per 30 s) {e['false_blink_runs']}")
        print(f"open-eye frames read shut (AU45 or AU43 >= 1): {e['open_frames_read_shut']} of {e['open_frames']}")
        print(f"closed-eye frames with AU05 >= 1: {e['closed_frames_au05']} of {e['closed_frames']}")


def print_targets(report):
    """Issue 19's targets for real video, each met or missed."""
    def line(ok, text):
        print(f"  {'met   ' if ok else 'MISSED'} {text}")

    aus = report["aus"]
    print("targets:")
    if "eyes" in report:
        e = report["eyes"]
        line(e["found"] == e["closures"], f"every closure found ({e['found']} of {e['closures']})")
        line(e["false_blinks_per_30s"] <= 1.0, f"at most 1 false blink per 30 s ({e['false_blinks_per_30s']:.1f})")
        line(e["closed_frames_au05"] == 0, f"no closed-eye frame with AU05 >= 1 ({e['closed_frames_au05']})")
    over = [f"{au} {100 * v['false_activity']:.0f}%" for au, v in aus.items()
            if not math.isnan(v["false_activity"]) and v["false_activity"] > 0.10]
    line(not over, "false activity <= 10% for every AU" + (f" ({', '.join(over)})" if over else ""))
    low = [f"{au} {v['r']:.2f}" for au, v in aus.items() if v["moves"] and not math.isnan(v["r"]) and v["r"] < 0.3]
    line(report["median_r_moving"] >= 0.7 and not low,
         f"median r >= 0.7 over the AUs the face moves ({report['median_r_moving']:.2f}), none below 0.3"
         + (f" ({', '.join(low)})" if low else ""))
    drifted = [au for au, v in aus.items() if v["drifted"]]
    line(not drifted, "no AU that climbs while its measure stays flat" + (f" ({', '.join(drifted)})" if drifted else ""))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("aus", help="aus.csv written by facsimile track")
    parser.add_argument("landmarks", help="68-point landmarks per frame, OpenFace's CSV layout")
    parser.add_argument("--closures", help="eye closures counted by eye: 'first last' per line")
    parser.add_argument("--widenings", help="eye widenings (AU05) counted by eye: 'first last' per line")
    parser.add_argument("--regions", help="regions.json written by facsimile track, for the features' placement")
    parser.add_argument("--fps", type=float, default=25.0, help="the video's frame rate (default 25)")
    parser.add_argument("--json", help="also write the figures to this file")
    parser.add_argument("--raw-mouth", action="store_true",
                        help="the mouth's shape measures as they are, the jaw's share left in")
    args = parser.parse_args()
    if not args.fps > 0:
        fail(f"--fps {args.fps}: expected a positive frame rate")
    report = evaluate(args.aus, args.landmarks, args.closures, args.fps, args.regions, args.raw_mouth,
                      args.widenings)
    print_report(report)
    print_targets(report)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
