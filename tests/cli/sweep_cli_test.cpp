// Sweeps and margins through the CLI: layout, determinism across thread counts, equality
// with separate runs fixed by --set, resume, summarize output, margin refusals.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "io/h5.hpp"
#include "support/h5_digest.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

const char* kSweep =
    "[study]\nname = sw\nsamples = 8\nseed = 4\nsampler = lhs\n"
    "variants = rteel+asbs2, teel+sbs\nreference = teel+sbs\ntraces = 1\n"
    "[scenario]\nduration_s = 4\n"
    "[sample]\ndisturbance.torque.amplitude = uniform(0, 1)\n"
    "disturbance.force.frequency = loguniform(0.1, 10)\n"
    "[sweep]\ndisturbance.force.amplitude = 0, 2.5\nvehicle.inertia_scale = 0.5, 2\n";

TEST(SweepCli, LayoutHasLeadingPointDimension) {
  TempDir d;
  d.write("sw.ini", kSweep);
  ASSERT_EQ(run_command(exe() + " run sw.ini --out sw.h5 -q", d.path).code, 0);
  h5::File f = h5::File::open(d.file("sw.h5"), false);
  const H5::Group root = f.root();
  EXPECT_EQ(h5::get_attr_uint64(root, "n_points"), 4u);
  std::vector<hsize_t> dims;
  const auto amp =
      h5::read_doubles(root.openGroup("sweep"), "disturbance.force.amplitude", &dims);
  EXPECT_EQ(amp, (std::vector<double>{0, 0, 2.5, 2.5}));
  const auto sc = h5::read_doubles(root.openGroup("sweep"), "vehicle.inertia_scale");
  EXPECT_EQ(sc, (std::vector<double>{0.5, 2, 0.5, 2}));
  h5::read_doubles(root.openGroup("sweep"), "point", &dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{4, 2}));
  h5::read_doubles(root.openGroup("variants/rteel+asbs2/metrics"), "pos_rms", &dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{4, 8}));
  h5::read_doubles(root.openGroup("variants/rteel+asbs2/metrics"), "gain_final", &dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{4, 8, 3}));
  EXPECT_EQ(h5::read_doubles(root.openGroup("variants/teel+sbs/failures"), "failure_rate")
                .size(),
            4u);
  EXPECT_TRUE(h5::exists(root, "traces/teel+sbs/p3/0/position"));
  const auto s = run_command(exe() + " summarize sw.h5", d.path);
  EXPECT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.out.find("disturbance.force.amplitude = 2.5, vehicle.inertia_scale = 2"),
            std::string::npos)
      << s.out;
  const auto m = run_command(exe() + " summarize sw.h5 --metric pos_tail_max", d.path);
  EXPECT_EQ(m.code, 0);
  EXPECT_NE(m.out.find("rows: sweep points, columns: variants"), std::string::npos)
      << m.out;
  const auto c = run_command(exe() + " summarize sw.h5 --csv", d.path);
  EXPECT_NE(c.out.find(
                "variant,point,disturbance.force.amplitude,vehicle.inertia_scale,metric"),
            std::string::npos)
      << c.out;
}

TEST(SweepCli, PointsEqualSeparateRunsFixedBySet) {
  TempDir d;
  d.write("sw.ini", kSweep);
  ASSERT_EQ(run_command(exe() + " run sw.ini --out sw.h5 -q", d.path).code, 0);
  // Point 2 = (force 2.5, inertia_scale 0.5): the same study without [sweep], fixed by
  // --set.
  std::string plain = kSweep;
  plain = plain.substr(0, plain.find("[sweep]"));
  d.write("plain.ini", plain);
  ASSERT_EQ(
      run_command(
          exe() + " run plain.ini --out p.h5 -q --set disturbance.force.amplitude=2.5 "
                  "--set vehicle.inertia_scale=0.5",
          d.path)
          .code,
      0);
  h5::File a = h5::File::open(d.file("sw.h5"), false),
           b = h5::File::open(d.file("p.h5"), false);
  for (const char* v : {"rteel+asbs2", "teel+sbs"}) {
    for (const char* m : {"pos_rms", "pos_tail_max", "effort_l2", "gain_final"}) {
      std::vector<hsize_t> dims;
      const auto all = h5::read_doubles(
          a.root().openGroup(std::string("variants/") + v + "/metrics"), m, &dims);
      const auto one = h5::read_doubles(
          b.root().openGroup(std::string("variants/") + v + "/metrics"), m);
      const std::size_t per_point = one.size();
      ASSERT_EQ(all.size(), 4 * per_point);
      EXPECT_EQ(
          std::memcmp(all.data() + 2 * per_point, one.data(), per_point * sizeof(double)),
          0)
          << v << " " << m;
    }
  }
}

TEST(SweepCli, DeterministicAcrossThreadsAndResumable) {
  TempDir d;
  d.write("sw.ini", kSweep);
  ASSERT_EQ(run_command(exe() + " run sw.ini --out a.h5 -q --threads 1", d.path).code, 0);
  ASSERT_EQ(run_command(exe() + " run sw.ini --out b.h5 -q --threads 2", d.path).code, 0);
  const auto a = test::dataset_digest(d.file("a.h5"));
  EXPECT_TRUE(test::differing(a, test::dataset_digest(d.file("b.h5"))).empty());
  ASSERT_EQ(
      run_command(exe() + " run sw.ini --out c.h5 -q --debug-stop-after 20", d.path).code,
      130);
  ASSERT_EQ(run_command(exe() + " run sw.ini --out c.h5 -q --resume", d.path).code, 0);
  const auto diff = test::differing(a, test::dataset_digest(d.file("c.h5")));
  EXPECT_TRUE(diff.empty()) << diff.front();
}

TEST(MarginCli, PrintsMarginsAndWritesThemRefusesBadInput) {
  TempDir d;
  std::string plain = kSweep;
  d.write("m.ini", plain.substr(0, plain.find("[sweep]")));
  const auto r =
      run_command(exe() +
                      " margin m.ini --parameter disturbance.force.amplitude "
                      "--range 0,12 --criterion 'failure_rate <= 0.2' --tol 0.5 "
                      "--out m.h5 -q",
                  d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("margin of disturbance.force.amplitude in [0, 12]"),
            std::string::npos)
      << r.out;
  h5::File f = h5::File::open(d.file("m.h5"), false);
  double margin[2];
  int k = 0;
  for (const char* v : {"rteel+asbs2", "teel+sbs"}) {
    const H5::Group g = f.root().openGroup(std::string("margin/") + v);
    // Both laws fail somewhere in [0, 12] and hold without disturbance.
    EXPECT_EQ(h5::get_attr_string(g, "outcome"), "found") << v;
    const double lo = h5::get_attr_double(g, "bracket_lo"),
                 hi = h5::get_attr_double(g, "bracket_hi");
    EXPECT_LE(hi - lo, 0.5) << v;
    EXPECT_EQ(h5::get_attr_double(g, "margin"), lo) << v;
    // The bisection's record: both range ends first, then the midpoints; the
    // criterion holds at the margin and fails at the upper bracket end.
    const auto value = h5::read_doubles(g, "value");
    const auto holds = h5::read_uint8(g, "holds");
    const auto rate = h5::read_doubles(g, "failure_rate");
    ASSERT_GE(value.size(), 3u);
    EXPECT_EQ(value[0], 0.0);
    EXPECT_EQ(value[1], 12.0);
    EXPECT_EQ(holds[0], 1);
    EXPECT_EQ(holds[1], 0);
    for (std::size_t i = 0; i < value.size(); ++i) {
      EXPECT_EQ(holds[i] == 1, rate[i] <= 0.2) << v << " " << value[i];
      if (value[i] == lo) {
        EXPECT_EQ(holds[i], 1);
      }
      if (value[i] == hi) {
        EXPECT_EQ(holds[i], 0);
      }
    }
    margin[k++] = lo;
  }
  // The robust law tolerates a larger force disturbance than Teel's.
  EXPECT_GT(margin[0], margin[1] + 1.0);
  struct Bad {
    std::string args, needle;
  };
  const std::vector<Bad> bad = {
      {"--parameter disturbance.force.amplitude --range 5,1 --criterion 'failure_rate <= "
       "0.1'",
       "LO must be below HI"},
      {"--parameter disturbance.force.amplitude --range 0 --criterion 'failure_rate <= "
       "0.1'",
       "LO,HI"},
      {"--parameter disturbance.force.amplitude --range 0,1 --criterion 'p95(bogus) <= "
       "1'",
       "bogus"},
      {"--parameter disturbance.force.amplitude --range 0,1 --criterion 'failure_rate'",
       "operator"},
      {"--parameter vehicle.mas --range 0,1 --criterion 'failure_rate <= 0.1'",
       "did you mean 'vehicle.mass'"},
      {"--parameter scenario.plant --range 0,1 --criterion 'failure_rate <= 0.1'",
       "not numeric"},
      {"--parameter vehicle.mass --range -1,1 --criterion 'failure_rate <= 0.1'",
       "vehicle.mass"},
      {"--parameter disturbance.force.amplitude --range 0,1 --tol 0 --criterion "
       "'failure_rate <= 0.1'",
       "--tol"},
  };
  for (const auto& b : bad) {
    const auto e =
        run_command(exe() + " margin m.ini " + b.args + " --out x.h5 -q", d.path);
    EXPECT_EQ(e.code, 2) << b.args << "\n" << e.err;
    EXPECT_NE(e.err.find(b.needle), std::string::npos) << b.args << "\n" << e.err;
  }
  EXPECT_FALSE(std::filesystem::exists(d.file("x.h5")));
}

}  // namespace
}  // namespace quadmc
