// The gallery of `cipg reproduce` (index.html): every figure, video and claim is on the page, every
// link is relative and inside the folder, and headless Chromium loads every image and decodes
// every video from the file system.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::read_text;

// One tiny reproduction (with its videos) shared by the tests of this file.
class Gallery : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new fs::path(fs::path(testing::make_temp_dir("gallery")) / "out");
    const auto r = testing::run_cipg({"reproduce", "--profile", "tiny", "--no-progress", "-o", out_->string()});
    status_ = r.exit_code;
    err_ = new std::string(r.err);
  }
  static void TearDownTestSuite() {
    delete out_;
    delete err_;
  }
  void SetUp() override { ASSERT_EQ(status_, 0) << *err_; }
  static fs::path* out_;
  static std::string* err_;
  static int status_;
};
fs::path* Gallery::out_ = nullptr;
std::string* Gallery::err_ = nullptr;
int Gallery::status_ = -1;

// Values of attribute `name` of every `tag` element of `page`.
std::vector<std::string> attributes(const std::string& page, const std::string& tag, const std::string& name) {
  std::vector<std::string> found;
  const std::regex element("<" + tag + "\\b[^>]*\\b" + name + "=\"([^\"]*)\"");
  for (std::sregex_iterator it(page.begin(), page.end(), element), end; it != end; ++it) found.push_back((*it)[1]);
  return found;
}

std::set<std::string> files_with(const fs::path& out, const std::string& folder, const std::string& extension) {
  std::set<std::string> found;
  for (const auto& e : fs::directory_iterator(out / folder))
    if (e.path().extension() == extension) found.insert(folder + "/" + e.path().filename().string());
  return found;
}

TEST_F(Gallery, ShowsEveryFigureVideoAndClaim) {
  const fs::path& out = *out_;
  const std::string page = read_text(out / "index.html");
  ASSERT_FALSE(page.empty()) << "no index.html beside REPORT.md";
  const std::vector<std::string> images = attributes(page, "img", "src"), videos = attributes(page, "video", "src");
  // every PNG the reproduction drew, and nothing else
  std::set<std::string> expected = files_with(out, "fig2", ".png");
  for (const auto& f : files_with(out, "figures", ".png")) expected.insert(f);
  EXPECT_GT(expected.size(), 10u);
  EXPECT_EQ(std::set<std::string>(images.begin(), images.end()), expected);
  EXPECT_EQ(images.size(), expected.size()) << "a figure shown twice";
  const std::set<std::string> mp4 = files_with(out, "videos", ".mp4");
  EXPECT_GE(mp4.size(), 3u);
  EXPECT_EQ(std::set<std::string>(videos.begin(), videos.end()), mp4);
  // one table row per learning-curve claim of REPORT.md's verdict table and per check and diagnostic
  const std::string report = read_text(out / "REPORT.md");
  const size_t table_start = report.find("### Learning-curve claims");
  const std::string curves = report.substr(table_start, report.find("Our numbers behind each verdict") - table_start);
  const size_t checks_start = report.find("### Checks (reading-independent)");
  const std::string verdicts =
      curves + report.substr(checks_start, report.find("### Greedy or stochastic evaluation") - checks_start);
  const std::regex claim_row("\n\\| (Fig\\.|Table I)[^|]*\\|");
  const auto claims = std::distance(std::sregex_iterator(verdicts.begin(), verdicts.end(), claim_row), {});
  const std::regex page_row("<tr><td>(Fig\\.|Table I)");
  const auto rows = std::distance(std::sregex_iterator(page.begin(), page.end(), page_row), {});
  EXPECT_GT(claims, 10);
  EXPECT_EQ(rows, claims);
  // openable from the file system: relative links to files in the folder, nothing fetched
  std::vector<std::string> links = images;
  links.insert(links.end(), videos.begin(), videos.end());
  for (const auto& href : attributes(page, "a", "href"))
    if (href[0] != '#') links.push_back(href);
  for (const auto& link : links) {
    EXPECT_EQ(link.find(':'), std::string::npos) << link << ": not a relative path";
    EXPECT_NE(link[0], '/') << link;
    EXPECT_TRUE(fs::exists(out / link)) << link << " does not exist";
  }
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("@import"), std::string::npos);
  EXPECT_EQ(page.find("url("), std::string::npos);
}

// Headless Chromium opens the page from disk; a copy of it with a small script appended records
// into the DOM, after the load event and each video's first decoded frame (or error), the
// naturalWidth of every image and the readyState / error of every video.
TEST_F(Gallery, LoadsInHeadlessChromium) {
  std::string chromium;
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    if (chromium.empty()) chromium = testing::find_on_path(name);
  if (chromium.empty()) GTEST_SKIP() << "no chromium on PATH (Debian package chromium); the gallery was not opened";
  const fs::path& out = *out_;
  std::string page = read_text(out / "index.html");
  const size_t body_end = page.rfind("</body>");
  ASSERT_NE(body_end, std::string::npos);
  const std::string probe = R"(<script>
(async () => {
  await new Promise(r => document.readyState === 'complete' ? r() : addEventListener('load', r));
  const videos = [...document.querySelectorAll('video')];
  await Promise.all(videos.map(v => new Promise(r => {
    if (v.readyState >= 2 || v.error) return r();
    v.addEventListener('loadeddata', r); v.addEventListener('error', r);
    v.preload = 'auto'; v.load();
  })));
  const lines = [...document.images].map(i => 'img ' + i.getAttribute('src') + ' ' + (i.complete ? i.naturalWidth : -1));
  for (const v of videos)
    lines.push('video ' + v.getAttribute('src') + ' ' + v.readyState + ' ' + (v.error ? v.error.code : 0) + ' ' +
               v.videoWidth + 'x' + v.videoHeight);
  const pre = document.createElement('pre');
  pre.id = 'probe';
  pre.textContent = 'PROBE\n' + lines.join('\n') + '\nEND';
  document.body.appendChild(pre);
})();
</script>
)";
  page.insert(body_end, probe);
  const fs::path check = out / "index-probe.html";
  {
    std::ofstream f(check);
    f << page;
  }
  const auto r = testing::run_command({chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                                       "--mute-audio", "--user-data-dir=" + (out / ".chromium").string(),
                                       "--virtual-time-budget=20000", "--dump-dom", "file://" + check.string()});
  fs::remove(check);
  fs::remove_all(out / ".chromium");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const size_t from = r.out.find("PROBE\n"), to = r.out.find("\nEND");
  ASSERT_NE(from, std::string::npos) << "the probe did not finish within the time budget:\n" << r.err;
  const std::string result = r.out.substr(from + 6, to - from - 6);
  std::printf("%s\n", result.c_str());
  int images = 0, videos = 0;
  const std::regex img_line("img (\\S+) (-?\\d+)"), video_line("video (\\S+) (\\d) (\\d) (\\d+)x(\\d+)");
  for (std::sregex_iterator it(result.begin(), result.end(), img_line), end; it != end; ++it, ++images)
    EXPECT_GT(std::stoi((*it)[2]), 0) << (*it)[1] << " did not load";
  for (std::sregex_iterator it(result.begin(), result.end(), video_line), end; it != end; ++it, ++videos) {
    EXPECT_EQ((*it)[3], "0") << (*it)[1] << ": MediaError code " << (*it)[3] << " (4: format not supported)";
    EXPECT_GE(std::stoi((*it)[2]), 2) << (*it)[1] << ": no frame decoded (readyState " << (*it)[2] << ")";
    EXPECT_EQ((*it)[4], "480") << (*it)[1];
  }
  EXPECT_EQ(images, static_cast<int>(attributes(page, "img", "src").size()));
  EXPECT_EQ(videos, static_cast<int>(attributes(page, "video", "src").size()));
  EXPECT_GT(images, 10);
  EXPECT_GE(videos, 3);
}

}  // namespace
}  // namespace cipg
