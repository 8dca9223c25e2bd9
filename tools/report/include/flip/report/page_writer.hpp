// Writing a report directory: the shared assets (the page's script and style, three.js, uPlot),
// and per page an HTML skeleton plus its data script (`window.FLIP_REPORT = {...};`) beside it.
// Pages work opened from disk: relative paths only, plain scripts, nothing from the network.
#pragma once

#include "flip/common/result.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace flip::report {

// The files every report needs, looked up in the asset directory.
const std::vector<std::string>& assetFiles();

// Copies assetFiles() from asset_dir to out/assets. Errors name the missing file.
Status writeAssets(const std::filesystem::path& asset_dir, const std::filesystem::path& out);

// The page at out / page (e.g. "index.html", "runs/000-a-s1.html") and its data script
// (page with ".data.js" for ".html"), written to temporary names and renamed into place.
Status writePage(const std::filesystem::path& out, const std::string& page,
                 const std::string& title, const nlohmann::json& data);

// The HTML of a page `depth` folders below the report directory (pure).
std::string pageHtml(const std::string& title, const std::string& data_script, int depth);

// "<" ">" "&" and quotes escaped for HTML text and attributes (pure).
std::string escapeHtml(const std::string& text);

}  // namespace flip::report
