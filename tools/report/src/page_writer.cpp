#include "flip/report/page_writer.hpp"

#include "flip/recorder/row_writer.hpp"

#include <algorithm>
#include <system_error>

namespace flip::report {

namespace fs = std::filesystem;

namespace {

// The recorder's atomic write (a reader sees the old or the new file), after making the folder.
Status writeInto(const fs::path& file, const std::string& text) {
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (ec) return Error{file.parent_path().string() + ": cannot create: " + ec.message()};
  return recorder::writeFileAtomically(file, text);
}

}  // namespace

const std::vector<std::string>& assetFiles() {
  static const std::vector<std::string> kFiles = {"report.js",         "report.css",
                                                  "three.min.js",      "OrbitControls.js",
                                                  "uPlot.iife.min.js", "uPlot.min.css"};
  return kFiles;
}

Status writeAssets(const fs::path& asset_dir, const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out / "assets", ec);
  if (ec) return Error{(out / "assets").string() + ": cannot create: " + ec.message()};
  for (const std::string& name : assetFiles()) {
    const fs::path from = asset_dir / name;
    if (!fs::is_regular_file(from, ec)) {
      return Error{from.string() +
                   ": missing (./flip build stages the report's assets; "
                   "three.js comes from Debian's libjs-three, uPlot from npm: ./flip setup)"};
    }
    fs::copy_file(from, out / "assets" / name, fs::copy_options::overwrite_existing, ec);
    if (ec) return Error{(out / "assets" / name).string() + ": cannot write: " + ec.message()};
  }
  return Status::success();
}

std::string escapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string pageHtml(const std::string& title, const std::string& data_script, int depth) {
  std::string a;
  for (int i = 0; i < depth; ++i) a += "../";
  a += "assets/";
  const std::string data = escapeHtml(data_script);
  return "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
         escapeHtml(title) +
         "</title>\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<link rel=\"stylesheet\" href=\"" +
         a +
         "uPlot.min.css\">"
         "<link rel=\"stylesheet\" href=\"" +
         a +
         "report.css\">\n"
         "</head><body><div id=\"app\"><noscript>This report needs JavaScript.</noscript></div>\n"
         "<script src=\"" +
         a + "three.min.js\"></script><script src=\"" + a +
         "OrbitControls.js\"></script>\n<script src=\"" + a +
         "uPlot.iife.min.js\"></script>\n"
         "<script src=\"" +
         data + "\"></script><script src=\"" + a + "report.js\"></script>\n</body></html>\n";
}

Status writePage(const fs::path& out, const std::string& page, const std::string& title,
                 const nlohmann::json& data) {
  const fs::path html = out / page;
  const std::string stem = html.stem().string();
  const std::string data_name = stem + ".data.js";
  const int depth = static_cast<int>(std::count(page.begin(), page.end(), '/'));
  // error_handler replace: a run's strings (log details) may hold invalid UTF-8.
  const std::string script = "window.FLIP_REPORT = " +
                             data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                             ";\n";
  if (Status s = writeInto(html.parent_path() / data_name, script); !s) return s;
  return writeInto(html, pageHtml(title, data_name, depth));
}

}  // namespace flip::report
