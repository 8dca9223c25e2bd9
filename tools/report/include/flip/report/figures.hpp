// PNG figures of a report page for papers: each element the page marks with data-figure, cut
// out of a screenshot of the page itself (one code path for the page and the figures).
#pragma once

#include "flip/common/result.hpp"
#include "flip/report/browser.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace flip::report {

// Waits until the page says it is drawn (window.flipReport.ready, and no error it reports).
Status openReportPage(Browser& browser, const std::filesystem::path& page, double timeout_s);

// The page region of the figure `id` (scrolled into view): {x, y, width, height} in CSS pixels,
// the clip for Browser::screenshot. Error when there is no such figure or it has no area.
Result<nlohmann::json> figureClip(Browser& browser, const std::string& id);

// Opens the page, puts the replay at its last frame, and writes out_dir/<prefix><figure>.png for
// every figure. Returns the files written.
Result<std::vector<std::filesystem::path>> renderFigures(Browser& browser,
                                                         const std::filesystem::path& page,
                                                         const std::filesystem::path& out_dir,
                                                         const std::string& prefix,
                                                         double timeout_s);

// A figure id as a file name: letters, digits, '-', '_' and '.' kept, anything else '_'.
std::string figureFileName(const std::string& prefix, const std::string& id);

}  // namespace flip::report
