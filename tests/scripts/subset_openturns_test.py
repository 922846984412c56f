#!/usr/bin/python3
"""quadmc's subset simulation against a peer implementation (issue 39): OpenTURNS'
SubsetSampling (Debian python3-openturns) on the benchmarks of
tests/study/subset_simulation_test.cpp, with the same budget (N = 1000 per level,
p0 = 0.1) over 50 seeds. quadmc's mean reported coefficient of variation (Au & Beck's
delta) must be within 30 % of OpenTURNS' for each benchmark, and both mean estimates
within 3 of their standard errors of the exact value.

    subset_openturns_test.py STUDY_TESTS      exit 0 pass, 1 fail, 77 without openturns
"""
import math
import re
import subprocess
import sys

try:
    import openturns as ot
except ImportError:  # pragma: no cover
    print("skipped: python3-openturns missing")
    sys.exit(77)

study_tests = sys.argv[1]
out = subprocess.run([study_tests, "--gtest_filter=SubsetSimulation.Linear*:"
                      "SubsetSimulation.ThreePoint*:SubsetSimulation.NonLinear*"],
                     capture_output=True, text=True)
if out.returncode != 0:
    print(out.stdout[-3000:], out.stderr[-2000:])
    print("FAIL: the C++ benchmarks failed")
    sys.exit(1)
quadmc = {}
for m in re.finditer(r"^(.+?): (\d+) of (\d+) covered; CoV delta ([0-9.]+), spread ([0-9.]+)",
                     out.stdout, re.M):
    quadmc[m.group(1)] = (float(m.group(4)), float(m.group(5)))

PHI = lambda b: 0.5 * math.erfc(b / math.sqrt(2))


def linear(d):
    return "(" + "+".join("x%d" % i for i in range(d)) + ")/sqrt(%d)" % d


def chi2_upper_even(k, x):  # P(chi2_k >= x) for even k: a Poisson sum
    return math.exp(-x / 2) * sum((x / 2) ** i / math.factorial(i) for i in range(k // 2))


BENCH = {
    "linear, 2-d, beta 3.5": (2, linear(2), 3.5, PHI(3.5)),
    "linear, 10-d, beta 3.5": (10, linear(10), 3.5, PHI(3.5)),
    "linear, 10-d, beta 4.5": (10, linear(10), 4.5, PHI(4.5)),
    "series system, 2-d": (2, "max(x0,x1)", 3.0, 1 - (1 - PHI(3.0)) ** 2),
    "hypersphere, 10-d": (10, "+".join("x%d^2" % i for i in range(10)), 40.0,
                          chi2_upper_even(10, 40.0)),
}
errors = []
for name, (d, expr, b, exact) in BENCH.items():
    f = ot.SymbolicFunction(["x%d" % i for i in range(d)], [expr])
    event = ot.ThresholdEvent(ot.CompositeRandomVector(f, ot.RandomVector(ot.Normal(d))),
                              ot.GreaterOrEqual(), b)
    ps, covs = [], []
    for seed in range(50):
        ot.RandomGenerator.SetSeed(seed)
        algo = ot.SubsetSampling(event)
        algo.setMaximumOuterSampling(1000)
        algo.setBlockSize(1)
        algo.setConditionalProbability(0.1)
        algo.run()
        r = algo.getResult()
        ps.append(r.getProbabilityEstimate())
        covs.append(r.getCoefficientOfVariation())
    mean = sum(ps) / len(ps)
    spread = math.sqrt(sum((p - mean) ** 2 for p in ps) / (len(ps) - 1)) / mean
    ot_cov = sum(covs) / len(covs)
    if name not in quadmc:
        errors.append("%s: no line from the C++ benchmark" % name)
        continue
    q_cov, q_spread = quadmc[name]
    print("%-24s exact %.3g  OpenTURNS: mean %.3g, CoV %.3f (spread %.3f)  quadmc: CoV %.3f "
          "(spread %.3f)  ratio %.2f" % (name, exact, mean, ot_cov, spread, q_cov, q_spread,
                                         q_cov / ot_cov))
    if abs(q_cov / ot_cov - 1) > 0.3:
        errors.append("%s: quadmc's CoV %.3f vs OpenTURNS' %.3f" % (name, q_cov, ot_cov))
    if abs(mean - exact) > 3 * spread * mean / math.sqrt(len(ps)):
        errors.append("%s: OpenTURNS' mean %.3g vs exact %.3g" % (name, mean, exact))
for e in errors:
    print("FAIL:", e)
print("subset simulation vs OpenTURNS:", "ok" if not errors else "%d failure(s)" % len(errors))
sys.exit(1 if errors else 0)
