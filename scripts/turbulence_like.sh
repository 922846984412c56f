#!/usr/bin/env bash
# Writes the turbulence.ini-like study of the speed targets (issue 34) to FILE:
# experiments/turbulence.ini at one sweep point (W20 = 8 m/s) with the rest of the
# realistic features on: rotor mixer, motor lag 20 ms, transport delay 2.4 ms, sensor
# noise and gyro bias, Dryden turbulence, rotor drag (30 cases of 30 s; the callers pick
# the variants). Used by scripts/bench.sh and scripts/engine_compare.sh.
#
# usage: scripts/turbulence_like.sh FILE
set -euo pipefail
if [ $# -ne 1 ]; then
  sed -n 2,8p "$0"
  exit 2
fi
cd "$(dirname "$0")/.."
sed -e '/^\[sweep\]/,/^$/d' -e 's/^\[wind\]/[wind]\nw20_m_s = 8/' \
    -e 's/^\[actuator\]/[vehicle]\nmixer = true\n[actuator]\ndelay_s = 0.0024/' \
    experiments/turbulence.ini > "$1"
cat >> "$1" <<'INI'
[sensor]
position_std_m = 0.01, 0.01, 0.01
velocity_std_m_s = 0.02, 0.02, 0.02
attitude_std_rad = 0.002, 0.002, 0.002
rate_std_rad_s = 0.005, 0.005, 0.005
gyro_bias_rad_s = 0.001, -0.001, 0.0005
INI
