// The DDS-Security documents of a run as text (pure): the governance shared by every participant
// and one permissions document per identity. Fast DDS 2.9.1's parser wants every element, in the
// order written here; the caller signs them (run_pki.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace flip::security {

// The topics one identity may publish and subscribe (exact DDS topic names).
struct Grant {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

// One participant identity of a run: its certificate's common name and what it may do.
struct Identity {
  std::string name;  // e.g. "flip_agent_7"; letters, digits, '_', '-', '.'
  Grant grant;
};

// The certificate subject of an identity, as given to `openssl req -subj` ("/O=FLIP/CN=name")
// and as Fast DDS compares it with <subject_name> (RFC 2253, reversed: "CN=name,O=FLIP").
std::string opensslSubject(const std::string& name);
std::string rfc2253Subject(const std::string& name);

// The run's governance for `domain`: join access control, read and write access control on every
// topic, discovery and liveliness encrypted, user payloads encrypted and their submessages
// signed (no whole-message protection: it costs per destination; docs/dds.md "Secured runs").
std::string governanceXml(uint32_t domain);

// A grant's validity, in the local time of the processes that check it (Fast DDS 2.9.1 parses it
// with mktime): "YYYY-MM-DDThh:mm:ss".
struct Validity {
  std::string not_before;
  std::string not_after;
};

// One identity's permissions in `domain`: publish and subscribe exactly its grant, deny the rest.
// An empty list gets no <publish>/<subscribe> rule at all.
std::string permissionsXml(const Identity& identity, uint32_t domain, const Validity& validity);

// Validity from `now_s` (Unix time) minus `before_s` to plus `after_s`, formatted in local time.
Validity validityAround(int64_t now_s, int64_t before_s, int64_t after_s);

// A name usable as a file name and certificate CN (non-empty, [A-Za-z0-9_.-], no leading '.').
bool isIdentityName(const std::string& name);

}  // namespace flip::security
