/** Scripted "human" styles that stand in for a player in tests and experiments. */
#pragma once

#include "dodge/control/controller.hpp"
#include "dodge/core/rng.hpp"

#include <memory>
#include <string_view>
#include <vector>

namespace dodge::control {

/**
 * Dodges perpendicular to a ball on its line, taking its preferred side (north for a ball flying
 * east or west, west for one flying north or south) with probability `sidePreference`; otherwise
 * keeps a middle distance with short random strafes and throws when in line. Never steps into an
 * approaching ball's path.
 */
class Sidestepper final : public Controller {
public:
    explicit Sidestepper(std::uint64_t seed, double sidePreference = 0.7)
        : rng_(seed), preference_(sidePreference) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "sidestepper"; }
    double sidePreference() const { return preference_; }

private:
    core::Rng rng_;
    double preference_;
    core::Dir strafe_ = core::Dir::N;
};

/** Holds a distance of about `range` cells and circles the opponent (clockwise, reversing when
 *  blocked), dodging balls on its line; throws when in line. */
class Kiter final : public Controller {
public:
    explicit Kiter(std::uint64_t seed, int range = 7) : rng_(seed), range_(range) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "kiter"; }

private:
    core::Rng rng_;
    int range_;
    bool clockwise_ = true;
};

/** Closes in on the opponent and throws at every chance; dodges only balls about to arrive. */
class Charger final : public Controller {
public:
    explicit Charger(std::uint64_t seed) : rng_(seed) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "charger"; }

private:
    core::Rng rng_;
};

/** The demonstrator names: sidestepper, kiter, charger, random. */
std::vector<std::string_view> demonstratorNames();
/** A demonstrator by name, or nullptr for an unknown name. */
std::unique_ptr<Controller> makeDemonstrator(std::string_view name, std::uint64_t seed);

} // namespace dodge::control
