/** The learning NPC (work in progress). */
#pragma once

namespace dodge::agent {
class LearningNpc {
public:
    virtual ~LearningNpc() = default;
};
} // namespace dodge::agent
