#pragma once
// The little English the answers need: "a green bottle", "an orange cup".
#include <string>

namespace fv {

/// `words` with its indefinite article.
inline std::string withArticle(const std::string& words) {
  const bool vowel = !words.empty() && std::string("aeiouAEIOU").find(words.front()) != std::string::npos;
  return (vowel ? "an " : "a ") + words;
}

}  // namespace fv
