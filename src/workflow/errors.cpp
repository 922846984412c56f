#include "quadmc/workflow/errors.hpp"

namespace quadmc {

std::string shorten_quoted(const std::string& m, std::size_t max_chars) {
  std::string out;
  std::size_t i = 0;
  while (i < m.size()) {
    const std::size_t open = m.find('\'', i);
    const std::size_t close = open == std::string::npos ? open : m.find('\'', open + 1);
    if (close == std::string::npos) {
      out += m.substr(i);
      break;
    }
    const std::size_t len = close - open - 1;
    out += m.substr(i, open + 1 - i);
    if (len > max_chars) {
      const std::size_t head = max_chars * 2 / 3, tail = max_chars / 6;
      out += m.substr(open + 1, head) + "...(" + std::to_string(len) + " characters)..." +
             m.substr(close - tail, tail);
    } else {
      out += m.substr(open + 1, len);
    }
    out += '\'';
    i = close + 1;
  }
  return out;
}

}  // namespace quadmc
