#include "apps/input/engine_names.h"

#include <map>

namespace fdem::input {

std::string entry_of_engine_key(const std::string& key) {
  // dem::LapJointGeometry (joint.*), dem::TensionTestSettings (test.*),
  // coupling::BridgingDomainSpec (domain.*) and the hybrid specimens (coupling.*).
  static const std::map<std::string, std::string> entries = {
      {"joint.bolt_rows", "Joint/bolt rows"},
      {"joint.bolt_columns", "Joint/bolt columns"},
      {"joint.pitch", "Joint/pitch"},
      {"joint.gauge", "Joint/gauge"},
      {"joint.hole_diameter", "Geometry/hole diameter"},
      {"joint.washer_diameter", "Joint/washer diameter"},
      {"joint.lap_length", "Joint/lap length"},
      {"joint.width", "Geometry/width"},
      {"test.gauge_length", "Loading/gauge length"},
      {"test.grip_length", "Loading/grip length"},
      {"domain.overlap_width", "Coupling/overlap width"},
      {"domain.floor", "Coupling/weight floor"},
      {"domain.band", "Coupling/size (the band's half length)"},
      {"domain.radius", "Coupling/size"},
      {"domain.region", "Coupling/region"},
      {"coupling.element_size", "Coupling/element size"},
      {"coupling.size", "Coupling/size"},
      {"coupling.region", "Coupling"},
  };
  const auto it = entries.find(key);
  return it == entries.end() ? std::string() : it->second;
}

} // namespace fdem::input
