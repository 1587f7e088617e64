"""rlarm_geom - the arm's geometry and the scenario, as PAPER-NOTES fixes them.

Frame: shoulder at the origin, x right, y up. theta1 is link 1's angle from the
downward vertical (counter-clockwise positive), theta2 the relative elbow angle:
    elbow = l1 (sin th1, -cos th1),  tip = elbow + l2 (sin(th1 - th2), -cos(th1 - th2)).
Obstacles are rectangles [x0, y0, x1, y1] (m); a collision is any point of
either link inside one. Used for drawing and, when `rlarm cspace` is not
available, for a numpy configuration-space map of the same definition as
trainer/sim/cspace.h (cell centres, 4-connected flood fill from both IK solutions).
"""

import collections
import math

import numpy as np

L1, L2 = 0.23, 0.25
CSPACE_N = 240


class Scenario:
    """The part of a scenario the figures need. Defaults: PAPER-NOTES."""

    def __init__(self):
        self.th_min = [math.pi / 4, -3 * math.pi / 4]
        self.th_max = [7 * math.pi / 4, 3 * math.pi / 4]
        self.dest = (-0.193, 0.395)
        self.tol = 0.03
        self.obstacles = [("A", (-0.40, -0.06, -0.10, 0.00)),
                          ("B", (0.06, 0.30, 0.30, 0.48)),
                          ("C", (0.26, -0.02, 0.48, 0.10))]
        self.max_steps = 100
        self.source = "default scenario (PAPER-NOTES)"

    @classmethod
    def load(cls, path):
        """Read the key = value scenario file of trainer/io/scenario_file.h over the
        defaults (the first `obstacle` line replaces the default obstacles).
        Keys the figures do not use are accepted and ignored."""
        s = cls()
        s.source = str(path)
        replaced = False
        with open(path) as fh:
            for n, line in enumerate(fh, 1):
                line = line.split("#", 1)[0].strip()
                if not line:
                    continue
                if "=" not in line:
                    raise ValueError("%s:%d: expected key = value" % (path, n))
                key, val = (p.strip() for p in line.split("=", 1))
                try:
                    nums = [float(v) for v in val.split(",")] if key != "model" else []
                except ValueError:
                    raise ValueError("%s:%d: %s: bad number in %r" % (path, n, key, val)) from None
                if key == "obstacle":
                    if len(nums) != 4:
                        raise ValueError("%s:%d: obstacle needs X0, Y0, X1, Y1" % (path, n))
                    if not replaced:
                        s.obstacles, replaced = [], True
                    s.obstacles.append((chr(ord("A") + len(s.obstacles)), tuple(nums)))
                elif key == "dest":
                    s.dest = tuple(nums[:2])
                elif key == "tol":
                    s.tol = nums[0]
                elif key == "max_steps":
                    s.max_steps = int(nums[0])
                elif key in ("theta1_min", "theta2_min", "theta1_max", "theta2_max"):
                    (s.th_min if key.endswith("min") else s.th_max)[int(key[5]) - 1] = nums[0]
        return s

    def ik(self):
        """The two inverse-kinematics solutions (theta1, theta2) of the destination,
        theta2 < 0 first (the paper's peak (1)), then theta2 > 0 (peak (2))."""
        return ik(*self.dest)


def fk(th1, th2):
    """Elbow and tip positions (ex, ey, tx, ty), arrays like th1."""
    th1 = np.asarray(th1, dtype=float)
    th2 = np.asarray(th2, dtype=float)
    ex, ey = L1 * np.sin(th1), -L1 * np.cos(th1)
    phi = th1 - th2
    return ex, ey, ex + L2 * np.sin(phi), ey - L2 * np.cos(phi)


def ik(x, y):
    r2 = x * x + y * y
    c2 = (r2 - L1 * L1 - L2 * L2) / (2 * L1 * L2)
    if abs(c2) > 1:
        raise ValueError("destination (%g, %g) is out of reach" % (x, y))
    psi = math.atan2(x, -y)
    out = []
    for th2 in (-math.acos(c2), math.acos(c2)):
        th1 = psi + math.atan2(L2 * math.sin(th2), L1 + L2 * math.cos(th2))
        out.append((th1 % (2 * math.pi), th2))
    return out


def segment_hits_rect(x0, y0, x1, y1, rect):
    """True where the segment (x0,y0)-(x1,y1) has a point inside the closed
    rectangle rect = (rx0, ry0, rx1, ry1) (Liang-Barsky clipping, vectorized)."""
    rx0, ry0, rx1, ry1 = rect
    dx, dy = x1 - x0, y1 - y0
    t0 = np.zeros(np.broadcast(x0, x1).shape)
    t1 = np.ones_like(t0)
    ok = np.ones(t0.shape, dtype=bool)
    for p, q in ((-dx, x0 - rx0), (dx, rx1 - x0), (-dy, y0 - ry0), (dy, ry1 - y0)):
        p = np.broadcast_to(p, t0.shape)
        q = np.broadcast_to(q, t0.shape)
        par = p == 0
        ok &= ~(par & (q < 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(par, 0.0, q / np.where(par, 1.0, p))
        t0 = np.where(~par & (p < 0), np.maximum(t0, r), t0)
        t1 = np.where(~par & (p > 0), np.minimum(t1, r), t1)
    return ok & (t0 <= t1)


def arm_collides(scn, th1, th2):
    """True where configuration (th1, th2) puts a link inside an obstacle."""
    ex, ey, tx, ty = fk(th1, th2)
    hit = np.zeros(np.shape(ex), dtype=bool)
    zero = np.zeros_like(ex)
    for _, rect in scn.obstacles:
        hit |= segment_hits_rect(zero, zero, ex, ey, rect)
        hit |= segment_hits_rect(ex, ey, tx, ty, rect)
    return hit


def cspace_numpy(scn, n=CSPACE_N):
    """(theta1 centres, theta2 centres, label[i1, i2]) with 0 blocked, 1 trapped,
    2 reachable: collision test at every cell centre, then a 4-connected flood
    fill from the cells of both IK solutions."""
    t1 = scn.th_min[0] + (np.arange(n) + 0.5) * (scn.th_max[0] - scn.th_min[0]) / n
    t2 = scn.th_min[1] + (np.arange(n) + 0.5) * (scn.th_max[1] - scn.th_min[1]) / n
    T1, T2 = np.meshgrid(t1, t2, indexing="ij")
    free = ~arm_collides(scn, T1, T2)
    lab = np.where(free, 1, 0)
    todo = collections.deque()
    for a, b in scn.ik():
        i = int((a - scn.th_min[0]) / (scn.th_max[0] - scn.th_min[0]) * n)
        j = int((b - scn.th_min[1]) / (scn.th_max[1] - scn.th_min[1]) * n)
        if 0 <= i < n and 0 <= j < n and lab[i, j] == 1:
            lab[i, j] = 2
            todo.append((i, j))
    while todo:
        i, j = todo.popleft()
        for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= a < n and 0 <= b < n and lab[a, b] == 1:
                lab[a, b] = 2
                todo.append((a, b))
    return t1, t2, lab
