#pragma once

#include <string>

namespace tcopt {

/// The current time as "YYYY-MM-DD HH:MM:SS UTC", for what a person reads (reports, lock
/// holders), never for ordering.
std::string utc_now_text();

}  // namespace tcopt
