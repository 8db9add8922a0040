#pragma once
// A minimal HTTP/1.0 GET over a TCP socket, for scraping /metrics from the CLI
// and tests without extra dependencies.

#include <string>

#include "absl/status/statusor.h"

namespace automoma {

/// GET http://host:port/path; returns the body of a 200 response.
/// Errors: UNAVAILABLE (cannot connect), INTERNAL (non-200 or malformed).
absl::StatusOr<std::string> HttpGet(const std::string& host_port, const std::string& path,
                                    double timeout_s = 5.0);

}  // namespace automoma
