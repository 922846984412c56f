// study.sampler = saltelli (study_plan.hpp): the blocks A, B, AB_g of a study's samples
// are exactly the halves of one 2d-dimensional Sobol point per base row, a group being
// one [sample] entry; the plan refuses sample counts and designs that cannot be one.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "quadmc/study/config.hpp"
#include "quadmc/study/sampler.hpp"
#include "quadmc/study/study_plan.hpp"

namespace quadmc {
namespace {

Config saltelli_config(const std::string& samples, const std::string& replicates = "1") {
  return build_config({
      {"study.name", "sal", "t"},
      {"study.samples", samples, "t"},
      {"study.replicates", replicates, "t"},
      {"study.seed", "17", "t"},
      {"study.sampler", "saltelli", "t"},
      {"study.variants", "rteel+sbs", "t"},
      {"study.reference", "rteel+sbs", "t"},
      {"scenario.duration_s", "1", "t"},
      {"sample.vehicle.mass", "scale_uniform(0.8, 1.2)", "t"},
      {"sample.disturbance.force.amplitude", "uniform(0, 2)", "t"},
      {"sample.disturbance.torque.phase_x", "uniform(0, 1)", "t"},
  });
}

TEST(Saltelli, GroupsAreTheSampleEntries) {
  const StudyPlan plan = make_plan(saltelli_config("40"));  // k = 3: N (3 + 2) = 40
  const auto groups = plan.groups();
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].name, "vehicle.mass");
  EXPECT_EQ(groups[1].name, "disturbance.force.amplitude");
  EXPECT_EQ(groups[1].dims, (std::vector<std::size_t>{1, 2, 3}));  // three axes
  EXPECT_EQ(groups[2].name, "disturbance.torque.phase_x");
  EXPECT_EQ(plan.saltelli_base(), 8u);
}

TEST(Saltelli, BlocksAreTheHalvesOfOneSobolPointPerRow) {
  const StudyPlan plan = make_plan(saltelli_config("40"));
  const SampleGenerator gen(plan);
  const std::size_t d = plan.drawn_dims();  // 5
  const std::uint64_t n = plan.saltelli_base();
  const Sampler sobol(SamplerKind::kSobol, plan.seed, n, 2 * static_cast<int>(d));
  const auto groups = plan.groups();
  std::vector<double> u(d);
  for (std::uint64_t j = 0; j < n; ++j) {
    const std::vector<double> ab = sobol.point(j);
    for (std::uint64_t block = 0; block < groups.size() + 2; ++block) {
      gen.unit_point(block * n + j, u.data());
      for (std::size_t k = 0; k < d; ++k) {
        bool from_b = block == 1;
        if (block >= 2)
          for (std::size_t g : groups[block - 2].dims) from_b = from_b || g == k;
        EXPECT_EQ(u[k], ab[from_b ? d + k : k]) << "block " << block << " row " << j;
      }
    }
  }
  EXPECT_THROW(gen.unit_point(40, u.data()), std::out_of_range);
  // The sampled values are the distributions' transforms of those points.
  gen.unit_point(n + 3, u.data());
  const std::vector<double> v = gen.values(n + 3);
  EXPECT_EQ(v[1], plan.params[1].dist.sample(u[1], 0.0));
}

TEST(Saltelli, RefusesASampleCountThatIsNotNTimesKPlusTwo) {
  for (const char* bad : {"41", "5", "6"}) {
    try {
      make_plan(saltelli_config(bad));
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("study.samples"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("multiple of 5"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(make_plan(saltelli_config("10")));  // N = 2
}

// R replicates: replicate r is the whole A, B, AB_g design of its own digitally shifted
// Sobol sampler (saltelli_replicate_seed; r = 0 is the one-replicate design), and the
// noise seed is shared by the rows of one base point, new for every replicate.
TEST(Saltelli, ReplicatesAreIndependentlyShiftedDesigns) {
  const StudyPlan plan = make_plan(saltelli_config("120", "3"));  // 3 x N 5, N = 8
  EXPECT_EQ(plan.replicates, 3u);
  EXPECT_EQ(plan.saltelli_base(), 8u);
  const SampleGenerator gen(plan);
  const std::size_t d = plan.drawn_dims();
  const std::uint64_t n = 8, per = 40;
  const auto groups = plan.groups();
  std::vector<double> u(d);
  for (std::uint64_t r = 0; r < 3; ++r) {
    const Sampler sobol(SamplerKind::kSobol, saltelli_replicate_seed(plan.seed, r), n,
                        2 * static_cast<int>(d));
    for (std::uint64_t j = 0; j < n; ++j) {
      const std::vector<double> ab = sobol.point(j);
      for (std::uint64_t block = 0; block < groups.size() + 2; ++block) {
        const std::uint64_t i = r * per + block * n + j;
        gen.unit_point(i, u.data());
        for (std::size_t k = 0; k < d; ++k) {
          bool from_b = block == 1;
          if (block >= 2)
            for (std::size_t g : groups[block - 2].dims) from_b = from_b || g == k;
          EXPECT_EQ(u[k], ab[from_b ? d + k : k]) << "r " << r << " block " << block;
        }
        EXPECT_EQ(gen.seed_of(i), sample_seed(plan.seed, r * n + j)) << i;
      }
    }
  }
  EXPECT_EQ(saltelli_replicate_seed(17, 0), 17u);
  EXPECT_NE(saltelli_replicate_seed(17, 1), saltelli_replicate_seed(17, 2));
  EXPECT_NE(saltelli_replicate_seed(17, 1), saltelli_replicate_seed(18, 1));
  // Replicate 0 is the design of a one-replicate study of the same seed.
  const StudyPlan one = make_plan(saltelli_config("40"));
  const SampleGenerator g1(one);
  std::vector<double> v(d);
  for (std::uint64_t i = 0; i < 40; ++i) {
    gen.unit_point(i, u.data());
    g1.unit_point(i, v.data());
    EXPECT_EQ(u, v) << i;
  }
  // The count must be R N (k + 2); replicates belong to saltelli only.
  try {
    make_plan(saltelli_config("40", "3"));
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("multiple of 15"), std::string::npos) << e.what();
  }
  Config c = saltelli_config("40", "3");
  c.study.sampler = "sobol";
  try {
    make_plan(c);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("study.replicates"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(saltelli_config("40", "0"), ConfigError);
  // The resolved config keeps R (so resume and merge rebuild the same design), and
  // says nothing of it for one replicate.
  EXPECT_NE(saltelli_config("120", "3").resolved_ini().find("replicates = 3"),
            std::string::npos);
  EXPECT_EQ(saltelli_config("40").resolved_ini().find("replicates"), std::string::npos);
}

TEST(Saltelli, SamplerRefusesTheKindItself) {
  EXPECT_THROW(Sampler(SamplerKind::kSaltelli, 1, 10, 2), std::invalid_argument);
  EXPECT_EQ(parse_sampler("saltelli"), SamplerKind::kSaltelli);
}

}  // namespace
}  // namespace quadmc
