#!/usr/bin/python3
"""Instruction-set isolation of the vector paths (docs/design.md, "Batched engine").

The AVX2 and AVX-512 code of quadmc lives only in Highway's per-target namespaces (the
math of src/simd/ and each variant unit's batched engine, compiled once per target
through hwy/foreach_target.h), which run after the CPU check. An inline function shared with baseline code and compiled
into a path unit could be linked in place of the baseline copy and execute AVX
instructions on a CPU without them. This test disassembles the binary and fails naming
every function that uses AVX instructions (VEX or EVEX encoded: every mnemonic "v...";
AVX-512 also zmm or mask registers) but does not belong to a path: Highway's
per-target namespaces (N_AVX2, N_AVX3), which also name each path's batch type
(qm::Batch<8, simd::N_AVX3::BatchMath>: its instantiations are the path's own).

usage: isa_isolation_test.py BINARY
"""
import re
import subprocess
import sys

ALLOWED = {
    "avx": re.compile(r"N_AVX2|N_AVX3"),
    "avx512": re.compile(r"N_AVX3"),
}
# The AVX2 unit's other extensions (BMI1/2, LZCNT). Not tzcnt: GCC emits `rep bsf` for
# baseline code (objdump shows it as tzcnt; older CPUs run it as bsf, the same result).
BMI = {"andn", "bextr", "blsi", "blsmsk", "blsr", "bzhi", "lzcnt", "mulx", "pdep", "pext",
       "rorx", "sarx", "shlx", "shrx"}
INSN = re.compile(r"^\s*[0-9a-f]+:\s+(\S+)\s*(.*)$")
AVX512_OPERAND = re.compile(r"%zmm|%k[0-7]\b|\{%k")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    try:
        dis = subprocess.run(["objdump", "-d", "-C", "--no-show-raw-insn", sys.argv[1]],
                             check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        print("isa_isolation_test: cannot disassemble %s: %s" % (sys.argv[1], e))
        return 77
    leaks, paths, name = [], 0, None
    used = set()
    for line in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if m:
            name, used = m.group(1), set()
            continue
        if name is None:
            continue
        i = INSN.match(line)
        if not i:
            continue
        mnemonic, operands = i.group(1), i.group(2)
        kinds = []
        if mnemonic.startswith("v") or mnemonic in BMI:
            kinds.append("avx")
        if AVX512_OPERAND.search(operands):
            kinds.append("avx512")
        for kind in kinds:
            if kind in used:
                continue
            used.add(kind)
            if ALLOWED[kind].search(name):
                paths += 1
            else:
                leaks.append("%s uses %s (%s %s)" % (name, kind, mnemonic, operands))
    for l in leaks[:40]:
        print("leak:", l)
    if leaks:
        print("isa_isolation_test: %d function(s) outside the vector paths use AVX registers"
              % len(leaks))
        return 1
    if paths == 0:
        print("isa_isolation_test: no AVX code found at all (are the path units built?)")
        return 1
    print("isa_isolation_test: %d AVX uses, all inside the vector paths" % paths)
    return 0


if __name__ == "__main__":
    sys.exit(main())
