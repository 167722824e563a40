// Names of the agent's enumerations, for flags, status lines and saves.
#include "dodge/agent/agent_config.hpp"

#include <array>
#include <utility>

namespace dodge::agent {

namespace {
template <typename E, std::size_t N>
std::optional<E> lookup(const std::array<std::pair<std::string_view, E>, N>& table,
                        std::string_view s) {
    for (const auto& [name, value] : table) {
        if (name == s) {
            return value;
        }
    }
    return std::nullopt;
}
template <typename E, std::size_t N>
std::string_view nameOf(const std::array<std::pair<std::string_view, E>, N>& table, E v) {
    for (const auto& [name, value] : table) {
        if (value == v) {
            return name;
        }
    }
    return "?";
}

constexpr std::array<std::pair<std::string_view, Mode>, 4> kModes{
    {{"fsm", Mode::Fsm}, {"mdp", Mode::Mdp}, {"mdp-fsm", Mode::MdpFsm}, {"hybrid", Mode::Hybrid}}};
constexpr std::array<std::pair<std::string_view, StateKind>, 2> kKinds{
    {{"paper", StateKind::Paper}, {"ego", StateKind::Ego}}};
constexpr std::array<std::pair<std::string_view, RecordRule>, 3> kRules{
    {{"tick", RecordRule::Tick}, {"change", RecordRule::Change}, {"option", RecordRule::Option}}};
constexpr std::array<std::pair<std::string_view, PolicyKind>, 2> kPolicies{
    {{"greedy", PolicyKind::Greedy}, {"soft", PolicyKind::Soft}}};
constexpr std::array<std::pair<std::string_view, Source>, 3> kSources{
    {{"own", Source::Own}, {"human", Source::Human}, {"both", Source::Both}}};
} // namespace

std::string_view modeName(Mode m) {
    return nameOf(kModes, m);
}
std::optional<Mode> parseMode(std::string_view s) {
    return lookup(kModes, s);
}
std::string_view stateKindName(StateKind k) {
    return nameOf(kKinds, k);
}
std::optional<StateKind> parseStateKind(std::string_view s) {
    return lookup(kKinds, s);
}
std::string_view recordRuleName(RecordRule r) {
    return nameOf(kRules, r);
}
std::optional<RecordRule> parseRecordRule(std::string_view s) {
    return lookup(kRules, s);
}
std::string_view sourceName(Source s) {
    return nameOf(kSources, s);
}
std::optional<Source> parseSource(std::string_view s) {
    return lookup(kSources, s);
}

std::string_view policyKindName(PolicyKind p) {
    return nameOf(kPolicies, p);
}
std::optional<PolicyKind> parsePolicyKind(std::string_view s) {
    return lookup(kPolicies, s);
}

} // namespace dodge::agent
