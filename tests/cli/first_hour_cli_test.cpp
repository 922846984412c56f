// The first hour of a new user: each message points at the fix (the exact suggestion or
// hint asserted), `quadmc list` lists every key the config reader accepts, and the result
// files use one attribute name for units, real units for gains, variable-length names and
// the bootstrap settings that reproduce every comparison interval.

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>
#include <sstream>

#include "io/h5.hpp"
#include "quadmc/study/config.hpp"
#include "quadmc/study/config_file.hpp"
#include "quadmc/study/distribution.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/statistics.hpp"
#include "quadmc/study/study_summary.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::kSmoke;
using test::run_command;
using test::smoke;
using test::TempDir;

// stderr of `quadmc check FILE ARGS` in a fresh directory holding FILE = text.
test::CommandResult check(const std::string& text, const std::string& args = "") {
  TempDir d;
  d.write("s.ini", text);
  return run_command(exe() + " check s.ini " + args, d.path);
}

const char* const kStudy = "[study]\nvariants = teel+bs\n";

TEST(FirstHour, KeyInTheWrongSectionSuggestsTheRightSections) {
  auto r = check(std::string(kStudy) + "[scenario]\nmass = 1\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown config key 'scenario.mass' (s.ini:4); did you mean "
                       "'vehicle.mass' or 'nominal.mass'?"),
            std::string::npos)
      << r.err;
  r = check(std::string(kStudy) + "[vehicle]\nduration_s = 1\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(
      r.err.find("'vehicle.duration_s' (s.ini:4); did you mean 'scenario.duration_s'?"),
      std::string::npos)
      << r.err;
  r = check(std::string(kStudy) + "[sample]\nmass = uniform(0.5, 1)\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean 'sample.vehicle.mass' or 'sample.nominal.mass'? "
                       "(s.ini:4)"),
            std::string::npos)
      << r.err;
  // A typo still gets the nearest whole key.
  r = check(std::string(kStudy) + "[vehicle]\nmas = 1\n");
  EXPECT_NE(r.err.find("did you mean 'vehicle.mass'?"), std::string::npos) << r.err;
}

TEST(FirstHour, NearMissVariantsGetASuggestion) {
  auto r = check(kStudy, "--set study.variants=rteel+asbs3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean 'rteel+asbs1' or 'rteel+asbs2'?"), std::string::npos)
      << r.err;
  r = check(kStudy, "--set study.variants=rteel_asbs2");
  EXPECT_NE(r.err.find("unknown variant 'rteel_asbs2' for plant quadrotor; did you mean "
                       "'rteel+asbs2'?"),
            std::string::npos)
      << r.err;
  r = check(kStudy, "--set study.variants=asbs2");
  EXPECT_NE(r.err.find("did you mean 'teel+asbs2' or 'rteel+asbs2'? 'asbs2' alone is a "
                       "variant of plant attitude (scenario.plant = attitude)"),
            std::string::npos)
      << r.err;
  r = check("[study]\nvariants = smc\n[scenario]\nplant = atitude\n");
  EXPECT_NE(
      r.err.find("'scenario.plant': unknown value 'atitude'; did you mean 'attitude'?"),
      std::string::npos)
      << r.err;
}

TEST(FirstHour, PositionalKeyValueSaysUseSet) {
  TempDir d;
  const auto r = run_command(
      exe() + " run " + smoke() + " scenario.duration_s=1 --out o.h5", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'scenario.duration_s=1' is not a file: settings are given as "
                       "--set scenario.duration_s=1"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("o.h5")));
}

// Boost.Program_options expands "%canonical_option%" in its messages in a loop that does
// not end when the user's text contains the placeholder; ctest's time limit catches a
// hang.
TEST(FirstHour, PercentPlaceholdersInArgumentsGetAnErrorNotAHang) {
  TempDir d;
  auto r = run_command(exe() + " run " + smoke() + " --%canonical_option%", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--%canonical_option%"), std::string::npos) << r.err;
  r = run_command(exe() + " run " + smoke() + " --samples=%canonical_option%", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'--samples'"), std::string::npos) << r.err;
}

TEST(FirstHour, DistributionUnderSweepSaysPutItInSample) {
  const auto r =
      check(std::string(kStudy) + "[sweep]\nvehicle.mass = uniform(0.5, 1.5)\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(
      r.err.find("'uniform(0.5, 1.5)' is not a sweep value: a [sweep] key takes a "
                 "list of numbers 'a, b, c', linspace(a, b, n) or logspace(a, b, n); "
                 "to draw 'uniform(...)' per sample, put it in [sample]"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("is not a number"), std::string::npos) << r.err;
}

TEST(FirstHour, SemicolonInADistributionIsExplained) {
  auto r = check(std::string(kStudy) + "[sample]\nvehicle.mass = uniform(0.8;1.2)\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("got 1 (parameters are separated by ',', not ';'; in an INI file "
                       "';' after a space starts a comment)"),
            std::string::npos)
      << r.err;
  // With a space before ';' the rest of the line is a comment: the ')' is gone.
  r = check(std::string(kStudy) + "[sample]\nvehicle.mass = uniform(0.8 ;1.2)\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing ')' (in an INI file ';' or '#' after a space starts a "
                       "comment: separate parameters by ',')"),
            std::string::npos)
      << r.err;
}

TEST(FirstHour, MoreTracesThanSamplesIsClampedWithAWarning) {
  TempDir d;
  // ci_smoke has traces = 2.
  const auto r =
      run_command(exe() + " run " + smoke() + " --samples 1 --out o.h5", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: study.traces = 2 exceeds study.samples = 1: recording 1 "
                       "traces"),
            std::string::npos)
      << r.err;
  h5::File f = h5::File::open(d.file("o.h5"), false);
  const auto traced = h5::members(f.root().openGroup("traces/rteel+asbs2"));
  EXPECT_EQ(traced.size(), 1u);
  // The file records what was done: the resolved config says traces = 1.
  EXPECT_NE(h5::get_attr_string(f.root(), "config").find("traces = 1\n"),
            std::string::npos);
}

// "  key   = default   doc" lines of `quadmc list`.
std::set<std::string> listed_keys(const std::string& out) {
  std::set<std::string> keys;
  std::istringstream in(out);
  std::string line;
  const std::regex row("^  ([a-z_0-9.A-Z]+) +=(.*)$");
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_match(line, m, row)) keys.insert(m[1]);
  return keys;
}

// The keys of a resolved config (what the reader round-trips): "section.key".
std::set<std::string> resolved_keys(const std::string& ini) {
  std::set<std::string> keys;
  for (const auto& e : read_ini_text(ini, "resolved")) keys.insert(e.key);
  return keys;
}

TEST(FirstHour, ListShowsEveryKeyTheReaderAccepts) {
  TempDir d;
  const auto r = run_command(exe() + " list", d.path);
  ASSERT_EQ(r.code, 0);
  const std::set<std::string> listed = listed_keys(r.out);
  // The reader's own set: every key of a resolved config (study, scenario, sweep), taken
  // from a config that uses a [sample] and a [sweep] section.
  const Config cfg = build_config(read_ini_text(
      "[study]\nvariants = teel+bs\n[sample]\nvehicle.mass = uniform(0.5, 1)\n[sweep]\n"
      "mode = zip\nvehicle.arm = 0.2, 0.3\n",
      "t.ini"));
  std::set<std::string> reader;
  for (const auto& k : resolved_keys(cfg.resolved_ini()))
    if (k.rfind("sample.", 0) != 0 && (k.rfind("sweep.", 0) != 0 || k == "sweep.mode"))
      reader.insert(k);
  ASSERT_GT(reader.size(), 80u);
  for (const auto& k : reader)
    EXPECT_TRUE(listed.count(k)) << k << " is not in quadmc list";
  // And everything listed is accepted by the reader with the listed default.
  std::istringstream in(r.out);
  std::string line;
  const std::regex row("^  ([a-z_0-9.A-Z]+) += (.*?) {2,}.*$");
  std::smatch m;
  int accepted = 0;
  while (std::getline(in, line)) {
    if (!std::regex_match(line, m, row)) continue;
    std::string value = m[2];
    if (value.front() == '(') value = m[1] == "study.variants" ? "teel+bs" : "";
    const std::string key = m[1];
    const auto dot = key.find('.');
    const std::string ini =
        "[" + key.substr(0, dot) + "]\n" + key.substr(dot + 1) + " = " + value + "\n";
    EXPECT_NO_THROW(build_config(read_ini_text(ini, "t.ini"))) << ini;
    ++accepted;
  }
  EXPECT_EQ(accepted, static_cast<int>(listed.size()));
  // The sections beyond plain keys: samplers, distributions, [sample] and [sweep] forms.
  EXPECT_NE(r.out.find("samplers: random lhs sobol"), std::string::npos);
  for (const auto& s : distribution_signatures())
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  EXPECT_NE(r.out.find("[sample] KEY = DISTRIBUTION"), std::string::npos);
  EXPECT_NE(r.out.find("[sweep]  KEY = VALUES"), std::string::npos);
  // An unlisted study key is refused.
  EXPECT_THROW(build_config(read_ini_text("[study]\nbogus = 1\n", "t.ini")), ConfigError);
}

TEST(FirstHour, FileAttributesUseUnitsEverywhereAndStoreTheBootstrap) {
  TempDir d;
  ASSERT_EQ(run_command(exe() + " run " + smoke() + " -q --out o.h5", d.path).code, 0);
  h5::File f = h5::File::open(d.file("o.h5"), false);
  const H5::Group root = f.root();
  const H5::Group samples = root.openGroup("samples");
  for (const auto& p : h5::members(samples)) {
    if (p == "index" || p == "seed") continue;
    const H5::DataSet ds = samples.openDataSet(p);
    EXPECT_TRUE(h5::has_attr(ds, "units")) << p;
    EXPECT_FALSE(h5::has_attr(ds, "unit")) << p;
  }
  EXPECT_EQ(h5::get_attr_string(samples.openDataSet("vehicle.mass"), "units"), "kg");
  // Gains in the unit of the law's gain: K-hat of asbs2 in rad/s^2.
  const H5::Group m = root.openGroup("variants/rteel+asbs2/metrics");
  EXPECT_EQ(h5::get_attr_string(m.openDataSet("gain_final"), "units"), "rad/s^2");
  EXPECT_EQ(h5::get_attr_string(m.openDataSet("pos_rms"), "units"), "m");
  const H5::Group tr = root.openGroup("traces/rteel+asbs2");
  const H5::Group t0 = tr.openGroup(h5::members(tr).front());
  EXPECT_EQ(h5::get_attr_string(t0.openDataSet("gain"), "units"), "rad/s^2");
  // Summary metric names are variable-length strings.
  const H5::DataSet sd = root.openDataSet("variants/rteel+asbs2/summary");
  const H5::CompType st = sd.getCompType();
  EXPECT_TRUE(st.getMemberStrType(st.getMemberIndex("metric")).isVariableStr());

  // The stored bootstrap settings reproduce every comparison interval bit for bit.
  const std::string ref = h5::get_attr_string(root, "reference");
  const auto ref_status = h5::read_uint8(root.openGroup("variants/" + ref), "status");
  const H5::Group cg = root.openGroup("comparison/rteel+asbs2");
  ASSERT_EQ(h5::get_attr_uint64(cg, "bootstrap_resamples"),
            static_cast<std::uint64_t>(kBootstrapResamples));
  const auto status = h5::read_uint8(root.openGroup("variants/rteel+asbs2"), "status");
  int reproduced = 0;
  for (const auto& metric : h5::members(cg)) {
    if (!m.nameExists(metric)) continue;  // per-axis rows (gain_final_x, ...)
    const auto a_all = h5::read_doubles(m, metric);
    const auto r_all =
        h5::read_doubles(root.openGroup("variants/" + ref + "/metrics"), metric);
    // settle_time_s: an ok run that never settled (NaN) counts as the duration (5 s in
    // ci_smoke.ini) or the largest settle time if larger (docs/design.md, "Study
    // statistics").
    double never = 5.0;
    for (std::size_t i = 0; i < status.size(); ++i) {
      if (status[i] == 0) never = std::fmax(never, a_all[i]);
      if (ref_status[i] == 0) never = std::fmax(never, r_all[i]);
    }
    const auto coded = [&](double x) {
      return metric == "settle_time_s" && std::isnan(x) ? never : x;
    };
    std::vector<double> a, r;
    for (std::size_t i = 0; i < status.size(); ++i) {
      if (status[i] != 0 || ref_status[i] != 0) continue;
      a.push_back(coded(a_all[i]));
      r.push_back(coded(r_all[i]));
    }
    const H5::DataSet ds = cg.openDataSet(metric);
    const std::uint64_t seed = h5::get_attr_uint64(ds, "bootstrap_seed");
    const PairedComparison pc = compare_paired(
        a, r, seed, static_cast<int>(h5::get_attr_uint64(cg, "bootstrap_resamples")));
    double stored[6];
    H5::CompType ct(sizeof stored);
    ct.insertMember("ci_lo", 0, H5::PredType::NATIVE_DOUBLE);
    ct.insertMember("ci_hi", sizeof(double), H5::PredType::NATIVE_DOUBLE);
    ds.read(stored, ct);
    EXPECT_EQ(pc.ci_lo, stored[0]) << metric;
    EXPECT_EQ(pc.ci_hi, stored[1]) << metric;
    ++reproduced;
  }
  EXPECT_GT(reproduced, 10);
}

}  // namespace
}  // namespace quadmc
