#!/usr/bin/python3
"""A fake differential-drive robot for ROS 1: the test oracle of safenav-ros.

It knows the map and physics, nothing of the navigator:
  - publishes a latched /map (nav_msgs/OccupancyGrid) from a map_server YAML + PGM,
  - integrates /cmd_vel with the unicycle model at --rate Hz (default 50) and publishes /odom
    (nav_msgs/Odometry, pose in the odom frame) and /tf (odom -> base_link, and map -> odom when
    --odom-offset is given),
  - ray-casts /scan (sensor_msgs/LaserScan) against the true map (the map plus --unmapped-box
    obstacles) and the moving obstacles (--moving),
  - sends one goal on /move_base_simple/goal,
  - judges the run: reached (centre within --goal-tolerance of the goal, commanded to stop, for
    --settle s), collision (the robot
    disc overlaps an occupied or unknown cell, or a moving obstacle), or timeout,
and prints one JSON line, exiting 0 (reached; stayed with --expect stay; resumed with
--expect resume: drove 0.1 m after a --fault window passed without a command), 1 collision,
2 timeout, 3 moved although --expect stay, 4 bad input, 5 a non-zero command in a fault window.

Faults for the bad-input tests (--fault KIND@T, seconds after start):
  nan-odom@T     odometry with NaN positions from T for --fault-duration s
  stop-odom@T    no odometry from T for --fault-duration s
  short-map      the map's data has one cell fewer than width x height
  map-delay@T    the map is published only at T (the goal is sent first)
During a fault window (from T + --fault-grace to its end) every command must be zero.

Run with /usr/bin/python3 (the Debian interpreter that has rospy).
"""

import argparse
import json
import math
import os
import sys
import time

import rospy
import yaml
from geometry_msgs.msg import PoseStamped, TransformStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

FREE, OCCUPIED, UNKNOWN = 0, 1, 2


def read_pgm(path):
    """(width, height, maxval, pixels top row first) of a binary or ASCII PGM."""
    with open(path, "rb") as f:
        data = f.read()
    tokens, i = [], 0
    while len(tokens) < 4:
        while data[i : i + 1].isspace():
            i += 1
        if data[i : i + 1] == b"#":
            while data[i : i + 1] not in (b"\n", b""):
                i += 1
            continue
        j = i
        while not data[j : j + 1].isspace():
            j += 1
        tokens.append(data[i:j])
        i = j
    magic, w, h, maxval = tokens[0], int(tokens[1]), int(tokens[2]), int(tokens[3])
    if magic == b"P5":
        i += 1
        if maxval < 256:
            px = list(data[i : i + w * h])
        else:
            px = [data[i + 2 * k] * 256 + data[i + 2 * k + 1] for k in range(w * h)]
    elif magic == b"P2":
        px = [int(t) for t in data[i:].split()][: w * h]
    else:
        raise ValueError("%s: not a PGM (magic %r)" % (path, magic))
    if len(px) != w * h:
        raise ValueError("%s: %d pixels, expected %d" % (path, len(px), w * h))
    return w, h, maxval, px


class Map:
    """The true world: cells row 0 at the bottom, map_server's trinary rule."""

    def __init__(self, yaml_path):
        with open(yaml_path) as f:
            meta = yaml.safe_load(f)
        image = meta["image"]
        if not os.path.isabs(image):
            image = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), image)
        self.res = float(meta["resolution"])
        self.ox, self.oy = float(meta["origin"][0]), float(meta["origin"][1])
        negate = int(meta.get("negate", 0))
        occ_t = float(meta.get("occupied_thresh", 0.65))
        free_t = float(meta.get("free_thresh", 0.196))
        w, h, maxval, px = read_pgm(image)
        self.w, self.h = w, h
        self.cells = bytearray(w * h)
        for row in range(h):
            for col in range(w):
                p = px[row * w + col] / maxval
                occ = p if negate else 1.0 - p
                s = OCCUPIED if occ > occ_t else FREE if occ < free_t else UNKNOWN
                self.cells[(h - 1 - row) * w + col] = s
        self.published = bytes(self.cells)

    def add_box(self, x0, y0, x1, y1):
        """Occupies every cell whose centre is in the box (the true world, not the map)."""
        for cy in range(self.h):
            for cx in range(self.w):
                x, y = self.ox + (cx + 0.5) * self.res, self.oy + (cy + 0.5) * self.res
                if x0 <= x <= x1 and y0 <= y <= y1:
                    self.cells[cy * self.w + cx] = OCCUPIED

    def state(self, cx, cy):
        if 0 <= cx < self.w and 0 <= cy < self.h:
            return self.cells[cy * self.w + cx]
        return OCCUPIED

    def clearance(self, x, y, radius):
        """Distance from (x, y) to the nearest occupied or unknown cell square within
        radius + one cell (larger values are reported as that bound)."""
        r = self.res
        reach = radius + r
        best = reach
        cx0, cx1 = int(math.floor((x - reach - self.ox) / r)), int(math.floor((x + reach - self.ox) / r))
        cy0, cy1 = int(math.floor((y - reach - self.oy) / r)), int(math.floor((y + reach - self.oy) / r))
        for cy in range(cy0, cy1 + 1):
            for cx in range(cx0, cx1 + 1):
                if self.state(cx, cy) == FREE:
                    continue
                lx, ly = self.ox + cx * r, self.oy + cy * r
                dx = max(lx - x, 0.0, x - (lx + r))
                dy = max(ly - y, 0.0, y - (ly + r))
                best = min(best, math.hypot(dx, dy))
        return best

    def ray(self, x, y, angle, max_range):
        """Distance along the ray to the first occupied cell (grid traversal), or None."""
        r = self.res
        dx, dy = math.cos(angle), math.sin(angle)
        gx, gy = (x - self.ox) / r, (y - self.oy) / r
        cx, cy = int(math.floor(gx)), int(math.floor(gy))
        step_x = 1 if dx > 0 else -1
        step_y = 1 if dy > 0 else -1
        inf = float("inf")
        t_dx = abs(1.0 / dx) if dx != 0 else inf
        t_dy = abs(1.0 / dy) if dy != 0 else inf
        t_x = ((cx + 1 - gx) if dx > 0 else (gx - cx)) * t_dx if dx != 0 else inf
        t_y = ((cy + 1 - gy) if dy > 0 else (gy - cy)) * t_dy if dy != 0 else inf
        limit = max_range / r
        t = 0.0
        while t <= limit:
            if not (0 <= cx < self.w and 0 <= cy < self.h):
                return None
            if self.cells[cy * self.w + cx] == OCCUPIED:
                return t * r
            if t_x < t_y:
                t, t_x, cx = t_x, t_x + t_dx, cx + step_x
            else:
                t, t_y, cy = t_y, t_y + t_dy, cy + step_y
        return None


class Mover:
    """A disc going back and forth between two points at a constant speed."""

    def __init__(self, spec):
        x0, y0, x1, y1, speed, radius = (float(v) for v in spec.split(","))
        self.a, self.b, self.speed, self.radius = (x0, y0), (x1, y1), speed, radius
        self.length = math.hypot(x1 - x0, y1 - y0)

    def at(self, t):
        if self.length == 0 or self.speed == 0:
            return self.a
        s = (self.speed * t) % (2 * self.length)
        f = (s if s <= self.length else 2 * self.length - s) / self.length
        return (self.a[0] + f * (self.b[0] - self.a[0]), self.a[1] + f * (self.b[1] - self.a[1]))


def ray_disc(x, y, angle, cx, cy, radius):
    dx, dy = math.cos(angle), math.sin(angle)
    fx, fy = x - cx, y - cy
    b = fx * dx + fy * dy
    c = fx * fx + fy * fy - radius * radius
    disc = b * b - c
    if disc < 0:
        return None
    t = -b - math.sqrt(disc)
    return t if t >= 0 else None


def quat(yaw):
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def triple(text, n):
    v = [float(s) for s in text.split(",")]
    if len(v) != n or not all(math.isfinite(x) for x in v):
        raise ValueError("expected %d comma-separated numbers, got %r" % (n, text))
    return v


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--map", required=True, help="map_server YAML")
    ap.add_argument("--start", required=True, help="x,y,yaw (map frame, m, rad)")
    ap.add_argument("--goal", required=True, help="x,y (map frame, m)")
    ap.add_argument("--radius", type=float, default=0.1, help="robot disc radius (m)")
    ap.add_argument("--goal-tolerance", type=float, default=0.25)
    ap.add_argument("--settle", type=float, default=0.5,
                    help="s the robot must be at the goal with a zero command to count as reached")
    ap.add_argument("--timeout", type=float, default=60.0, help="s")
    ap.add_argument("--rate", type=float, default=50.0, help="integration and odom rate (Hz)")
    ap.add_argument("--scan-rate", type=float, default=10.0)
    ap.add_argument("--beams", type=int, default=180)
    ap.add_argument("--range-max", type=float, default=3.5)
    ap.add_argument("--moving", action="append", default=[], help="x0,y0,x1,y1,speed,radius")
    ap.add_argument("--unmapped-box", action="append", default=[], help="x0,y0,x1,y1 (true world only)")
    ap.add_argument("--odom-offset", help="x,y,yaw of the odom frame in the map frame (publishes map->odom)")
    ap.add_argument("--expect", choices=["reach", "stay", "resume"], default="reach",
                    help="resume: pass once the robot drove 0.1 m after the fault window")
    ap.add_argument("--stay-for", type=float, default=6.0, help="with --expect stay: watch this long (s)")
    ap.add_argument("--fault", help="nan-odom@T, stop-odom@T, short-map, map-delay@T")
    ap.add_argument("--fault-duration", type=float, default=3.0)
    ap.add_argument("--fault-grace", type=float, default=0.8, help="s after a fault starts before commands must be zero")
    ap.add_argument("--goal-delay", type=float, default=1.0, help="s after start before the goal is sent")
    ap.add_argument("--trace", help="write t,x,y,yaw,v,w rows (map frame) to this CSV")
    args = ap.parse_args(rospy.myargv()[1:])

    def finish(outcome, code, **extra):
        line = dict(outcome=outcome, **extra)
        print(json.dumps(line), flush=True)
        rospy.signal_shutdown(outcome)
        sys.exit(code)

    try:
        world = Map(args.map)
        for box in args.unmapped_box:
            world.add_box(*triple(box, 4))
        x, y, yaw = triple(args.start, 3)
        gx, gy = triple(args.goal, 2)
        movers = [Mover(m) for m in args.moving]
        off = triple(args.odom_offset, 3) if args.odom_offset else None
        fault, fault_t = None, 0.0
        if args.fault:
            kind, _, at = args.fault.partition("@")
            if kind not in ("nan-odom", "stop-odom", "short-map", "map-delay"):
                raise ValueError("unknown fault %r" % kind)
            fault, fault_t = kind, float(at or 0.0)
    except (OSError, ValueError, KeyError, yaml.YAMLError) as e:
        print(json.dumps(dict(outcome="bad-input", error=str(e))), flush=True)
        sys.exit(4)

    rospy.init_node("fake_robot", disable_signals=False)
    map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
    odom_pub = rospy.Publisher("/odom", Odometry, queue_size=10)
    tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
    scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=5)
    goal_pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
    cmd = {"v": 0.0, "w": 0.0, "t": None}
    cmds = []  # (t, v, w) as received

    t0 = time.monotonic()

    def on_cmd(msg):
        v, w = msg.linear.x, msg.angular.z
        now = time.monotonic() - t0
        cmds.append((now, v, w))
        # A non-finite command is a navigator bug: the base refuses it and stops.
        if math.isfinite(v) and math.isfinite(w):
            cmd["v"], cmd["w"] = v, w
        else:
            cmd["v"], cmd["w"] = 0.0, 0.0
        cmd["t"] = now

    rospy.Subscriber("/cmd_vel", Twist, on_cmd, queue_size=10)

    def map_msg():
        m = OccupancyGrid()
        m.header.frame_id = "map"
        m.header.stamp = rospy.Time.now()
        m.info.resolution = world.res
        m.info.width, m.info.height = world.w, world.h
        m.info.origin.position.x, m.info.origin.position.y = world.ox, world.oy
        m.info.origin.orientation.w = 1.0
        m.data = [0 if s == FREE else 100 if s == OCCUPIED else -1 for s in world.published]
        if fault == "short-map":
            m.data = m.data[:-1]
        return m

    map_sent = False
    if fault != "map-delay":
        map_pub.publish(map_msg())
        map_sent = True
    goal_sent = False

    trace = open(args.trace, "w") if args.trace else None
    if trace:
        trace.write("t_s,x_m,y_m,yaw_rad,v_m_s,omega_rad_s\n")

    dt_nominal = 1.0 / args.rate
    next_scan = 0.0
    last = time.monotonic()
    length = 0.0
    min_clear = float("inf")
    max_disp = 0.0
    sx, sy = x, y
    rate = rospy.Rate(args.rate)
    odom_frame = "odom"
    resume_from = None  # where the robot was when the fault window was judged
    settled_since = None  # since when the robot is at the goal with a zero command
    while not rospy.is_shutdown():
        now_abs = time.monotonic()
        t = now_abs - t0
        dt = min(now_abs - last, 5 * dt_nominal)
        last = now_abs
        v, w = cmd["v"], cmd["w"]
        # Unicycle, heading at the start of the step (safenav's eq 8 reading).
        nx, ny = x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw)
        length += math.hypot(nx - x, ny - y)
        x, y, yaw = nx, ny, math.atan2(math.sin(yaw + w * dt), math.cos(yaw + w * dt))
        max_disp = max(max_disp, math.hypot(x - sx, y - sy))
        if trace:
            trace.write("%.3f,%.4f,%.4f,%.4f,%.4f,%.4f\n" % (t, x, y, yaw, v, w))

        clear = world.clearance(x, y, args.radius)
        for m in movers:
            mx, my = m.at(t)
            clear = min(clear, math.hypot(x - mx, y - my) - m.radius)
        min_clear = min(min_clear, clear)
        summary = dict(
            time_s=round(t, 3),
            final=[round(x, 3), round(y, 3), round(yaw, 3)],
            path_length_m=round(length, 3),
            min_clearance_m=round(min_clear, 3),
            max_displacement_m=round(max_disp, 3),
            commands=len(cmds),
        )
        if clear < args.radius:
            finish("collision", 1, **summary)

        if fault == "map-delay" and not map_sent and t >= fault_t:
            map_pub.publish(map_msg())
            map_sent = True
        if not goal_sent and t >= args.goal_delay:
            g = PoseStamped()
            g.header.frame_id = "map"
            g.header.stamp = rospy.Time.now()
            g.pose.position.x, g.pose.position.y = gx, gy
            g.pose.orientation.w = 1.0
            goal_pub.publish(g)
            goal_sent = True

        # Odometry in the odom frame: map = off * odom, so odom = off^-1 * map.
        ox, oy, oyaw = x, y, yaw
        if off:
            c, s = math.cos(off[2]), math.sin(off[2])
            dx, dy = x - off[0], y - off[1]
            ox, oy, oyaw = c * dx + s * dy, -s * dx + c * dy, yaw - off[2]
        in_fault = fault in ("nan-odom", "stop-odom") and fault_t <= t < fault_t + args.fault_duration
        stamp = rospy.Time.now()
        if not (in_fault and fault == "stop-odom"):
            o = Odometry()
            o.header.frame_id = odom_frame
            o.header.stamp = stamp
            o.child_frame_id = "base_link"
            o.pose.pose.position.x = float("nan") if (in_fault and fault == "nan-odom") else ox
            o.pose.pose.position.y = oy
            q = quat(oyaw)
            o.pose.pose.orientation.z, o.pose.pose.orientation.w = q[2], q[3]
            o.twist.twist.linear.x, o.twist.twist.angular.z = v, w
            odom_pub.publish(o)
            tfs = TFMessage()
            tb = TransformStamped()
            tb.header.frame_id, tb.header.stamp, tb.child_frame_id = odom_frame, stamp, "base_link"
            tb.transform.translation.x, tb.transform.translation.y = ox, oy
            tb.transform.rotation.z, tb.transform.rotation.w = q[2], q[3]
            tfs.transforms.append(tb)
            if off:
                tm = TransformStamped()
                tm.header.frame_id, tm.header.stamp, tm.child_frame_id = "map", stamp, odom_frame
                tm.transform.translation.x, tm.transform.translation.y = off[0], off[1]
                qm = quat(off[2])
                tm.transform.rotation.z, tm.transform.rotation.w = qm[2], qm[3]
                tfs.transforms.append(tm)
            tf_pub.publish(tfs)

        if t >= next_scan:
            next_scan = t + 1.0 / args.scan_rate
            sc = LaserScan()
            sc.header.frame_id, sc.header.stamp = "base_link", stamp
            n = args.beams
            sc.angle_min, sc.angle_increment = -math.pi, 2 * math.pi / n
            sc.angle_max = sc.angle_min + (n - 1) * sc.angle_increment
            sc.range_min, sc.range_max = 0.05, args.range_max
            sc.scan_time, sc.time_increment = 1.0 / args.scan_rate, 0.0
            movers_now = [(m.at(t), m.radius) for m in movers]
            ranges = []
            for k in range(n):
                a = yaw + sc.angle_min + k * sc.angle_increment
                best = world.ray(x, y, a, args.range_max)
                for (mx, my), mr in movers_now:
                    d = ray_disc(x, y, a, mx, my, mr)
                    if d is not None and (best is None or d < best):
                        best = d
                ranges.append(best if best is not None and best < args.range_max else float("inf"))
            sc.ranges = ranges
            scan_pub.publish(sc)

        if fault in ("nan-odom", "stop-odom") and t >= fault_t + args.fault_duration + 0.5:
            window = [c for c in cmds if fault_t + args.fault_grace <= c[0] < fault_t + args.fault_duration]
            worst = max([abs(c[1]) + abs(c[2]) for c in window] or [0.0])
            summary["fault_window_commands"] = len(window)
            summary["fault_window_max_cmd"] = worst
            if worst > 0.0 or not window:
                finish("fault-violated", 5, **summary)
            fault = "checked"
            resume_from = (x, y)
        if fault == "map-delay" and t >= fault_t and "before_map_max_cmd" not in summary:
            early = [c for c in cmds if c[0] < fault_t]
            worst = max([abs(c[1]) + abs(c[2]) for c in early] or [0.0])
            if worst > 0.0:
                summary["before_map_max_cmd"] = worst
                finish("fault-violated", 5, **summary)
            if resume_from is None:
                resume_from = (x, y)
        if args.expect == "resume" and resume_from is not None:
            if math.hypot(x - resume_from[0], y - resume_from[1]) >= 0.1:
                finish("resumed", 0, **summary)

        # Reached: within the tolerance and told to stop (zero command) for --settle s.
        at_goal = math.hypot(x - gx, y - gy) <= args.goal_tolerance
        if at_goal and v == 0.0 and w == 0.0:
            if settled_since is None:
                settled_since = t
            if args.expect == "reach" and t - settled_since >= args.settle:
                finish("reached", 0, **summary)
        else:
            settled_since = None
        if args.expect == "stay":
            if max_disp > 0.05:
                finish("moved", 3, **summary)
            if t >= args.stay_for:
                finish("stayed", 0, **summary)
        if t >= args.timeout:
            finish("timeout", 2, **summary)
        rate.sleep()


if __name__ == "__main__":
    main()
