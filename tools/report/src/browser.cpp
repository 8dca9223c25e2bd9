#include "flip/report/browser.hpp"

#include "flip/report/base64.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <thread>

namespace flip::report {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::vector<std::string> chromiumArguments(const BrowserOptions& o, const fs::path& profile) {
  return {o.executable, "--headless",
          "--no-sandbox",  // root in a container has no user namespace for the sandbox
          "--remote-debugging-pipe", "--user-data-dir=" + (profile / "data").string(),
          // Software WebGL for the replay: no GPU here, and Chromium asks for the opt-in.
          "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
          // Nothing of Chromium's own may leave the machine either.
          "--disable-background-networking", "--disable-component-update", "--disable-sync",
          "--disable-default-apps", "--disable-extensions", "--no-first-run",
          "--no-default-browser-check", "--mute-audio", "--hide-scrollbars",
          "--window-size=" + std::to_string(o.width) + "," + std::to_string(o.height),
          "about:blank"};
}

[[noreturn]] void execChild(const std::vector<std::string>& args, int socket_fd,
                            const fs::path& log) {
  setpgid(0, 0);
  const int devnull = ::open("/dev/null", O_RDWR);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  dup2(devnull, 0);
  dup2(log_fd >= 0 ? log_fd : devnull, 1);
  dup2(log_fd >= 0 ? log_fd : devnull, 2);
  // Chromium's crash handler leaves the process group (it double-forks); a configuration home in
  // the profile puts the profile's path on its command line, which is how close() finds it.
  setenv("XDG_CONFIG_HOME", (log.parent_path() / "config").c_str(), 1);
  // Chromium reads the protocol from 3 and writes it to 4. The socket may be 3 or 4 itself (dup2
  // onto itself would keep its close-on-exec flag), so it moves out of the way first.
  const int moved = fcntl(socket_fd, F_DUPFD, 10);
  dup2(moved, 3);
  dup2(moved, 4);
  for (int fd = 5; fd < 1024; ++fd) ::close(fd);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execvp(argv[0], argv.data());
  _exit(127);
}

// The last lines of Chromium's log but its D-Bus complaints (there is no bus here), indented.
std::string logTail(const fs::path& log) {
  std::ifstream in(log);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (line.find("dbus") == std::string::npos) lines.push_back(line);
  }
  std::string out;
  for (std::size_t i = lines.size() > 8 ? lines.size() - 8 : 0; i < lines.size(); ++i) {
    out += "\n    " + lines[i];
  }
  return out;
}

// Processes whose command line names `marker` (the profile's unique path).
std::vector<pid_t> processesMentioning(const std::string& marker) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "cmdline", std::ios::binary);
    const std::string cmdline((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
    if (cmdline.find(marker) != std::string::npos) out.push_back(std::stoi(name));
  }
  return out;
}

std::string consoleText(const nlohmann::json& args) {
  std::string text;
  if (!args.is_array()) return text;
  for (const nlohmann::json& a : args) {
    if (!text.empty()) text += ' ';
    if (a.contains("value")) {
      text += a["value"].is_string() ? a["value"].get<std::string>() : a["value"].dump();
    } else {
      text += a.value("description", a.value("type", std::string()));
    }
  }
  return text;
}

}  // namespace

Result<Browser> Browser::launch(const BrowserOptions& options) {
  char profile_template[] = "/tmp/flip-chromium-XXXXXX";
  if (mkdtemp(profile_template) == nullptr) {
    return Error{std::string("chromium: cannot make a profile directory: ") + std::strerror(errno)};
  }
  const fs::path profile = profile_template;
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
    return Error{std::string("chromium: socketpair: ") + std::strerror(errno)};
  }
  const std::vector<std::string> args = chromiumArguments(options, profile);
  // Chromium's zygote and crash handler outlive their parents; as a subreaper this process gets
  // them as children and close() can reap them (otherwise they are init's, which may not reap).
  prctl(PR_SET_CHILD_SUBREAPER, 1);
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(sv[0]);
    ::close(sv[1]);
    return Error{std::string("chromium: fork: ") + std::strerror(errno)};
  }
  if (pid == 0) execChild(args, sv[1], profile / "chromium.log");
  setpgid(pid, pid);  // also here: no race with a signal before the child's own call
  ::close(sv[1]);
  Browser browser(pid, sv[0], profile, options);
  auto target = browser.call("Target.createTarget", {{"url", "about:blank"}}, false);
  if (!target) {
    return Error{"chromium (" + options.executable + "): " + target.error().message +
                 " (is Debian's chromium installed? ./flip setup); its log ends:" +
                 logTail(profile / "chromium.log")};
  }
  auto session = browser.call(
      "Target.attachToTarget",
      {{"targetId", (*target)["targetId"].get<std::string>()}, {"flatten", true}}, false);
  if (!session) return session.error();
  browser.session_ = (*session)["sessionId"].get<std::string>();
  for (const char* domain : {"Runtime.enable", "Log.enable", "Network.enable", "Page.enable"}) {
    if (auto r = browser.call(domain, nlohmann::json::object()); !r) return r.error();
  }
  if (Status s = browser.setViewport(options.width, options.height, options.device_scale); !s) {
    return s.error();
  }
  return browser;
}

Browser::Browser(pid_t pid, int fd, fs::path profile, BrowserOptions options)
    : pid_(pid), fd_(fd), profile_(std::move(profile)), options_(std::move(options)) {}

Browser::Browser(Browser&& other) noexcept
    : pid_(other.pid_),
      fd_(other.fd_),
      profile_(std::move(other.profile_)),
      options_(std::move(other.options_)),
      buffer_(std::move(other.buffer_)),
      session_(std::move(other.session_)),
      next_id_(other.next_id_),
      loaded_(other.loaded_),
      console_(std::move(other.console_)),
      requests_(std::move(other.requests_)) {
  other.pid_ = -1;
  other.fd_ = -1;
  other.profile_.clear();
}

Browser::~Browser() { close(); }

void Browser::close() {
  if (fd_ >= 0) {
    const double timeout = options_.timeout_s;
    options_.timeout_s = 5.0;
    (void)call("Browser.close", nlohmann::json::object(), false);
    options_.timeout_s = timeout;
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ > 0) {
    // Wait (without reaping, so the group id stays ours) for the main process, then end whatever
    // of its group is left (renderers, the GPU process) and reap it.
    const auto start = Clock::now();
    siginfo_t info{};
    while (secondsSince(start) < 5.0) {
      info.si_pid = 0;
      if (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
          info.si_pid == pid_) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(-pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    // Its orphans came to this process (a subreaper, see launch): reap the group's and kill and
    // reap the crash handlers outside it, found by the pids that name this profile.
    const std::string marker = profile_.string() + "/";
    const auto reap_start = Clock::now();
    while (secondsSince(reap_start) < 5.0) {
      while (waitpid(-pid_, &status, WNOHANG) > 0) {
      }
      const std::vector<pid_t> handlers = processesMentioning(marker);
      for (pid_t p : handlers) {
        kill(p, SIGKILL);
        waitpid(p, &status, WNOHANG);
      }
      if (handlers.empty() && kill(-pid_, 0) != 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    pid_ = -1;
  }
  if (!profile_.empty()) {
    std::error_code ec;
    fs::remove_all(profile_, ec);
    profile_.clear();
  }
}

Result<nlohmann::json> Browser::readMessage(double timeout_s) {
  const auto start = Clock::now();
  for (;;) {
    const std::size_t end = buffer_.find('\0');
    if (end != std::string::npos) {
      nlohmann::json message = nlohmann::json::parse(buffer_.substr(0, end), nullptr, false);
      buffer_.erase(0, end + 1);
      if (!message.is_object()) return Error{"chromium: a protocol message that is not JSON"};
      return message;
    }
    const double left = timeout_s - secondsSince(start);
    if (left <= 0.0) return Error{"chromium: no answer within " + std::to_string(timeout_s) + " s"};
    pollfd p{fd_, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(left * 1000.0) + 1);
    if (ready < 0 && errno != EINTR)
      return Error{std::string("chromium: poll: ") + strerror(errno)};
    if (ready <= 0) continue;
    char chunk[65536];
    const ssize_t n = recv(fd_, chunk, sizeof chunk, 0);
    if (n == 0) return Error{"chromium exited (see its log in the profile directory)"};
    if (n < 0) {
      if (errno == EINTR) continue;
      return Error{std::string("chromium: recv: ") + std::strerror(errno)};
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

Result<nlohmann::json> Browser::call(const std::string& method, const nlohmann::json& params,
                                     bool in_page) {
  if (fd_ < 0) return Error{"chromium: not running"};
  const int id = next_id_++;
  nlohmann::json message = {{"id", id}, {"method", method}, {"params", params}};
  if (in_page) message["sessionId"] = session_;
  const std::string text = message.dump() + '\0';
  for (std::size_t sent = 0; sent < text.size();) {
    const ssize_t n = send(fd_, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return Error{"chromium: " + method + ": the browser is gone"};
    sent += static_cast<std::size_t>(n);
  }
  const auto start = Clock::now();
  for (;;) {
    auto reply = readMessage(options_.timeout_s - secondsSince(start));
    if (!reply) return Error{reply.error().message + " (" + method + ")"};
    if (reply->value("id", -1) != id) {
      handleEvent(*reply);
      continue;
    }
    if (reply->contains("error")) {
      return Error{"chromium: " + method + ": " + (*reply)["error"].value("message", "error")};
    }
    return reply->value("result", nlohmann::json::object());
  }
}

void Browser::handleEvent(const nlohmann::json& message) {
  const std::string method = message.value("method", "");
  const nlohmann::json& params = message.contains("params") ? message["params"] : message;
  if (method == "Runtime.consoleAPICalled") {
    console_.push_back({params.value("type", "log"), consoleText(params["args"])});
  } else if (method == "Runtime.exceptionThrown") {
    const nlohmann::json& d = params["exceptionDetails"];
    std::string text = d.value("text", std::string());
    if (d.contains("exception")) text += " " + d["exception"].value("description", std::string());
    console_.push_back({"exception", text});
  } else if (method == "Log.entryAdded") {
    const nlohmann::json& e = params["entry"];
    console_.push_back(
        {e.value("level", "info"), e.value("text", std::string()) + " " + e.value("url", "")});
  } else if (method == "Network.requestWillBeSent") {
    requests_.push_back(params["request"].value("url", std::string()));
  } else if (method == "Page.loadEventFired") {
    loaded_ = true;
  }
}

Status Browser::open(const std::string& url) {
  loaded_ = false;
  auto nav = call("Page.navigate", {{"url", url}});
  if (!nav) return nav.error();
  if (nav->contains("errorText")) {
    return Error{"chromium: " + url + ": " + (*nav)["errorText"].get<std::string>()};
  }
  const auto start = Clock::now();
  while (!loaded_) {
    auto event = readMessage(options_.timeout_s - secondsSince(start));
    if (!event) return Error{event.error().message + " (loading " + url + ")"};
    handleEvent(*event);
  }
  return Status::success();
}

Result<nlohmann::json> Browser::evaluate(const std::string& expression) {
  auto r = call("Runtime.evaluate",
                {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}});
  if (!r) return r.error();
  if (r->contains("exceptionDetails")) {
    const nlohmann::json& d = (*r)["exceptionDetails"];
    std::string text = d.value("text", std::string("exception"));
    if (d.contains("exception")) text += " " + d["exception"].value("description", std::string());
    return Error{"page: " + text};
  }
  const nlohmann::json& value = (*r)["result"];
  return value.contains("value") ? value["value"] : nlohmann::json();
}

Status Browser::waitFor(const std::string& expression, double timeout_s) {
  const auto start = Clock::now();
  for (;;) {
    auto v = evaluate("!!(" + expression + ")");
    if (!v) return v.error();
    if (v->is_boolean() && v->get<bool>()) return Status::success();
    if (secondsSince(start) > timeout_s) {
      return Error{"page: " + expression + " still false after " + std::to_string(timeout_s) +
                   " s"};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

Result<std::string> Browser::screenshot(const std::optional<nlohmann::json>& clip) {
  nlohmann::json params = {{"format", "png"}};
  if (clip) {
    params["clip"] = *clip;
    params["clip"]["scale"] = 1;
    params["captureBeyondViewport"] = true;
  }
  auto r = call("Page.captureScreenshot", params);
  if (!r) return r.error();
  auto png = decodeBase64(r->value("data", std::string()));
  if (!png) return Error{"chromium: the screenshot is not base64"};
  return *png;
}

Status Browser::setViewport(int width, int height, double device_scale) {
  auto r = call("Emulation.setDeviceMetricsOverride", {{"width", width},
                                                       {"height", height},
                                                       {"deviceScaleFactor", device_scale},
                                                       {"mobile", false}});
  if (!r) return r.error();
  return Status::success();
}

std::optional<std::pair<int, int>> pngSize(const std::string& png) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (png.size() < 24 || png.compare(0, 8, kSignature, 8) != 0 || png.compare(12, 4, "IHDR") != 0) {
    return std::nullopt;
  }
  const auto be32 = [&png](std::size_t at) {
    int v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  return std::make_pair(be32(16), be32(20));
}

}  // namespace flip::report
