// quadmc simulate: one closed-loop simulation written to HDF5
// (workflow/simulation_case.hpp does the work).

#include <cstdio>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "quadmc/sim/plant_info.hpp"
#include "quadmc/workflow/output_file.hpp"
#include "quadmc/workflow/simulation_case.hpp"

namespace quadmc::cli {

int cmd_simulate(int argc, char** argv, int argc0, char** argv0) {
  po::options_description desc(
      "usage: quadmc simulate [CONFIG.ini] --variant V [--set section.key=value]... "
      "--out FILE\n                       [--force]\n\nRuns one closed-loop simulation with the "
      "nominal values of CONFIG (defaults without\nCONFIG) and writes /trace/*, "
      "/metrics/*, /status to FILE (an earlier simulate output\nthere is replaced; "
      "anything else, e.g. a study, only with --force).\n\noptions");
  SimulationRequest rq;
  std::string out;
  long sample = -1, point = 0;
  bool quiet = false, force = false;
  desc.add_options()                                                             //
      ("help,h", "show this help")                                               //
      ("variant,v", po::value(&rq.variant), "controller variant, e.g. teel+bs")  //
      ("set", po::value(&rq.sets)->composing(),
       "override a config key: section.key=value")               //
      ("out,o", po::value(&out), "output HDF5 file (required)")  //
      ("sample,s", po::value(&sample),
       "replay sample i of the study CONFIG exactly (same sampled values as in run)")  //
      ("point,p", po::value(&point), "with --sample: the sweep point (default 0)")     //
      ("force", po::bool_switch(&force),
       "replace FILE even when it is not an earlier simulate output (e.g. a study)")  //
      ("quiet,q", po::bool_switch(&quiet), "no result line on stdout");
  po::options_description hidden;
  hidden.add_options()("config", po::value(&rq.config));
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "simulate", vm))
    return kExitOk;
  if (out.empty()) throw CliError{kExitInvalid, "--out FILE is required"};
  if (vm.count("sample")) rq.sample = sample;
  if (vm.count("point")) rq.point = point;
  rq.command_line = joined_command_line(argc0, argv0);
  SimulationCase c(rq);
  c.claim_output(out, force);  // before the run: a bad --out loses no work
  c.run();
  c.write(out);
  const SimulationResult& r = c.result();
  if (!quiet) {
    const MetricValues& m = r.metrics;
    std::printf(
        "%s on %s: status %s%s%s, pos_rms %.4g, pos_tail_max %.4g, final error %.3g; "
        "%llu steps in %.3f s -> %s\n",
        c.variant().name.c_str(), plant_name(c.config().scenario.plant).c_str(),
        status_name(r.status), r.message.empty() ? "" : " (",
        r.message.empty() ? "" : (r.message + ")").c_str(),
        m[metric_offset(Metric::kPosRms)], m[metric_offset(Metric::kPosTailMax)],
        c.final_error(), static_cast<unsigned long long>(r.steps), c.wall_time_s(),
        out.c_str());
  }
  return r.status == Status::kError ? kExitSimError : kExitOk;
}

}  // namespace quadmc::cli
