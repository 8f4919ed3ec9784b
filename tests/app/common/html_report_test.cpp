// report.html: the Markdown conversion, and the page opened in a real browser (Debian's headless
// Chromium), which must load every picture and play every video from the report's folder.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <string>

#include "sensei/app/html_report.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/engine/scene_view.hpp"

namespace sensei::app {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("sensei-report-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir / "compare");
  return dir;
}

// A report folder of the test's own: a table, a picture, an H.264 video and its link.
fs::path write_sample_report(const std::string& name) {
  const fs::path dir = fresh_dir(name);
  cv::Mat picture(120, 160, CV_8UC3, cv::Scalar(30, 120, 220));
  write_png((dir / "compare" / "01-A-B.png").string(), picture);
  {
    engine::VideoRecorder video((dir / "compare" / "01-A-B.mp4").string(), 30.0,
                                cv::Size(160, 120));
    for (int i = 0; i < 20; ++i)
      video.write(cv::Mat(120, 160, CV_8UC3, cv::Scalar(10 * i, 90, 40)));
    video.finish();
  }
  std::ofstream(dir / "report.md")
      << "# sample report\n\n"
      << "| object | learned S |\n|---|---|\n| A | 0.1 |\n| B | 1 |\n\n"
      << "![01-A-B](compare/01-A-B.png)\n\n"
      << "[compare/01-A-B.mp4](compare/01-A-B.mp4)\n";
  write_html_report(dir.string(), "sample <report>");
  return dir;
}

TEST(HtmlReport, TablesPicturesAndVideoPlayersWithRelativeLinksOnly) {
  const std::string html = report_html(
      "# t\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n![p](compare/x.png)\n\n[v](compare/x.mp4)\n",
      "a & b");
  EXPECT_NE(html.find("<title>a &amp; b</title>"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td>2</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<img src=\"compare/x.png\" alt=\"p\""), std::string::npos) << html;
  EXPECT_NE(html.find("<video controls preload=\"metadata\" src=\"compare/x.mp4\"></video>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<a href=\"compare/x.mp4\">v</a>"), std::string::npos) << html;
  EXPECT_EQ(html.find("://"), std::string::npos) << "the page must load nothing from a network";
}

TEST(HtmlReport, AMissingReportIsAnErrorNamingTheFile) {
  const fs::path dir = fresh_dir("missing");
  try {
    write_html_report(dir.string(), "t");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("report.md"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "report.html"));
}

// The test's own instrumentation, added to a copy of the page: once every video has data (or
// failed, or 8 s passed), the page's body gets a <pre id="loaded"> with what loaded.
constexpr const char* kProbe = R"js(<script>
window.addEventListener('load', () => {
  const videos = [...document.querySelectorAll('video')];
  const ready = v => new Promise(done => {
    if (v.readyState >= 2) return done();
    v.addEventListener('loadeddata', done); v.addEventListener('error', done);
    setTimeout(done, 8000);
  });
  Promise.all(videos.map(ready)).then(() => {
    const out = {
      images: [...document.images].map(i => ({src: i.getAttribute('src'),
                                              ok: i.complete && i.naturalWidth > 0})),
      videos: videos.map(v => ({src: v.getAttribute('src'), ok: v.readyState >= 2 && v.videoWidth > 0,
                                error: v.error ? v.error.code : 0})),
      tables: document.querySelectorAll('table').length};
    const pre = document.createElement('pre');
    pre.id = 'loaded';
    pre.textContent = JSON.stringify(out);
    document.body.appendChild(pre);
  });
});
</script>)js";

std::string chromium(const fs::path& dir, const std::string& arguments) {
  const std::string command =
      "chromium --headless --no-sandbox --disable-gpu --no-first-run "
      "--user-data-dir='" +
      (dir / "chromium-profile").string() + "' --virtual-time-budget=15000 " + arguments +
      " 2>/dev/null";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return "";
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  ::pclose(pipe);
  return out;
}

TEST(HtmlReport, HeadlessChromiumLoadsEveryPictureAndPlaysEveryVideo) {
  ASSERT_EQ(std::system("command -v chromium >/dev/null 2>&1"), 0)
      << "Debian's chromium is not installed (./run.sh test installs it)";
  const fs::path dir = write_sample_report("browser");
  std::string page = slurp(dir / "report.html");
  ASSERT_NE(page.find("</body>"), std::string::npos);
  page.insert(page.find("</body>"), kProbe);
  std::ofstream(dir / "probe.html") << page;
  const std::string dom =
      chromium(dir, "--dump-dom 'file://" + (dir / "probe.html").string() + "'");
  std::smatch found;
  ASSERT_TRUE(std::regex_search(dom, found, std::regex("<pre id=\"loaded\">([^<]*)</pre>")))
      << "the page did not finish loading:\n"
      << dom.substr(0, 2000);
  std::string text = found[1];
  text = std::regex_replace(text, std::regex("&quot;"), "\"");
  const auto loaded = nlohmann::json::parse(text);
  EXPECT_EQ(loaded["tables"], 1);
  ASSERT_EQ(loaded["images"].size(), 1u);
  EXPECT_TRUE(loaded["images"][0]["ok"].get<bool>()) << loaded.dump();
  ASSERT_EQ(loaded["videos"].size(), 1u);
  EXPECT_TRUE(loaded["videos"][0]["ok"].get<bool>()) << loaded.dump();

  // And a screenshot of the page itself, as a user sees it.
  const fs::path shot = dir / "screenshot.png";
  chromium(dir, "--window-size=1000,800 --screenshot='" + shot.string() + "' 'file://" +
                    (dir / "report.html").string() + "'");
  const cv::Mat image = cv::imread(shot.string());
  ASSERT_FALSE(image.empty()) << "no screenshot";
  EXPECT_EQ(image.cols, 1000);
}

}  // namespace
}  // namespace sensei::app
