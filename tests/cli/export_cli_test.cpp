// `quadmc export` and the tidy table behind it (workflow/study_table.hpp): CSV quoting of
// messages, integer columns, a sweep study's columns, an incomplete study, bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "quadmc/workflow/study_table.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::smoke;
using test::TempDir;

// RFC 4180 fields, parsed back: quoted fields may hold commas, quotes ("") and line
// breaks.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false, in_field = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && !in_field) {
      quoted = in_field = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
      in_field = false;
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      in_field = false;
      rows.emplace_back();
    } else {
      field += c;
      in_field = true;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

TEST(ExportCsv, QuotesTextAndWritesIntegersExactly) {
  StudyTable t;
  t.rows = 3;
  t.columns.push_back({"message",
                       TableColumn::Kind::kText,
                       "",
                       {"a, b", "say \"hi\"", "two\nlines"},
                       {}});
  t.columns.push_back(
      {"sample", TableColumn::Kind::kInteger, "", {}, {99999, 100000, 123456789}});
  t.columns.push_back(
      {"x", TableColumn::Kind::kReal, "", {}, {0.1 + 0.2, 1e-300 / 1e10, -INFINITY}});
  std::ostringstream out;
  write_csv(t, out, "test");
  const auto rows = parse_csv(out.str());
  ASSERT_EQ(rows.size(), 4u) << out.str();
  EXPECT_EQ(rows[0], (std::vector<std::string>{"message", "sample", "x"}));
  EXPECT_EQ(rows[1][0], "a, b");
  EXPECT_EQ(rows[2][0], "say \"hi\"");
  EXPECT_EQ(rows[3][0], "two\nlines");
  EXPECT_EQ(rows[1][1], "99999");
  EXPECT_EQ(rows[2][1], "100000");  // not 1e+05
  EXPECT_EQ(rows[3][1], "123456789");
  EXPECT_EQ(std::strtod(rows[1][2].c_str(), nullptr),
            0.1 + 0.2);  // shortest text, same double
  EXPECT_EQ(rows[1][2], "0.30000000000000004");
  EXPECT_EQ(std::strtod(rows[2][2].c_str(), nullptr), 1e-300 / 1e10);  // subnormal
  EXPECT_EQ(rows[3][2], "-Inf");
}

TEST(ExportCli, SweepStudyColumnsAndRows) {
  TempDir d;
  ASSERT_EQ(run_command(exe() + " run " + smoke() +
                            " --samples 3 --set 'sweep.vehicle.mass=0.6, 0.7' "
                            "--set sweep.reference.climb=1,2 --out s.h5 -q",
                        d.path)
                .code,
            0);
  const auto r = run_command(exe() + " export s.h5", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 1u + 3 * 4 * 3);  // header + variants x points x samples
  const auto& h = rows[0];
  EXPECT_EQ(h[0], "variant");
  EXPECT_EQ(h[1], "point");
  // vehicle.mass is also sampled (scale_uniform): the sweep column is renamed.
  EXPECT_EQ(h[2], "sweep:vehicle.mass");
  EXPECT_EQ(h[3], "reference.climb");
  EXPECT_EQ(h[4], "sample");
  EXPECT_EQ(h.back(), "message");
  EXPECT_EQ(h[h.size() - 2], "status");
  for (std::size_t k = 1; k < rows.size(); ++k) EXPECT_EQ(rows[k].size(), h.size()) << k;
  EXPECT_EQ(rows[1][0], "rteel+asbs2");
  EXPECT_EQ(rows[1][1], "0");
  EXPECT_EQ(rows[4][1], "1");  // the second point after 3 samples
  EXPECT_EQ(rows[12][1], "3");
  EXPECT_EQ(rows[13][0], "teel+asbs2");
}

TEST(ExportCli, IncompleteStudyExportsTheRowsThatRanWithAWarning) {
  TempDir d;
  ASSERT_EQ(run_command(exe() + " run " + smoke() +
                            " --samples 20 --out s.h5 -q --debug-stop-after 7",
                        d.path)
                .code,
            130);
  auto r = run_command(exe() + " export s.h5", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("interrupted study"), std::string::npos) << r.err;
  r = run_command(exe() + " export s.h5.partial --out t.csv", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("incomplete study"), std::string::npos) << r.err;
  const auto rows = parse_csv(test::slurp(d.file("t.csv")));
  EXPECT_GE(rows.size(), 1u + 7);
  EXPECT_LT(rows.size(), 1u + 60);
}

TEST(ExportCli, RefusesBadInputWithoutWriting) {
  TempDir d;
  EXPECT_EQ(run_command(exe() + " export", d.path).code, 2);
  EXPECT_EQ(run_command(exe() + " export nothing.h5 --out t.csv", d.path).code, 2);
  ASSERT_EQ(run_command(exe() + " simulate --out sim.h5 -q", d.path).code, 0);
  const auto r = run_command(exe() + " export sim.h5 --out t.csv", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a quadmc run file"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("t.csv")));
  ASSERT_EQ(
      run_command(exe() + " run " + smoke() + " --samples 2 --out s.h5 -q", d.path).code,
      0);
  EXPECT_EQ(run_command(exe() + " export s.h5 --out s.h5", d.path).code, 2);
  EXPECT_EQ(run_command(exe() + " export s.h5 --out /nonexistent/d/t.csv", d.path).code,
            3);
}

}  // namespace
}  // namespace quadmc
