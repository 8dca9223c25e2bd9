// The run's PKI through the real openssl CLI: every file, owner-only keys, signatures that
// openssl itself verifies, subjects as the permissions name them, the role grants, and errors
// that name the failing step.
#include "flip/security/run_pki.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>

#include "flip/participant_setup/participant_setup.hpp"
#include "flip/security/identity_tag.hpp"
#include "flip_test/temp_dir.hpp"

namespace flip::security {
namespace {

namespace fs = std::filesystem;

// stdout and stderr of a shell command.
std::string shell(const std::string& command) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[512];
  while (fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
  pclose(pipe);
  return out;
}

unsigned mode(const fs::path& path) {
  struct stat st {};
  stat(path.c_str(), &st);
  return st.st_mode & 0777;
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

TEST(RunPkiTest, EveryIdentityGetsAVerifiableCertificateKeyAndSignedPermissions) {
  const flip_test::TempDir temp("run_pki");
  const SecurityDir dir(temp / "security");
  const auto identities = participant_setup::runIdentities(2);
  ASSERT_EQ(identities.size(), 5u);  // 2 agents, world, recorder, one tool
  const Status made = createRunPki(dir, identities, 9);
  ASSERT_TRUE(made) << made.error().message;
  EXPECT_EQ(mode(dir.path()), 0700u);
  EXPECT_EQ(mode(dir.caKey()), 0600u);
  const std::string ca = dir.caCertificate().string();
  EXPECT_NE(shell("openssl smime -verify -text -in " + dir.governance().string() + " -CAfile " +
                  ca + " -out /dev/null")
                .find("Verification successful"),
            std::string::npos);
  std::set<protocol::IdentityTag> tags;
  for (const Identity& identity : identities) {
    const IdentityFiles files = dir.identity(identity.name);
    EXPECT_EQ(mode(files.private_key), 0600u) << identity.name;
    EXPECT_NE(shell("openssl verify -CAfile " + ca + " " + files.certificate.string()).find(": OK"),
              std::string::npos)
        << identity.name;
    EXPECT_EQ(
        shell("openssl x509 -noout -subject -nameopt RFC2253 -in " + files.certificate.string()),
        "subject=" + rfc2253Subject(identity.name) + "\n");
    EXPECT_NE(shell("openssl smime -verify -text -in " + files.permissions.string() + " -CAfile " +
                    ca + " -out /dev/null")
                  .find("Verification successful"),
              std::string::npos)
        << identity.name;
    Result<protocol::IdentityTag> tag = identityTagOfCertificate(files.certificate);
    ASSERT_TRUE(tag) << tag.error().message;
    EXPECT_TRUE(protocol::isAuthenticatedPrefix(tag->data()));
    tags.insert(*tag);
  }
  EXPECT_EQ(tags.size(), identities.size());  // every identity is told apart
}

TEST(RunPkiTest, EachRoleIsGrantedExactlyItsTopics) {
  const auto identities = participant_setup::runIdentities(2);
  const Grant& agent = identities[0].grant;
  const Grant& world = identities[2].grant;
  const Grant& recorder = identities[3].grant;
  const Grant& tool = identities[4].grant;
  EXPECT_EQ(identities[0].name, "flip_agent_0");
  EXPECT_EQ(identities[2].name, "flip_world");
  EXPECT_EQ(identities[3].name, "flip_recorder");
  EXPECT_EQ(identities[4].name, "flip_tool_0");
  EXPECT_EQ(agent.publish, std::vector<std::string>{"rt/flip/trajectory"});
  EXPECT_EQ(agent.subscribe.size(), 5u);  // ground truth: a restarted agent's body position
  for (const char* t : {"rt/flip/trajectory", "rt/flip/clock", "rt/flip/map", "rt/flip/commands",
                        "rt/flip/ground_truth"}) {
    EXPECT_TRUE(contains(agent.subscribe, t)) << t;
  }
  EXPECT_EQ(world.publish.size(), 5u);
  for (const char* t : {"rt/flip/clock", "rt/flip/ground_truth", "rt/flip/map", "rt/flip/events",
                        "rt/flip/commands"}) {
    EXPECT_TRUE(contains(world.publish, t)) << t;
  }
  EXPECT_EQ(world.subscribe, std::vector<std::string>{"rt/flip/trajectory"});
  EXPECT_TRUE(recorder.publish.empty());
  EXPECT_EQ(recorder.subscribe.size(), 6u);
  EXPECT_TRUE(tool.publish.empty());
  EXPECT_EQ(tool.subscribe.size(), 6u);
}

TEST(RunPkiTest, AnExistingDirectoryIsRefusedSoNoRunReusesKeys) {
  const flip_test::TempDir temp("run_pki_exists");
  fs::create_directories(temp / "security");
  const Status made = createRunPki(SecurityDir(temp / "security"), {}, 1);
  ASSERT_FALSE(made);
  EXPECT_NE(made.error().message.find("exists already"), std::string::npos) << made.error().message;
}

TEST(RunPkiTest, AMissingOrFailingOpensslNamesTheStep) {
  const flip_test::TempDir temp("run_pki_bad");
  PkiParams missing;
  missing.openssl = (temp / "no-such-openssl").string();
  const Status absent = createRunPki(SecurityDir(temp / "a"), {}, 1, missing);
  ASSERT_FALSE(absent);
  EXPECT_NE(absent.error().message.find("not found"), std::string::npos) << absent.error().message;
  PkiParams failing;
  failing.openssl = "false";  // runs, exits 1
  const Status failed = createRunPki(SecurityDir(temp / "b"), {}, 1, failing);
  ASSERT_FALSE(failed);
  EXPECT_NE(failed.error().message.find("openssl req -x509 (the CA) failed with exit code 1"),
            std::string::npos)
      << failed.error().message;
}

TEST(RunPkiTest, ATagNeedsACertificate) {
  const flip_test::TempDir temp("run_pki_tag");
  const fs::path junk = temp / "junk.pem";
  FILE* f = std::fopen(junk.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("not a certificate\n", f);
  std::fclose(f);
  const Result<protocol::IdentityTag> tag = identityTagOfCertificate(junk);
  ASSERT_FALSE(tag);
  EXPECT_NE(tag.error().message.find("junk.pem: not a PEM certificate"), std::string::npos);
  EXPECT_FALSE(identityTagOfCertificate(temp / "absent.pem"));
}

}  // namespace
}  // namespace flip::security
