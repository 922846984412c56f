#include "quadmc/workflow/search_output.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "io/h5.hpp"
#include "io/provenance_attrs.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc {

SearchOutput::SearchOutput(std::string out, bool force, std::string config,
                           std::string command_line)
    : out_(std::move(out)),
      config_(std::move(config)),
      command_line_(std::move(command_line)),
      force_(force) {}

SearchOutput::~SearchOutput() {
  if (lock_) std::remove(partial_path(out_).c_str());
}

void SearchOutput::check(const StudyPlan& plan, const std::string& suffix) {
  if (out_.empty()) out_ = default_output_path(plan.config.study.name + "_" + suffix);
  check_output_apart("--out", out_, {{"the config file", config_}});
  if (file_exists(out_) && !force_)
    throw OutputError("'" + out_ + "' exists; use --force to overwrite");
  lock_ = std::make_unique<OutputLock>(partial_path(out_));
}

void SearchOutput::write(const StudyPlan& plan, std::uint64_t seed, std::uint64_t simulations,
                         const std::function<void(H5::Group&)>& fill) {
  try {
    const std::string tmp = partial_path(out_);
    {
      h5::File f = h5::File::create(tmp);
      H5::Group root = f.root();
      write_provenance(root, Provenance{command_line_, plan.config.resolved_ini()});
      h5::set_attr(root, "study_name", plan.config.study.name);
      h5::set_attr(root, "seed", seed);
      h5::set_attr(root, "simulations", simulations);
      std::string vn, dims;
      for (const auto& v : plan.variants) vn += (vn.empty() ? "" : ",") + v.name;
      for (std::size_t j = 0; j < plan.drawn_dims(); ++j)
        dims += (dims.empty() ? "" : ",") + plan.params[j].name;
      h5::set_attr(root, "variants", vn);
      h5::set_attr(root, "dimensions", dims);
      fill(root);
      f.flush();
    }
    if (std::rename(tmp.c_str(), out_.c_str()) != 0)
      throw OutputError("cannot rename '" + tmp + "' to '" + out_ + "': " +
                        std::strerror(errno));
    lock_.reset();  // committed
  } catch (const OutputError&) {
    throw;
  } catch (...) {
    throw OutputError(h5::current_exception_message());
  }
}

bool is_search_file(const std::string& path, const std::string& attr,
                    const std::string& group) {
  try {
    h5::File f = h5::File::open(path, false);
    const H5::Group root = f.root();
    return h5::has_attr(root, attr) && h5::exists(root, group);
  } catch (...) {
    return false;
  }
}

}  // namespace quadmc
