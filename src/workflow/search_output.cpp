#include "quadmc/workflow/search_output.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "io/h5.hpp"
#include "io/provenance_attrs.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"
#include "quadmc/study/parameters.hpp"

namespace quadmc {

struct SearchOutput::Journal {
  h5::File file;
  std::map<std::string, h5::ExtendibleDataset> sets;
};

SearchOutput::SearchOutput(std::string out, bool force, bool resume, std::string config,
                           std::string command_line)
    : out_(std::move(out)),
      config_(std::move(config)),
      command_line_(std::move(command_line)),
      force_(force),
      resume_(resume) {}

SearchOutput::~SearchOutput() {
  journal_.reset();
  // An unfinished search keeps its journal for --resume once it holds a value; a
  // refused --resume leaves the interrupted file as it was.
  if (lock_ && journaled_ == 0 && !resume_) std::remove(partial_path(out_).c_str());
}

void SearchOutput::check(const StudyPlan& plan, const std::string& suffix) {
  if (out_.empty()) out_ = default_output_path(plan.config.study.name + "_" + suffix);
  check_output_apart("--out", out_, {{"the config file", config_}});
  const std::string partial = partial_path(out_);
  const bool interrupted = file_exists(partial);
  if (resume_ && !interrupted)
    throw ConfigError("--resume: there is no interrupted search at '" + partial + "'");
  if (!resume_ && file_exists(out_) && !force_)
    throw OutputError("'" + out_ + "' exists; use --force to overwrite");
  if (!resume_ && interrupted && !force_) {
    const OutputLock probe(partial);  // "in use by pid N" while another search writes it
    throw OutputError("'" + partial +
                      "' holds an interrupted search of this output; use --resume to "
                      "continue it or --force to start over");
  }
  lock_ = std::make_unique<OutputLock>(partial);
}

std::map<std::string, std::vector<double>> SearchOutput::begin(const std::string& fingerprint) {
  const std::string partial = partial_path(out_);
  std::map<std::string, std::vector<double>> done;
  try {
    if (resume_) {
      journal_ = std::make_unique<Journal>(Journal{h5::File::open(partial, true), {}});
      const H5::Group root = journal_->file.root();
      const std::string old =
          h5::has_attr(root, "fingerprint") ? h5::get_attr_string(root, "fingerprint") : "";
      if (old != fingerprint)
        throw ConfigError("--resume: '" + partial +
                          "' is an interrupted search of another definition (the config, "
                          "the options or the seed differ); run it without --resume and "
                          "--force to start over");
      if (h5::exists(root, "journal")) {
        const H5::Group j = root.openGroup("journal");
        for (const std::string& v : h5::members(j)) {
          done[v] = h5::read_doubles(j, v);
          // Only the values of flushed batches count (rows a failed append extended the
          // dataset by are not values).
          const H5::DataSet ds = j.openDataSet(v);
          const std::uint64_t committed =
              h5::has_attr(ds, "committed") ? h5::get_attr_uint64(ds, "committed") : 0;
          if (committed < done[v].size()) done[v].resize(committed);
          journaled_ += done[v].size();
          journal_->sets[v] = h5::ExtendibleDataset::open(j, v, H5::PredType::NATIVE_DOUBLE);
        }
      }
    } else {
      journal_ = std::make_unique<Journal>(Journal{h5::File::create(partial), {}});
      h5::set_attr(journal_->file.root(), "fingerprint", fingerprint);
      h5::ensure_group(journal_->file.root(), "journal");
      journal_->file.flush();
    }
  } catch (const ConfigError&) {
    journal_.reset();
    throw;
  } catch (...) {
    journal_.reset();
    const std::string m = h5::current_exception_message();
    if (resume_) throw ConfigError("--resume: cannot read '" + partial + "': " + m);
    throw OutputError(m);
  }
  return done;
}

void SearchOutput::journal(const std::string& variant, const double* values, std::size_t n) {
  try {
    auto it = journal_->sets.find(variant);
    if (it == journal_->sets.end())
      it = journal_->sets
               .emplace(variant, h5::ExtendibleDataset::create(
                                     journal_->file.root().openGroup("journal"), variant,
                                     H5::PredType::NATIVE_DOUBLE, 0, 1024))
               .first;
    std::uint64_t row = 0;
    if (h5::has_attr(it->second.dataset(), "committed"))
      row = h5::get_attr_uint64(it->second.dataset(), "committed");
    it->second.write(row, n, values);
    h5::set_attr(it->second.dataset(), "committed", row + n);
    journal_->file.flush();
    journaled_ += n;
  } catch (...) {
    throw OutputError(h5::current_exception_message());
  }
}

void SearchOutput::write(const StudyPlan& plan, std::uint64_t seed, std::uint64_t simulations,
                         const std::function<void(H5::Group&)>& fill) {
  try {
    const std::string tmp = partial_path(out_);
    {
      h5::File& f = journal_->file;
      H5::Group root = f.root();
      // A resumed search whose earlier write failed part-way: its results go again.
      for (const std::string& m : h5::members(root))
        if (m != "journal") h5::remove_if_exists(root, m);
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
    journal_.reset();  // closed before the rename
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

std::string interrupted_message(std::uint64_t simulations, const std::string& out) {
  if (simulations == 0) return "interrupted before the first batch ended: nothing kept";
  return "interrupted after " + std::to_string(simulations) + " simulations; '" +
         partial_path(out) + "' keeps them: the same command with --resume continues bit "
         "for bit";
}

bool JournalReplay::replay(std::size_t n, double* v) {
  if (cursor_ >= done_.size()) return false;
  if (cursor_ + n > done_.size())
    throw ConfigError("--resume: the journal of " + variant_ + " ends inside a batch (" +
                      std::to_string(done_.size()) + " values, the batch needs " +
                      std::to_string(cursor_ + n) + "): not a journal this search wrote");
  std::copy(done_.begin() + static_cast<std::ptrdiff_t>(cursor_),
            done_.begin() + static_cast<std::ptrdiff_t>(cursor_ + n), v);
  cursor_ += n;
  return true;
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
