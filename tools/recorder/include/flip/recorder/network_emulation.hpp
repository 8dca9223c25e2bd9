// The scenario's network section as the transport's emulation (docs/scenario_format.md,
// `network`). Stand-in until the shared scenario -> NetworkEmulation helper lands; same mapping.
#pragma once

#include "flip/scenario/scenario.hpp"
#include "flip/transport/link_model.hpp"

namespace flip::recorder {

// LinkSpec -> LinkParams: latency_ms / 1000 -> latency_mean_s, jitter_ms / 1000 ->
// latency_jitter_s, loss, Gilbert-Elliott p_good_to_bad / p_bad_to_good / loss_in_bad ->
// burst_enter / burst_exit / burst_loss (no bursts without gilbert_elliott).
transport::LinkParams linkParams(const scenario::LinkSpec& link);

// Endpoints -> participant indices of transport::RunLayout: agent i -> i, world -> N,
// recorder -> N + 1, any -> kAnyParticipant.
uint32_t participantIndex(const scenario::Endpoint& endpoint, int agents);

// Every override becomes a rule in order; enabled when any link is impaired. Seeded by
// network.seed.
transport::NetworkEmulation networkEmulation(const scenario::Scenario& scenario);

}  // namespace flip::recorder
