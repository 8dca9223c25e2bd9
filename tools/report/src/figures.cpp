#include "flip/report/figures.hpp"

#include <fstream>

namespace flip::report {

namespace fs = std::filesystem;

namespace {

std::string jsString(const std::string& text) { return nlohmann::json(text).dump(); }

}  // namespace

std::string figureFileName(const std::string& prefix, const std::string& id) {
  std::string name = prefix;
  for (char c : id) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.';
    name += keep ? c : '_';
  }
  return name + ".png";
}

Result<nlohmann::json> figureClip(Browser& browser, const std::string& id) {
  auto rect = browser.evaluate(
      "(() => { const e = document.querySelector('[data-figure=' + JSON.stringify(" + jsString(id) +
      ") + ']'); if (!e) return null; e.scrollIntoView(); const r = e.getBoundingClientRect();"
      " return {x: r.left + scrollX, y: r.top + scrollY, width: r.width, height: r.height}; "
      "})()");
  if (!rect) return rect.error();
  if (rect->is_null() || (*rect)["width"].get<double>() < 1.0 ||
      (*rect)["height"].get<double>() < 1.0) {
    return Error{"figure " + id + " has no area"};
  }
  return rect;
}

Status openReportPage(Browser& browser, const fs::path& page, double timeout_s) {
  const std::string url = "file://" + fs::absolute(page).lexically_normal().string();
  if (Status s = browser.open(url); !s) return s;
  if (Status s = browser.waitFor("window.flipReport && window.flipReport.ready", timeout_s); !s) {
    return Error{page.string() + ": " + s.error().message};
  }
  auto errors = browser.evaluate("window.flipReport.errors || []");
  if (errors && errors->is_array() && !errors->empty()) {
    return Error{page.string() + ": the page reports errors: " + errors->dump()};
  }
  return Status::success();
}

Result<std::vector<fs::path>> renderFigures(Browser& browser, const fs::path& page,
                                            const fs::path& out_dir, const std::string& prefix,
                                            double timeout_s) {
  if (Status s = openReportPage(browser, page, timeout_s); !s) return s.error();
  // The replay's figure shows the end of the flight: trails, the final formation and its ghost.
  auto replay = browser.evaluate(
      "window.flipReplay ? (flipReplay.pause(), flipReplay.setTime(1e300), true) : false");
  if (!replay) return replay.error();
  auto settled =
      browser.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))");
  if (!settled) return settled.error();
  auto ids = browser.evaluate("window.flipReport.figures || []");
  if (!ids) return ids.error();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return Error{out_dir.string() + ": cannot create: " + ec.message()};
  std::vector<fs::path> written;
  for (const nlohmann::json& id : *ids) {
    if (!id.is_string()) continue;
    const std::string name = id.get<std::string>();
    auto rect = figureClip(browser, name);
    if (!rect) return Error{page.string() + ": " + rect.error().message};
    auto png = browser.screenshot(*rect);
    if (!png) return png.error();
    const fs::path file = out_dir / figureFileName(prefix, name);
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << *png;
    if (!out.flush()) return Error{file.string() + ": cannot write"};
    written.push_back(file);
  }
  return written;
}

}  // namespace flip::report
