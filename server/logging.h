#pragma once
// Structured one-line logs on stderr, logfmt style:
//   ts=2026-12-13T08:30:00.123Z level=info msg="listening" address=127.0.0.1:50051

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include "server/config.h"

namespace automoma::server {

void SetLogLevel(LogLevel level);

using LogField = std::pair<std::string_view, std::string>;

/// Writes one line atomically (one write(2) call) if `level` is enabled.
void Log(LogLevel level, std::string_view message, std::initializer_list<LogField> fields = {});

}  // namespace automoma::server
