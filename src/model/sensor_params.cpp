#include "quadmc/model/sensor_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadmc {

namespace {

void require(bool ok, const char* field, double value, const char* constraint) {
  if (ok) return;
  std::ostringstream os;
  os << "sensor." << field << " = " << value << " violates " << constraint;
  throw std::invalid_argument(os.str());
}

}  // namespace

void SensorParams::validate() const {
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(position_std_m[i]) && position_std_m[i] >= 0.0,
            "position_std_m", position_std_m[i], "std >= 0");
    require(std::isfinite(velocity_std_m_s[i]) && velocity_std_m_s[i] >= 0.0,
            "velocity_std_m_s", velocity_std_m_s[i], "std >= 0");
    require(std::isfinite(attitude_std_rad[i]) && attitude_std_rad[i] >= 0.0 &&
                attitude_std_rad[i] <= 0.5,
            "attitude_std_rad", attitude_std_rad[i],
            "0 <= std <= 0.5 (a small rotation)");
    require(std::isfinite(rate_std_rad_s[i]) && rate_std_rad_s[i] >= 0.0,
            "rate_std_rad_s", rate_std_rad_s[i], "std >= 0");
    require(std::isfinite(gyro_bias_rad_s[i]), "gyro_bias_rad_s", gyro_bias_rad_s[i],
            "finite");
  }
}

}  // namespace quadmc
