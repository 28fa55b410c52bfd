#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace haystack {

/// Levenshtein edit distance, case-insensitive.
int editDistance(std::string_view a, std::string_view b);

/// The candidate closest to `word` if it is close enough to be a plausible typo, else "".
std::string closestName(std::string_view word, const std::vector<std::string>& candidates);

/// ` (did you mean "X"?)` or "" when nothing is close.
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace haystack
