// Reading and checking the hosts file of a run across hosts.
#include "flip/launch/hosts_file.hpp"

#include "flip/common/ipv4.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace flip::launch {
namespace {

constexpr std::uintmax_t kMaxHostsFileBytes = 1 << 20;
constexpr std::size_t kMaxHosts = 64;  // as network.hosts

class Problems {
 public:
  explicit Problems(std::string source) : source_(std::move(source)) {}
  void add(const std::string& field, const std::string& reason) {
    text_ += source_ + ": " + (field.empty() ? "" : field + ": ") + reason + "\n";
  }
  bool empty() const { return text_.empty(); }
  const std::string& text() const { return text_; }

 private:
  std::string source_;
  std::string text_;
};

std::string shown(const YAML::Node& node) {
  if (node.IsScalar()) {
    std::string quoted(1, '\'');  // built up: GCC 12 warns falsely on "'" + s + "'"
    quoted.append(node.Scalar(), 0, 80).push_back('\'');
    return quoted;
  }
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

// A scalar that is a plain word: no control characters (it ends up in a command line).
bool isPlainText(const YAML::Node& node) {
  if (!node.IsScalar() || node.Scalar().empty() || node.Scalar().size() > 4096) return false;
  const std::string& s = node.Scalar();
  return std::none_of(s.begin(), s.end(),
                      [](char c) { return static_cast<unsigned char>(c) < 32; });
}

void readText(const YAML::Node& entry, const std::string& key, const std::string& path,
              Problems& problems, std::string& out, bool absolute_path) {
  const YAML::Node node = entry[key];
  if (!node.IsDefined()) return;
  if (!isPlainText(node)) {
    problems.add(path + "." + key, "expected text, got " + shown(node));
    return;
  }
  if (absolute_path && node.Scalar().front() != '/') {
    problems.add(path + "." + key, "expected an absolute path, got " + shown(node));
    return;
  }
  out = node.Scalar();
}

HostEntry readHost(const YAML::Node& entry, const std::string& path, Problems& problems) {
  HostEntry host;
  if (!entry.IsMap()) {
    problems.add(path, "expected a map with address (and ssh or exec), got " + shown(entry));
    return host;
  }
  static const std::set<std::string> kKeys{"address",  "ssh",      "exec",
                                           "launcher", "run_root", "lock_dir"};
  for (const auto& kv : entry) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (kKeys.count(key) == 0) {
      problems.add(path + "." + key,
                   "unknown key (expected address, ssh, exec, launcher, run_root, lock_dir)");
    }
  }
  const YAML::Node address = entry["address"];
  if (!address.IsDefined()) {
    problems.add(path + ".address", "missing: the IPv4 address the other hosts reach it at");
  } else if (!address.IsScalar() || !isIpv4(address.Scalar())) {
    problems.add(path + ".address", "expected a dotted IPv4 address, got " + shown(address));
  } else {
    host.address = address.Scalar();
  }
  readText(entry, "ssh", path, problems, host.ssh, false);
  if (!host.ssh.empty() && host.ssh.front() == '-') {
    problems.add(path + ".ssh", "expected [user@]host, got '" + host.ssh + "'");
  }
  if (const YAML::Node exec = entry["exec"]; exec.IsDefined()) {
    if (!exec.IsSequence() || exec.size() == 0 || exec.size() > 64) {
      problems.add(path + ".exec", "expected a non-empty list of words, got " + shown(exec));
    } else {
      for (std::size_t i = 0; i < exec.size(); ++i) {
        if (!isPlainText(exec[i])) {
          problems.add(path + ".exec[" + std::to_string(i) + "]",
                       "expected a word, got " + shown(exec[i]));
        } else {
          host.exec.push_back(exec[i].Scalar());
        }
      }
    }
  }
  if (!host.ssh.empty() && entry["exec"].IsDefined()) {
    problems.add(path, "ssh and exec both given: one way to start commands there");
  }
  readText(entry, "launcher", path, problems, host.launcher, true);
  readText(entry, "run_root", path, problems, host.run_root, true);
  readText(entry, "lock_dir", path, problems, host.lock_dir, true);
  return host;
}

}  // namespace

Result<HostsFile> parseHostsFile(const std::string& text, const std::string& source) {
  Problems problems(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    problems.add("", "not YAML: " + std::string(e.what()));
    return Error{problems.text()};
  }
  HostsFile file;
  if (!root.IsMap()) {
    problems.add("", "expected a map with hosts (and domain), got " + shown(root));
    return Error{problems.text()};
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (key != "hosts" && key != "domain") {
      problems.add(key, "unknown key (expected hosts, domain)");
    }
  }
  if (const YAML::Node domain = root["domain"]; domain.IsDefined()) {
    int value = -1;
    if (!domain.IsScalar() || !YAML::convert<int>::decode(domain, value) || value < 0 ||
        value > 115) {
      problems.add("domain", "expected a DDS domain id 0..115, got " + shown(domain));
    } else {
      file.domain = value;
    }
  }
  const YAML::Node hosts = root["hosts"];
  if (!hosts.IsDefined() || !hosts.IsSequence() || hosts.size() < 2 || hosts.size() > kMaxHosts) {
    problems.add("hosts", "expected a list of 2 to " + std::to_string(kMaxHosts) +
                              " hosts, one per part of the run, got " +
                              (hosts.IsSequence() ? std::to_string(hosts.size()) + " entries"
                                                  : shown(hosts)));
  } else {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < hosts.size(); ++i) {
      const std::string path = "hosts[" + std::to_string(i) + "]";
      HostEntry host = readHost(hosts[i], path, problems);
      if (!host.address.empty() && !seen.insert(host.address).second) {
        problems.add(path + ".address", "'" + host.address + "' is listed twice (one per host)");
      }
      file.hosts.push_back(std::move(host));
    }
  }
  if (!problems.empty()) return Error{problems.text()};
  return file;
}

Result<HostsFile> loadHostsFile(const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return Error{file.string() + ": cannot read the hosts file (" + ec.message() + ")\n"};
  if (size > kMaxHostsFileBytes) {
    return Error{file.string() + ": the file has " + std::to_string(size) +
                 " bytes, more than a hosts file's 1 MiB\n"};
  }
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) return Error{file.string() + ": cannot read the hosts file\n"};
  return parseHostsFile(text.str(), file.string());
}

}  // namespace flip::launch
