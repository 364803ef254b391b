#pragma once
// What the coordinator accepts of a submitted case beyond what the model checks: the case a
// job or a hosted optimisation carries is self-contained. A file named by a client would be
// read on the coordinator's (and each worker's) machine: any file the process may read, given
// by a peer, and parts of it could come back in an error message.

#include <nlohmann/json.hpp>

namespace tcopt::coordinator {

/// Throws InputError naming the field when a submitted case names a file instead of carrying
/// its content: "vehicle", "track", "conditions[i].vehicle" given as file names; a measured
/// irregularity file ("track.irregularities.measured.file",
/// "conditions[i].irregularities.measured.file"); a wheel or rail profile other than the
/// built-in S1002 and 60E1 ("vehicle.wheel.profile", "track.rail.profile",
/// "conditions[i].vehicle.wheel.profile"), which names a profile file; a design-limits file
/// ("optimisation.design_limits.file", which cases::read_self_contained_case puts in place). `tcopt
/// submit`, `sweep` and `optimise --detach` send the parameter and measured files' content in
/// place.
void require_self_contained(const nlohmann::json& case_content);

}  // namespace tcopt::coordinator
