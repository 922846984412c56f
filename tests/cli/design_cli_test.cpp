// `[sample] design = FILE.csv` through the CLI: `quadmc run` stores the design's cells as
// /samples and its SHA-1 as design_sha1, `simulate --sample i` replays row i, bad files
// exit 2 naming row and column without writing anything, and resume and merge refuse a
// design that changed.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "io/h5.hpp"
#include "support/replay.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

const char* const kStudy =
    "[study]\nname = designed\nvariants = rteel+asbs2, teel+asbs2\nseed = 3\n"
    "[scenario]\nduration_s = 0.5\n[output]\ntrace_stride = 50\n"
    "[sample]\ndesign = points.csv\n";

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// 16 rows of (vehicle.mass, vehicle.inertia_xx) around the os4 values (0.65 kg,
// 7.5e-3 kg m^2), with cells that %g would round (1/3, 0.1 + 0.2).
struct Design16 {
  std::vector<double> mass, ixx;
  std::string csv;
};

Design16 design16() {
  Design16 d;
  d.csv = "vehicle.mass,vehicle.inertia_xx\n";
  for (int i = 0; i < 16; ++i) {
    d.mass.push_back(0.5 + (0.1 + 0.2) * i / 15.0);
    d.ixx.push_back(7.5e-3 * (0.5 + i / 15.0));
  }
  d.mass[1] = 1.0 / 3.0 + 0.3;
  d.ixx[2] = (0.1 + 0.2) / 40.0;
  for (int i = 0; i < 16; ++i) d.csv += g17(d.mass[i]) + "," + g17(d.ixx[i]) + "\n";
  return d;
}

// A study directory: s.ini and points.csv.
void write_study(const TempDir& d, const std::string& csv) {
  d.write("s.ini", kStudy);
  d.write("points.csv", csv);
}

TEST(DesignCli, RunStoresTheDesignValuesAndItsSha1) {
  TempDir d;
  const Design16 z = design16();
  write_study(d, z.csv);
  const auto r = run_command(exe() + " run s.ini --out o.h5 -q --threads 2", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  h5::File f = h5::File::open(d.file("o.h5"), false);
  const H5::Group root = f.root();
  EXPECT_EQ(h5::get_attr_uint64(root, "n_samples"), 16u);  // the row count
  const H5::Group s = root.openGroup("samples");
  EXPECT_EQ(h5::read_doubles(s, "vehicle.mass"), z.mass);  // == on every element
  EXPECT_EQ(h5::read_doubles(s, "vehicle.inertia_xx"), z.ixx);
  EXPECT_EQ(h5::get_attr_string(s.openDataSet("vehicle.mass"), "distribution"), "design");
  EXPECT_EQ(h5::get_attr_string(s.openDataSet("vehicle.mass"), "units"), "kg");
  // design_sha1 is sha1sum of the file.
  const auto sum = run_command("sha1sum points.csv", d.path);
  ASSERT_EQ(sum.code, 0);
  ASSERT_GE(sum.out.size(), 40u);
  EXPECT_EQ(h5::get_attr_string(root, "design_sha1"), sum.out.substr(0, 40));
  // The resolved config records the absolute path and the row count.
  const std::string cfg = h5::get_attr_string(root, "config");
  EXPECT_NE(cfg.find("[sample]\ndesign = " + d.file("points.csv") + "\n"),
            std::string::npos)
      << cfg;
  EXPECT_NE(cfg.find("samples = 16\n"), std::string::npos) << cfg;
  // Every sample ran, and the samples differ: the design reached the simulations.
  const auto pos =
      h5::read_doubles(root.openGroup("variants/teel+asbs2/metrics"), "pos_rms");
  for (auto st : h5::read_uint8(root.openGroup("variants/teel+asbs2"), "status"))
    EXPECT_EQ(st, 0);
  EXPECT_NE(pos[0], pos[15]);

  // --samples below the row count takes the first rows; above it is refused.
  ASSERT_EQ(run_command(exe() + " run s.ini --out five.h5 -q --samples 5", d.path).code,
            0);
  h5::File five = h5::File::open(d.file("five.h5"), false);
  EXPECT_EQ(h5::read_doubles(five.root().openGroup("samples"), "vehicle.mass"),
            std::vector<double>(z.mass.begin(), z.mass.begin() + 5));
  const auto big = run_command(exe() + " run s.ini --out big.h5 -q --samples 17", d.path);
  EXPECT_EQ(big.code, 2);
  EXPECT_NE(big.err.find("study.samples = 17 exceeds the 16 data rows of design file"),
            std::string::npos)
      << big.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("big.h5")));
  EXPECT_FALSE(std::filesystem::exists(d.file("big.h5.partial")));

  // summarize works from the file alone (the design may be gone).
  std::filesystem::rename(d.file("points.csv"), d.file("moved.csv"));
  const auto sm = run_command(exe() + " summarize o.h5", d.path);
  EXPECT_EQ(sm.code, 0) << sm.err;
}

TEST(DesignCli, RelativeDesignIsFoundFromAnotherDirectory) {
  TempDir d;
  std::filesystem::create_directories(d.file("study"));
  d.write("study/s.ini", kStudy);
  d.write("study/points.csv", design16().csv);
  const auto r =
      run_command(exe() + " run study/s.ini --out o.h5 -q --samples 2", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  h5::File f = h5::File::open(d.file("o.h5"), false);
  EXPECT_NE(h5::get_attr_string(f.root(), "config")
                .find("design = " + d.file("study/points.csv") + "\n"),
            std::string::npos);
}

TEST(DesignCli, BadDesignsExitTwoNamingRowAndColumnAndWriteNothing) {
  struct Case {
    std::string csv;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"vehicle.mass,vehicle.inertia_xxx\n0.6,0.0075\n",
       {"design file '",
        "points.csv': unknown parameter key 'vehicle.inertia_xxx' in the "
        "header (line 1), column 2; did you mean 'vehicle.inertia_xx'"}},
      {"vehicle.mass,vehicle.inertia_xx\n0.6,0.0075\n0.7,0.0075\n0.8,abc\n",
       {"points.csv': data row 3 (line 4), column 'vehicle.inertia_xx': 'abc' is not a "
        "number"}},
  };
  for (const auto& c : cases) {
    TempDir d;
    write_study(d, c.csv);
    for (const std::string cmd : {" run s.ini --out o.h5", " check s.ini"}) {
      const auto r = run_command(exe() + cmd, d.path);
      EXPECT_EQ(r.code, 2) << cmd << ": " << r.err;
      for (const auto& n : c.needles)
        EXPECT_NE(r.err.find(n), std::string::npos) << cmd << ": " << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(d.file("o.h5")));
    EXPECT_FALSE(std::filesystem::exists(d.file("o.h5.partial")));
    EXPECT_FALSE(std::filesystem::exists(d.file("results")));
  }
}

TEST(DesignCli, SimulateSampleReplaysThatRow) {
  TempDir d;
  write_study(d, design16().csv);
  ASSERT_EQ(run_command(exe() + " run s.ini --out o.h5 -q", d.path).code, 0);
  const auto r = run_command(
      exe() + " simulate s.ini --variant teel+asbs2 --sample 3 --out r.h5 -q", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  h5::File rf = h5::File::open(d.file("r.h5"), false);
  h5::File sf = h5::File::open(d.file("o.h5"), false);
  EXPECT_EQ(h5::get_attr_string(rf.root(), "design_sha1"),
            h5::get_attr_string(sf.root(), "design_sha1"));
  const int compared =
      test::expect_replay_matches_row(d.file("r.h5"), d.file("o.h5"), "teel+asbs2", 3);
  EXPECT_GT(compared, 15);
  // Row 3, not a neighbour: its pos_rms differs from rows 2 and 4.
  const auto pos =
      h5::read_doubles(sf.root().openGroup("variants/teel+asbs2/metrics"), "pos_rms");
  const auto one = h5::read_doubles(rf.root().openGroup("metrics"), "pos_rms");
  EXPECT_NE(one[0], pos[2]);
  EXPECT_NE(one[0], pos[4]);
  // A sample beyond the rows is refused.
  EXPECT_EQ(
      run_command(exe() + " simulate s.ini --variant teel+asbs2 --sample 16 --out x.h5",
                  d.path)
          .code,
      2);
}

TEST(DesignCli, ResumeAndMergeRefuseAChangedDesign) {
  TempDir d;
  const Design16 z = design16();
  write_study(d, z.csv);
  // An interrupted run, then the design changes (same size, one cell): --resume refuses.
  auto r = run_command(exe() + " run s.ini --out o.h5 -q --debug-stop-after 4", d.path);
  ASSERT_EQ(r.code, 130) << r.err;
  ASSERT_TRUE(std::filesystem::exists(d.file("o.h5.partial")));
  std::string changed = z.csv;
  ASSERT_NE(changed.find("\n0.5,"), std::string::npos);
  changed.insert(changed.find("\n0.5,") + 4, "5");  // first mass 0.5 -> 0.55
  d.write("points.csv", changed);
  r = run_command(exe() + " run s.ini --out o.h5 -q --resume", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("was written with another version of design file '" +
                       d.file("points.csv") + "'"),
            std::string::npos)
      << r.err;
  // The original design resumes to the same result as one uninterrupted run.
  d.write("points.csv", z.csv);
  r = run_command(exe() + " run s.ini --out o.h5 -q --resume", d.path);
  ASSERT_EQ(r.code, 0) << r.err;

  // Shards merge to the single run; a changed design is refused by merge.
  for (int k = 0; k < 2; ++k)
    ASSERT_EQ(run_command(exe() + " run s.ini -q --shard " + std::to_string(k) +
                              "/2 --out p" + std::to_string(k) + ".h5",
                          d.path)
                  .code,
              0);
  r = run_command(exe() + " merge p0.h5 p1.h5 --out m.h5", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  {
    h5::File m = h5::File::open(d.file("m.h5"), false);
    h5::File o = h5::File::open(d.file("o.h5"), false);
    EXPECT_EQ(h5::read_doubles(m.root().openGroup("samples"), "vehicle.mass"), z.mass);
    EXPECT_EQ(
        h5::read_doubles(m.root().openGroup("variants/rteel+asbs2/metrics"), "pos_rms"),
        h5::read_doubles(o.root().openGroup("variants/rteel+asbs2/metrics"), "pos_rms"));
    EXPECT_EQ(h5::get_attr_string(m.root(), "design_sha1"),
              h5::get_attr_string(o.root(), "design_sha1"));
  }
  d.write("points.csv", changed);
  r = run_command(exe() + " merge p0.h5 p1.h5 --out m2.h5", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'p0.h5' was written with another version of design file"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("m2.h5")));
}

}  // namespace
}  // namespace quadmc
