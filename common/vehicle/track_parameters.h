#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/track/irregularities.h"

namespace tcopt::vehicle {

/// One direction of the discrete track under a wheelset: a mass on a spring and a viscous
/// damper to the ground, moving along with the wheelset (seed Fig. 1a, 1b).
struct TrackDirection {
  double mass_kg = 0.0;        ///< > 0
  double stiffness_npm = 0.0;  ///< N/m, > 0
  double damping_nspm = 0.0;   ///< N·s/m, >= 0
};

/// Rails and their set-up, as the contact geometry takes them.
struct RailParameters {
  std::string profile = "60E1";  ///< "60E1" or a profile file path
  double inclination = 0.025;    ///< rail cant as tan of the angle (1:40 = 0.025), in [0, 0.1]
  double gauge_m = 0.0;          ///< measured 14 mm below the top of rail, > 0
};

/// The flexible track: per-wheelset discrete lateral and vertical models and the rails, and
/// the rails' irregularities ("irregularities"; absent: the rails at their design position).
struct TrackParameters {
  std::string name;
  TrackDirection lateral;
  TrackDirection vertical;
  RailParameters rail;
  std::optional<track::IrregularitySpec> irregularities;

  void validate(const std::string& path = "track") const;
};

/// `base_directory` resolves a measured irregularity file named in it ("" = as given).
TrackParameters parse_track_parameters(const nlohmann::json& json,
                                       const std::string& path = "track",
                                       const std::string& base_directory = "");
TrackParameters load_track_parameters(const std::string& file);

}  // namespace tcopt::vehicle
