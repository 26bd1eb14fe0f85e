#include "core/atomic_file.h"

#include "core/output_set.h"

namespace drillkit {

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  OutputSet output;
  output.Write(path, write);
  output.Commit();
}

}  // namespace drillkit
