#include "quadmc/io/simulation_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "io/h5.hpp"
#include "io/provenance_attrs.hpp"
#include "io/status_codes.hpp"
#include "quadmc/sim/simulate.hpp"

namespace quadmc {

namespace {

// The applicable metrics of plant p as datasets of group g (scalars, or 3-vectors).
void write_metric_datasets(const H5::Group& g, const Variant& v, const MetricValues& m) {
  const PlantKind p = v.plant;
  for (int i = 0; i < kMetricCount; ++i) {
    const Metric id = static_cast<Metric>(i);
    if (!metric_applies(p, id)) continue;
    const MetricInfo& info = metric_info(id);
    H5::DataSet ds = info.width == 1
                         ? h5::write_scalar(g, info.name, m[metric_offset(id)])
                         : h5::write_doubles(g, info.name, &m[metric_offset(id)], 3, 0);
    h5::set_attr(ds, "units", std::string(metric_unit(v, id)));
    h5::set_attr(ds, "definition", std::string(info.doc));
    h5::set_attr(ds, "direction", std::string(direction_name(info.direction)));
  }
}

}  // namespace

void write_simulation(const std::string& path, const Provenance& prov, PlantKind plant,
                      const std::string& variant, const SimulationResult& r,
                      const Trace& trace) {
  const std::string tmp = path + ".partial";
  {
    h5::File f = h5::File::create(tmp);
    H5::Group root = f.root();
    write_provenance(root, prov);
    h5::set_attr(root, "plant", plant_name(plant));
    h5::set_attr(root, "variant", variant);
    h5::set_attr(root, "status_name", std::string(status_name(r.status)));
    h5::set_attr(root, "message", r.message);
    h5::set_attr(root, "sim_steps", static_cast<std::uint64_t>(r.steps));
    h5::set_attr(root, "simulated_s", r.simulated_s);
    H5::DataSet st =
        h5::write_scalar_uint8(root, "status", static_cast<std::uint8_t>(r.status));
    h5::set_attr(st, "meaning",
                 status_codes_meaning());
    write_metric_datasets(h5::ensure_group(root, "metrics"),
                          parse_variant(plant, variant), r.metrics);
    H5::Group tg = h5::ensure_group(root, "trace");
    const std::size_t rows = trace.rows();
    for (const auto& c : trace.columns()) {
      H5::DataSet ds =
          h5::write_doubles(tg, c.name, c.data.data(), rows,
                            c.width == 1 ? 0 : static_cast<std::size_t>(c.width));
      h5::set_attr(ds, "units", c.unit);
    }
    f.flush();
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot move '" + tmp + "' to '" + path + "': " + why);
  }
}

}  // namespace quadmc
