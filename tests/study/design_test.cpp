// External designs (`[sample] design = FILE.csv`): the sampled values are the file's
// cells bit for bit, distributions combine with it as without it, study.samples follows
// the rows, and every refusal names the file, the row and the column.

#include "quadmc/study/design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "quadmc/study/config_file.hpp"
#include "quadmc/study/study_plan.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::TempDir;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// %.17g: exact, and not the shortest text (0.1 + 0.2 prints as 0.30000000000000004).
std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// 16 rows of (vehicle.mass, disturbance.force.amplitude_z), including values that do
// not survive %g (six digits): 0.1 + 0.2, 1/3, 2/3, pi/5, and a value near 1 ulp apart.
struct Table {
  std::vector<double> mass, amp;
};

Table table16() {
  Table t;
  for (int i = 0; i < 16; ++i) {
    t.mass.push_back(0.5 + i / 30.0);
    t.amp.push_back(std::ldexp(1.0, -i) / 3.0);
  }
  t.mass[3] = 0.1 + 0.2;
  t.mass[4] = 1.0 / 3.0;
  t.mass[5] = 2.0 / 3.0;
  t.mass[6] = std::nextafter(0.65, 1.0);
  t.amp[7] = M_PI / 5;
  t.amp[8] = 0.0;
  return t;
}

// The CSV text of a table: %.17g cells in one column, the shortest round-trip text in
// the other (both are exact).
std::string csv(const Table& t) {
  std::string s = "vehicle.mass,disturbance.force.amplitude_z\n";
  for (std::size_t i = 0; i < t.mass.size(); ++i)
    s += g17(t.mass[i]) + "," + format_real(t.amp[i]) + "\n";
  return s;
}

Config study(const std::string& design, std::vector<ConfigEntry> extra = {}) {
  std::vector<ConfigEntry> e = {{"study.variants", "rteel+bs, teel+bs", "t"},
                                {"scenario.duration_s", "1", "t"}};
  if (!design.empty()) e.push_back({"sample.design", design, "t.ini:9"});
  e.insert(e.end(), extra.begin(), extra.end());
  return build_config(e);
}

TEST(Design, TwoColumnsBySixteenRowsGiveExactlyThoseValues) {
  TempDir d;
  const Table t = table16();
  ASSERT_NE(g17(t.mass[3]), "0.3");
  ASSERT_NE(std::stod(g17(t.mass[3]).substr(0, 8)), t.mass[3]);  // %g would lose it
  d.write("p.csv", csv(t));
  for (const char* sampler : {"random", "lhs", "sobol"}) {
    const StudyPlan plan =
        make_plan(study(d.file("p.csv"), {{"study.sampler", sampler, "t"}}));
    ASSERT_EQ(plan.n_samples, 16u) << sampler;  // study.samples defaults to the rows
    ASSERT_EQ(plan.params.size(), 2u);
    EXPECT_EQ(plan.params[0].name, "vehicle.mass");
    EXPECT_EQ(plan.params[1].name, "disturbance.force.amplitude_z");
    EXPECT_EQ(plan.drawn_dims(), 0u);
    const SampleGenerator gen(plan);
    for (std::uint64_t i = 0; i < 16; ++i) {
      const std::vector<double> v = gen.values(i);
      EXPECT_EQ(v[0], t.mass[i]) << sampler << " sample " << i;
      EXPECT_EQ(v[1], t.amp[i]) << sampler << " sample " << i;
      const Scenario sc = gen.scenario(i);
      EXPECT_EQ(sc.vehicle.mass_kg, t.mass[i]);
      EXPECT_EQ(sc.disturbance.force.amplitude[2], t.amp[i]);
      // The other elements keep their configured value.
      EXPECT_EQ(sc.disturbance.force.amplitude[0],
                plan.config.scenario.disturbance.force.amplitude[0]);
    }
    // The resolved config records the absolute path and the row count, and reads back
    // to the same plan.
    const std::string ini = plan.config.resolved_ini();
    EXPECT_NE(ini.find("\n[sample]\ndesign = " + d.file("p.csv") + "\n"),
              std::string::npos)
        << ini;
    EXPECT_NE(ini.find("samples = 16\n"), std::string::npos) << ini;
    const StudyPlan again = make_plan(build_config(read_ini_text(ini, "resolved")));
    EXPECT_EQ(again.config.resolved_ini(), ini);
    EXPECT_EQ(SampleGenerator(again).values(6), gen.values(6));
  }
}

TEST(Design, ReadDesignHashesTheBytesAndKeepsTheHeaderKeys) {
  TempDir d;
  const std::string text = csv(table16());
  d.write("p.csv", text);
  const Design z = read_design(d.file("p.csv"));
  EXPECT_EQ(z.rows(), 16u);
  ASSERT_EQ(z.columns.size(), 2u);
  EXPECT_EQ(z.columns[1].key, "disturbance.force.amplitude_z");
  EXPECT_EQ(z.columns[1].param.element, 2);
  EXPECT_EQ(z.sha1, sha1_hex(text));
  EXPECT_EQ(z.path, d.file("p.csv"));
  // FIPS 180 test vectors.
  EXPECT_EQ(sha1_hex("abc"), "a9993e364706816aba3e25717850c26c9cd0d89d");
  EXPECT_EQ(sha1_hex(""), "da39a3ee5e6b4b0d3255bfef95601890afd80709");
  EXPECT_EQ(sha1_hex(std::string(1000000, 'a')),
            "34aa973cd4c4daa4f61eeb2bdbad27316534016f");
  // Two blocks (FIPS 180-4's second example: the padding spills into a second block).
  EXPECT_EQ(sha1_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "84983e441c3bd26ebaae4aa1f95129e5e54670f1");
}

TEST(Design, DistributionsAreDrawnAsWithoutTheDesign) {
  TempDir d;
  const Table t = table16();
  d.write("p.csv", csv(t));
  for (const char* sampler : {"random", "lhs", "sobol"}) {
    const std::vector<ConfigEntry> dist = {
        {"study.sampler", sampler, "t"},
        {"sample.vehicle.inertia_xx", "scale_uniform(0.5, 1.5)", "t"},
        {"sample.disturbance.torque.amplitude", "uniform(0, 2)", "t"}};
    const StudyPlan with = make_plan(study(d.file("p.csv"), dist));
    std::vector<ConfigEntry> dist16 = dist;
    dist16.push_back({"study.samples", "16", "t"});
    const StudyPlan without = make_plan(study("", dist16));
    ASSERT_EQ(with.n_samples, 16u);
    ASSERT_EQ(with.drawn_dims(), 4u);  // inertia_xx and the three torque amplitudes
    ASSERT_EQ(with.params.size(), 6u);
    EXPECT_TRUE(with.params[4].from_design());
    const SampleGenerator gw(with), go(without);
    for (std::uint64_t i = 0; i < 16; ++i) {
      const auto a = gw.values(i), b = go.values(i);
      for (std::size_t j = 0; j < 4; ++j) EXPECT_EQ(a[j], b[j]) << sampler << " " << i;
      EXPECT_EQ(a[4], t.mass[i]);
      EXPECT_EQ(a[5], t.amp[i]);
      const Scenario sc = gw.scenario(i);
      EXPECT_EQ(sc.vehicle.mass_kg, t.mass[i]);
      EXPECT_EQ(sc.vehicle.inertia_kgm2[0], a[0]);
    }
  }
}

TEST(Design, SamplesDefaultToTheRowsSmallerTakesTheFirstRowsLargerIsRefused) {
  TempDir d;
  const Table t = table16();
  d.write("p.csv", csv(t));
  const StudyPlan five = make_plan(study(d.file("p.csv"), {{"study.samples", "5", "t"}}));
  EXPECT_EQ(five.n_samples, 5u);
  const SampleGenerator g(five);
  for (std::uint64_t i = 0; i < 5; ++i) EXPECT_EQ(g.values(i)[0], t.mass[i]);
  EXPECT_NE(five.config.resolved_ini().find("samples = 5\n"), std::string::npos);
  EXPECT_EQ(make_plan(study(d.file("p.csv"), {{"study.samples", "16", "t"}})).n_samples,
            16u);
  const std::string msg = error_of([&] {
    make_plan(study(d.file("p.csv"), {{"study.samples", "17", "--set"}}));
  });
  EXPECT_NE(msg.find("study.samples = 17 exceeds the 16 data rows of design file '" +
                     d.file("p.csv") + "'"),
            std::string::npos)
      << msg;
  // Traces are clamped to the row count.
  const StudyPlan tr = make_plan(study(d.file("p.csv"), {{"study.traces", "20", "t"}}));
  EXPECT_EQ(tr.config.study.traces, 16);
}

TEST(Design, RelativePathsFollowTheIniFileOrTheCurrentDirectory) {
  TempDir d;
  std::filesystem::create_directories(d.file("sub"));
  d.write("sub/p.csv", csv(table16()));
  d.write("sub/s.ini", "[study]\nvariants = teel+bs\n[sample]\ndesign = p.csv\n");
  // Read from another current directory: the path is that of the INI's directory.
  const Config c = load_config(d.file("sub/s.ini"), {});
  EXPECT_EQ(c.design.path, d.file("sub/p.csv"));
  EXPECT_EQ(c.design.origin, d.file("sub/s.ini") + ":4");
  EXPECT_EQ(make_plan(c).n_samples, 16u);
  // A relative INI path: still the INI's directory, made absolute.
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(d.path);
  const Config rel = load_config("sub/s.ini", {});
  // --set: the current directory.
  const Config set = load_config("sub/s.ini", {"sample.design=sub/./p.csv"});
  const Config none = load_config("sub/s.ini", {"sample.design="});
  std::filesystem::current_path(cwd);
  EXPECT_EQ(rel.design.path, d.file("sub/p.csv"));
  EXPECT_EQ(set.design.path, d.file("sub/p.csv"));
  EXPECT_EQ(set.design.origin, "--set");
  EXPECT_FALSE(none.design.active());  // an empty value removes the design
  EXPECT_EQ(none.resolved_ini().find("design"), std::string::npos);
}

TEST(Design, ListKeysFillEveryElementAndEmptyHeadersOrQuotesAreHandled) {
  TempDir d;
  d.write(
      "p.csv",
      "\xEF\xBB\xBF\"initial.position\", vehicle.mass \r\n\r\n1.5, 0.7\r\n-2,0.8\r\n");
  const StudyPlan plan = make_plan(study(d.file("p.csv")));
  ASSERT_EQ(plan.n_samples, 2u);
  ASSERT_EQ(plan.params.size(), 4u);
  EXPECT_EQ(plan.params[0].name, "initial.position_x");
  EXPECT_EQ(plan.params[2].name, "initial.position_z");
  const SampleGenerator g(plan);
  EXPECT_EQ(g.values(1), (std::vector<double>{-2, -2, -2, 0.8}));
  EXPECT_EQ(g.scenario(0).initial.position_m.z(), 1.5);
}

struct Refusal {
  std::string text;                  // file contents
  std::vector<std::string> needles;  // in the message (besides the file name)
};

TEST(Design, EveryFileProblemIsRefusedNamingFileRowAndColumn) {
  TempDir d;
  const std::vector<Refusal> cases = {
      {"vehicle.mas,vehicle.inertia_xx\n1,2\n",
       {"unknown parameter key 'vehicle.mas' in the header (line 1), column 1",
        "did you mean 'vehicle.mass'?"}},
      {"vehicle.mass,mass\n1,2\n",
       {"unknown parameter key 'mass' in the header (line 1), column 2",
        "'vehicle.mass' or 'nominal.mass'"}},
      {"vehicle.mass,vehicle.mass\n1,2\n",
       {"header column 2 'vehicle.mass' duplicates column 1 'vehicle.mass'"}},
      {"initial.position,initial.position_z\n1,2\n",
       {"header column 2 'initial.position_z' writes the same value as column 1 "
        "'initial.position'"}},
      {"gains.translational.K_x,gains.translational.K\n1,2\n",
       {"writes the same value as column 1"}},
      {"vehicle.mass,scenario.trajectory\n1,2\n",
       {"column 2 'scenario.trajectory' is not numeric and cannot be sampled"}},
      {"vehicle.mass,,vehicle.arm\n1,2,3\n", {"header (line 1), column 2 is empty"}},
      {"vehicle.mass,vehicle.inertia_xx\n1,2\n3,4\n5,abc\n",
       {"data row 3 (line 4), column 'vehicle.inertia_xx': 'abc' is not a number"}},
      {"vehicle.mass,vehicle.inertia_xx\n1,2\n\n3,\n",
       {"data row 2 (line 4), column 'vehicle.inertia_xx': empty cell"}},
      {"vehicle.mass,vehicle.inertia_xx\ninf,2\n",
       {"data row 1 (line 2), column 'vehicle.mass': 'inf' is not a finite number"}},
      {"vehicle.mass,vehicle.inertia_xx\n1,nan\n",
       {"data row 1 (line 2), column 'vehicle.inertia_xx': 'nan' is not a finite "
        "number"}},
      {"vehicle.mass,vehicle.inertia_xx\n1,1e999\n",
       {"data row 1 (line 2), column 'vehicle.inertia_xx': '1e999' is outside the "
        "range"}},
      {"vehicle.mass,vehicle.inertia_xx\n1,0x10\n", {"'0x10' is not a number"}},
      {"vehicle.mass,vehicle.inertia_xx\n1,2 3\n", {"'2 3' is not a number"}},
      {"vehicle.mass,vehicle.inertia_xx\n1,2\n3\n",
       {"data row 2 (line 3) has 1 cell, the header has 2 columns"}},
      {"vehicle.mass,vehicle.inertia_xx\n1,2,3\n",
       {"data row 1 (line 2) has 3 cells, the header has 2 columns"}},
      {"vehicle.mass,vehicle.inertia_xx\n", {"has a header but no data rows"}},
      {"\n  \n", {"is empty: expected a header row of parameter keys"}},
      {std::string("vehicle.mass\n1\0\n", 16), {"NUL byte"}},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string name = "bad" + std::to_string(k) + ".csv";
    { std::ofstream(d.file(name), std::ios::binary) << cases[k].text; }
    const std::string msg = error_of([&] { make_plan(study(d.file(name))); });
    EXPECT_NE(msg.find("design file '" + d.file(name) + "'"), std::string::npos)
        << k << ": " << msg;
    EXPECT_NE(msg.find("([sample] design, t.ini:9)"), std::string::npos) << msg;
    for (const auto& n : cases[k].needles)
      EXPECT_NE(msg.find(n), std::string::npos) << k << ": " << msg;
  }
  // A leading '+' and an exponent are numbers.
  d.write("ok.csv", "vehicle.mass\n+0.5\n6.5e-1\n");
  const StudyPlan ok = make_plan(study(d.file("ok.csv")));
  EXPECT_EQ(SampleGenerator(ok).values(0)[0], 0.5);
  EXPECT_EQ(SampleGenerator(ok).values(1)[0], 0.65);
}

TEST(Design, UnreadableFilesAreRefusedNamingThem) {
  TempDir d;
  std::string msg = error_of([&] { make_plan(study(d.file("missing.csv"))); });
  EXPECT_NE(msg.find("cannot read design file '" + d.file("missing.csv") +
                     "': No such file or directory ([sample] design, t.ini:9)"),
            std::string::npos)
      << msg;
  msg = error_of([&] { make_plan(study(d.path)); });
  EXPECT_NE(msg.find("design file '" + d.path + "' is a directory"), std::string::npos)
      << msg;
  msg = error_of([&] { read_design("/dev/null"); });
  EXPECT_NE(msg.find("is not a regular file"), std::string::npos) << msg;
}

TEST(Design, ConflictsWithDistributionsAndSweepsAreRefusedNamingTheKey) {
  TempDir d;
  d.write("p.csv", csv(table16()));
  std::string msg = error_of([&] {
    make_plan(
        study(d.file("p.csv"), {{"sample.vehicle.mass", "uniform(0.5, 1)", "t.ini:7"}}));
  });
  EXPECT_NE(
      msg.find("config key 'sample.vehicle.mass' (t.ini:7): 'vehicle.mass' is also a "
               "column of design file '" +
               d.file("p.csv") + "'"),
      std::string::npos)
      << msg;
  // A whole list key against a design element.
  msg = error_of([&] {
    make_plan(study(d.file("p.csv"), {{"sample.disturbance.force.amplitude",
                                       "uniform(0, 1)", "t.ini:8"}}));
  });
  EXPECT_NE(msg.find("config key 'sample.disturbance.force.amplitude' (t.ini:8): "
                     "'disturbance.force.amplitude_z' is also a column"),
            std::string::npos)
      << msg;
  // Another element of the same key is fine.
  EXPECT_NO_THROW(
      make_plan(study(d.file("p.csv"),
                      {{"sample.disturbance.force.amplitude_x", "uniform(0, 1)", "t"}})));
  msg = error_of([&] {
    make_plan(study(d.file("p.csv"), {{"sweep.vehicle.mass", "0.5, 0.6", "t"}}));
  });
  EXPECT_NE(
      msg.find("design file '" + d.file("p.csv") +
               "': column 'vehicle.mass' is swept in [sweep] ('sweep.vehicle.mass')"),
      std::string::npos)
      << msg;
  // A sweep of another key runs every design row at every point.
  const StudyPlan sw =
      make_plan(study(d.file("p.csv"), {{"sweep.vehicle.arm", "0.2, 0.3", "t"}}));
  EXPECT_EQ(sw.n_points(), 2u);
  EXPECT_EQ(SampleGenerator(sw).values(3, 1)[0], table16().mass[3]);
  EXPECT_EQ(SampleGenerator(sw).scenario(3, 1).vehicle.arm_m, 0.3);
  // A value the design replaces is reported.
  const StudyPlan w =
      make_plan(study(d.file("p.csv"), {{"vehicle.mass", "0.7", "t.ini:3"}}));
  ASSERT_FALSE(w.warnings.empty());
  EXPECT_NE(w.warnings.front().find("'vehicle.mass' (t.ini:3) has no effect: column "
                                    "'vehicle.mass' of design file"),
            std::string::npos)
      << w.warnings.front();
}

TEST(Design, HashCheckAndSkippedDesigns) {
  TempDir d;
  d.write("p.csv", csv(table16()));
  const StudyPlan plan = make_plan(study(d.file("p.csv")));
  EXPECT_NO_THROW(check_design_hash(plan, plan.design->sha1, "'o.h5'"));
  const std::string msg =
      error_of([&] { check_design_hash(plan, std::string(40, '0'), "'o.h5'"); });
  EXPECT_NE(msg.find("'o.h5' was written with another version of design file '" +
                     d.file("p.csv") + "' (design_sha1 " + std::string(40, '0') +
                     " in the file, " + plan.design->sha1 + " now)"),
            std::string::npos)
      << msg;
  // Readers of result rows need no design file.
  std::filesystem::remove(d.file("p.csv"));
  const StudyPlan skipped =
      make_plan(study(d.file("p.csv"), {{"study.samples", "16", "t"}}), DesignUse::kSkip);
  EXPECT_EQ(skipped.n_samples, 16u);
  EXPECT_FALSE(skipped.design);
  EXPECT_THROW(SampleGenerator{skipped}, std::logic_error);
  EXPECT_THROW(make_plan(study(d.file("p.csv"))), ConfigError);
}

TEST(Design, UnknownSampleKeySuggestsDesign) {
  const std::string msg = error_of([] {
    build_config(
        {{"study.variants", "teel+bs", "t"}, {"sample.desing", "p.csv", "t.ini:2"}});
  });
  EXPECT_NE(msg.find("did you mean 'sample.design'?"), std::string::npos) << msg;
  const std::string bad = error_of([] {
    build_config({{"sample.design", "a ;b.csv", "--set"}});
  });
  EXPECT_NE(bad.find("cannot be recorded in the resolved INI config"), std::string::npos)
      << bad;
}

}  // namespace
}  // namespace quadmc
