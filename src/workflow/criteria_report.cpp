#include "quadmc/workflow/criteria_report.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/h5.hpp"
#include "quadmc/io/study_reader.hpp"
#include "quadmc/study/config_file.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"
#include "quadmc/workflow/text_table.hpp"

namespace quadmc {

namespace {

std::string value_text(const CriterionResult& r) {
  std::string s = format_g4(r.value);
  if (!std::isnan(r.ci_lo) || !std::isnan(r.ci_hi))
    s += " [" + format_g4(r.ci_lo) + ", " + format_g4(r.ci_hi) + "]";
  return s;
}

std::string label(const CriterionResult& r, const std::vector<std::string>& points) {
  if (points.empty()) return r.text;
  const std::string pl = r.point < points.size() ? points[r.point] : "";
  return r.text + " @ point " + std::to_string(r.point) +
         (pl.empty() ? "" : " (" + pl + ")");
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0 (except tab, newline).
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') {
          o += '?';
        } else {
          o += c;
        }
    }
  }
  return o;
}

}  // namespace

std::string criteria_table(const std::vector<CriterionResult>& results,
                           const std::vector<std::string>& point_labels) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : results)
    rows.push_back({r.pass ? "pass" : "FAIL", r.variant, label(r, point_labels),
                    value_text(r), "n=" + std::to_string(r.n)});
  std::ostringstream os;
  os << "criteria: " << results.size() - count_failed(results) << " of " << results.size()
     << " hold (a failed sample counts as the worst value)\n";
  std::istringstream lines(text_table(rows, {}, 1));
  for (std::string line; std::getline(lines, line);) os << "  " << line << "\n";
  return os.str();
}

void write_junit(const std::string& path, const std::string& study,
                 const std::vector<CriterionResult>& results,
                 const std::vector<std::string>& point_labels) {
  const std::size_t failed = count_failed(results);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites name=\"quadmc\" tests=\"" << results.size() << "\" failures=\""
    << failed << "\" errors=\"0\">\n"
    << "  <testsuite name=\"quadmc." << xml_escape(study) << "\" tests=\""
    << results.size() << "\" failures=\"" << failed << "\" errors=\"0\" skipped=\"0\">\n";
  for (const auto& r : results) {
    const std::string value = "value " + value_text(r) + ", n=" + std::to_string(r.n);
    x << "    <testcase classname=\"quadmc." << xml_escape(study) << "."
      << xml_escape(r.variant) << "\" name=\"" << xml_escape(label(r, point_labels))
      << "\">\n";
    if (!r.pass)
      x << "      <failure message=\""
        << xml_escape(value + ": " + r.text + " does not hold")
        << "\" type=\"criterion\"/>\n";
    x << "      <system-out>" << xml_escape(value) << "</system-out>\n    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  const std::string tmp = partial_path(path);
  const OutputLock lock(tmp);  // no planted link followed, no second writer
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << x.str();
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      std::remove(tmp.c_str());
      throw OutputError("cannot write JUnit file '" + path + "': " + why);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw OutputError("cannot write JUnit file '" + path + "': " + why);
  }
}

FileCriteria evaluate_file_criteria(const std::string& path,
                                    const std::vector<std::string>& requirements) {
  FileCriteria fc;
  std::string config;
  bool shard = false;
  {
    h5::File f = h5::File::open(path, false);
    config = h5::get_attr_string(f.root(), "config");
    shard = h5::has_attr(f.root(), "shard_count") &&
            h5::get_attr_uint64(f.root(), "shard_count") > 1;
  }
  try {
    Config cfg = build_config(read_ini_text(config, path + ":config"));
    for (const auto& r : requirements) add_requirement(cfg, r);
    fc.plan = make_plan(cfg, DesignUse::kSkip);  // the rows only: no design file needed
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError("cannot rebuild the study of '" + path + "': " + e.what());
  }
  const auto criteria = parse_study_criteria(fc.plan);
  if (shard) return fc;
  fc.evaluated = true;
  if (criteria.empty()) return fc;  // nothing to evaluate: the rows are not read
  StudyResults results;
  results.reset(fc.plan.variants.size(), fc.plan.n_points() * fc.plan.n_samples);
  read_result_rows(path, fc.plan, 0, fc.plan.n_samples, results);
  fc.results = evaluate_criteria(fc.plan, criteria, results);
  return fc;
}

}  // namespace quadmc
