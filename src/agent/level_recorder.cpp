// A level's record rules (level_recorder.hpp).
#include "dodge/agent/level_recorder.hpp"

#include "dodge/agent/paper_encoder.hpp"

#include <cassert>
#include <cmath>
#include <span>

namespace dodge::agent {

namespace {
using Kind = learning::JournalEntry::Kind;
learning::JournalEntry entry(Kind kind, int s, int a, int s1, double value, int feature = 0) {
    return {kind,
            0,
            static_cast<std::uint8_t>(feature),
            static_cast<std::uint32_t>(s),
            static_cast<std::uint32_t>(a),
            static_cast<std::uint32_t>(s1),
            value};
}
} // namespace

LevelRecorder::LevelRecorder(const StateEncoder& encoder,
                             RecordRule rule,
                             const AgentConfig& config,
                             const learning::LevelShape& shape)
    : encoder_(&encoder), rule_(rule), config_(&config), shape_(&shape) {}

RewardWeights LevelRecorder::levelRewards() const {
    RewardWeights w = config_->rewards;
    w.throwRange = config_->fsm.throwRange;
    if (rule_ != RecordRule::Option) {
        w.line = 0.0; // the throwing-chance bonus is the option zone level's (RewardWeights::line)
    }
    return w;
}

void LevelRecorder::endTick(const core::World& world,
                            const std::array<core::Dir, 2>& moves,
                            const std::array<bool, 2>& observeSide,
                            EncodingCache& cache,
                            Sink& sink) {
    cache.endTick(world);
    const RewardWeights weights = levelRewards();
    for (int side = 0; side < 2; ++side) {
        const auto i = static_cast<std::size_t>(side);
        if (!observeSide[i] || cache.before(side) < 0) {
            continue;
        }
        const int s0 = cache.before(side);
        const core::Dir move = moves[i];
        if (rule_ == RecordRule::Option) {
            double r = 0;
            const int s1 = encoder_->encodeWithReward(world, side, weights, r);
            cache.remember(side, s1);
            optionTick(side, s0, s1, r, move, world, sink);
            continue;
        }
        if (side == core::kPlayer && move != core::Dir::None) {
            sink.apply(entry(Kind::HumanAction, s0, core::index(move), 0, 1.0));
        }
        if (rule_ == RecordRule::Tick) {
            // Only a move is recorded: without one, neither the next state nor the reward is
            // needed (both are pure functions of the world).
            if (move != core::Dir::None) {
                double r = 0;
                const int s1 = encoder_->encodeWithReward(world, side, weights, r);
                cache.remember(side, s1);
                sink.apply(entry(Kind::Transition, s0, core::index(move), s1, r));
            }
            continue;
        }
        double r = 0;
        const int s1 = encoder_->encodeWithReward(world, side, weights, r);
        cache.remember(side, s1);
        const bool hit = world.chars[i].hit;
        Segment& seg = segments_[i];
        if (seg.start < 0) {
            seg = Segment{s0, -1, 0, 0, 0};
        }
        if (move != core::Dir::None) {
            seg.action = core::index(move);
        }
        ++seg.ticks;
        (hit ? seg.hitReward : seg.rewardSum) += r;
        if (s1 != seg.start) {
            if (seg.action >= 0) {
                sink.apply(entry(Kind::Transition,
                                 seg.start,
                                 seg.action,
                                 s1,
                                 seg.rewardSum / seg.ticks + seg.hitReward));
            }
            seg = Segment{s1, -1, 0, 0, 0};
        }
    }
}

void LevelRecorder::optionTick(
    int side, int s0, int s1, double r, core::Dir move, const core::World& world, Sink& sink) {
    // The executor's own end rules (LearningNpc runs the same ones): a go-d ends at the first
    // zone change, a hold after holdTicks in the zone or when a ball comes (the takeover), a
    // takeover when the ball has passed or after holdTicks. Whoever moved, a stretch that ends
    // so is an execution of that option ("intra-option" data: the FSM's and the player's alike).
    const auto& zoneEnc = static_cast<const PaperEncoder&>(*encoder_);
    OptionSegment& seg = optionSegments_[static_cast<std::size_t>(side)];
    if (seg.start < 0) {
        const PaperEncoder::Features f = zoneEnc.decode(s0);
        seg.start = s0;
        seg.zone = f.selfZone;
        seg.takeover = f.threat;
        seg.lastMove = -1;
        seg.ticks = 0;
    }
    seg.rewards[static_cast<std::size_t>(seg.ticks)] = r;
    ++seg.ticks;
    if (move != core::Dir::None) {
        seg.lastMove = core::index(move);
    }
    const PaperEncoder::Features f1 = zoneEnc.decode(s1);
    if (sink.counts().options.featureCount() > 0) {
        // The option level's threat bit is the takeover condition (Threat::Incoming).
        assert(zoneEnc.threatRule() == PaperEncoder::Threat::Incoming);
        const auto t = static_cast<std::size_t>(seg.ticks - 1);
        rewardFeatures(world,
                       side,
                       move == core::Dir::None,
                       f1.threat,
                       config_->fsm.throwRange,
                       zoneEnc.zones(),
                       std::span<double, kRewardFeatures>(seg.features.data() + t * kRewardFeatures,
                                                          kRewardFeatures));
    }
    const bool full = seg.ticks >= config_->holdTicks;
    int opt = -1;
    if (seg.takeover) {
        if (!f1.threat || full) {
            opt = kHold;
        }
    } else if (f1.selfZone != seg.zone) {
        const ZoneGrid& zg = zoneEnc.zones();
        for (core::Dir d : core::kDirs) {
            if (zg.neighbour(seg.zone, d) == f1.selfZone) {
                opt = core::index(d);
            }
        }
        if (opt < 0) { // not a neighbour (cannot happen by walking): drop the stretch
            seg.start = -1;
            return;
        }
    } else if (f1.threat) {
        // A ball comes: the takeover ends the option. The stretch is attributed to the way
        // self was heading (the go-d it is consistent with), or to a hold if it stood.
        opt = seg.lastMove >= 0 ? seg.lastMove : kHold;
    } else if (full) {
        opt = kHold;
    }
    if (opt < 0) {
        return;
    }
    option(side, seg.start, opt, s1, seg, sink);
    seg.start = -1;
}

void LevelRecorder::option(int side, int s, int o, int s1, const OptionSegment& seg, Sink& sink) {
    const std::span<const double> rewards(seg.rewards.data(), static_cast<std::size_t>(seg.ticks));
    double sum = 0;
    for (const double r : rewards) {
        sum += r;
    }
    sink.apply(entry(Kind::Transition, s, o, s1, sum));
    for (std::size_t t = 0; t < rewards.size(); ++t) {
        sink.apply(entry(Kind::OptionReward, s, o, static_cast<int>(t), rewards[t]));
    }
    if (sink.counts().options.featureCount() > 0) {
        const std::span<const double> phi(seg.features.data(), rewards.size() * kRewardFeatures);
        for (std::size_t i = 0; i < phi.size(); ++i) {
            if (phi[i] != 0.0) { // one-hot bands and rare events: a few entries per tick
                sink.apply(entry(Kind::OptionFeature,
                                 s,
                                 o,
                                 static_cast<int>(i / kRewardFeatures),
                                 phi[i],
                                 static_cast<int>(i % kRewardFeatures)));
            }
        }
    }
    sink.apply(entry(Kind::OptionEnd, s, o, seg.ticks, 1.0));
    if (side == core::kPlayer) {
        if (playerLastGo_ >= 0 && !seg.takeover) {
            // Persistence: this option after a go, against what the per-state habits predict.
            const learning::FadingCounts& human = sink.counts().humanActions;
            const std::uint8_t* feasible =
                shape_->feasible.data() + static_cast<std::size_t>(s) * kOptionActions;
            std::array<double, kOptionActions> p{};
            double z = 0;
            for (int b = 0; b < kOptionActions; ++b) {
                p[static_cast<std::size_t>(b)] = feasible[b] ? human(s, b) + 1.0 : 0.0;
                z += p[static_cast<std::size_t>(b)];
            }
            for (int b = 0; b < kOptionActions && z > 0; ++b) {
                persist_[kRelations + relation(playerLastGo_, b)] +=
                    p[static_cast<std::size_t>(b)] / z;
            }
            persist_[relation(playerLastGo_, o)] += 1.0;
        }
        playerLastGo_ = !seg.takeover && o != kHold ? o : -1;
        sink.apply(entry(Kind::HumanAction, s, o, 0, 1.0));
    }
}

LevelRecorder::Relation LevelRecorder::relation(int previous, int option) {
    if (option == kHold) {
        return Stop;
    }
    if (option == previous) {
        return Same;
    }
    return core::dirFromIndex(option) == core::opposite(core::dirFromIndex(previous)) ? Back : Turn;
}

double LevelRecorder::persistence(Relation rel) const {
    return (persist_[rel] + 1.0) / (persist_[kRelations + rel] + 1.0);
}

bool LevelRecorder::setPersistenceCounts(const std::array<double, 2 * kRelations>& counts) {
    for (const double c : counts) {
        if (!(c >= 0) || !std::isfinite(c)) {
            return false;
        }
    }
    persist_ = counts;
    return true;
}

void LevelRecorder::breakSegments() {
    optionSegments_ = {};
    playerLastGo_ = -1;
    segments_ = {};
}

void LevelRecorder::clear() {
    persist_ = {};
    breakSegments();
}

void LevelRecorder::decay(double factor) {
    for (double& c : persist_) {
        c *= factor;
    }
}

} // namespace dodge::agent
