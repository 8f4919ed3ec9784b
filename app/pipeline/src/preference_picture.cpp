#include "sensei/app/pipeline/preference_picture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "sensei/app/render_options.hpp"

namespace sensei::app::pipeline {
namespace {

namespace fs = std::filesystem;

void dashed_line(cv::Mat& image, cv::Point a, cv::Point b, const cv::Scalar& colour) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int dashes = std::max(1, static_cast<int>(length / 10));
  for (int k = 0; k < dashes; k += 2) {
    const double s0 = static_cast<double>(k) / dashes, s1 = std::min(1.0, (k + 1.0) / dashes);
    cv::line(image, a + (b - a) * s0, a + (b - a) * s1, colour, 2, cv::LINE_AA);
  }
}

}  // namespace

void write_png_via_dot(const std::string& dot_file, const std::string& png, const cv::Mat& own) {
  // Graphviz when installed; else our own drawing.
  if (std::system("command -v dot >/dev/null 2>&1") == 0) {
    const std::string tmp = png + ".tmp.png";
    const std::string command = "dot -Tpng '" + dot_file + "' -o '" + tmp + "' 2>/dev/null";
    if (std::system(command.c_str()) == 0 && fs::exists(tmp)) {
      fs::rename(tmp, png);
      return;
    }
    fs::remove(tmp);
  }
  write_png(png, own);
}

cv::Mat draw_preference_graph(const std::vector<std::string>& names, const std::vector<int>& depth,
                              const std::vector<std::tuple<int, int, bool>>& edges,
                              const std::string& title) {
  const int n = static_cast<int>(names.size());
  int columns = 0;
  bool missing = false;
  for (int d : depth) {
    columns = std::max(columns, d + 1);
    missing = missing || d < 0;
  }
  const int total_columns = std::max(1, columns + (missing ? 1 : 0));
  std::vector<std::vector<int>> column(total_columns);
  for (int o = 0; o < n; ++o) column[depth[o] >= 0 ? depth[o] : total_columns - 1].push_back(o);
  std::size_t rows = 1;
  for (const auto& c : column) rows = std::max(rows, c.size());
  const int radius = 30, dx = 200, dy = 110, margin = 70, top = 60;
  cv::Mat image(top + margin + static_cast<int>(rows - 1) * dy + margin,
                std::max(460, 2 * margin + (total_columns - 1) * dx), CV_8UC3,
                cv::Scalar(255, 255, 255));
  std::vector<cv::Point> at(n);
  const int x0 = std::max(margin, (460 - (total_columns - 1) * dx) / 2);
  for (int c = 0; c < total_columns; ++c) {
    const int height = static_cast<int>(column[c].size() - 1) * dy;
    const int y0 = top + margin + (static_cast<int>(rows - 1) * dy - height) / 2;
    for (std::size_t k = 0; k < column[c].size(); ++k) {
      // Objects of one column alternate a little left and right, so ties inside it stay apart.
      const int wiggle = column[c].size() > 1 ? (k % 2 == 0 ? -25 : 25) : 0;
      at[column[c][k]] = cv::Point(x0 + c * dx + wiggle, y0 + static_cast<int>(k) * dy);
    }
  }
  cv::putText(image, title, cv::Point(10, 25), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
  cv::putText(image, "arrows: less -> more sensitive", cv::Point(10, 48), cv::FONT_HERSHEY_SIMPLEX,
              0.45, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const auto [from, to, tie] = edges[k];
    const cv::Point2d a = at[from], b = at[to];
    const cv::Point2d d = b - a;
    const double length = std::max(1.0, std::hypot(d.x, d.y));
    const cv::Point2d u = d / length;
    const cv::Point p = a + u * radius, q = b - u * (radius + 2);
    const cv::Scalar colour = tie ? cv::Scalar(120, 120, 120) : cv::Scalar(40, 40, 40);
    if (tie) {
      dashed_line(image, p, q, colour);
    } else {
      cv::arrowedLine(image, p, q, colour, 2, cv::LINE_AA, 0, 14.0 / length);
    }
    // The label a little off the middle, on the edge's left.
    const cv::Point2d normal(-u.y, u.x);
    const cv::Point label = (a + b) * 0.5 + normal * 14 - cv::Point2d(10, -5);
    cv::putText(image, "#" + std::to_string(k + 1), label, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(30, 30, 200), 1, cv::LINE_AA);
  }
  for (int o = 0; o < n; ++o) {
    const bool in = depth[o] >= 0;
    cv::circle(image, at[o], radius, in ? cv::Scalar(250, 225, 200) : cv::Scalar(235, 235, 235),
               cv::FILLED, cv::LINE_AA);
    cv::circle(image, at[o], radius, in ? cv::Scalar(120, 60, 20) : cv::Scalar(160, 160, 160), 2,
               cv::LINE_AA);
    int base = 0;
    const cv::Size text = cv::getTextSize(names[o], cv::FONT_HERSHEY_SIMPLEX, 0.55, 1, &base);
    cv::putText(image, names[o], at[o] + cv::Point(-text.width / 2, text.height / 2),
                cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  return image;
}

}  // namespace sensei::app::pipeline
