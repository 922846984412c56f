// quadmc merge: combine the shard files of one study into the full study file
// (workflow/merge.hpp does the work).

#include <cstdio>
#include <filesystem>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "io/damage_probe.hpp"
#include "quadmc/workflow/merge.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc::cli {

int cmd_merge(int argc, char** argv, int argc0, char** argv0) {
  po::options_description desc(
      "usage: quadmc merge PART.h5... --out FILE [--force] [--require 'V: EXPR']...\n"
      "                    [--junit FILE]\n"
      "\nCombines the shard files of one study (quadmc run --shard k/n) into the study "
      "file\na single run would have written: checks that every part comes from the "
      "same\nconfig, seed and quadmc version, is complete, and that the shards cover "
      "every sample\nexactly once (naming any missing or duplicated shard), then "
      "recomputes summaries and\npaired comparisons and evaluates the study's criteria "
      "(exit 5 when one fails). A\nfailed shard can be re-run alone and merged again."
      "\n\noptions");
  MergeRequest rq;
  std::string junit;
  desc.add_options()("help,h", "show this help")("out,o", po::value(&rq.out),
                                                 "merged output file")(
      "force", po::bool_switch(&rq.force), "overwrite FILE if it exists")(
      "require", po::value(&rq.requirements)->composing(),
      "criterion 'VARIANT: EXPR' added to the study's [criteria]")(
      "junit", po::value(&junit), "write the criteria as JUnit XML to FILE");
  po::options_description hidden;
  hidden.add_options()("parts", po::value(&rq.parts)->composing());
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"parts", -1}}, "merge", vm)) return kExitOk;
  rq.command_line = joined_command_line(argc0, argv0);
  for (const auto& p : rq.parts)  // a damaged part: exit 2, not a crash (issue 38.9)
    if (std::filesystem::exists(p)) probe_readable(p);
  {
    std::vector<NamedPath> others{{"--out", rq.out},
                                  {"the output's temporary", partial_path(rq.out)}};
    for (const auto& p : rq.parts) others.push_back({"the part", p});
    check_output_apart("--junit", junit, others);
  }
  std::atomic<bool> stop{false};
  const StopOnSignal signals(stop);
  rq.stop = &stop;
  const MergeReport r = merge_shards(rq);
  std::printf(
      "quadmc merge: %zu shards of %llu, %llu samples x %llu points x %zu variants -> "
      "%s\n",
      r.parts, static_cast<unsigned long long>(r.shard_count),
      static_cast<unsigned long long>(r.n_samples),
      static_cast<unsigned long long>(r.n_points), r.variants, r.out.c_str());
  report_criteria(r.criteria, r.plan, junit, true, "merge");
  return count_failed(r.criteria) > 0 ? kExitCriteria : kExitOk;
}

}  // namespace quadmc::cli
