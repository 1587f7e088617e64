#!/usr/bin/env python3
"""rlarm_export - write the C header that compiles trained tables into the firmware.

    rlarm_export.py TABLES.bin -o rlarm_tables_gen.h [--format f32|i16|i8] [--functions mu|mu,v|all]
                    [--dequantized OUT.bin]

The header holds const arrays (flash) of the chosen functions (mu1, mu2 always, and
mu3 for tables of three joints; V
for monitoring; sigma too with "all", which on-line learning needs), one
ctrl_tables_t descriptor `rlarm_tables` pointing at them (include/rlarm_ctrl.h),
and the CMAC layout, the source file's CRC-32, the arrays' CRC-32
(RLARM_TABLES_ARRAYS_CRC32, the descriptor's crc32: ctrl_init refuses arrays that do
not match it), the trained control period (RLARM_TABLES_DT in s, RLARM_TABLES_DT_US
for timers, the descriptor's dt) and the training run's seed and configuration as
macros. Static assertions stop the build when the header does not
match the firmware's rlarm_config.h (K, joints, capacity), when its layout is not
self-consistent (direct size = K * prod(Q), hashed size a power of two), or when
the build pins another layout with -DRLARM_EXPECT_LAYOUT_ID=0x....
With RLARM_TABLES_LAYOUT_ONLY defined the header gives the layout's macros alone
(RLARM_TABLES_LO, _SCALE = float32(K / width), _Q0.., _SIZE, _HASHED, _FORMAT):
the firmware's controller (RLARM_CTRL_FIXED) compiles them in as constants.

Int16 and int8 quantization, in IEEE double so that this tool and C agree on every
integer, with M = 32767 (int16) or 127 (int8):
    scale = max|w| / M (1.0 for an all-zero table)
    q = sign(w) * floor(|w| / scale + 0.5), saturated to [-M, M]
The descriptor's scale is float32(scale); the controller computes
mu = (float)(sum of the K integers as int32) * scale.

Tables of the goal build (build/rlarm-goal: two goal inputs after the joint state,
include/rlarm_goal.h) give a header for a firmware built with RLARM_GOAL_INPUTS=2:
the layout of all six inputs, the goal geometry (RLARM_TABLES_GOAL_ENC, _LINK and
the descriptor's goal), which the layout id and the arrays' CRC-32 cover; a static
assertion stops a build of the other kind.

--dequantized OUT.bin also writes a tables file equal to the input but for the
exported functions, each weight replaced by the value the controller gives its
integer, float32(q) * float32(scale): the trainer's evaluation (`rlarm eval`)
on it measures the quantized tables (the table-size study).

Deterministic: no timestamp; the same input gives the same bytes.
"""

import argparse
import os
import re
import struct
import sys
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rlarm_tables import Tables, TablesError, func_names, per_joint  # noqa: E402

TOOL_VERSION = "1.0"
CTRL_TABLES_VERSION = 3
I16_MAX = 32767
I8_MAX = 127
# --format: (C macro, C type, the integers' magnitude bound or None, bytes per weight)
FORMATS = {"f32": ("CTRL_FMT_F32", "float", None, 4), "i16": ("CTRL_FMT_I16", "int16_t", I16_MAX, 2),
           "i8": ("CTRL_FMT_I8", "int8_t", I8_MAX, 1)}
# --functions: the functions exported, for an arm of J joints
FUNC_SETS = {"mu": lambda j: func_names(j)[1:1 + j], "mu,v": lambda j: func_names(j)[:1 + j],
             "all": func_names}
C_FUNC = {"V": "RLARM_F_V", "mu1": "RLARM_F_MU(0)", "mu2": "RLARM_F_MU(1)",
          "sigma1": "RLARM_F_SIGMA(0)", "sigma2": "RLARM_F_SIGMA(1)"}


def quantize(w, qmax=I16_MAX):
    """(integer array, scale as Python float = double) of float32 weights w, as above,
    for integers of magnitude up to qmax (I16_MAX: int16, I8_MAX: int8)."""
    w = np.asarray(w, dtype=np.float64)
    if not np.all(np.isfinite(w)):
        raise ValueError("table has non-finite weights")
    m = float(np.max(np.abs(w))) if w.size else 0.0
    scale = m / qmax if m > 0.0 else 1.0
    q = np.sign(w) * np.floor(np.abs(w) / scale + 0.5)
    q = np.clip(q, -qmax, qmax).astype(np.int16 if qmax == I16_MAX else np.int8)
    return q, scale


def dequantize(q, scale):
    """The controller's value of each integer: float32(q) * float32(scale)."""
    return np.asarray(q, np.float32) * np.float32(scale)


def goal_bytes(t):
    """The goal geometry as the C descriptor holds it (enc u32, links f32); b"" for
    tables without goal inputs."""
    if not t.goal_inputs:
        return b""
    return struct.pack("<I", t.goal_enc) + np.asarray(t.goal_link, "<f4").tobytes()


def c_float(v):
    """A float32 value as a C literal that parses back to the same bits."""
    v = np.float32(v)
    if not np.isfinite(v):
        raise ValueError("non-finite value %r" % v)
    s = "%.9e" % float(v)
    assert np.float32(float(s)) == v
    return s + "f"


def layout_id(t):
    """CRC-32 of the layout (K, size, hashed, lo, width, q as little-endian words):
    a build can pin it with -DRLARM_EXPECT_LAYOUT_ID."""
    b = struct.pack("<3I", t.K, t.size, t.hashed)
    b += np.asarray(t.lo, "<f4").tobytes() + np.asarray(t.width, "<f4").tobytes()
    b += np.asarray(t.q, "<u4").tobytes() + goal_bytes(t)
    return zlib.crc32(b) & 0xFFFFFFFF


def dt_us(dt):
    """The control period in whole microseconds (a timer's reload); dt must be one."""
    us = int(round(float(dt) * 1e6))
    if us < 1 or us > 10 ** 9:
        raise ValueError("dt %g s: the period must be 1 us .. 1000 s" % dt)
    return us


def arrays_crc32(arrays, names, goal=b""):
    """CRC-32 of the exported arrays, by function index (names: func_names order), as
    ctrl_tables_crc32: the goal geometry's bytes first (goal_bytes), then float32
    arrays as little-endian bytes; int16 and int8 ones preceded by their float32
    scale."""
    crc = zlib.crc32(goal)
    for name in names:
        if name in arrays:
            crc = zlib.crc32(arrays[name], crc)
    return crc & 0xFFFFFFFF


def array_lines(values, fmt, per_line):
    out = []
    for i in range(0, len(values), per_line):
        out.append("    " + ", ".join(fmt(v) for v in values[i:i + per_line]) + ",")
    return out


def generate(t, source, fmt, funcs, guard="RLARM_TABLES_GEN_H"):
    if not re.fullmatch(r"[A-Z_][A-Z0-9_]*", guard):
        raise ValueError("bad include guard %r" % guard)
    if not np.all(np.isfinite(t.w)):
        raise ValueError("%s: the tables hold non-finite weights" % source)
    fmt_macro, ctype, qmax, _ = FORMATS[fmt]
    N, K, size = t.N, t.K, t.size
    L = []
    w = L.append
    w("/*")
    w(" * Generated by tools/rlarm_export.py %s - do not edit." % TOOL_VERSION)
    w(" * Source: %s (CRC-32 0x%08x), %s" % (source, t.crc, t.describe().split(": ", 1)[1]))
    w(" * Training run: preset %s, seed %d, %d cycles, %s model, dt %g s, torque_max %g Nm,"
      % (t.preset, t.seed, t.cycles, t.model, t.dt, t.torque_max))
    w(" *   alpha %g beta %s lambda %g gamma %g sigma_init %s sigma in [%s, %s] |mu| <= %s queue %d,"
      % (t.alpha, per_joint(t.beta), t.lambda_, t.gamma, per_joint(t.sigma_init),
         per_joint(t.sigma_min), per_joint(t.sigma_max), per_joint(t.mu_max), t.queue_len))
    w(" *   scenario hash 0x%08x." % t.scenario_hash)
    w(" * Format: %s; functions: %s." % ("float32" if fmt == "f32" else "%s with a per-table scale"
                                        % ctype[:-2], ", ".join(funcs)))
    if qmax:
        w(" * %s quantization (IEEE double): scale = max|w| / %d (1.0 if all zero),"
          % (ctype[:-2].capitalize(), qmax))
        w(" *   q = sign(w) * floor(|w| / scale + 0.5) saturated to [-%d, %d];" % (qmax, qmax))
        w(" *   the controller uses mu = (float)(sum of the K %s as int32) * (float)scale."
          % ctype[:-2])
    if t.goal_inputs:
        w(" * Goal inputs: 2 after the joint state, %s (rlarm_goal.h), links %s m:"
          % ("the error D - tip" if t.goal_enc == 0 else "the destination D",
             ", ".join("%.9g" % v for v in t.goal_link)))
        w(" *   for a firmware built with RLARM_GOAL_INPUTS=2 (ctrl_set_dest gives D).")
    w(" * Include this header in ONE translation unit: its arrays are static const (flash).")
    w(" */")
    w("#ifndef %s" % guard)
    w("#define %s" % guard)
    w("")
    w("#include <stddef.h>")
    w("#include <stdint.h>")
    w('#include "rlarm_config.h"')
    w('#include "rlarm_ctrl.h"')
    w("")
    w("#define RLARM_TABLES_VERSION %d" % CTRL_TABLES_VERSION)
    w("#if !defined(CTRL_TABLES_VERSION) || CTRL_TABLES_VERSION != RLARM_TABLES_VERSION")
    w('#error "rlarm tables header of descriptor version %d: regenerate it with this firmware\'s tools/rlarm_export.py"'
      % CTRL_TABLES_VERSION)
    w("#endif")
    w("")
    w("/* The CMAC layout these tables were made for. */")
    w("#define RLARM_TABLES_JOINTS %du" % t.joints)
    w("#define RLARM_TABLES_GOAL_INPUTS %du /* goal inputs after the joint state */" % t.goal_inputs)
    w("#define RLARM_TABLES_K %du" % K)
    w("#define RLARM_TABLES_SIZE %du          /* cells per function */" % size)
    w("#define RLARM_TABLES_HASHED %du" % t.hashed)
    w("#define RLARM_TABLES_DIRECT_CELLS %du  /* K * prod(Q) */" % (K * t.cells))
    for i in range(N):
        w("#define RLARM_TABLES_Q%d %du" % (i, t.q[i]))
    w("#define RLARM_TABLES_LO {%s}" % ", ".join(c_float(v) for v in t.lo))
    w("#define RLARM_TABLES_WIDTH {%s}" % ", ".join(c_float(v) for v in t.width))
    # K / width in float32, as cmac_layout_init computes it (IEEE division, correctly rounded)
    w("#define RLARM_TABLES_SCALE {%s} /* K / width */"
      % ", ".join(c_float(np.float32(K) / np.float32(v)) for v in t.width))
    w("#define RLARM_TABLES_HASH \"%s\"" % ("FNV-1a-32 + fmix32 of (k, elements), masked"
                                            if t.hashed else "none (direct index)"))
    w("#define RLARM_TABLES_LAYOUT_ID 0x%08xu /* CRC-32 of K, size, hashed, lo, width, q%s */"
      % (layout_id(t), ", the goal geometry" if t.goal_inputs else ""))
    if t.goal_inputs:
        w("#define RLARM_TABLES_GOAL_ENC %du /* GOAL_ENC_%s */"
          % (t.goal_enc, "ERROR" if t.goal_enc == 0 else "ABS"))
        w("#define RLARM_TABLES_GOAL_LINK {%s} /* m */" % ", ".join(c_float(v) for v in t.goal_link))
    w("#define RLARM_TABLES_FORMAT %s" % fmt_macro)
    w("#define RLARM_TABLES_SRC_CRC32 0x%08xu" % t.crc)
    w("#define RLARM_TABLES_SEED %du" % t.seed)
    w("#define RLARM_TABLES_CYCLES %du" % t.cycles)
    w('#define RLARM_TABLES_PRESET "%s"' % re.sub(r"[^A-Za-z0-9_.-]", "?", t.preset))
    w("#define RLARM_TABLES_TORQUE_MAX %s /* Nm, as trained */" % c_float(t.torque_max))
    w("#define RLARM_TABLES_DT %s /* s */" % c_float(t.dt))
    w("#define RLARM_TABLES_DT_US %du /* the control period in whole microseconds, for timers */"
      % dt_us(t.dt))
    w("")
    w("/* The firmware must have been configured for this layout. */")
    w("RLARM_STATIC_ASSERT(RLARM_TABLES_JOINTS == RLARM_JOINTS, tables_joints_match_config);")
    w("RLARM_STATIC_ASSERT(RLARM_TABLES_GOAL_INPUTS == RLARM_GOAL_INPUTS, tables_goal_inputs_match_config);")
    w("RLARM_STATIC_ASSERT(RLARM_TABLES_K == RLARM_CMAC_K, tables_K_matches_config);")
    w("RLARM_STATIC_ASSERT(RLARM_TABLES_SIZE <= RLARM_CMAC_CAPACITY, tables_fit_capacity);")
    q_prod = " * ".join("RLARM_TABLES_Q%d" % i for i in range(N))
    w("RLARM_STATIC_ASSERT(RLARM_TABLES_DIRECT_CELLS == RLARM_TABLES_K * %s, tables_direct_cells);"
      % q_prod)
    w("RLARM_STATIC_ASSERT(RLARM_TABLES_HASHED ? (RLARM_TABLES_SIZE < RLARM_TABLES_DIRECT_CELLS &&")
    w("                    (RLARM_TABLES_SIZE & (RLARM_TABLES_SIZE - 1u)) == 0)")
    w("                    : RLARM_TABLES_SIZE == RLARM_TABLES_DIRECT_CELLS, tables_size_consistent);")
    w("#if defined(RLARM_EXPECT_LAYOUT_ID) && RLARM_EXPECT_LAYOUT_ID != RLARM_TABLES_LAYOUT_ID")
    w('#error "these tables were made for another CMAC layout than the firmware expects (RLARM_EXPECT_LAYOUT_ID)"')
    w("#endif")
    w("")
    crc_at = len(L)  # the arrays' CRC-32 goes here, with the constants, once they are made
    w("/* RLARM_TABLES_LAYOUT_ONLY: the macros above without the tables (the controller's")
    w(" * fixed-layout build, RLARM_CTRL_FIXED, takes its constants from them). */")
    w("#ifndef RLARM_TABLES_LAYOUT_ONLY")
    w("")
    ptrs = {f: {} for f in FORMATS}
    scales = {}
    arrays = {}
    names = func_names(t.joints)
    fidx = {n: i for i, n in enumerate(names)}
    for name in funcs:
        col = t.w[:, fidx[name]]
        cname = "rlarm_tables_%s" % name.lower()
        ptrs[fmt][name] = cname
        if fmt == "f32":
            w("static const float %s[RLARM_TABLES_SIZE] = {" % cname)
            L.extend(array_lines(col, c_float, 6))
            arrays[name] = np.asarray(col, "<f4").tobytes()
        else:
            q, scale = quantize(col, qmax)
            scales[name] = scale
            w("/* %s: scale %.17g (double), max |w| %.9g */" % (name, scale, float(np.max(np.abs(col)))))
            w("static const %s %s[RLARM_TABLES_SIZE] = {" % (ctype, cname))
            L.extend(array_lines(q.tolist(), lambda v: "%d" % v, 12 if qmax == I16_MAX else 16))
            arrays[name] = struct.pack("<f", np.float32(scale)) + q.astype(q.dtype.newbyteorder("<")).tobytes()
        w("};")
        w("RLARM_STATIC_ASSERT(sizeof %s / sizeof %s[0] == RLARM_TABLES_SIZE, %s_length);"
          % (cname, cname, cname))
        w("")
    L[crc_at:crc_at] = [
        "/* CRC-32 of the arrays as ctrl_tables_crc32 computes it: ctrl_init refuses other bytes. */",
        "#define RLARM_TABLES_ARRAYS_CRC32 0x%08xu" % arrays_crc32(arrays, names, goal_bytes(t)), ""]
    w("static const ctrl_tables_t rlarm_tables = {")
    w("    .version = CTRL_TABLES_VERSION,")
    w("    .lo = RLARM_TABLES_LO,")
    w("    .width = RLARM_TABLES_WIDTH,")
    w("    .q = {%s}," % ", ".join("RLARM_TABLES_Q%d" % i for i in range(N)))
    w("    .size = RLARM_TABLES_SIZE,")
    w("    .hashed = RLARM_TABLES_HASHED,")
    w("    .format = RLARM_TABLES_FORMAT,")
    for f in FORMATS:
        w("    .%s = {%s}," % (f, ", ".join(ptrs[f].get(n, "NULL") for n in names)))
    w("    .scale = {%s}," % ", ".join(c_float(scales[n]) if n in scales else "0.0f" for n in names))
    w("    .dt = RLARM_TABLES_DT,")
    w("    .crc32 = RLARM_TABLES_ARRAYS_CRC32,")
    if t.goal_inputs:
        w("    .goal = {RLARM_TABLES_GOAL_ENC, RLARM_TABLES_GOAL_LINK},")
    w("};")
    w("")
    w("#endif /* RLARM_TABLES_LAYOUT_ONLY */")
    w("#endif /* %s */" % guard)
    return "\n".join(L) + "\n"


def write_dequantized(t, src, out, fmt, funcs):
    """The tables file src with the functions funcs dequantized as fmt's controller
    sees them (--dequantized): header bytes as they are, the weights replaced, the
    CRC-32 made anew."""
    qmax = FORMATS[fmt][2]
    data = open(src, "rb").read()
    w = t.w.copy()
    names = func_names(t.joints)
    for name in funcs:
        f = names.index(name)
        if qmax:
            w[:, f] = dequantize(*quantize(w[:, f], qmax))
    head = len(data) - 4 - 4 * w.size  # a tables file: header, weights, CRC-32
    b = bytearray(data[:head]) + np.asarray(w, "<f4").tobytes()
    b += struct.pack("<I", zlib.crc32(bytes(b)) & 0xFFFFFFFF)
    with open(out + ".tmp", "wb") as fh:
        fh.write(b)
    os.replace(out + ".tmp", out)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Write the firmware's C header of a tables file.")
    ap.add_argument("tables", help="a tables file (trainer/io/tables.h format)")
    ap.add_argument("-o", "--out", required=True, help="header to write")
    ap.add_argument("--format", choices=sorted(FORMATS), default="f32")
    ap.add_argument("--functions", choices=sorted(FUNC_SETS), default="mu,v",
                    help="mu: mu1, mu2 (three joints: mu3 too); mu,v: and V (monitoring); "
                    "all: and sigma (on-line learning)")
    ap.add_argument("--source-name", help="source path to print in the banner (default: as given)")
    ap.add_argument("--dequantized", metavar="OUT",
                    help="also write the tables file with the exported functions as the "
                    "controller's values of their integers (i16, i8)")
    a = ap.parse_args(argv)
    try:
        t = Tables.load(a.tables)
    except TablesError as e:
        raise SystemExit("rlarm_export: %s" % e)
    if t.kind != "tables":
        raise SystemExit("rlarm_export: %s is a %s, not a tables file" % (a.tables, t.kind))
    try:
        funcs = FUNC_SETS[a.functions](t.joints)
        text = generate(t, a.source_name or a.tables, a.format, funcs)
    except ValueError as e:
        raise SystemExit("rlarm_export: %s" % e)
    tmp = a.out + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, a.out)
    if a.dequantized:
        write_dequantized(t, a.tables, a.dequantized, a.format, funcs)
    nbytes = t.size * len(funcs) * FORMATS[a.format][3]
    print("rlarm_export: %s -> %s (%s, %s, %d cells, %d bytes of tables)"
          % (a.tables, a.out, a.format, a.functions, t.size, nbytes))


if __name__ == "__main__":
    main()
