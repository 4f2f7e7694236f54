#include "paper/numbers.h"

#include <cctype>
#include <sstream>

namespace cipg::report {

void GeneratedNumbers::add(const std::string& key, const std::string& value, const std::string& what) {
  for (const Entry& e : entries_)
    if (e.key == key) return;
  entries_.push_back({key, value, what});
}

std::string GeneratedNumbers::value(const std::string& key) const {
  for (const Entry& e : entries_)
    if (e.key == key) return e.value;
  return "";
}

std::string GeneratedNumbers::markdown(const std::string& header) const {
  std::ostringstream md;
  md << header << "\n\n| key | value | what |\n|---|---|---|\n";
  // a table cell may not hold "|"
  auto cell = [](const std::string& s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("/") : std::string(1, c);
    return out;
  };
  for (const Entry& e : entries_)
    md << "| <a id=\"" << e.key << "\"></a>`" << e.key << "` | " << cell(e.value) << " | " << cell(e.what) << " |\n";
  return md.str();
}

std::string key_of(const std::string& text) {
  std::string out;
  bool dash = false;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '.') {
      if (dash && !out.empty()) out += '-';
      out += static_cast<char>(std::tolower(u));
      dash = false;
    } else {
      dash = true;
    }
  }
  return out;
}

}  // namespace cipg::report
