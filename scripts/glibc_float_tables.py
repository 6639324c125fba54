#!/usr/bin/env python3
"""Reads the data of glibc's single-precision expf and logf from its own
source files (sysdeps/ieee754/flt-32/e_exp2f_data.c and e_logf_data.c, from
Debian's glibc-source package, fetched by `make setup`) and writes them as
IEEE-754 bit patterns, one named row each, for o2a-learners' build script.

o2a-learners evaluates DDPG's softplus with glibc's own expf/logf algorithm
on four lanes at once; these tables make it give glibc's bits (its tests
compare every input of the domain used against the C library).

usage: glibc_float_tables.py e_exp2f_data.c e_logf_data.c > tables.txt
"""
import re
import sys

HEX = r"-?0x[0-9a-fA-F.]+p[+-]?\d+"


def hexfloat(expr: str, n: int) -> float:
    """A C constant expression of the data files: a hex float, possibly
    multiplied or divided by N (a power of two, so exact)."""
    expr = expr.strip()
    m = re.fullmatch(rf"({HEX})((?:\s*[*/]\s*N)*)", expr)
    if not m:
        raise SystemExit(f"glibc_float_tables: cannot read the constant '{expr}'")
    v = float.fromhex(m.group(1))
    for op in re.findall(r"[*/]", m.group(2)):
        v = v * n if op == "*" else v / n
    return v


def bits(v: float) -> str:
    import struct

    return "0x%016x" % struct.unpack("<Q", struct.pack("<d", v))[0]


def field(text: str, name: str) -> str:
    """The initialiser of `.name = ...`: a braced block (nested braces
    matched) or a single expression up to the next comma."""
    m = re.search(rf"\.{name}\s*=\s*", text)
    if not m:
        raise SystemExit(f"glibc_float_tables: no field .{name}")
    i = m.end()
    if text[i] != "{":
        return text[i:].split(",", 1)[0]
    depth = 0
    for j in range(i, len(text)):
        depth += {"{": 1, "}": -1}.get(text[j], 0)
        if depth == 0:
            return text[i : j + 1]
    raise SystemExit(f"glibc_float_tables: unbalanced braces in .{name}")


def items(block: str) -> list:
    return [s for s in re.split(r"[,{}\s]+", block.strip()) if s]


def main() -> None:
    exp_src, log_src = (open(p).read() for p in sys.argv[1:3])
    m = re.search(r"#define\s+EXP2F_TABLE_BITS\s+(\d+)", open(sys.argv[1]).read())
    table_bits = int(m.group(1)) if m else 5
    n = 1 << table_bits
    # The __exp2f_data initialiser (the powf table before it is not used).
    exp_data = exp_src[exp_src.index("const struct exp2f_data __exp2f_data") :]
    tab = [int(x, 16) for x in items(field(exp_data, "tab"))]
    if len(tab) != n:
        raise SystemExit(f"glibc_float_tables: exp2f tab has {len(tab)} entries, not {n}")
    poly_scaled = [hexfloat(x, n) for x in field(exp_data, "poly_scaled").strip("{} \n").split(",") if x.strip()]
    shift = hexfloat(field(exp_data, "shift"), n)
    invln2 = hexfloat(field(exp_data, "invln2_scaled"), n)

    log_data = log_src[log_src.index("const struct logf_data __logf_data") :]
    pairs = re.findall(rf"\{{\s*({HEX})\s*,\s*({HEX})\s*\}}", field(log_data, "tab"))
    invc = [float.fromhex(a) for a, _ in pairs]
    logc = [float.fromhex(b) for _, b in pairs]
    ln2 = float.fromhex(field(log_data, "ln2"))
    poly = [float.fromhex(x) for x in items(field(log_data, "poly"))]
    if len(invc) != 16 or len(poly) != 3 or len(poly_scaled) != 3:
        raise SystemExit("glibc_float_tables: unexpected table sizes")

    out = sys.stdout
    out.write("# glibc expf/logf data (sysdeps/ieee754/flt-32), as IEEE-754 bits\n")
    out.write("exp2f_tab " + " ".join("0x%016x" % t for t in tab) + "\n")
    out.write("exp2f_invln2_scaled " + bits(invln2) + "\n")
    out.write("exp2f_shift " + bits(shift) + "\n")
    out.write("exp2f_poly_scaled " + " ".join(bits(v) for v in poly_scaled) + "\n")
    out.write("logf_invc " + " ".join(bits(v) for v in invc) + "\n")
    out.write("logf_logc " + " ".join(bits(v) for v in logc) + "\n")
    out.write("logf_ln2 " + bits(ln2) + "\n")
    out.write("logf_poly " + " ".join(bits(v) for v in poly) + "\n")


if __name__ == "__main__":
    main()
