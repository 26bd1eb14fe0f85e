#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/number_format.h"

namespace drillkit::cli {

// A plain-text table with a header row, columns padded to their widest cell.
class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header);
  void AddRow(std::vector<std::string> cells);
  void Print(std::ostream& out) const;

 private:
  std::vector<std::vector<std::string>> rows_;
};

using drillkit::Fixed;
using drillkit::Significant;

}  // namespace drillkit::cli
