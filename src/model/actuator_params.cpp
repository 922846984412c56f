#include "quadmc/model/actuator_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadmc {

namespace {

void require(bool ok, const char* field, double value, const char* constraint) {
  if (ok) return;
  std::ostringstream os;
  os << "actuator." << field << " = " << value << " violates " << constraint;
  throw std::invalid_argument(os.str());
}

}  // namespace

void ActuatorParams::validate() const {
  require(std::isfinite(motor_tau_s) && motor_tau_s >= 0.0, "motor_tau_s", motor_tau_s,
          "motor_tau_s >= 0 (0: no lag)");
  require(std::isfinite(delay_s) && delay_s >= 0.0 && delay_s <= 10.0, "delay_s", delay_s,
          "0 <= delay_s <= 10 (0: no delay)");
}

}  // namespace quadmc
