#include "firmware/safety/rule_table.hpp"

#include <algorithm>

namespace aca {
namespace {

// Latches one threshold: turns on past `on`, off past `off` (on the other side), else holds.
bool hysteresis_below(bool was, double x, double on_below, double off_above) {
  return was ? x <= off_above : x < on_below;
}
bool hysteresis_above(bool was, double x, double on_above, double off_below) {
  return was ? x >= off_below : x > on_above;
}

std::size_t index(AvoidAction a) {
  return static_cast<std::size_t>(a);
}

std::uint16_t bit_if(bool b, Condition c) {
  return b ? static_cast<std::uint16_t>(c) : 0;
}

}  // namespace

const char* action_name(AvoidAction a) {
  static constexpr const char* kNames[kAvoidActionCount] = {
      "continue", "keep_away", "bypass_sphere", "bypass_body", "stop", "return"};
  return kNames[static_cast<int>(a)];
}

int action_rank(AvoidAction a) {
  switch (a) {
    case AvoidAction::kContinue:
      return 0;
    case AvoidAction::kReturn:
      return 1;
    case AvoidAction::kBypassBody:
      return 2;
    case AvoidAction::kBypassSphere:
      return 3;
    case AvoidAction::kKeepAway:
    case AvoidAction::kStop:
      return 4;
  }
  return 4;
}

const char* rule_name(RuleId id) {
  static constexpr const char* kNames[kRuleCount + 1] = {"blocked_stop",
                                                         "breach_keep_away",
                                                         "fast_keep_away",
                                                         "slow_bypass_sphere",
                                                         "moving_impedes_sphere",
                                                         "static_bypass_body",
                                                         "approaching_keep_sphere",
                                                         "impeding_keep_sphere",
                                                         "impeding_keep_body",
                                                         "clear_return",
                                                         "return_done",
                                                         "returning",
                                                         "default_continue",
                                                         "dwell_hold"};
  return kNames[static_cast<int>(id)];
}

const Rule& first_match(std::uint16_t c, AvoidAction current) {
  const std::uint8_t cur = from(current);
  for (const Rule& r : kRuleTable) {
    if ((c & r.require_true) != r.require_true) continue;
    if ((c & r.require_false) != 0) continue;
    if (r.from_actions != 0 && (r.from_actions & cur) == 0) continue;
    return r;
  }
  return kRuleTable.back();  // the default row matches everything
}

void RuleEngine::configure(const SafetyConfig& config) {
  config_ = config;
  reset();
}

void RuleEngine::reset() {
  action_ = AvoidAction::kContinue;
  conditions_ = 0;
  pending_ = false;
  switches_ = 0;
  entries_.fill(0);
  flip_flopped_.fill(false);
  entered_relaxing_ = false;
}

std::uint16_t RuleEngine::latch(const SituationFacts& f) const {
  const RuleTableConfig& r = config_.rules;
  const SafetyParams& p = config_.params;
  const auto was = [this](Condition c) { return (conditions_ & c) != 0; };
  const double d_obs = r.d_obs_m;
  std::uint16_t c = 0;
  c |= bit_if(f.human_present, kPresent);
  c |= bit_if(
      hysteresis_above(was(kFast), f.approach_speed_mps, p.v_h_danger_mps + r.fast_on_margin_mps,
                       p.v_h_danger_mps - r.speed_band_mps),
      kFast);
  c |= bit_if(hysteresis_above(was(kApproaching), f.approach_speed_mps, r.approaching_mps, 0.0),
              kApproaching);
  c |= bit_if(hysteresis_below(was(kStatic), f.human_speed_mps, r.static_speed_mps,
                               r.static_speed_mps + r.static_band_mps),
              kStatic);
  c |=
      bit_if(hysteresis_below(was(kNear), f.separation_m, d_obs, d_obs + r.distance_band_m), kNear);
  c |= bit_if(hysteresis_below(was(kBreach), f.separation_m, p.d_hr_min_m,
                               p.d_hr_min_m + r.distance_band_m),
              kBreach);
  c |= bit_if(f.impedes_path, kImpedes);
  c |= bit_if(f.all_blocked, kBlocked);
  c |= bit_if(f.on_path, kOnPath);
  return c;
}

RuleDecision RuleEngine::evaluate(const SituationFacts& facts, double now_s) {
  conditions_ = latch(facts);
  const Rule& r = first_match(conditions_, action_);
  RuleDecision d;
  d.conditions = conditions_;
  d.matched = r.id;
  d.requested = r.action;
  d.rule = r.id;
  const AvoidAction next = debounce(r.action, now_s);
  if (next == action_ && next != r.action) d.rule = RuleId::kDwellHold;
  if (next != action_) {
    const bool escalation = action_rank(next) > action_rank(action_);
    // A flip-flop: relaxed into this avoiding action, and now escalated out of it again. RETURN
    // is no such action: once nobody is near, approaching or in the way (the distance
    // hysteresis), going back to the path never waits longer than min_dwell_s.
    const bool avoiding = (from(action_) & kAvoiding) != 0;
    if (escalation && entered_relaxing_ && avoiding) flip_flopped_[index(action_)] = true;
    entered_relaxing_ = action_rank(next) < action_rank(action_);
    if (next == AvoidAction::kContinue) flip_flopped_.fill(false);  // the episode is over
    action_ = next;
    pending_ = false;
    ++switches_;
    ++entries_[index(next)];
    d.changed = true;
  }
  d.action = action_;
  return d;
}

// Equal or more protective: at once. Less protective: once the table has asked for that same
// action continuously for its dwell.
AvoidAction RuleEngine::debounce(AvoidAction next, double now_s) {
  if (action_rank(next) >= action_rank(action_)) {
    pending_ = false;
    return next;
  }
  if (!pending_ || pending_action_ != next) {
    pending_ = true;
    pending_since_s_ = now_s;
    pending_action_ = next;
  }
  const bool dwelt = now_s - pending_since_s_ >= relax_dwell_s(next);
  return dwelt ? next : action_;
}

double RuleEngine::relax_dwell_s(AvoidAction to) const {
  const RuleTableConfig& r = config_.rules;
  return flip_flopped_[index(to)] ? std::max(r.min_dwell_s, r.reentry_dwell_s) : r.min_dwell_s;
}

}  // namespace aca
