#include "quadmc/study/distribution.hpp"

#include <gtest/gtest.h>

#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "quadmc/study/parameters.hpp"

namespace quadmc {
namespace {

constexpr const char* kKey = "sample.vehicle.mass";

struct Moments {
  double mean;
  double var;
};

// Mean and variance of d.sample(u, 1) over the midpoint grid u_k = (k + 1/2) / K
// (two passes, so that a small variance around a large mean keeps its precision).
Moments grid_moments(const Distribution& d, int K = 100000) {
  std::vector<double> x(K);
  double sum = 0.0;
  for (int k = 0; k < K; ++k) {
    x[k] = d.sample((k + 0.5) / K, 1.0);
    sum += x[k];
  }
  const double mean = sum / K;
  double sum2 = 0.0;
  for (const double v : x) sum2 += (v - mean) * (v - mean);
  return {mean, sum2 / K};
}

// Closed-form moments of N(mu, sigma^2) restricted to [a, b], with tail-safe masses.
Moments truncnormal_moments(double mu, double sigma, double a, double b) {
  const boost::math::normal_distribution<double> n01;
  const double al = (a - mu) / sigma, be = (b - mu) / sigma;
  const double pa = boost::math::pdf(n01, al), pb = boost::math::pdf(n01, be);
  const double z = al >= 0 ? boost::math::cdf(boost::math::complement(n01, al)) -
                                 boost::math::cdf(boost::math::complement(n01, be))
                           : boost::math::cdf(n01, be) - boost::math::cdf(n01, al);
  const double r = (pa - pb) / z;
  const double var = 1.0 + (al * pa - be * pb) / z - r * r;
  return {mu + sigma * r, sigma * sigma * var};
}

TEST(Distribution, ParsesEveryForm) {
  struct Case {
    const char* text;
    DistKind kind;
    bool scale;
    std::vector<double> params;
  };
  const std::vector<Case> cases = {
      {"fixed(2.5)", DistKind::kFixed, false, {2.5}},
      {"uniform(0.8,1.2)", DistKind::kUniform, false, {0.8, 1.2}},
      {"normal(1, 0.1)", DistKind::kNormal, false, {1, 0.1}},
      {"truncnormal(0,1,-2,3)", DistKind::kTruncNormal, false, {0, 1, -2, 3}},
      {"lognormal(-1,0.5)", DistKind::kLogNormal, false, {-1, 0.5}},
      {"loguniform(0.1,10)", DistKind::kLogUniform, false, {0.1, 10}},
      {"scale_fixed(1.1)", DistKind::kFixed, true, {1.1}},
      {"scale_uniform(0.8, 1.2)", DistKind::kUniform, true, {0.8, 1.2}},
      {"scale_normal(1,0.1)", DistKind::kNormal, true, {1, 0.1}},
      {"scale_truncnormal(1,0.2,0.5,1.5)",
       DistKind::kTruncNormal,
       true,
       {1, 0.2, 0.5, 1.5}},
      {"scale_lognormal(0,0.1)", DistKind::kLogNormal, true, {0, 0.1}},
      {"scale_loguniform(0.5,2)", DistKind::kLogUniform, true, {0.5, 2}},
      {"  \tuniform ( -1e-3 ,\t2E2 )  ", DistKind::kUniform, false, {-1e-3, 200}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const Distribution d = parse_distribution(kKey, c.text);
    EXPECT_EQ(d.kind, c.kind);
    EXPECT_EQ(d.scale, c.scale);
    EXPECT_EQ(d.is_scale(), c.scale);
    EXPECT_EQ(d.source, trim(c.text));
    for (std::size_t i = 0; i < d.params.size(); ++i) {
      EXPECT_EQ(d.params[i], i < c.params.size() ? c.params[i] : 0.0) << i;
    }
    EXPECT_TRUE(d.values.empty());
  }
  const Distribution c = parse_distribution(kKey, "choice( 1, 2.5 ,-3 )");
  EXPECT_EQ(c.kind, DistKind::kChoice);
  EXPECT_FALSE(c.scale);
  EXPECT_EQ(c.values, (std::vector<double>{1, 2.5, -3}));
  const Distribution sc = parse_distribution(kKey, "scale_choice(0.5,2)");
  EXPECT_EQ(sc.kind, DistKind::kChoice);
  EXPECT_TRUE(sc.scale);
  EXPECT_EQ(sc.values, (std::vector<double>{0.5, 2}));
}

TEST(Distribution, BadInputsThrowConfigErrorNamingKeyTextAndProblem) {
  struct Bad {
    const char* text;
    const char* problem;  // fragment of the message
  };
  const std::vector<Bad> corpus = {
      {"uniform(2,1)", "lower bound must be below upper bound"},
      {"uniform(1,1)", "lower bound must be below upper bound"},
      {"normal(0,-1)", "sigma must be > 0"},
      {"loguniform(0,1)", "lower bound must be > 0"},
      {"loguniform(-1,1)", "lower bound must be > 0"},
      {"loguniform(2,1)", "lower bound must be below upper bound"},
      {"uniform(1)", "takes 2 parameters"},
      {"uniform(0,1,2)", "takes 2 parameters"},
      {"uniform(a,b)", "'a' is not a finite number"},
      {"normal(0,inf)", "'inf' is not a finite number"},
      {"uniform(nan,1)", "'nan' is not a finite number"},
      {"gaussian(0,1)", "unknown distribution 'gaussian'"},
      {"scale_gaussian(1,0.1)", "unknown distribution 'scale_gaussian'"},
      {"uniform(0,1)x", "unexpected text 'x' after ')'"},
      {"uniform(0,1))", "unexpected text ')' after ')'"},
      {"uniform(0,1", "missing ')'"},
      {"uniform 0,1", "expected '('"},
      {"uniform(0,)", "second parameter is empty"},
      {"choice()", "at least one value"},
      {"choice(1,,2)", "second parameter is empty"},
      {"truncnormal(0,1,2,1)", "lower bound must be below upper bound"},
      {"truncnormal(0,0,1,2)", "sigma must be > 0"},
      {"truncnormal(0,1,2)", "takes 4 parameters"},
      {"", "empty distribution"},
      {"   ", "empty distribution"},
      {"scale_fixed()", "takes 1 parameter"},
      {"fixed(1,2)", "takes 1 parameter"},
      {"lognormal(0,0)", "sigma must be > 0"},
      {"0.5", "fixed(0.5)"},
      {"(0,1)", "expected a distribution name"},
  };
  for (const auto& b : corpus) {
    SCOPED_TRACE(b.text);
    try {
      parse_distribution(kKey, b.text);
      ADD_FAILURE() << "no exception";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(kKey), std::string::npos) << msg;
      std::string quoted = "'";  // (built stepwise: GCC 12 -Wrestrict false positive)
      quoted += trim(b.text);
      quoted += '\'';
      EXPECT_NE(msg.find(quoted), std::string::npos) << msg;
      EXPECT_NE(msg.find(b.problem), std::string::npos) << msg;
    }
  }
}

TEST(Distribution, UnknownNameSuggestsNearest) {
  try {
    parse_distribution(kKey, "lognormall(0,1)");
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'lognormal'"), std::string::npos)
        << e.what();
  }
}

TEST(Distribution, UniformMoments) {
  const Moments m = grid_moments(parse_distribution(kKey, "uniform(2,5)"));
  EXPECT_NEAR(m.mean, 3.5, 1e-10);
  EXPECT_NEAR(m.var, 0.75, 1e-8);
}

TEST(Distribution, NormalMoments) {
  const Moments m = grid_moments(parse_distribution(kKey, "normal(1.5,0.7)"));
  EXPECT_NEAR(m.mean, 1.5, 1e-9);
  // The grid leaves out the mass beyond ~4.4 sigma: variance low by ~1.3e-5 relative.
  EXPECT_NEAR(m.var / (0.7 * 0.7), 1.0, 1e-4);
}

TEST(Distribution, LogNormalMoments) {
  const double mu = 0.1, sigma = 0.25;
  const boost::math::lognormal_distribution<double> ref(mu, sigma);
  const Moments m = grid_moments(parse_distribution(kKey, "lognormal(0.1,0.25)"));
  EXPECT_NEAR(boost::math::mean(ref), std::exp(mu + sigma * sigma / 2), 1e-14);
  EXPECT_NEAR(m.mean / boost::math::mean(ref), 1.0, 3e-6);
  EXPECT_NEAR(m.var / boost::math::variance(ref), 1.0, 2e-4);
}

TEST(Distribution, LogUniformMoments) {
  const double a = 0.1, b = 10;
  const double l = std::log(b / a);
  const Moments m = grid_moments(parse_distribution(kKey, "loguniform(0.1,10)"));
  const double mean = (b - a) / l;
  const double var = (b * b - a * a) / (2 * l) - mean * mean;
  EXPECT_NEAR(m.mean / mean, 1.0, 1e-8);
  EXPECT_NEAR(m.var / var, 1.0, 1e-8);
}

TEST(Distribution, TruncNormalMoments) {
  struct Case {
    double mu, sigma, a, b;
  };
  // Straddling the mean, one-sided, non-standard, and tails in both directions.
  const std::vector<Case> cases = {{0, 1, -0.5, 2},   {10, 2, 9, 14}, {0, 1, 0.3, 5},
                                   {1, 0.5, -3, 0.2}, {0, 1, 5, 6},   {0, 1, 8, 9},
                                   {0, 1, -9, -8},    {-2, 3, -50, 4}};
  for (const auto& c : cases) {
    SCOPED_TRACE(testing::Message() << "truncnormal(" << c.mu << "," << c.sigma << ","
                                    << c.a << "," << c.b << ")");
    const Distribution d = parse_distribution(
        kKey, "truncnormal(" + format_real(c.mu) + "," + format_real(c.sigma) + "," +
                  format_real(c.a) + "," + format_real(c.b) + ")");
    const Moments m = grid_moments(d);
    const Moments ref = truncnormal_moments(c.mu, c.sigma, c.a, c.b);
    EXPECT_NEAR(m.mean, ref.mean, 5e-6 * c.sigma);
    EXPECT_NEAR(m.var / ref.var, 1.0, 2e-4);
  }
}

TEST(Distribution, TruncNormalFarTailStaysAccurateAndInRange) {
  // Beyond ~38 sigma Phi rounds to 1 and Q = 1 - Phi underflows. Given X > lo, N(0,1)
  // has mean 1/R(lo) and variance 1 - m (m - lo), R = Q/phi being the Mills ratio. With
  // its continued fraction R(x) = 1/t1, t_k = x + k/t_(k+1): m = t1 = lo + 1/t2 and the
  // variance is (2 t2/t3 - 1)/t2^2, both free of cancellation. The upper bound lo + 1
  // cuts off a fraction ~exp(-lo) of the mass, which is negligible.
  auto tail_moments = [](double x) {
    double t[4] = {};
    double tk = x;
    for (int k = 200; k >= 1; --k) {
      tk = x + k / tk;
      if (k <= 3) t[k] = tk;
    }
    return Moments{t[1], (2 * t[2] / t[3] - 1) / (t[2] * t[2])};
  };
  for (const double lo : {29.9, 30.1, 40.0, 100.0, 1000.0}) {
    SCOPED_TRACE(lo);
    const Distribution up = parse_distribution(
        kKey, "truncnormal(0,1," + format_real(lo) + "," + format_real(lo + 1) + ")");
    const Distribution down = parse_distribution(
        kKey, "truncnormal(0,1," + format_real(-lo - 1) + "," + format_real(-lo) + ")");
    const Moments ref = tail_moments(lo);
    const Moments m = grid_moments(up);
    // The grid's own error is ~3.4e-6 of the spread 1/lo; the (x/lo) phi(x) starting
    // approximation alone would be off by 1/lo^3.
    EXPECT_NEAR(m.mean, ref.mean, 1e-5 / lo);
    EXPECT_NEAR(m.var / ref.var, 1.0, 1e-3);
    EXPECT_NEAR(grid_moments(down).mean, -m.mean, 1e-9 * lo);
    for (const double u : {0.0, 1e-16, 0.5, 1 - 1e-16, 1.0}) {
      EXPECT_GE(up.sample(u, 1), lo);
      EXPECT_LE(up.sample(u, 1), lo + 1);
      EXPECT_GE(down.sample(u, 1), -lo - 1);
      EXPECT_LE(down.sample(u, 1), -lo);
    }
  }
}

TEST(Distribution, RangesRespectedAndMonotoneForAnyU) {
  const std::vector<std::string> texts = {
      "uniform(-1,3)",        "loguniform(1e-3,1e3)",        "truncnormal(0,1,-0.5,2)",
      "truncnormal(5,1,0,1)", "truncnormal(0,1,-1e-9,1e-9)", "truncnormal(0,1,37,38)"};
  std::vector<double> us = {0.0,       -1.0,
                            1e-300,    1e-16,
                            1e-10,     1e-3,
                            0.25,      0.5,
                            0.75,      1 - 1e-10,
                            1 - 1e-16, 1.0,
                            2.0,       std::numeric_limits<double>::quiet_NaN()};
  for (int k = 0; k < 1000; ++k) us.push_back((k + 0.5) / 1000);
  for (const auto& t : texts) {
    SCOPED_TRACE(t);
    const Distribution d = parse_distribution(t, t);
    const double a = d.kind == DistKind::kTruncNormal ? d.params[2] : d.params[0];
    const double b = d.kind == DistKind::kTruncNormal ? d.params[3] : d.params[1];
    for (const double u : us) {
      const double x = d.sample(u, 1.0);
      EXPECT_GE(x, a) << u;
      EXPECT_LE(x, b) << u;
    }
    double prev = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < 1000; ++k) {
      const double x = d.sample((k + 0.5) / 1000, 1.0);
      EXPECT_GE(x, prev) << k;
      prev = x;
    }
  }
  // Unbounded forms stay finite at the clamped extremes.
  for (const char* t : {"normal(0,1)", "lognormal(0,1)"}) {
    const Distribution d = parse_distribution(kKey, t);
    for (const double u : {0.0, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
      EXPECT_TRUE(std::isfinite(d.sample(u, 1.0))) << t << " " << u;
    }
    EXPECT_LT(d.sample(0.0, 1.0), d.sample(0.5, 1.0));
    EXPECT_GT(d.sample(1.0, 1.0), d.sample(0.5, 1.0));
  }
}

TEST(Distribution, ScaleFormsMultiplyTheNominalOthersIgnoreIt) {
  const std::vector<std::string> bodies = {
      "fixed(1.1)",       "uniform(0.8,1.2)",           "normal(1,0.1)",
      "lognormal(0,0.2)", "truncnormal(1,0.2,0.5,1.5)", "loguniform(0.5,2)",
      "choice(0.9,1,1.1)"};
  for (const auto& body : bodies) {
    SCOPED_TRACE(body);
    const Distribution plain = parse_distribution(kKey, body);
    const Distribution scaled = parse_distribution(kKey, "scale_" + body);
    for (const double u : {0.01, 0.3, 0.5, 0.77, 0.99}) {
      const double draw = plain.sample(u, 123.0);
      EXPECT_EQ(plain.sample(u, -7.0), draw);  // nominal ignored
      EXPECT_DOUBLE_EQ(scaled.sample(u, 2.5), 2.5 * draw);
      EXPECT_DOUBLE_EQ(scaled.sample(u, -0.4), -0.4 * draw);
      EXPECT_EQ(scaled.sample(u, 0.0), 0.0);
    }
  }
}

TEST(Distribution, ChoicePicksEachValueWithEqualFrequency) {
  const Distribution d = parse_distribution(kKey, "choice(1, 2, 5)");
  const int K = 100000;
  int count[3] = {0, 0, 0};
  for (int k = 0; k < K; ++k) {
    const double x = d.sample((k + 0.5) / K, 1.0);
    if (x == 1) {
      ++count[0];
    } else if (x == 2) {
      ++count[1];
    } else if (x == 5) {
      ++count[2];
    } else {
      ADD_FAILURE() << "unexpected value " << x;
    }
  }
  for (const int c : count) EXPECT_NEAR(static_cast<double>(c) / K, 1.0 / 3, 2e-5);
  EXPECT_EQ(d.sample(1e-16, 1.0), 1);
  EXPECT_EQ(d.sample(0.34, 1.0), 2);
  EXPECT_EQ(d.sample(1.0, 1.0), 5);  // floor(u k) clamped to k - 1
  const Distribution one = parse_distribution(kKey, "choice(7)");
  EXPECT_EQ(one.sample(1e-16, 1.0), 7);
  EXPECT_EQ(one.sample(1 - 1e-16, 1.0), 7);
}

TEST(Distribution, TextIsCanonicalAndRoundTrips) {
  EXPECT_EQ(parse_distribution(kKey, " scale_uniform( 0.8 ,1.2 ) ").text(),
            "scale_uniform(0.8, 1.2)");
  EXPECT_EQ(parse_distribution(kKey, "choice(1,2.50,-3)").text(), "choice(1, 2.5, -3)");
  EXPECT_EQ(parse_distribution(kKey, "truncnormal(0,1e0,-2,3)").text(),
            "truncnormal(0, 1, -2, 3)");
  const std::vector<std::string> texts = {
      "fixed(0.1)",
      "uniform(-3, 1.2345678901234568e-05)",
      "normal(6.283185307179586, 0.30000000000000004)",
      "truncnormal(1e-300, 1e+300, -1e+308, 1e+308)",
      "lognormal(-0.5, 0.25)",
      "loguniform(0.1, 10)",
      "choice(1, 0.3333333333333333, 1e-05)",
      "scale_fixed(1)",
      "scale_uniform(0.8, 1.2)",
      "scale_normal(1, 0.1)",
      "scale_truncnormal(1, 0.2, 0.5, 1.5)",
      "scale_lognormal(0, 0.1)",
      "scale_loguniform(0.5, 2)",
      "scale_choice(0.9, 1.1)"};
  for (const auto& t : texts) {
    SCOPED_TRACE(t);
    const Distribution d = parse_distribution(kKey, t);
    EXPECT_EQ(d.text(), t);
    const Distribution back = parse_distribution(kKey, d.text());
    EXPECT_EQ(back.kind, d.kind);
    EXPECT_EQ(back.scale, d.scale);
    EXPECT_EQ(back.params, d.params);
    EXPECT_EQ(back.values, d.values);
    EXPECT_EQ(back.text(), d.text());
  }
}

}  // namespace
}  // namespace quadmc
