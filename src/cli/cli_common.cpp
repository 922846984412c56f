#include "cli_common.hpp"

#include <csignal>
#include <iostream>

#include "io/h5.hpp"
#include "quadmc/workflow/errors.hpp"

namespace quadmc::cli {

namespace {
std::atomic<bool>* g_stop = nullptr;
extern "C" void on_stop_signal(int) {
  if (g_stop) g_stop->store(true);
}
}  // namespace

StopOnSignal::StopOnSignal(std::atomic<bool>& flag) {
  g_stop = &flag;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

StopOnSignal::~StopOnSignal() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  g_stop = nullptr;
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
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "";
  }
}

void print_error(const std::string& cmd, const std::string& msg) {
  std::cerr << "quadmc " << cmd << ": error: " << msg << std::endl;
}

}  // namespace quadmc::cli
