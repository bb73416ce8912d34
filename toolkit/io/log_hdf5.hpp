#pragma once
// The toolkit's own log format: HDF5, schema v1 (documented in
// toolkit/io/LOG_SCHEMA.md).
#include <memory>
#include <string>

#include "core/log.hpp"

namespace tagalong::io {

constexpr int kLogSchemaVersion = 1;

void write_log_hdf5(const Log& log, const std::string& path);
// Whole log in memory.
Log read_log_hdf5(const std::string& path);
// Frame-by-frame, without loading the whole file.
std::unique_ptr<LogSource> open_log_hdf5(const std::string& path);

}  // namespace tagalong::io
