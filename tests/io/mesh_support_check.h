#pragma once
// Line-by-line comparison of a written text file with its source.

#include <gtest/gtest.h>

#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

namespace warpkit::testing {

inline std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t nl = s.find('\n', start);
    if (nl == std::string::npos) {
      lines.push_back(s.substr(start));
      break;
    }
    lines.push_back(s.substr(start, nl + 1 - start));
    start = nl + 1;
  }
  return lines;
}

/// Same number of lines, and every line not starting with one of `changed` identical.
inline void expect_same_lines_except(const std::string& before, const std::string& after,
                                     std::initializer_list<const char*> changed) {
  const std::vector<std::string> a = split_lines(before), b = split_lines(after);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    bool may_change = false;
    for (const char* prefix : changed) may_change |= a[i].rfind(prefix, 0) == 0;
    if (!may_change) EXPECT_EQ(a[i], b[i]) << "line " << i + 1;
  }
}

}  // namespace warpkit::testing
