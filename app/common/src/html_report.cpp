#include "sensei/app/html_report.hpp"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sensei/engine/path.hpp"

namespace sensei::app {
namespace {

// The page's style: readable tables and media no wider than the page.
constexpr const char* kStyle = R"css(
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.92em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }
th { background: #eef1f5; }
tr:nth-child(even) td { background: #f8f9fb; }
img, video { max-width: 100%; height: auto; }
video { display: block; margin: 0.5em 0; background: #000; }
code { background: #f2f2f2; padding: 0 0.2em; }
pre { background: #f2f2f2; padding: 0.6em; overflow-x: auto; }
)css";

std::string html_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

struct NodeDeleter {
  void operator()(cmark_node* node) const { cmark_node_free(node); }
};
struct ParserDeleter {
  void operator()(cmark_parser* parser) const { cmark_parser_free(parser); }
};
struct IterDeleter {
  void operator()(cmark_iter* iter) const { cmark_iter_free(iter); }
};

// Puts a video player before every link to an .mp4 file.
void add_video_players(cmark_node* document) {
  std::vector<cmark_node*> videos;
  {
    std::unique_ptr<cmark_iter, IterDeleter> iter(cmark_iter_new(document));
    for (cmark_event_type event; (event = cmark_iter_next(iter.get())) != CMARK_EVENT_DONE;) {
      cmark_node* node = cmark_iter_get_node(iter.get());
      if (event != CMARK_EVENT_ENTER || cmark_node_get_type(node) != CMARK_NODE_LINK) continue;
      const char* url = cmark_node_get_url(node);
      if (url != nullptr && ends_with(url, ".mp4")) videos.push_back(node);
    }
  }
  for (cmark_node* link : videos) {
    cmark_node* player = cmark_node_new(CMARK_NODE_HTML_INLINE);
    const std::string html = "<video controls preload=\"metadata\" src=\"" +
                             html_escaped(cmark_node_get_url(link)) + "\"></video>";
    cmark_node_set_literal(player, html.c_str());
    cmark_node_insert_before(link, player);
  }
}

}  // namespace

std::string report_html(const std::string& markdown, const std::string& title) {
  static std::once_flag registered;
  std::call_once(registered, [] { cmark_gfm_core_extensions_ensure_registered(); });
  std::unique_ptr<cmark_parser, ParserDeleter> parser(cmark_parser_new(CMARK_OPT_DEFAULT));
  cmark_syntax_extension* table = cmark_find_syntax_extension("table");
  if (table == nullptr) throw std::runtime_error("cmark-gfm has no table extension");
  cmark_parser_attach_syntax_extension(parser.get(), table);
  cmark_parser_feed(parser.get(), markdown.data(), markdown.size());
  std::unique_ptr<cmark_node, NodeDeleter> document(cmark_parser_finish(parser.get()));
  add_video_players(document.get());
  // CMARK_OPT_UNSAFE keeps the players (raw HTML); the reports hold no other raw HTML.
  char* body = cmark_render_html(document.get(), CMARK_OPT_UNSAFE,
                                 cmark_parser_get_syntax_extensions(parser.get()));
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
       << html_escaped(title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n"
       << body << "</body>\n</html>\n";
  std::free(body);
  return page.str();
}

void write_html_report(const std::string& dir, const std::string& title) {
  const std::string md = (std::filesystem::path(dir) / "report.md").string();
  std::ifstream in(md, std::ios::binary);
  if (!in) throw std::runtime_error(md + ": cannot read the report");
  std::ostringstream text;
  text << in.rdbuf();
  engine::write_file_atomically((std::filesystem::path(dir) / "report.html").string(),
                                report_html(text.str(), title));
}

}  // namespace sensei::app
