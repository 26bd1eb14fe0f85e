#pragma once

#include <string>
#include <vector>

namespace drillkit {

// `value` with `significant` significant digits, without trailing zeros ("0.001178"), as
// messages and tables print numbers.
std::string Significant(double value, int significant = 6);

// `value` with exactly `decimals` decimals ("0.950").
std::string Fixed(double value, int decimals);

// `items` with `separator` between them ("a, b, c"), as messages list things.
std::string Joined(const std::vector<std::string>& items, const std::string& separator);

}  // namespace drillkit
