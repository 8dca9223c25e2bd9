// The openssl CLI steps of a run's PKI, each a child process whose output goes to openssl.log.
#include "flip/security/run_pki.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <set>

extern char** environ;

namespace flip::security {
namespace {

namespace fs = std::filesystem;

// Extensions of the CA (it also signs the documents: digitalSignature) and of identities; -subj
// gives the names.
constexpr const char* kOpensslConfig =
    "[req]\n"
    "distinguished_name = dn\n"
    "prompt = no\n"
    "[dn]\n"
    "[ca_ext]\n"
    "basicConstraints = critical, CA:TRUE\n"
    "keyUsage = critical, digitalSignature, keyCertSign, cRLSign\n"
    "subjectKeyIdentifier = hash\n"
    "[identity_ext]\n"
    "basicConstraints = critical, CA:FALSE\n"
    "keyUsage = critical, digitalSignature, keyAgreement\n";

Status writeText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    return Error{"security: cannot write " + file.string()};
  }
  return Status::success();
}

// Runs argv (PATH lookup), stdin from /dev/null, stdout and stderr appended to `log`.
Status run(const std::vector<std::string>& argv, const fs::path& log, const std::string& step) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));
  }
  args.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned == ENOENT) {
    return Error{"security: '" + argv[0] +
                 "' not found (install Debian's openssl package: tools/setup.sh)"};
  }
  if (spawned != 0) {
    return Error{"security: " + step + ": cannot start '" + argv[0] +
                 "': " + std::strerror(spawned)};
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      return Error{"security: " + step + ": waitpid: " + std::strerror(errno)};
    }
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    return Status::success();
  }
  const std::string how = WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                            : "signal " + std::to_string(WTERMSIG(status));
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    return Error{"security: " + step + ": '" + argv[0] +
                 "' could not be run (exit 127; install Debian's openssl: tools/setup.sh)"};
  }
  return Error{"security: " + step + " failed with " + how + " (its output: " + log.string() + ")"};
}

// A fresh EC P-256 key and its certificate, self-signed (the CA) or signed by the CA.
Status makeCertificate(const PkiParams& p, const SecurityDir& dir, const std::string& subject,
                       const fs::path& key, const fs::path& cert, bool ca,
                       const std::string& step) {
  std::vector<std::string> argv = {p.openssl,
                                   "req",
                                   "-x509",
                                   "-new",
                                   "-newkey",
                                   "ec",
                                   "-pkeyopt",
                                   "ec_paramgen_curve:prime256v1",
                                   "-noenc",
                                   "-keyout",
                                   key.string(),
                                   "-subj",
                                   subject,
                                   "-days",
                                   std::to_string(p.validity_days + 1),
                                   "-sha256",
                                   "-config",
                                   (dir.path() / "openssl.cnf").string(),
                                   "-extensions",
                                   ca ? "ca_ext" : "identity_ext",
                                   "-out",
                                   cert.string()};
  if (!ca) {
    argv.insert(argv.end(), {"-CA", dir.caCertificate().string(), "-CAkey", dir.caKey().string()});
  }
  if (Status s = run(argv, dir.opensslLog(), step); !s) {
    return s;
  }
  if (chmod(key.c_str(), 0600) != 0) {
    return Error{"security: chmod 0600 " + key.string() + ": " + std::strerror(errno)};
  }
  return Status::success();
}

// Writes `xml` next to `signed_file` (same name, .xml) and signs it as S/MIME text.
Status signDocument(const PkiParams& p, const SecurityDir& dir, const std::string& xml,
                    const fs::path& signed_file, const std::string& step) {
  fs::path plain = signed_file;
  plain.replace_extension(".xml");
  if (Status s = writeText(plain, xml); !s) {
    return s;
  }
  return run(
      {p.openssl, "smime", "-sign", "-text", "-in", plain.string(), "-out", signed_file.string(),
       "-signer", dir.caCertificate().string(), "-inkey", dir.caKey().string()},
      dir.opensslLog(), step);
}

}  // namespace

Status createRunPki(const SecurityDir& dir, const std::vector<Identity>& identities,
                    uint32_t domain, const PkiParams& params) {
  std::set<std::string> names;
  for (const Identity& identity : identities) {
    if (!isIdentityName(identity.name)) {
      return Error{"security: identity name '" + identity.name +
                   "' is not a file name of [A-Za-z0-9_.-]"};
    }
    if (!names.insert(identity.name).second) {
      return Error{"security: identity name '" + identity.name + "' appears twice"};
    }
  }
  std::error_code ec;
  if (!fs::create_directories(dir.path(), ec) || ec) {
    return Error{"security: cannot create " + dir.path().string() +
                 (ec ? ": " + ec.message() : " (it exists already)")};
  }
  fs::permissions(dir.path(), fs::perms::owner_all, ec);
  if (ec) {
    return Error{"security: chmod 0700 " + dir.path().string() + ": " + ec.message()};
  }
  if (Status s = writeText(dir.path() / "openssl.cnf", kOpensslConfig); !s) {
    return s;
  }
  PkiParams p = params;
  if (p.now_s == 0) {
    p.now_s = static_cast<int64_t>(std::time(nullptr));
  }
  if (Status s = makeCertificate(p, dir, "/O=FLIP/CN=FLIP run CA", dir.caKey(), dir.caCertificate(),
                                 /*ca=*/true, "openssl req -x509 (the CA)");
      !s) {
    return s;
  }
  if (Status s = signDocument(p, dir, governanceXml(domain), dir.governance(),
                              "openssl smime -sign (governance)");
      !s) {
    return s;
  }
  const Validity validity = validityAround(p.now_s, 24 * 3600, int64_t{p.validity_days} * 86400);
  for (const Identity& identity : identities) {
    const IdentityFiles files = dir.identity(identity.name);
    const std::string what = " (identity " + identity.name + ")";
    if (Status s = makeCertificate(p, dir, opensslSubject(identity.name), files.private_key,
                                   files.certificate, /*ca=*/false, "openssl req -x509" + what);
        !s) {
      return s;
    }
    if (Status s = signDocument(p, dir, permissionsXml(identity, domain, validity),
                                files.permissions, "openssl smime -sign" + what);
        !s) {
      return s;
    }
  }
  return Status::success();
}

}  // namespace flip::security
