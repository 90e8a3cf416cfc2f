#pragma once
// The little English the answers need: "a green bottle", "an orange cup",
// "27.6 cm".
#include <iomanip>
#include <sstream>
#include <string>

namespace fv {

/// `words` with its indefinite article.
inline std::string withArticle(const std::string& words) {
  const bool vowel = !words.empty() && std::string("aeiouAEIOU").find(words.front()) != std::string::npos;
  return (vowel ? "an " : "a ") + words;
}

/// `value` with `digits` after the point: fixed(0.2764, 3) is "0.276".
inline std::string fixed(double value, int digits) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

}  // namespace fv
