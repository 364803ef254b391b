#pragma once
// `tcopt critical-speed CASE.json --out DIR`: the nonlinear critical speed of the case's
// vehicle on straight track of the case's track (common/sim/critical_speed.h): the bracket
// and every stability run, written as data.
#include <iosfwd>
#include <string>

#include "common/sim/critical_speed.h"

namespace tcopt::cli {

struct CriticalSpeedStudyOptions {
  std::string case_file;
  std::string out;  // output directory
  sim::CriticalSpeedOptions search;
};

/// Runs the search for the case's vehicle and track (its simulation settings; the route and
/// speed are not used), writes OUT/critical-speed.json (the estimate, the bracket, whether it
/// was bracketed, the options) and OUT/runs.csv (one row per stability run, in the order run)
/// and prints the bracket on `out`. Returns 0 when bracketed, 3 when the low speed was
/// already unstable or the high one still stable (no estimate; the runs are written).
/// Throws InputError naming the option or field for bad input.
int critical_speed_study(const CriticalSpeedStudyOptions& o, std::ostream& out);

}  // namespace tcopt::cli
