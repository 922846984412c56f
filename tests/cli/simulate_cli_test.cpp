// CLI contract of `quadmc simulate`: exit codes, messages naming the offender, no output
// on invalid input, and the documented file layout.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/h5.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

struct BadCase {
  std::string args;
  std::string must_mention;
};

TEST(SimulateCli, InvalidInputExitsTwoNamesOffenderCreatesNothing) {
  TempDir d;
  d.write("bad_key.ini", "[vehicle]\nmas = 1\n");
  d.write("bad_number.ini", "[scenario]\nduration_s = 1O\n");
  const std::vector<BadCase> cases = {
      {"--variant teel+xx --out o.h5", "teel+xx"},
      {"--variant teel+bs --set vehicle.mas=1 --out o.h5", "vehicle.mas"},
      {"bad_key.ini --variant teel+bs --out o.h5", "vehicle.mas"},
      {"--variant teel+bs --set scenario.duration_s=abc --out o.h5", "abc"},
      {"bad_number.ini --variant teel+bs --out o.h5", "1O"},
      {"--variant teel+bs --set scenario.duration_s=-5 --out o.h5",
       "scenario.duration_s"},
      {"--variant teel+bs --set gains.translational.L=5 --out o.h5",
       "gains.translational.L"},
      {"--variant teel+bs --set novalue --out o.h5", "novalue"},
      {"missing.ini --variant teel+bs --out o.h5", "missing.ini"},
      {"--variant teel+bs --bogus-option --out o.h5", "bogus-option"},
  };
  for (const auto& c : cases) {
    const auto r = run_command(exe() + " simulate " + c.args, d.path);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.must_mention), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.h5"))) << c.args;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.h5.partial"))) << c.args;
  }
  const auto r = run_command(
      exe() + " simulate --variant teel+bs --out o.h5 --set vehicle.mas=1", d.path);
  EXPECT_NE(r.err.find("did you mean 'vehicle.mass'"), std::string::npos) << r.err;
}

TEST(SimulateCli, UnwritableOutputExitsThree) {
  TempDir d;
  const auto r = run_command(
      exe() + " simulate --variant teel+bs --set scenario.duration_s=1 --out nodir/o.h5",
      d.path);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("nodir"), std::string::npos);
}

TEST(SimulateCli, WritesDocumentedLayout) {
  TempDir d;
  const auto r = run_command(
      exe() + " simulate --variant teel+bs --set scenario.duration_s=60 --out hover.h5",
      d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("status ok"), std::string::npos) << r.out;
  h5::File f = h5::File::open(d.file("hover.h5"), false);
  const H5::Group root = f.root();
  for (const char* a : {"quadmc_version", "git_commit", "vector_math", "created_utc",
                        "command_line", "config"})
    EXPECT_TRUE(h5::has_attr(root, a)) << a;
  EXPECT_NE(h5::get_attr_string(root, "config").find("[gains.attitude]"),
            std::string::npos);
  EXPECT_NE(h5::get_attr_string(root, "command_line").find("duration_s=60"),
            std::string::npos);
  for (const char* t :
       {"t", "position", "position_ref", "velocity", "euler", "thrust", "torque"})
    EXPECT_TRUE(h5::exists(f.root().openGroup("trace"), t)) << t;
  for (const char* m : {"pos_rms", "pos_max", "pos_tail_max", "thrust_max", "torque_max",
                        "effort_l2", "torque_tv", "r33_min"})
    EXPECT_TRUE(h5::exists(f.root().openGroup("metrics"), m)) << m;
  EXPECT_EQ(h5::read_uint8(root, "status").at(0), 0);
  std::vector<hsize_t> dims;
  const auto p = h5::read_doubles(root.openGroup("trace"), "position", &dims);
  const auto pr = h5::read_doubles(root.openGroup("trace"), "position_ref");
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_EQ(dims[1], 3u);
  const std::size_t n = p.size();
  const double e =
      std::sqrt(std::pow(p[n - 1] - pr[n - 1], 2) + std::pow(p[n - 2] - pr[n - 2], 2) +
                std::pow(p[n - 3] - pr[n - 3], 2));
  EXPECT_LT(e, 0.01);
}

TEST(SimulateCli, HelpAndVersion) {
  TempDir d;
  const auto v = run_command(exe() + " --version", d.path);
  EXPECT_EQ(v.code, 0);
  // The vector-math path chosen at start is named; QUADMC_SIMD selects a lower one.
  EXPECT_NE(v.out.find("vector math: "), std::string::npos) << v.out;
  const auto b = run_command("QUADMC_SIMD=baseline " + exe() + " --version", d.path);
  EXPECT_NE(b.out.find("vector math: baseline"), std::string::npos) << b.out;
  EXPECT_NE(run_command(exe() + " --help", d.path).out.find("simulate"),
            std::string::npos);
  const auto h = run_command(exe() + " simulate --help", d.path);
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--variant"), std::string::npos);
  EXPECT_EQ(run_command(exe() + " frobnicate", d.path).code, 2);
}

}  // namespace
}  // namespace quadmc
