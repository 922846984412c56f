#include "cli_common.hpp"

#include <csignal>
#include <cstdio>
#include <iostream>

#include "io/h5.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/workflow/criteria_report.hpp"
#include "quadmc/workflow/errors.hpp"

namespace quadmc::cli {

namespace {
// The flag a signal sets (a lock-free atomic pointer: safe to read in a handler).
std::atomic<std::atomic<bool>*> g_stop{nullptr};
extern "C" void on_stop_signal(int) {
  if (std::atomic<bool>* f = g_stop.load()) f->store(true);
}
}  // namespace

StopOnSignal::StopOnSignal(std::atomic<bool>& flag) {
  g_stop.store(&flag);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

void StopOnSignal::retarget(std::atomic<bool>& flag) {
  std::atomic<bool>* old = g_stop.exchange(&flag);
  if (old && old->load()) flag.store(true);  // a signal that arrived before the switch
}

StopOnSignal::~StopOnSignal() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  g_stop.store(nullptr);
}

std::string joined_command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i) s += ' ';
    const std::string a = argv[i];
    const bool quote = a.find_first_of(" \t\"'") != std::string::npos || a.empty();
    s += quote ? "'" + a + "'" : a;
  }
  return s;
}

int exit_code(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const CliError& c) {
    return c.code;
  } catch (const OutputError&) {
    return kExitOutput;
  } catch (const h5::Error&) {
    return kExitOutput;
  } catch (const H5::Exception&) {
    return kExitOutput;
  } catch (const Interrupted&) {
    return kExitInterrupted;
  } catch (...) {
    return kExitInvalid;
  }
}

std::string error_message(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const CliError& c) {
    return c.message;
  } catch (...) {
    return h5::current_exception_message();
  }
}

void report_criteria(const std::vector<CriterionResult>& results, const StudyPlan& plan,
                     const std::string& junit, bool complete, const char* cmd) {
  if (!complete) {
    if (!plan.config.criteria.empty() || !junit.empty())
      std::fprintf(stderr, "quadmc %s: the study is incomplete: criteria not evaluated\n",
                   cmd);
    return;
  }
  std::vector<std::string> labels;
  if (plan.sweep.active()) {
    for (const auto& pt : plan.sweep.points) {
      std::string s;
      for (std::size_t a = 0; a < pt.size(); ++a)
        s += (a ? ", " : "") + plan.sweep.axes[a].name + " = " + format_real(pt[a]);
      labels.push_back(s);
    }
  }
  if (!results.empty()) std::printf("%s", criteria_table(results, labels).c_str());
  if (!junit.empty()) write_junit(junit, plan.config.study.name, results, labels);
}

void print_error(const std::string& cmd, const std::string& msg) {
  std::cerr << "quadmc " << cmd << ": error: " << shorten_quoted(msg) << std::endl;
}

}  // namespace quadmc::cli
