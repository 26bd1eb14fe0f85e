#pragma once

#include <string>
#include <vector>

namespace drillkit {

// The candidates nearest to `name`, for "did you mean" in a message: those within an edit
// distance (Levenshtein, letters compared without case) of a third of the name's length,
// nearest first, at most `most`. Empty when none is that close.
std::vector<std::string> NearestNames(const std::string& name,
                                      const std::vector<std::string>& candidates,
                                      std::size_t most = 3);

// "; did you mean \"a\" or \"b\"?" for the nearest candidates, or "" when there is none.
std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace drillkit
