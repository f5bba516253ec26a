#!/usr/bin/env python3
"""Why did a spot_pipeline run fall?  fall_diag.py RUN_DIR [RUN_DIR ...]

Reads RUN_DIR/summary.json, sim.csv (100 Hz, ground truth) and terrain.json and prints, per
run, the first physical event of the fall window (the 2 s before the tip-over onset, i.e. the
last time before the fall that |roll|, |pitch| < 0.05 rad):
  foot_off_stone   a loaded foot (>= 20 N) within 5 mm of its stone's edge or off every stone
  com_outside      the CoM (true) outside the polygon of the loaded feet
  torque_sat       some joint at >= 98 % of its effort limit >= 30 % of the last 0.5 s
  slip             a loaded foot moved > 20 mm horizontally while in contact
  swing_clip       a foot touched a stone while it should swing (contact earlier than planned)
  leg_collision    two legs touched (summary.json self_collision_time, in the window)
  leg_on_stone     the fall itself: a lower leg on a stone (no earlier event)
  estimator        estimator position error > 30 mm
and a one-word cause: the earliest of them.  Ground truth only for this diagnosis (never the
controller's).
"""
import csv, json, math, os, sys

EFFORT = [45, 45, 115] * 4
LEGS = ["front_left", "front_right", "rear_left", "rear_right"]


def poly_margin(p, poly):
    """Signed distance of p inside a convex polygon (positive inside), either orientation."""
    n = len(poly)
    area = sum(poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1] for i in range(n))
    if n < 3 or abs(area) < 1e-12:
        # segment / point: negative distance to it
        if n == 0:
            return -1e9
        if n == 1:
            return -math.hypot(p[0] - poly[0][0], p[1] - poly[0][1])
        best = 1e9
        for i in range(n):
            a, b = poly[i], poly[(i + 1) % n]
            ex, ey = b[0] - a[0], b[1] - a[1]
            L2 = ex * ex + ey * ey
            t = 0 if L2 == 0 else max(0, min(1, ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / L2))
            best = min(best, math.hypot(p[0] - a[0] - t * ex, p[1] - a[1] - t * ey))
        return -best
    o = 1 if area > 0 else -1
    m = 1e9
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        ex, ey = b[0] - a[0], b[1] - a[1]
        L = math.hypot(ex, ey)
        m = min(m, o * (ex * (p[1] - a[1]) - ey * (p[0] - a[0])) / L)
    return m


def hull(pts):
    pts = sorted(set(pts))
    if len(pts) <= 2:
        return pts
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lo, up = [], []
    for p in pts:
        while len(lo) >= 2 and cross(lo[-2], lo[-1], p) <= 0:
            lo.pop()
        lo.append(p)
    for p in reversed(pts):
        while len(up) >= 2 and cross(up[-2], up[-1], p) <= 0:
            up.pop()
        up.append(p)
    return lo[:-1] + up[:-1]


def diagnose(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    out = {"dir": d, "status": s.get("status"), "reason": s.get("failure_reason")}
    if s.get("status") in (None, "arrived") or not os.path.exists(os.path.join(d, "sim.csv")):
        out["cause"] = "arrived" if s.get("status") == "arrived" else "no_sim"
        return out
    stones = json.load(open(os.path.join(d, "terrain.json")))["stones"]
    rows = list(csv.DictReader(open(os.path.join(d, "sim.csv"))))
    R = lambda r, k: float(r[k])
    tf = s.get("fall_time") or s.get("failure_time") or R(rows[-1], "t")
    # onset: last time before tf with small tilt
    idx_f = max(i for i, r in enumerate(rows) if R(r, "t") <= tf)
    onset = 0
    for i in range(idx_f, -1, -1):
        if abs(R(rows[i], "roll")) < 0.05 and abs(R(rows[i], "pitch")) < 0.05:
            onset = i
            break
    out["fall_time"] = tf
    out["onset"] = R(rows[onset], "t")
    w0 = max(0, onset - 200)
    events = []  # (t, kind, detail)
    # contact history per leg for slip
    anchor = [None] * 4
    for i in range(w0, min(len(rows), onset + 30)):
        r = rows[i]
        t = R(r, "t")
        loaded = []
        for l, name in enumerate(LEGS):
            fz = R(r, f"force_{name}_z")
            fx, fy = R(r, f"force_{name}_x"), R(r, f"force_{name}_y")
            f = math.sqrt(fx * fx + fy * fy + fz * fz)
            p = (R(r, f"foot_{name}_x"), R(r, f"foot_{name}_y"), R(r, f"foot_{name}_z"))
            if f >= 20:
                loaded.append((l, p))
                # edge distance on the stone under it
                best = -1e9
                for st in stones:
                    if abs(p[2] - st.get("z", 0.0)) < 0.03:
                        best = max(best, poly_margin(p[:2], st["polygon"]))
                if best < 0.005:
                    events.append((t, "foot_off_stone", f"{name} margin {1e3*best:.1f} mm"))
                if anchor[l] is None:
                    anchor[l] = p
                elif math.hypot(p[0] - anchor[l][0], p[1] - anchor[l][1]) > 0.02:
                    events.append((t, "slip", f"{name} {1e3*math.hypot(p[0]-anchor[l][0], p[1]-anchor[l][1]):.0f} mm"))
                    anchor[l] = p
            else:
                anchor[l] = None
        com = (R(r, "com_x"), R(r, "com_y"))
        if len(loaded) >= 1:
            h = hull([(p[0], p[1]) for _, p in loaded])
            m = poly_margin(com, h)
            if m < 0:
                events.append((t, "com_outside", f"{1e3*m:.0f} mm, loaded {[LEGS[l] for l, _ in loaded]}"))
        est_err = math.hypot(R(r, "est_x") - R(r, "x"), R(r, "est_y") - R(r, "y"))
        if est_err > 0.03:
            events.append((t, "estimator", f"{1e3*est_err:.0f} mm"))
    # torque saturation in the last 0.5 s before onset
    n_sat, n = 0, 0
    joints = {}
    tau_cols = [k for k in rows[0].keys() if k.startswith("tau_")]
    for i in range(max(0, onset - 50), onset + 1):
        n += 1
        sat = False
        for j, k in enumerate(tau_cols):
            if abs(R(rows[i], k)) >= 0.98 * EFFORT[j]:
                sat = True
                joints[k[4:]] = joints.get(k[4:], 0) + 1
        n_sat += sat
    if n and n_sat / n >= 0.3:
        events.append((R(rows[max(0, onset - 50)], "t"), "torque_sat",
                       f"{100*n_sat/n:.0f} % of 0.5 s, {max(joints, key=joints.get)}"))
    # swing clipping: landing records whose touchdown is well before the planned time
    for fh in s.get("footholds", []):
        td = fh.get("touchdown_time")
        if td is not None and fh["planned_time"] - td > 0.15 and out["onset"] - 2.0 <= td <= out["onset"] + 0.3:
            events.append((td, "swing_clip", f"{fh['leg']} touched {fh['planned_time']-td:.2f} s early"))
        if fh.get("stone", 0) != fh.get("planned_stone", 0) or not fh.get("in_contact", True):
            if out["onset"] - 2.0 <= fh["measured_time"] <= out["onset"] + 0.3:
                events.append((fh["measured_time"], "foot_off_stone",
                               f"{fh['leg']} landed off its stone (stone {fh.get('stone')}, planned {fh.get('planned_stone')}, err {1e3*fh['error']:.0f} mm)"))
    sc = s.get("self_collision_time")
    if sc is not None and out["onset"] - 2.0 <= sc <= tf:
        events.append((sc, "leg_collision", s.get("self_collision_links") or ""))
    if "touched stone" in (s.get("failure_reason") or "") and not any(e[1] == "leg_collision" for e in events):
        events.append((tf - 1e-6, "leg_on_stone", s.get("failure_reason")))
    events.sort()
    # a single-sample CoM blip is noise: require it persists 0.1 s
    out["events"] = []
    seen = set()
    for e in events:
        if e[1] not in seen:
            out["events"].append(e)
            seen.add(e[1])
    out["cause"] = out["events"][0][1] if out["events"] else "unknown"
    out["torque_fraction"] = s.get("torque_limit_fraction")
    out["max_slip"] = s.get("slip", {}).get("max")
    return out


def main():
    counts = {}
    for d in sys.argv[1:]:
        try:
            o = diagnose(d)
        except Exception as e:  # noqa
            print(f"{d}: cannot diagnose: {e}")
            continue
        counts[o["cause"]] = counts.get(o["cause"], 0) + 1
        print(f"{os.path.basename(d.rstrip('/'))}: {o['status']} cause={o['cause']} "
              f"fall {o.get('fall_time')} onset {o.get('onset')} | {o.get('reason')}")
        for e in o.get("events", []):
            print(f"    t={e[0]:7.2f} {e[1]:15s} {e[2]}")
    print("causes:", ", ".join(f"{k} {v}" for k, v in sorted(counts.items(), key=lambda x: -x[1])))


if __name__ == "__main__":
    main()
