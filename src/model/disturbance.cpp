#include "quadmc/model/disturbance.hpp"

#include <sstream>
#include <stdexcept>

namespace quadmc {

void SinusoidalDisturbance::validate(const char* prefix) const {
  const char axis[3] = {'x', 'y', 'z'};
  auto fail = [&](const char* field, int i, double v, const char* what) {
    std::ostringstream os;
    os << prefix << "." << field << "_" << axis[i] << " = " << v << " violates " << what;
    throw std::invalid_argument(os.str());
  };
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(amplitude[i]) || amplitude[i] < 0.0)
      fail("amplitude", i, amplitude[i], "amplitude >= 0");
    if (!std::isfinite(frequency_rad_s[i]) || frequency_rad_s[i] < 0.0)
      fail("frequency", i, frequency_rad_s[i], "frequency >= 0");
    if (!std::isfinite(phase_rad[i])) fail("phase", i, phase_rad[i], "finite");
    if (!std::isfinite(bias[i])) fail("bias", i, bias[i], "finite");
  }
}

}  // namespace quadmc
