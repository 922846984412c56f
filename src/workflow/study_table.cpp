#include "quadmc/workflow/study_table.hpp"

#include <charconv>
#include <cmath>
#include <ostream>

#include "io/h5.hpp"
#include "quadmc/sim/plant_info.hpp"
#include "quadmc/sim/status.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/study_summary.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc {

const TableColumn* StudyTable::find(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

namespace {

std::string unit_of(const H5::DataSet& ds) {
  return h5::has_attr(ds, "units") ? h5::get_attr_string(ds, "units") : "";
}

void check_run_file(const H5::Group& root, const std::string& path) {
  if (!h5::has_attr(root, "variants") || !h5::has_attr(root, "n_samples") ||
      !h5::has_attr(root, "plant") || !h5::exists(root, "variants") ||
      !h5::exists(root, "samples"))
    throw ConfigError("'" + path +
                      "' is not a quadmc run file (a margin or simulate file?)");
}

StudyTable read_table(const std::string& path) {
  h5::File f = h5::File::open(path, false);
  const H5::Group root = f.root();
  check_run_file(root, path);
  auto bad = [&](const std::string& what) {
    return ConfigError("'" + path + "' is not a consistent study file: " + what);
  };
  const std::vector<std::string> variants =
      split_list(h5::get_attr_string(root, "variants"));
  const std::uint64_t N = h5::get_attr_uint64(root, "n_samples");
  const std::uint64_t P =
      h5::has_attr(root, "n_points") ? h5::get_attr_uint64(root, "n_points") : 1;
  if (P < 1 || P > 100000) throw bad("n_points = " + std::to_string(P));
  std::int64_t complete = 0;
  root.openAttribute("complete").read(H5::PredType::NATIVE_INT64, &complete);
  const PlantKind plant = parse_plant(h5::get_attr_string(root, "plant"));

  // Sweep columns and sampled parameters, indexed by (point, sample).
  std::vector<std::string> sweep_names;
  std::vector<double> sweep_table;  // P x K
  if (h5::exists(root, "sweep")) {
    const H5::Group swg = root.openGroup("sweep");
    sweep_names = split_list(h5::get_attr_string(swg.openDataSet("point"), "columns"));
    sweep_table = h5::read_doubles(swg, "point");
    if (sweep_table.size() != P * sweep_names.size())
      throw bad("/sweep/point does not hold n_points x columns values");
  }
  struct Sampled {
    std::string name, unit;
    std::vector<double> v;
    bool per_point{false};
  };
  std::vector<Sampled> sampled;
  const H5::Group sg = root.openGroup("samples");
  for (const auto& name : h5::members(sg)) {
    if (name == "index" || name == "seed") continue;
    Sampled s{name, unit_of(sg.openDataSet(name)), {}, false};
    std::vector<hsize_t> dims;
    s.v = h5::read_doubles(sg, name, &dims);
    s.per_point = dims.size() == 2;
    if (s.v.size() != (s.per_point ? P * N : N))
      throw bad("/samples/" + name + " has " + std::to_string(s.v.size()) + " values");
    sampled.push_back(std::move(s));
  }

  StudyTable t;
  t.complete = complete == 1;
  using K = TableColumn::Kind;
  auto add = [&](std::string name, K kind, std::string unit) -> TableColumn& {
    t.columns.push_back(TableColumn{std::move(name), kind, std::move(unit), {}, {}});
    return t.columns.back();
  };
  add("variant", K::kText, "");
  add("point", K::kInteger, "");
  const std::size_t sweep0 = t.columns.size();
  for (const auto& n : sweep_names) {
    bool clash = false;
    for (const auto& s : sampled) clash = clash || s.name == n;
    add(clash ? "sweep:" + n : n, K::kReal, "");
  }
  add("sample", K::kInteger, "");
  for (const auto& s : sampled) add(s.name, K::kReal, s.unit);
  const std::vector<MetricColumn> mcols = metric_columns(plant);
  const std::size_t metric0 = t.columns.size();
  for (const auto& c : mcols) add(c.name, K::kReal, "");
  add("status", K::kText, "");
  add("message", K::kText, "");
  // Sweep units: the parameter table's.
  for (std::size_t a = 0; a < sweep_names.size(); ++a) {
    if (const auto ref = find_param(sweep_names[a]))
      t.columns[sweep0 + a].unit = ref->def->unit;
  }

  for (const auto& vname : variants) {
    const std::string vpath = "variants/" + vname;
    if (!h5::exists(root, vpath)) throw bad("no group /" + vpath);
    const H5::Group vg = root.openGroup(vpath);
    const auto st = h5::read_uint8(vg, "status");
    const auto msg = h5::read_strings(vg, "messages");
    if (st.size() != P * N || msg.size() != P * N)
      throw bad("variant " + vname + " has " + std::to_string(st.size()) +
                " rows, the study " + std::to_string(P * N));
    // Per metric column: its dataset (a per-axis metric's axes share one) and unit.
    const H5::Group mg = vg.openGroup("metrics");
    std::vector<std::vector<double>> mdata(mcols.size());
    for (std::size_t m = 0; m < mcols.size(); ++m) {
      const MetricInfo& mi = metric_info(mcols[m].metric);
      if (mcols[m].slot != metric_offset(mcols[m].metric)) continue;  // read with axis 0
      mdata[m] = h5::read_doubles(mg, mi.name);
      if (mdata[m].size() != P * N * static_cast<std::uint64_t>(mi.width))
        throw bad("metric " + std::string(mi.name) + " of " + vname +
                  " has the wrong size");
      // The gain metrics take each law's unit: a column shared by laws with different
      // units gets none.
      const std::string u = unit_of(mg.openDataSet(mi.name));
      for (int a = 0; a < mi.width; ++a) {
        std::string& cu = t.columns[metric0 + m + static_cast<std::size_t>(a)].unit;
        cu = (&vname == &variants.front() || cu == u) ? u : "";
      }
    }
    for (std::uint64_t p = 0; p < P; ++p) {
      for (std::uint64_t i = 0; i < N; ++i) {
        const std::uint64_t r = p * N + i;
        if (st[r] == static_cast<std::uint8_t>(Status::kNotRun)) {
          ++t.not_run;
          continue;
        }
        std::size_t k = 0;
        t.columns[k++].text.push_back(vname);
        t.columns[k++].number.push_back(static_cast<double>(p));
        for (std::size_t a = 0; a < sweep_names.size(); ++a)
          t.columns[k++].number.push_back(sweep_table[p * sweep_names.size() + a]);
        t.columns[k++].number.push_back(static_cast<double>(i));
        for (const auto& s : sampled)
          t.columns[k++].number.push_back(s.v[s.per_point ? r : i]);
        for (std::size_t m = 0; m < mcols.size(); ++m) {
          const MetricColumn& c = mcols[m];
          const int w = metric_info(c.metric).width,
                    axis = c.slot - metric_offset(c.metric);
          const std::vector<double>& d = mdata[m - static_cast<std::size_t>(axis)];
          t.columns[k++].number.push_back(
              d[r * static_cast<std::uint64_t>(w) + static_cast<std::uint64_t>(axis)]);
        }
        t.columns[k++].text.push_back(status_name(static_cast<Status>(st[r])));
        t.columns[k++].text.push_back(msg[r]);
        ++t.rows;
      }
    }
  }
  return t;
}

void put_number(std::ostream& out, double v, bool integer) {
  if (integer) {  // exact, never in exponent form (100000, not 1e+05)
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<std::int64_t>(v));
    out.write(buf, r.ptr - buf);
  } else if (std::isnan(v)) {
    out << "NaN";
  } else if (std::isinf(v)) {
    out << (v > 0 ? "Inf" : "-Inf");
  } else {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
    out.write(buf, r.ptr - buf);
  }
}

void put_text(std::ostream& out, const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) {
    out << s;
    return;
  }
  out << '"';
  for (char c : s) {
    if (c == '"') out << '"';
    out << c;
  }
  out << '"';
}

// Runs `read` on the file `path` with the errors of read_study_table().
template <typename F>
auto reading(const std::string& path, F read) {
  if (!file_exists(path)) throw ConfigError("'" + path + "' does not exist");
  check_not_being_written(path);
  try {
    return read();
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError("'" + path + "' is not a readable study file: " + e.what());
  } catch (...) {
    throw ConfigError("'" + path + "' is not a readable study file: " +
                      h5::current_exception_message());
  }
}

}  // namespace

StudyTable read_study_table(const std::string& path) {
  return reading(path, [&] { return read_table(path); });
}

void check_readable_study(const std::string& path) {
  reading(path, [&] {
    h5::File f = h5::File::open(path, false);
    check_run_file(f.root(), path);
    return 0;
  });
}

void write_csv(const StudyTable& table, std::ostream& out, const std::string& what) {
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (c) out << ',';
    put_text(out, table.columns[c].name);
  }
  out << '\n';
  for (std::size_t r = 0; r < table.rows; ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      if (c) out << ',';
      const TableColumn& col = table.columns[c];
      if (col.kind == TableColumn::Kind::kText) {
        put_text(out, col.text[r]);
      } else {
        put_number(out, col.number[r], col.kind == TableColumn::Kind::kInteger);
      }
    }
    out << '\n';
    if (!out) break;
  }
  out.flush();
  if (!out) throw OutputError("cannot write " + what);
}

}  // namespace quadmc
