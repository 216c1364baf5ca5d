#pragma once
// Named sensor profiles, and the rule that keeps tuning and reporting apart:
//   mt9v034  TUNING family: an MT9V034-class global-shutter sensor (the EuRoC
//            VI-sensor's); front-end parameters are chosen on it, with seeds
//            1-999 and the repository's textures (tools/synth/textures).
//   heldout  REPORT family: other sensor constants and auto-exposure, used with
//            seeds >= 1000 and the held-out photographs; never used for tuning.
// See docs/synth.md for the values and which are datasheet-class.
#include <string>
#include <vector>

#include "synth/sensor_model.h"

namespace lmsckf::synth {

/// mt9v034, heldout.
const std::vector<std::string>& sensorProfileNames();

/// Sets every sensor field (model emva1288, noise constants, auto-exposure) to
/// profile `name` and turns on motion blur. Throws ConfigError for an unknown name.
void applySensorProfile(const std::string& name, SensorConfig& sensor, bool& blur);

/// File names of the held-out photographs (in ../shared/data/textures/{opencv,skimage},
/// not in tools/synth/textures).
const std::vector<std::string>& heldoutTextureNames();

/// The family a profile belongs to: "tuning", "report" or "" (no profile).
std::string profileFamily(const std::string& profile);

}  // namespace lmsckf::synth
