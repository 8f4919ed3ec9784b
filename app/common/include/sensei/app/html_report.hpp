#pragma once
/// \file
/// \brief report.html beside report.md: the same report as a page a browser opens from its folder.

#include <string>

namespace sensei::app {

/// Converts a report in Markdown (CommonMark with GitHub's tables, as Sensei's report.md files
/// are written) to one self-contained HTML page: its style inline, pictures as images, a link to
/// an `.mp4` file as a video player (with the link kept below it), every link as written in the
/// Markdown (the reports use paths relative to their folder, so the page loads nothing from the
/// network). `title` is the page's title.
std::string report_html(const std::string& markdown, const std::string& title);

/// Reads `dir`/report.md and writes `dir`/report.html (through a temporary file and a rename).
/// Throws std::runtime_error naming the file when report.md cannot be read or the page written.
void write_html_report(const std::string& dir, const std::string& title);

}  // namespace sensei::app
