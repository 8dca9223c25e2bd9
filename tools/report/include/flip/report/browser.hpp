// Headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe: JSON
// messages separated by NUL on file descriptors 3 and 4, no port, no websocket). It renders the
// report's figures (`flip report --png`) and is how the tests look at a page as a user would: the
// console, every network request, the page's state, screenshots.
//
// Chromium runs in its own process group with a throw-away profile; the destructor closes it and
// ends exactly that group, and the crash handler Chromium starts outside it (found by the
// profile's unique path on its command line). If this process dies first, Chromium sees its pipe
// close and exits, and its crash handler follows it about a second later. launch() makes this
// process a child subreaper (PR_SET_CHILD_SUBREAPER), so that Chromium's orphans are reaped here.
#pragma once

#include "flip/common/result.hpp"

#include <nlohmann/json.hpp>

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace flip::report {

struct BrowserOptions {
  std::string executable = "chromium";  // looked up in PATH
  int width = 1280;                     // CSS pixels of the viewport
  int height = 900;
  double device_scale = 1.0;  // 2: figures at twice the pixels
  double timeout_s = 60.0;    // for any one protocol call or wait
};

struct ConsoleMessage {
  std::string level;  // "error", "warning", "exception", ... ("log" and "info" are kept too)
  std::string text;
};

class Browser {
 public:
  // Starts Chromium and attaches to a new blank page. Errors: no such executable, it exited at
  // once, no answer within the timeout.
  static Result<Browser> launch(const BrowserOptions& options);

  Browser(Browser&& other) noexcept;
  Browser& operator=(Browser&&) = delete;
  Browser(const Browser&) = delete;
  ~Browser();

  // Navigates to `url` and waits for its load event.
  Status open(const std::string& url);
  // Evaluates a JavaScript expression in the page (promises awaited); the value as JSON.
  Result<nlohmann::json> evaluate(const std::string& expression);
  // Polls `expression` every 50 ms until it is truthy; error after timeout_s.
  Status waitFor(const std::string& expression, double timeout_s);
  // A PNG of the viewport, or of the page region clip = {x, y, width, height} (CSS pixels,
  // page coordinates).
  Result<std::string> screenshot(const std::optional<nlohmann::json>& clip = std::nullopt);
  // Changes the viewport (CSS pixels) and the device scale.
  Status setViewport(int width, int height, double device_scale);

  const std::vector<ConsoleMessage>& console() const { return console_; }
  const std::vector<std::string>& requests() const { return requests_; }  // every URL requested
  pid_t pid() const { return pid_; }  // also its process group id
  const std::filesystem::path& profile() const { return profile_; }

 private:
  Browser(pid_t pid, int fd, std::filesystem::path profile, BrowserOptions options);
  Result<nlohmann::json> call(const std::string& method, const nlohmann::json& params,
                              bool in_page = true);
  Result<nlohmann::json> readMessage(double timeout_s);
  void handleEvent(const nlohmann::json& message);
  void close();

  pid_t pid_ = -1;
  int fd_ = -1;
  std::filesystem::path profile_;
  BrowserOptions options_;
  std::string buffer_;
  std::string session_;
  int next_id_ = 1;
  bool loaded_ = false;
  std::vector<ConsoleMessage> console_;
  std::vector<std::string> requests_;
};

// PNG width and height from its header; nullopt when `png` is not a PNG.
std::optional<std::pair<int, int>> pngSize(const std::string& png);

}  // namespace flip::report
