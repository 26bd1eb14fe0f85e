#pragma once

#include <string>

namespace drillkit {

// `value` with `significant` significant digits, without trailing zeros ("0.001178"), as
// messages and tables print numbers.
std::string Significant(double value, int significant = 6);

}  // namespace drillkit
