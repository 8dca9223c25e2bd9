// flip_cyclone_probe: joins a FLIP run as a Cyclone DDS participant (another vendor than FLIP's
// Fast DDS) and counts the rt/flip/trajectory samples it receives for a few seconds; prints one
// JSON line. A normal run (SEDP) must be readable by it, a secured run must give it nothing.
#include <arpa/inet.h>
#include <errno.h>
#include <inttypes.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "Trajectory.h"
#include "dds/dds.h"

// FLIP's port layout (docs/dds.md "Ports and domains"): RTPS's rules with 500 ports per domain.
enum {
  kPortBase = 7400,
  kDomainGain = 500,
  kParticipantGain = 2,
  kOffsetMulticastMeta = 0,  // d0
  kOffsetUnicastMeta = 10,   // d1
  kOffsetMulticastData = 1,  // d2
  kOffsetUnicastData = 11,   // d3
  kMaxDomain = 115,          // the launcher's range: every port stays below 65536
  kMaxParticipants = 245,    // indices 0..244 fit in a domain's 500 ports
  kMaxFixedIndex = 120,      // Cyclone DDS 0.10 refuses a fixed ParticipantIndex above 120
  kBatch = 64,
};

static const char* const kUsage =
    "usage: flip_cyclone_probe --domain D --participants N --seconds S [--host 127.0.0.1]\n"
    "Joins the FLIP run of domain D as a Cyclone DDS participant on HOST's interface, with the\n"
    "run's participant indices 0..N-1 on HOST as unicast peers (N = agents + 3), counts the\n"
    "rt/flip/trajectory samples it receives for S seconds and prints one JSON line.\n"
    "Exit 0 when it ran (whatever it received), 2 on bad arguments, 1 when DDS set-up failed.\n";

typedef struct {
  long domain;
  long participants;
  double seconds;
  const char* host;
} Options;

static volatile sig_atomic_t g_stop = 0;
static void onSignal(int sig) {
  (void)sig;
  g_stop = 1;
}

static int usageError(const char* what, const char* value) {
  if (value != NULL) {
    fprintf(stderr, "flip_cyclone_probe: %s: '%s'\n", what, value);
  } else {
    fprintf(stderr, "flip_cyclone_probe: %s\n", what);
  }
  fputs(kUsage, stderr);
  return 2;
}

static bool parseLong(const char* s, long lo, long hi, long* out) {
  char* end = NULL;
  errno = 0;
  const long v = strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return false;
  *out = v;
  return true;
}

// 0 when the options are complete and valid, else 2 (after saying why).
static int parseOptions(int argc, char** argv, Options* o) {
  bool have_domain = false, have_participants = false, have_seconds = false;
  o->host = "127.0.0.1";
  for (int i = 1; i < argc; ++i) {
    const char* arg = argv[i];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
      fputs(kUsage, stdout);
      exit(0);
    }
    if (i + 1 >= argc) return usageError("missing value after", arg);
    const char* value = argv[++i];
    if (strcmp(arg, "--domain") == 0) {
      if (!parseLong(value, 0, kMaxDomain, &o->domain)) {
        return usageError("--domain must be an integer in [0, 115]", value);
      }
      have_domain = true;
    } else if (strcmp(arg, "--participants") == 0) {
      if (!parseLong(value, 1, kMaxParticipants, &o->participants)) {
        return usageError("--participants must be an integer in [1, 245]", value);
      }
      have_participants = true;
    } else if (strcmp(arg, "--seconds") == 0) {
      char* end = NULL;
      o->seconds = strtod(value, &end);
      if (end == value || *end != '\0' || !(o->seconds > 0.0 && o->seconds <= 86400.0)) {
        return usageError("--seconds must be a number in (0, 86400]", value);
      }
      have_seconds = true;
    } else if (strcmp(arg, "--host") == 0) {
      struct in_addr addr;
      if (inet_pton(AF_INET, value, &addr) != 1) {
        return usageError("--host must be an IPv4 address", value);
      }
      o->host = value;
    } else {
      return usageError("unknown argument", arg);
    }
  }
  if (!have_domain || !have_participants || !have_seconds) {
    return usageError("--domain, --participants and --seconds are required", NULL);
  }
  return 0;
}

static int port(long domain, long index, int offset) {
  return kPortBase + kDomainGain * (int)domain + offset + kParticipantGain * (int)index;
}

// Whether Cyclone could bind `p` (it binds its unicast sockets to any address, without reuse).
static bool portFree(int p) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  struct sockaddr_in a;
  memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons((uint16_t)p);
  const bool ok = bind(fd, (const struct sockaddr*)&a, sizeof a) == 0;
  close(fd);
  return ok;
}

// A participant index outside the run's layout (never one of its 0..N-1, which a process that
// starts late or restarts still needs) whose two unicast ports are free; -1 when none is.
static long freeIndex(const Options* o) {
  for (long i = o->participants; i <= kMaxFixedIndex; ++i) {
    if (portFree(port(o->domain, i, kOffsetUnicastMeta)) &&
        portFree(port(o->domain, i, kOffsetUnicastData))) {
      return i;
    }
  }
  return -1;
}

// The Cyclone configuration: FLIP's interface and port layout, no multicast, the run's
// metatraffic ports as peers (FLIP has no multicast discovery). Caller frees.
static char* makeConfig(const Options* o, long index) {
  const size_t size = 2048 + (size_t)o->participants * 64;
  char* xml = malloc(size);
  if (xml == NULL) return NULL;
  int n = snprintf(xml, size,
                   "<CycloneDDS><Domain id=\"any\">"
                   "<General><Interfaces><NetworkInterface address=\"%s\"/></Interfaces>"
                   "<AllowMulticast>false</AllowMulticast></General>"
                   "<Discovery><ParticipantIndex>%ld</ParticipantIndex>"
                   // FLIP's processes announce themselves every 10 s only to the run's own
                   // indices: announce every second so the run learns of this one quickly.
                   "<SPDPInterval>1 s</SPDPInterval>"
                   "<Ports><Base>%d</Base><DomainGain>%d</DomainGain>"
                   "<ParticipantGain>%d</ParticipantGain>"
                   "<MulticastMetaOffset>%d</MulticastMetaOffset>"
                   "<UnicastMetaOffset>%d</UnicastMetaOffset>"
                   "<MulticastDataOffset>%d</MulticastDataOffset>"
                   "<UnicastDataOffset>%d</UnicastDataOffset></Ports><Peers>",
                   o->host, index, kPortBase, kDomainGain, kParticipantGain, kOffsetMulticastMeta,
                   kOffsetUnicastMeta, kOffsetMulticastData, kOffsetUnicastData);
  for (long i = 0; i < o->participants && n > 0 && (size_t)n < size; ++i) {
    n += snprintf(xml + n, size - (size_t)n, "<Peer Address=\"%s:%d\"/>", o->host,
                  port(o->domain, i, kOffsetUnicastMeta));
  }
  if (n > 0 && (size_t)n < size) {
    n += snprintf(xml + n, size - (size_t)n, "</Peers></Discovery></Domain></CycloneDDS>");
  }
  if (n <= 0 || (size_t)n >= size) {
    free(xml);
    return NULL;
  }
  return xml;
}

// A growing set of keys (participant GUIDs, agent ids zero-padded to 16 bytes): tens to
// hundreds of members, so a linear search will do.
typedef struct {
  unsigned char (*keys)[16];
  size_t count;
  size_t capacity;
} KeySet;

static void addKey(KeySet* s, const void* key, size_t size) {
  unsigned char k[16] = {0};
  memcpy(k, key, size < sizeof k ? size : sizeof k);
  for (size_t i = 0; i < s->count; ++i) {
    if (memcmp(s->keys[i], k, sizeof k) == 0) return;
  }
  if (s->count == s->capacity) {
    const size_t capacity = s->capacity == 0 ? 64 : 2 * s->capacity;
    unsigned char(*bigger)[16] = realloc(s->keys, capacity * sizeof k);
    if (bigger == NULL) return;
    s->keys = bigger;
    s->capacity = capacity;
  }
  memcpy(s->keys[s->count++], k, sizeof k);
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int fail(const char* what, dds_return_t rc) {
  fprintf(stderr, "flip_cyclone_probe: %s: %s\n", what, dds_strretcode(rc));
  return 1;
}

int main(int argc, char** argv) {
  Options o;
  memset(&o, 0, sizeof o);
  const int bad = parseOptions(argc, argv, &o);
  if (bad != 0) return bad;

  const long index = freeIndex(&o);
  if (index < 0) {
    fprintf(stderr,
            "flip_cyclone_probe: no free participant index in [%ld, %d] of domain %ld (Cyclone "
            "DDS 0.10 takes fixed indices up to %d)\n",
            o.participants, kMaxFixedIndex, o.domain, kMaxFixedIndex);
    return 1;
  }
  char* config = makeConfig(&o, index);
  if (config == NULL) {
    fputs("flip_cyclone_probe: out of memory\n", stderr);
    return 1;
  }
  const dds_domainid_t domain_id = (dds_domainid_t)o.domain;
  const dds_entity_t domain = dds_create_domain(domain_id, config);
  free(config);
  if (domain < 0) return fail("dds_create_domain", domain);
  const dds_entity_t participant = dds_create_participant(domain_id, NULL, NULL);
  if (participant < 0) return fail("dds_create_participant", participant);
  dds_guid_t self;
  dds_return_t rc = dds_get_guid(participant, &self);
  if (rc != DDS_RETCODE_OK) return fail("dds_get_guid", rc);

  const dds_entity_t topic = dds_create_topic(participant, &flip_msgs_msg_dds__Trajectory__desc,
                                              "rt/flip/trajectory", NULL, NULL);
  if (topic < 0) return fail("dds_create_topic rt/flip/trajectory", topic);
  // The writers are best effort and volatile (idl/flip_dds_profile.xml, flip_trajectory); a best
  // effort, volatile reader matches them. Keep all: every sample counts, not the latest per agent.
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) return fail("dds_create_reader rt/flip/trajectory", reader);
  // Who was discovered, whether or not anything matched: a secured run's participants announce
  // themselves in plain SPDP, so they show up here while their data stays out of reach.
  const dds_entity_t peers =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL);
  if (peers < 0) return fail("dds_create_reader DCPSParticipant", peers);

  const dds_entity_t waitset = dds_create_waitset(participant);
  const dds_entity_t data_cond = dds_create_readcondition(reader, DDS_ANY_STATE);
  const dds_entity_t peer_cond = dds_create_readcondition(peers, DDS_ANY_STATE);
  if (waitset < 0 || data_cond < 0 || peer_cond < 0) {
    return fail("waitset", waitset < 0 ? waitset : data_cond < 0 ? data_cond : peer_cond);
  }
  if ((rc = dds_waitset_attach(waitset, data_cond, 0)) != DDS_RETCODE_OK ||
      (rc = dds_waitset_attach(waitset, peer_cond, 0)) != DDS_RETCODE_OK) {
    return fail("dds_waitset_attach", rc);
  }

  // SIGINT or SIGTERM ends the count early; the JSON line still follows.
  struct sigaction stop;
  memset(&stop, 0, sizeof stop);
  stop.sa_handler = onSignal;
  sigaction(SIGINT, &stop, NULL);
  sigaction(SIGTERM, &stop, NULL);
  KeySet agents = {0};
  KeySet participants = {0};
  uint64_t samples = 0;
  const double start = now();
  const double end = start + o.seconds;
  double t = start;
  while (!g_stop && t < end) {
    const double left = end - t;
    (void)dds_waitset_wait(waitset, NULL, 0, (dds_duration_t)(1e9 * (left < 0.2 ? left : 0.2)));
    void* buf[kBatch];
    dds_sample_info_t info[kBatch];
    int32_t n;
    do {
      buf[0] = NULL;  // let Cyclone lend its samples
      n = dds_take(reader, buf, info, kBatch, kBatch);
      for (int32_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        ++samples;
        const flip_msgs_msg_dds__Trajectory_* sample = buf[i];
        addKey(&agents, &sample->agent_id, sizeof sample->agent_id);
      }
      if (n > 0) dds_return_loan(reader, buf, n);
    } while (n == kBatch);
    do {
      buf[0] = NULL;
      n = dds_take(peers, buf, info, kBatch, kBatch);
      for (int32_t i = 0; i < n; ++i) {
        const dds_builtintopic_participant_t* p = buf[i];
        if (memcmp(p->key.v, self.v, sizeof self.v) != 0) {
          addKey(&participants, p->key.v, sizeof p->key.v);
        }
      }
      if (n > 0) dds_return_loan(peers, buf, n);
    } while (n == kBatch);
    t = now();
  }

  dds_subscription_matched_status_t matched;
  memset(&matched, 0, sizeof matched);
  (void)dds_get_subscription_matched_status(reader, &matched);
  printf(
      "{\"samples\": %" PRIu64 ", \"agents\": %zu, \"matched_writers\": %" PRIu32
      ", \"participants\": %zu, \"domain\": %ld, \"participant_index\": %ld, \"seconds\": %.1f}\n",
      samples, agents.count, matched.total_count, participants.count, o.domain, index, t - start);
  fflush(stdout);
  dds_delete(participant);
  dds_delete(domain);
  free(agents.keys);
  free(participants.keys);
  return 0;
}
