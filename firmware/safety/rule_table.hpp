#pragma once
// The paper's expert system (Du et al. 2018, "Active collision avoidance using expert system") as
// DATA: a priority-ordered table of rules, each a conjunction of conditions on the situation plus
// the actions it may fire from, and the action it selects. Evaluation is FIRST MATCH in table
// order (the order is the priority: blocked, breach, case 1, case 2, case 3, clear, return).
//
// Conditions are latched with hysteresis (each threshold has an on and an off level), and a
// switch to a LESS protective action (lower rank) happens only after the rule table has asked
// for it continuously for a dwell, so a person hovering at a threshold cannot make the arm
// chatter. The dwell is min_dwell_s, or reentry_dwell_s when, in the same avoidance episode (since
// the arm left CONTINUE), the arm had relaxed into that action and escalated out of it again (a
// flip-flop: a standing person whose "static" reading flickers makes case 3 -> 2 -> 3 -> ...).
// Switches to an equally or
// more protective action are immediate (case 2/3 -> case 1, case 3 -> case 2, anything -> STOP):
// safety never waits for a debounce; only relaxing is delayed.
//
//   RuleEngine rules;                     // boot: rules.configure(config)
//   every cycle: RuleDecision d = rules.evaluate(facts, now_s);   d.action, d.rule
#include <array>
#include <cstdint>

#include "firmware/safety/safety_config.hpp"

namespace aca {

enum class AvoidAction : std::uint8_t {
  kContinue = 0,  // follow the working path
  kKeepAway,      // case 1: retreat with the human's approach component (Fig. 7)
  kBypassSphere,  // case 2: APF around the bounding sphere of the human's reach
  kBypassBody,    // case 3: APF around the body cylinders of a static human
  kStop,          // every direction blocked: hold until the human moves away
  kReturn,        // back to the old path when clear
};
inline constexpr int kAvoidActionCount = 6;
const char* action_name(AvoidAction a);
// Protection rank: a switch to a lower rank must persist for the dwell time.
int action_rank(AvoidAction a);

// Condition bits (latched booleans the rules test).
enum Condition : std::uint16_t {
  kPresent = 1u << 0,      // a person is tracked (or depth points of one are seen)
  kFast = 1u << 1,         // approach speed > v_h_danger (off below v_h_danger - band)
  kApproaching = 1u << 2,  // approach speed > approaching_mps (off at <= 0)
  kStatic = 1u << 3,       // fastest joint < static_speed (off above static + band)
  kNear = 1u << 4,         // separation < D_obs (off above D_obs + band); S_p is the guard's
  kBreach = 1u << 5,       // separation < D_HR_min (off above D_HR_min + band)
  kImpedes = 1u << 6,      // the human is in the way of the working path (from the planner)
  kBlocked = 1u << 7,      // every motion direction is blocked (from the planner)
  kOnPath = 1u << 8,       // the arm is back on its old path (RETURN finished)
};

enum class RuleId : std::uint8_t {
  kBlockedStop = 0,
  kBreachKeepAway,
  kFastKeepAway,           // case 1 (also 2 -> 1 and 3 -> 1 on sudden acceleration)
  kSlowBypassSphere,       // case 2 (also 3 -> 2 when the human starts to move)
  kMovingImpedesSphere,    // case 2 for a human who moves in the way without approaching
  kStaticBypassBody,       // case 3
  kApproachingKeepSphere,  // avoiding, arm already clear, the human still approaches
  kImpedingKeepSphere,     // avoiding, arm already clear, a moving human still in the way
  kImpedingKeepBody,       // avoiding, arm already clear, a static human still in the way
  kClearReturn,
  kReturnDone,
  kReturning,
  kDefaultContinue,
  kDwellHold,  // pseudo-rule: a lower-rank switch is waiting for its dwell time
};
inline constexpr int kRuleCount = 13;  // table rows (kDwellHold is not a row)
const char* rule_name(RuleId id);

struct Rule {
  RuleId id;
  std::uint16_t require_true;   // every bit set must hold
  std::uint16_t require_false;  // every bit set must not hold
  std::uint8_t from_actions;    // bit per AvoidAction the rule applies in; 0 = any
  AvoidAction action;
};

constexpr std::uint8_t from(AvoidAction a) {
  return static_cast<std::uint8_t>(1u << static_cast<int>(a));
}

// The knowledge base. Priority = order.
inline constexpr std::uint8_t kAvoiding = from(AvoidAction::kKeepAway) |
                                          from(AvoidAction::kBypassSphere) |
                                          from(AvoidAction::kBypassBody) | from(AvoidAction::kStop);
inline constexpr std::array<Rule, kRuleCount> kRuleTable = {{
    {RuleId::kBlockedStop, kPresent | kBlocked, 0, 0, AvoidAction::kStop},
    {RuleId::kBreachKeepAway, kPresent | kBreach, 0, 0, AvoidAction::kKeepAway},
    {RuleId::kFastKeepAway, kPresent | kNear | kFast, 0, 0, AvoidAction::kKeepAway},
    {RuleId::kSlowBypassSphere, kPresent | kNear | kApproaching, kStatic, 0,
     AvoidAction::kBypassSphere},
    {RuleId::kMovingImpedesSphere, kPresent | kNear | kImpedes, kStatic, 0,
     AvoidAction::kBypassSphere},
    {RuleId::kStaticBypassBody, kPresent | kNear | kStatic | kImpedes, 0, 0,
     AvoidAction::kBypassBody},
    // Out of the protective zone, but the human still approaches or stands in the way of the
    // path ahead: keep bypassing (returning now would lead back into the zone and re-trigger).
    {RuleId::kApproachingKeepSphere, kPresent | kApproaching, kStatic, kAvoiding,
     AvoidAction::kBypassSphere},
    {RuleId::kImpedingKeepSphere, kPresent | kImpedes, kStatic, kAvoiding,
     AvoidAction::kBypassSphere},
    {RuleId::kImpedingKeepBody, kPresent | kImpedes | kStatic, 0, kAvoiding,
     AvoidAction::kBypassBody},
    {RuleId::kClearReturn, 0, 0, kAvoiding, AvoidAction::kReturn},
    {RuleId::kReturnDone, kOnPath, 0, from(AvoidAction::kReturn), AvoidAction::kContinue},
    {RuleId::kReturning, 0, 0, from(AvoidAction::kReturn), AvoidAction::kReturn},
    {RuleId::kDefaultContinue, 0, 0, 0, AvoidAction::kContinue},
}};

// What the rule table is told every cycle.
struct SituationFacts {
  bool human_present = false;
  double approach_speed_mps = 0.0;     // along the closest pair's line, + = approaching
  double human_speed_mps = 0.0;        // fastest tracked joint (the "static" test)
  double separation_m = 1e9;           // governing distance: min(skeleton, depth point)
  bool impedes_path = false;           // from the planner (PlanStep::impedes_path)
  bool all_blocked = false;            // from the planner (PlanStep::blocked)
  bool on_path = true;                 // arm within tolerance of the old path
};

struct RuleDecision {
  AvoidAction action = AvoidAction::kContinue;
  RuleId rule = RuleId::kDefaultContinue;          // the rule that fired (kDwellHold: held)
  RuleId matched = RuleId::kDefaultContinue;       // first matching table row
  AvoidAction requested = AvoidAction::kContinue;  // that row's action
  std::uint16_t conditions = 0;                    // latched condition bits
  bool changed = false;                            // action differs from the last cycle
};

// Pure table lookup: first row whose conditions and from-set match.
const Rule& first_match(std::uint16_t conditions, AvoidAction current);

class RuleEngine {
 public:
  void configure(const SafetyConfig& config);
  RuleDecision evaluate(const SituationFacts& facts, double now_s);
  void reset();

  AvoidAction action() const { return action_; }
  std::uint16_t conditions() const { return conditions_; }
  std::uint32_t switches() const { return switches_; }
  // Times each action was entered (index = AvoidAction).
  const std::array<std::uint32_t, kAvoidActionCount>& entries() const { return entries_; }

 private:
  std::uint16_t latch(const SituationFacts& f) const;
  // The requested action `next` after the dwell rules (the current one while a relaxation waits).
  AvoidAction debounce(AvoidAction next, double now_s);
  double relax_dwell_s(AvoidAction to) const;

  SafetyConfig config_;
  AvoidAction action_ = AvoidAction::kContinue;
  std::uint16_t conditions_ = 0;
  bool pending_ = false;  // a lower-rank request is being debounced
  AvoidAction pending_action_ = AvoidAction::kContinue;
  double pending_since_s_ = 0.0;
  bool entered_relaxing_ = false;  // the current action was entered by a relaxing switch
  // Actions relaxed into and escalated out of again in this episode (index = AvoidAction).
  std::array<bool, kAvoidActionCount> flip_flopped_{};
  std::uint32_t switches_ = 0;
  std::array<std::uint32_t, kAvoidActionCount> entries_{};
};

}  // namespace aca
