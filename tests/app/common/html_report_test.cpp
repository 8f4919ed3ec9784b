// report.html: the Markdown conversion, and the page opened in a real browser (Debian's headless
// Chromium), which must load every picture and play every video from the report's folder.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "browser_check.hpp"
#include "sensei/app/html_report.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/engine/png.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/video_recorder.hpp"

namespace sensei::app {
namespace {

namespace fs = std::filesystem;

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

TEST(HtmlReport, HeadlessChromiumLoadsEveryPictureAndPlaysEveryVideo) {
  const fs::path dir = write_sample_report("browser");
  const auto loaded = testing::open_in_chromium(dir / "report.html");
  EXPECT_EQ(loaded["tables"], 1);
  ASSERT_EQ(loaded["images"].size(), 1u);
  EXPECT_TRUE(loaded["images"][0]["ok"].get<bool>()) << loaded.dump();
  ASSERT_EQ(loaded["videos"].size(), 1u);
  EXPECT_TRUE(loaded["videos"][0]["ok"].get<bool>()) << loaded.dump();

  // And a screenshot of the page itself, as a user sees it.
  const fs::path shot = dir / "screenshot.png";
  testing::chromium_screenshot(dir / "report.html", shot, 1000, 800);
  const cv::Mat image = sensei::engine::read_png(shot.string());
  ASSERT_FALSE(image.empty()) << "no screenshot";
  EXPECT_EQ(image.cols, 1000);
}

}  // namespace
}  // namespace sensei::app
