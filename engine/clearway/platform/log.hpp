// Minimal levelled logging to stderr. printf-style so that call sites stay cheap to compile.
#pragma once

namespace cw {

enum class LogLevel { debug, info, warn, error };

// Messages below `level` are dropped. Default: info.
void set_log_level(LogLevel level);

[[gnu::format(printf, 2, 3)]] void log(LogLevel level, const char* fmt, ...);

}  // namespace cw
