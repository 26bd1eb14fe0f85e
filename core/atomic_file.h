#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace drillkit {

// Writes a file so that nothing half-written is ever left at `path`: `write` fills a
// temporary file in the same folder, which is flushed and renamed over `path` only when
// `write` returned normally. If `write` throws, the temporary file is removed and the
// exception propagates; an existing file at `path` is left as it was.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace drillkit
