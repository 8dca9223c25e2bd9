// The hosts file of a run across hosts, and how a command is started on a host.
#include "flip/launch/hosts_file.hpp"
#include "flip/launch/hosts_run.hpp"

#include <gtest/gtest.h>

namespace flip::launch {
namespace {

std::string problemsOf(const std::string& text) {
  const auto parsed = parseHostsFile(text, "h.yaml");
  EXPECT_FALSE(parsed.ok());
  return parsed.ok() ? "" : parsed.error().message;
}

TEST(HostsFile, ReadsEveryKindOfHost) {
  const auto parsed = parseHostsFile(R"(domain: 7
hosts:
  - address: 192.168.1.10
  - address: 192.168.1.11
    ssh: flip@node2
    launcher: /opt/flip/build/tools/flip_launch
  - address: 10.200.0.3
    exec: [ip, netns, exec, ns3]
    run_root: /var/tmp
    lock_dir: /var/tmp/locks
)",
                                     "h.yaml");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(parsed->domain, 7);
  ASSERT_EQ(parsed->hosts.size(), 3u);
  EXPECT_TRUE(parsed->hosts[0].local());
  EXPECT_EQ(parsed->hosts[0].run_root, "/tmp");
  EXPECT_EQ(parsed->hosts[1].ssh, "flip@node2");
  EXPECT_EQ(parsed->hosts[1].launcher, "/opt/flip/build/tools/flip_launch");
  EXPECT_EQ(parsed->hosts[2].exec, (std::vector<std::string>{"ip", "netns", "exec", "ns3"}));
  EXPECT_EQ(parsed->hosts[2].run_root, "/var/tmp");
  EXPECT_EQ(parsed->hosts[2].lock_dir, "/var/tmp/locks");
}

TEST(HostsFile, ListsEveryProblemWithFileFieldAndReason) {
  const std::string problems = problemsOf(R"(domain: 300
hots: 1
hosts:
  - address: node1
  - address: 10.0.0.2
    ssh: a@b
    exec: [x]
    run_root: tmp
    colour: red
  - {address: 10.0.0.2}
  - ssh: c@d
)");
  for (const char* line :
       {"h.yaml: domain: expected a DDS domain id 0..115, got '300'\n",
        "h.yaml: hots: unknown key (expected hosts, domain)\n",
        "h.yaml: hosts[0].address: expected a dotted IPv4 address, got 'node1'\n",
        "h.yaml: hosts[1]: ssh and exec both given: one way to start commands there\n",
        "h.yaml: hosts[1].run_root: expected an absolute path, got 'tmp'\n",
        "h.yaml: hosts[1].colour: unknown key (expected address, ssh, exec, launcher, run_root",
        "h.yaml: hosts[1].colour: unknown key (", ", lock_dir)\n",
        "h.yaml: hosts[2].address: '10.0.0.2' is listed twice (one per host)\n",
        "h.yaml: hosts[3].address: missing: the IPv4 address the other hosts reach it at\n"}) {
    EXPECT_NE(problems.find(line), std::string::npos) << "missing " << line << "in\n" << problems;
  }
}

TEST(HostsFile, NeedsTwoHostsAndValidYaml) {
  EXPECT_EQ(problemsOf("hosts:\n  - address: 10.0.0.1\n"),
            "h.yaml: hosts: expected a list of 2 to 64 hosts, one per part of the run, got 1 "
            "entries\n");
  EXPECT_NE(problemsOf("hosts: [").find("h.yaml: not YAML"), std::string::npos);
  EXPECT_NE(problemsOf("- 1\n").find("expected a map with hosts"), std::string::npos);
}

TEST(HostsFile, ACommandRunsLocallyBehindAPrefixOrOverSsh) {
  HostEntry host;
  EXPECT_EQ(commandOn(host, "echo 1"), (std::vector<std::string>{"sh", "-c", "echo 1"}));
  host.exec = {"ip", "netns", "exec", "h2"};
  EXPECT_EQ(commandOn(host, "echo 1"),
            (std::vector<std::string>{"ip", "netns", "exec", "h2", "sh", "-c", "echo 1"}));
  host.exec.clear();
  host.ssh = "flip@node2";
  EXPECT_EQ(commandOn(host, "echo 1"),
            (std::vector<std::string>{"ssh", "-T", "-o", "BatchMode=yes", "-o", "LogLevel=ERROR",
                                      "flip@node2", "echo 1"}));
}

TEST(HostsFile, ShellQuotingKeepsEveryWordWhole) {
  EXPECT_EQ(shellQuoted("a b"), "'a b'");
  EXPECT_EQ(shellQuoted("it's"), "'it'\\''s'");
  EXPECT_EQ(shellQuoted("$HOME;rm"), "'$HOME;rm'");
}

}  // namespace
}  // namespace flip::launch
