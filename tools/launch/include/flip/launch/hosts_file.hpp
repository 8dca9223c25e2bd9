// The hosts file of `flip run SCENARIO --hosts FILE` (docs/processes.md, "Across hosts"): one entry
// per part of the run, in part order, each saying the address the other parts reach that host at
// and how to start a command there.
//
//   domain: 7                        # optional: the run's DDS domain on every host
//   hosts:
//     - address: 192.168.1.10        # this host: started directly
//     - address: 192.168.1.11
//       ssh: flip@node2              # started with ssh -T (keys, no password prompt)
//       launcher: /opt/flip/build/tools/flip_launch
//     - address: 10.200.0.3
//       exec: [ip, netns, exec, ns3] # or any command prefix (what the tests use)
//       run_root: /var/tmp           # where the part's run directory goes (default /tmp)
//       lock_dir: /var/tmp/flip-domains
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "flip/common/result.hpp"

namespace flip::launch {

struct HostEntry {
  std::string address;            // IPv4: the other parts' DDS traffic to this host goes here
  std::string ssh;                // ssh destination ([user@]host); empty = no ssh
  std::vector<std::string> exec;  // command prefix instead of ssh; empty = none
  std::string launcher;           // flip_launch on that host; empty = the path of this one
  std::string run_root = "/tmp";  // absolute directory for the part's run directory
  std::string lock_dir;           // --lock-dir there; empty = flip_launch's default
  bool local() const { return ssh.empty() && exec.empty(); }
};

struct HostsFile {
  std::optional<int> domain;
  std::vector<HostEntry> hosts;
};

// Parses the text of a hosts file named `source` in messages. Every problem is listed, one per
// line: "<source>: hosts[1].address: expected a dotted IPv4 address, got 'node2'".
Result<HostsFile> parseHostsFile(const std::string& text, const std::string& source);
// Reads and parses `file` (at most 1 MiB).
Result<HostsFile> loadHostsFile(const std::filesystem::path& file);

}  // namespace flip::launch
