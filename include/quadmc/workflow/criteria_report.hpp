#pragma once
/// @file
/// Reports of a study's criteria for a front end (docs/design.md, "Criteria"): the
/// console table and a JUnit XML file, one test case per (variant, criterion[, point]),
/// so CI systems (GitHub Actions, GitLab, Jenkins) show them as tests.

#include <string>
#include <vector>

#include "quadmc/study/criteria.hpp"

namespace quadmc {

/// The table printed by `run`, `summarize` and `merge`: a header "criteria: K of M hold"
/// and one line per result: pass/FAIL, variant, criterion, value [95 % CI], n.
/// `point_label(p)` names a sweep point ("" without a sweep).
std::string criteria_table(const std::vector<CriterionResult>& results,
                           const std::vector<std::string>& point_labels = {});

/// Writes JUnit XML to `path` (through `path.partial` and a rename): a <testsuites> with
/// one <testsuite name="quadmc.STUDY"> whose <testcase classname="quadmc.STUDY.VARIANT"
/// name="CRITERION[ @ point]"> carry the measured value in <system-out> and, when the
/// criterion fails, a <failure message="..."> with the value. Throws OutputError.
void write_junit(const std::string& path, const std::string& study,
                 const std::vector<CriterionResult>& results,
                 const std::vector<std::string>& point_labels = {});

/// A complete study file's criteria: its stored [criteria] plus `requirements`
/// (`VARIANT: EXPR`), evaluated on its rows. `evaluated` is false for a shard file (its
/// criteria are evaluated on the merged file). Throws ConfigError for bad criteria or a
/// file that is not a readable study.
struct FileCriteria {
  StudyPlan plan;
  std::vector<CriterionResult> results;
  bool evaluated{false};
};
FileCriteria evaluate_file_criteria(const std::string& path,
                                    const std::vector<std::string>& requirements);

}  // namespace quadmc
