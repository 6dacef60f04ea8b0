#pragma once
// Timestamps written into parameter files, fit results and reports.

#include <string>

namespace hydroid {

/// The current UTC time as ISO 8601 "YYYY-MM-DDTHH:MM:SSZ".
std::string iso8601_utc_now();

}  // namespace hydroid
