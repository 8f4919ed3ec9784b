#pragma once
/// \file
/// \brief Opening a report page in a real browser, Debian's headless Chromium, for tests: which
/// pictures loaded and which videos played, and a screenshot.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

namespace sensei::app::testing {

// The test's own instrumentation, added to a copy of the page: once every video has data (or
// failed, or 8 s passed), the page's body gets a <pre id="loaded"> with what loaded.
inline constexpr const char* kLoadProbe = R"js(<script>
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
      videos: videos.map(v => ({src: v.getAttribute('src'),
                                ok: v.readyState >= 2 && v.videoWidth > 0,
                                error: v.error ? v.error.code : 0})),
      tables: document.querySelectorAll('table').length};
    const pre = document.createElement('pre');
    pre.id = 'loaded';
    pre.textContent = JSON.stringify(out);
    document.body.appendChild(pre);
  });
});
</script>)js";

/// Runs headless Chromium with `arguments` (a profile of its own beside `page`); its stdout.
inline std::string run_chromium(const std::filesystem::path& page, const std::string& arguments) {
  const std::string command =
      "chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir='" +
      (page.parent_path() / ".chromium-profile").string() + "' --virtual-time-budget=15000 " +
      arguments + " 2>/dev/null";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return "";
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  ::pclose(pipe);
  return out;
}

/// Opens `page` (an HTML file; a copy with the probe script is written beside it, so relative
/// links resolve the same) from file:// in headless Chromium and returns what loaded:
/// {"images": [{"src", "ok"}], "videos": [{"src", "ok", "error"}], "tables": N}. Fails the test
/// (returns null) when Chromium is missing or the page never finished loading.
inline nlohmann::json open_in_chromium(const std::filesystem::path& page) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    ADD_FAILURE() << "Debian's chromium is not installed (./run.sh test installs it)";
    return nullptr;
  }
  std::ifstream in(page);
  std::stringstream text;
  text << in.rdbuf();
  std::string html = text.str();
  const std::size_t end = html.find("</body>");
  if (end == std::string::npos) {
    ADD_FAILURE() << page << " has no </body>";
    return nullptr;
  }
  html.insert(end, kLoadProbe);
  const std::filesystem::path probe = page.parent_path() / ".probe.html";
  std::ofstream(probe) << html;
  const std::string dom = run_chromium(page, "--dump-dom 'file://" + probe.string() + "'");
  std::filesystem::remove(probe);
  std::smatch found;
  if (!std::regex_search(dom, found, std::regex("<pre id=\"loaded\">([^<]*)</pre>"))) {
    ADD_FAILURE() << "the page did not finish loading:\n" << dom.substr(0, 2000);
    return nullptr;
  }
  return nlohmann::json::parse(
      std::regex_replace(std::string(found[1]), std::regex("&quot;"), "\""));
}

/// Saves a `width` x `height` screenshot of `page` to `png`.
inline void chromium_screenshot(const std::filesystem::path& page, const std::filesystem::path& png,
                                int width, int height) {
  run_chromium(page, "--window-size=" + std::to_string(width) + "," + std::to_string(height) +
                         " --screenshot='" + png.string() + "' 'file://" + page.string() + "'");
}

}  // namespace sensei::app::testing
