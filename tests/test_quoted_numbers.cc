// Every result number README.md and docs/ quote comes from a generated file: a quoted number is a
// link to its key in a file under docs/generated/ (written by `cipg reproduce` or
// cipg_stats_coverage at a stated commit, copied by scripts/generate_docs.sh), and its text must be
// the generated value. A number that went stale when the code changed fails here once the
// generated files are regenerated.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace {
namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// key -> value of a generated numbers file ("| <a id="key"></a>`key` | value | what |" rows), read by
// hand (no std::regex: GCC 12 warns falsely inside <regex> under the sanitizers, and its recursive
// matcher overflows the stack on long text)
std::map<std::string, std::string> generated_values(const fs::path& file) {
  std::map<std::string, std::string> values;
  std::istringstream text(read(file));
  const std::string start = "| <a id=\"";
  for (std::string line; std::getline(text, line);) {
    if (line.rfind(start, 0) != 0) continue;
    const size_t key_end = line.find('"', start.size());
    if (key_end == std::string::npos) continue;
    const size_t tick = line.find('`', key_end);
    const size_t tick_end = tick == std::string::npos ? tick : line.find('`', tick + 1);
    if (tick_end == std::string::npos || line.compare(tick_end + 1, 3, " | ") != 0) continue;
    const size_t value_start = tick_end + 4, value_end = line.find(" |", value_start);
    if (value_end == std::string::npos) continue;
    std::string v = line.substr(value_start, value_end - value_start);
    while (!v.empty() && v.back() == ' ') v.pop_back();
    values.emplace(line.substr(start.size(), key_end - start.size()), v);
  }
  return values;
}

struct Quote {
  fs::path file;
  std::string text, target, key;
};

// Markdown links into generated/*.md#key; the link text may hold one level of brackets ("0.2 [0.1, 0.3]").
// Scanned by hand: std::regex's recursive matcher overflows the stack on long documents.
std::vector<Quote> quotes_in(const fs::path& file) {
  std::vector<Quote> quotes;
  const std::string text = read(file);
  for (size_t p = text.find("]("); p != std::string::npos; p = text.find("](", p + 2)) {
    const size_t close = text.find(')', p + 2);
    if (close == std::string::npos) break;
    const std::string target = text.substr(p + 2, close - p - 2);
    const size_t hash = target.find('#');
    if (hash == std::string::npos || target.find_first_of(" \t\n") != std::string::npos) continue;
    const std::string path = target.substr(0, hash), key = target.substr(hash + 1);
    const size_t g = path.find("generated/");
    if (g == std::string::npos || path.size() < 3 || path.compare(path.size() - 3, 3, ".md") != 0 || key.empty() ||
        path.size() == g + std::string("generated/").size() + 3)
      continue;
    // the link text: back from p to the '[' that opens it, one nested pair allowed
    int depth = 0;
    size_t open = std::string::npos;
    for (size_t i = p; i-- > 0;) {
      if (text[i] == ']') ++depth;
      if (text[i] == '[') {
        if (depth == 0) {
          open = i;
          break;
        }
        --depth;
      }
      if (text[i] == '\n' && i > 0 && text[i - 1] == '\n') break;  // a link does not span paragraphs
    }
    if (open == std::string::npos) continue;
    quotes.push_back({file, text.substr(open + 1, p - open - 1), path, key});
  }
  return quotes;
}

std::vector<fs::path> documentation() {
  const fs::path root(CIPG_SOURCE_DIR);
  std::vector<fs::path> files = {root / "README.md"};
  for (const auto& e : fs::directory_iterator(root / "docs"))
    if (e.path().extension() == ".md") files.push_back(e.path());
  return files;
}

TEST(QuotedNumbers, EveryQuotedNumberIsTheGeneratedOne) {
  std::map<fs::path, std::map<std::string, std::string>> generated;
  int checked = 0;
  for (const fs::path& doc : documentation()) {
    for (const Quote& q : quotes_in(doc)) {
      const fs::path target = fs::weakly_canonical(doc.parent_path() / q.target);
      ASSERT_TRUE(fs::exists(target)) << doc.filename() << " quotes " << q.target << ", which does not exist";
      if (!generated.count(target)) generated[target] = generated_values(target);
      const auto& values = generated[target];
      const auto it = values.find(q.key);
      ASSERT_NE(it, values.end()) << doc.filename() << " quotes key " << q.key << ", absent from " << q.target;
      EXPECT_EQ(q.text, it->second) << doc.filename() << " quotes '" << q.text << "' for " << q.key << "; "
                                    << q.target << " says '" << it->second << "'";
      ++checked;
    }
  }
  // the documentation does quote results this way (the test cannot pass on no quotes at all)
  EXPECT_GE(checked, 30);
}

// Each generated file says what wrote it and at which commit.
TEST(QuotedNumbers, GeneratedFilesNameTheirCommit) {
  const fs::path dir = fs::path(CIPG_SOURCE_DIR) / "docs" / "generated";
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".md" || e.path().filename() == "README.md") continue;
    const std::string text = read(e.path());
    EXPECT_NE(text.find(", commit "), std::string::npos) << e.path().filename();
    EXPECT_FALSE(generated_values(e.path()).empty()) << e.path().filename();
    ++files;
  }
  EXPECT_GE(files, 2);
}

// The checker itself: a wrong quote is found, brackets inside the link text are read whole.
TEST(QuotedNumbers, TheCheckerReadsLinksAndRows) {
  const fs::path dir = fs::temp_directory_path() / ("cipg_quotes_" + std::to_string(::getpid()));
  fs::create_directories(dir / "generated");
  std::ofstream(dir / "generated" / "n.md") << "# x, commit abc\n\n| key | value | what |\n|---|---|---|\n"
                                             << "| <a id=\"a.b\"></a>`a.b` | 0.2 [0.1, 0.3] | thing |\n";
  std::ofstream(dir / "doc.md") << "we get [0.2 [0.1, 0.3]](generated/n.md#a.b) and [0.25](generated/n.md#a.b).\n";
  const auto values = generated_values(dir / "generated" / "n.md");
  ASSERT_EQ(values.count("a.b"), 1u);
  EXPECT_EQ(values.at("a.b"), "0.2 [0.1, 0.3]");
  const auto quotes = quotes_in(dir / "doc.md");
  ASSERT_EQ(quotes.size(), 2u);
  EXPECT_EQ(quotes[0].text, values.at("a.b"));
  EXPECT_NE(quotes[1].text, values.at("a.b"));  // the stale quote
  fs::remove_all(dir);
}

}  // namespace
