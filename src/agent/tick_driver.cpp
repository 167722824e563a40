// The one tick protocol (tick_driver.hpp).
#include "dodge/agent/tick_driver.hpp"

namespace dodge::agent {

TickDriver::TickDriver(core::World& world,
                       control::Controller& player,
                       control::Controller& npc,
                       LearningNpc* learner)
    : world_(world), player_(player), npc_(npc), learner_(learner) {
    worldEdited(); // the learner may last have encoded another world
}

void TickDriver::setTraining(std::int64_t trainTicks, std::function<void()> solve) {
    trainTicks_ = trainTicks;
    solve_ = std::move(solve);
}

Tick TickDriver::tick() {
    if (autoRestart_ && world_.matchOver) {
        startNextMatch();
    }
    Tick t;
    t.commands = {player_.decide(world_, core::kPlayer), npc_.decide(world_, core::kNpc)};
    if (learner_ != nullptr) {
        learner_->beginTick(world_);
    }
    t.events = core::step(world_, t.commands);
    if (learner_ != nullptr) {
        learner_->endTick(world_, t.commands, t.events);
    }
    if (observer_) {
        observer_(world_, t.commands, t.events);
    }
    if (learner_ != nullptr && trainTicks_ > 0 && !learner_->hasPolicy() &&
        learner_->ticksObserved() >= trainTicks_) {
        if (solve_) {
            solve_();
        } else {
            learner_->computePolicy(world_.tick);
        }
        t.trained = true;
    }
    return t;
}

void TickDriver::startNextMatch() {
    core::startNextMatch(world_);
    player_.reset();
    npc_.reset();
    if (learner_ != nullptr && learner_ != &npc_ && learner_ != &player_) {
        learner_->reset();
    }
}

void TickDriver::worldEdited() {
    if (learner_ != nullptr) {
        learner_->forgetEncoding();
    }
}

} // namespace dodge::agent
