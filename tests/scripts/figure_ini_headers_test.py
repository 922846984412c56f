#!/usr/bin/python3
"""Checks the parameter block in the header of every experiments/figures/*.ini.

Each figure config opens with a block that lists every key the file sets, once, and
says where its value comes from:

    ; == Parameters: every key set below, listed once (tests/scripts/figure_ini_headers_test.py) ==
    ; Stated by the dissertation (key -- where):
    ;   gains.translational.M               -- sec. 5.3.1 example: M1..M3 = 0.5, 1.4, 4
    ; Chosen here, not stated by the dissertation (key = value -- why):
    ;   scenario.duration_s = 40            -- the time span of fig. 5.2 is not given
    ; quadmc settings (key = value -- what):
    ;   study.variants = teel               -- Teel's law (5.13)
    ; Defaults relied on, not set below (key = value -- why it matters):
    ;   scenario.substeps = 1               -- one RK4 plant step per control period
    ; == end of parameters ==

A list starts with a heading line beginning `; Stated by` (the source may be the
dissertation or, for lee2010_*.ini, the paper), `; Chosen here`, `; quadmc settings` or
`; Defaults relied on`. An entry is `;` + exactly three spaces + `section.key`, then
`= value` (required in all lists but the stated one, where it is optional), then ` -- `
and a non-empty note; a line of `;` + five or more spaces continues the note above.

The test fails, naming the file and the key, when
  (a) a key the file sets is not listed in the stated, chosen or quadmc list,
  (b) a listed key is not set (defaults excepted) or a default is set after all,
  (c) a key is listed twice,
  (d) a listed value differs from the value in the file,
  (e) a default is not a config key of quadmc (`quadmc list`; the key tables of
      docs/reference/config.md when no binary can be run), or its value is not quadmc's
      default (keys that the vehicle preset changes are compared only under the default
      preset os4),
or when a file has no block, two blocks, or a line in the block it cannot read.

usage: figure_ini_headers_test.py [--quadmc PATH] [DIR]
  DIR     folder of the figure configs (default: experiments/figures of this repository)
  PATH    quadmc binary for `quadmc list` (default: $QUADMC, else build/quadmc)
Standard library only; run with /usr/bin/python3.
"""

import argparse
import os
import re
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REFERENCE = os.path.join("docs", "reference", "config.md")

BLOCK_START = re.compile(r"^;\s*==\s*Parameters\b")
BLOCK_END = re.compile(r"^;\s*==\s*end of parameters\s*==\s*$")
HEADINGS = (("Stated by", "stated"), ("Chosen here", "chosen"),
            ("quadmc settings", "quadmc"), ("Defaults relied on", "defaults"))
KEY = r"[A-Za-z][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)+"
ENTRY = re.compile(r"^;   (?P<key>" + KEY + r")(?:\s*=\s*(?P<value>.*?))?\s+--\s+(?P<note>\S.*)$")
CONTINUATION = re.compile(r"^;\s{5,}\S")
ELEMENT_SUFFIX = re.compile(r"_(?:x|y|z|1|2|3)$")
# Defaults that the vehicle preset changes (quadmc list prints them for os4).
PRESET_DEPENDENT = re.compile(
    r"^(?:vehicle\.(?:mass|inertia_xx|inertia_yy|inertia_zz|arm|yaw_moment_ratio)"
    r"|nominal\..*|gains\.lee\.(?:kR|kW))$")


def strip_inline_comment(value):
    """`a = 1 ; note` -> `1` (a `;` or `#` after whitespace starts a comment)."""
    return re.split(r"\s[;#]", value, maxsplit=1)[0].strip()


def parse_ini(path):
    """Returns ({section.key: value}, [problems]) of the keys the config sets."""
    keys, problems, section = {}, [], None
    with open(path, encoding="utf-8") as f:
        for n, raw in enumerate(f, 1):
            line = raw.strip()
            if not line or line[0] in ";#":
                continue
            m = re.match(r"^\[([^\]]+)\]$", line)
            if m:
                section = m.group(1).strip()
                continue
            if "=" not in line:
                problems.append("line %d: neither a section, a key nor a comment: %r" % (n, line))
                continue
            name, value = line.split("=", 1)
            if section is None:
                problems.append("line %d: key %r before any [section]" % (n, name.strip()))
                continue
            full = section + "." + name.strip()
            if full in keys:
                problems.append("line %d: %s is set twice in the config" % (n, full))
            keys[full] = strip_inline_comment(value)
    return keys, problems


def parse_header(path):
    """Returns ({list: [(key, value or None, note, line)]}, [problems])."""
    lists = {kind: [] for _, kind in HEADINGS}
    problems = []
    with open(path, encoding="utf-8") as f:
        lines = [l.rstrip("\n") for l in f]
    starts = [i for i, l in enumerate(lines) if BLOCK_START.match(l)]
    if not starts:
        return lists, ["no parameter block ('; == Parameters ...' ... '; == end of parameters ==')"]
    if len(starts) > 1:
        problems.append("%d parameter blocks (lines %s); expected one"
                        % (len(starts), ", ".join(str(s + 1) for s in starts)))
    kind, last = None, None
    for i in range(starts[0] + 1, len(lines)):
        line, n = lines[i].rstrip(), i + 1
        if BLOCK_END.match(line):
            break
        if not line.startswith(";"):
            problems.append("line %d: the parameter block ends without '; == end of parameters =='" % n)
            break
        if line.strip() == ";":
            last = None
            continue
        text = line[1:].strip()
        heading = next((k for prefix, k in HEADINGS if text.startswith(prefix)), None)
        if heading and text.endswith(":"):
            kind, last = heading, None
            continue
        m = ENTRY.match(line)
        if m:
            if kind is None:
                problems.append("line %d: entry %s before any list heading" % (n, m.group("key")))
                continue
            value = m.group("value")
            if value is not None:
                value = value.strip()
            last = [m.group("key"), value, m.group("note").strip(), n]
            lists[kind].append(last)
            continue
        if CONTINUATION.match(line) and last is not None:
            last[2] += " " + text
            continue
        problems.append("line %d: not a heading, entry or continuation of the parameter block: %r"
                        % (n, line))
    else:
        problems.append("the parameter block has no '; == end of parameters ==' line")
    return lists, problems


def tokens(value):
    return [t.strip() for t in value.split(",")]


def same_value(a, b):
    """Equal as comma-separated lists: numbers numerically, words as written; one value
    equals a list of that value repeated (a scalar fills every entry of a list key)."""
    ta, tb = tokens(a), tokens(b)
    if len(ta) == 1 and len(tb) > 1:
        ta = ta * len(tb)
    elif len(tb) == 1 and len(ta) > 1:
        tb = tb * len(ta)
    if len(ta) != len(tb):
        return False
    for x, y in zip(ta, tb):
        try:
            fx, fy = float(x), float(y)
        except ValueError:
            if x != y:
                return False
            continue
        if fx != fy and abs(fx - fy) > 1e-12 * max(abs(fx), abs(fy)):
            return False
    return True


def run_quadmc_list(binary):
    """stdout of `quadmc list`, retried (the binary may be replaced by a rebuild)."""
    last = None
    for attempt in range(5):
        try:
            out = subprocess.run([binary, "list"], capture_output=True, text=True, timeout=60)
            if out.returncode == 0 and "config keys" in out.stdout:
                return out.stdout
            last = "exit %d: %s" % (out.returncode, out.stderr.strip()[:200])
        except OSError as e:
            last = str(e)
        time.sleep(1 + attempt)
    raise RuntimeError("%s list failed: %s" % (binary, last))


def keys_from_list(text):
    """{key: default} from the key tables of `quadmc list`."""
    keys = {}
    for line in text.splitlines():
        m = re.match(r"^  (" + KEY + r")\s+=\s+(.*?)(?:\s{2,}\S.*)?$", line)
        if m:
            keys[m.group(1)] = m.group(2).strip()
    return keys


def table_cells(line):
    """The cells of a Markdown table row; `\\|` is a pipe inside a cell."""
    cells = re.split(r"(?<!\\)\|", line.strip().strip("|"))
    return [c.strip().replace("\\|", "|") for c in cells]


def keys_from_reference(path):
    """{key: default} from the "## Config keys" and "## Study and sweep settings" tables
    of docs/reference/config.md (scripts/gen_reference.py writes them from `quadmc list`):
    | section | key | default | ..., the section in backticks on the first row of each
    section (empty below it), the key in backticks, the default as a code span."""
    keys, section, inside = {}, None, False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("## "):
                inside = line.strip() in ("## Config keys", "## Study and sweep settings")
                continue
            if not inside or not line.startswith("|") or line.startswith("|---"):
                continue
            cells = table_cells(line)
            if len(cells) < 3 or cells[0] == "section":
                continue
            if cells[0]:
                section = cells[0].strip("`")
            names = re.findall(r"`([A-Za-z][A-Za-z0-9_.]*)`", cells[1])
            default = cells[2]
            # A value is a code span; "(required)"-style notes are not values.
            default = default[1:-1] if default.startswith("`") and default.endswith("`") \
                else None
            for name in names:
                keys[section + "." + name] = default
    return keys


def valid_keys(binary):
    """({key: default or None}, description of the source)."""
    if binary and os.access(binary, os.X_OK):
        try:
            return keys_from_list(run_quadmc_list(binary)), "%s list" % binary
        except RuntimeError as e:
            print("warning: %s; using %s" % (e, REFERENCE), file=sys.stderr)
    else:
        print("warning: no quadmc binary (%s); using %s" % (binary or "none given", REFERENCE),
              file=sys.stderr)
    return keys_from_reference(os.path.join(REPO, REFERENCE)), REFERENCE


def base_key(key, known):
    """`disturbance.force.amplitude_z` -> `disturbance.force.amplitude` when that is a key."""
    if key in known:
        return key
    stripped = ELEMENT_SUFFIX.sub("", key)
    if stripped not in known:
        return None
    default = known[stripped]  # an element suffix needs a list key (3 values)
    return stripped if default is None or len(tokens(default)) == 3 else None


def check_file(path, known):
    name = os.path.basename(path)
    errors = []

    def fail(msg):
        errors.append("%s: %s" % (name, msg))

    keys, problems = parse_ini(path)
    for p in problems:
        fail(p)
    lists, problems = parse_header(path)
    for p in problems:
        fail(p)

    listed = {}
    for kind, entries in lists.items():
        for key, value, note, n in entries:
            if key in listed:
                fail("%s is listed twice (line %d, %s list, and line %d, %s list)"
                     % (key, listed[key][1], listed[key][0], n, kind))
                continue
            listed[key] = (kind, n)
            if kind != "stated" and value is None:
                fail("line %d: %s in the %s list needs '= value'" % (n, key, kind))
            if not note:
                fail("line %d: %s has no note after ' -- '" % (n, key))
            if kind == "defaults":
                if key in keys:
                    fail("%s is listed under 'Defaults relied on' (line %d) but the file sets "
                         "it (= %s): move it to the stated, chosen or quadmc list"
                         % (key, n, keys[key]))
                    continue
                base = base_key(key, known)
                if base is None:
                    fail("line %d: default %s is not a quadmc config key" % (n, key))
                    continue
                default = known[base]
                preset = keys.get("vehicle.preset", "os4")
                if (value is not None and default is not None and base == key
                        and not (PRESET_DEPENDENT.match(key) and preset != "os4")
                        and not same_value(value, default)):
                    fail("line %d: default %s = %s, but quadmc's default is %s"
                         % (n, key, value, default))
                continue
            if key not in keys:
                fail("line %d: %s is listed (%s list) but the file does not set it"
                     % (n, key, kind))
                continue
            if value is not None and not same_value(value, keys[key]):
                fail("line %d: %s is listed as %s but the file sets %s"
                     % (n, key, value, keys[key]))

    for key in keys:
        if key not in listed:
            fail("%s (= %s) is set but not listed in the header" % (key, keys[key]))
    counts = {kind: len(entries) for kind, entries in lists.items()}
    return errors, len(keys), counts


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", nargs="?", default=os.path.join(REPO, "experiments", "figures"))
    ap.add_argument("--quadmc", default=os.environ.get("QUADMC",
                                                       os.path.join(REPO, "build", "quadmc")))
    args = ap.parse_args()

    files = sorted(os.path.join(args.dir, f) for f in os.listdir(args.dir) if f.endswith(".ini"))
    if not files:
        print("FAIL: no .ini files in %s" % args.dir)
        return 1
    known, source = valid_keys(args.quadmc)
    if not known:
        print("FAIL: no config keys from %s" % source)
        return 1

    errors = []
    for path in files:
        e, nkeys, counts = check_file(path, known)
        errors += e
        print("%-42s %2d keys set; listed: %d stated, %d chosen, %d quadmc, %d defaults%s"
              % (os.path.basename(path), nkeys, counts["stated"], counts["chosen"],
                 counts["quadmc"], counts["defaults"], "" if not e else "  FAIL"))
    print("(config keys from %s)" % source)
    if errors:
        print("\n%d problem(s):" % len(errors))
        for e in errors:
            print("  " + e)
        return 1
    print("ok: %d figure configs, every key listed once" % len(files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
