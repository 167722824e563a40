/** @file The ego level's rotation prior: EgoEncoder::turned agrees with turning the world, and
 *  withSymmetryPrior lends a pair its turned images' experience, bounded by the prior's weight. */
#include "dodge/agent/ego_encoder.hpp"
#include "dodge/agent/mdp_level.hpp"
#include "dodge/learning/experience.hpp"
#include "support/board.hpp"

#include <doctest/doctest.h>
#include <string>
#include <vector>

using namespace dodge;

namespace {

/** The board turned a quarter clockwise: (x, y) of a W x H board goes to (H - 1 - y, x). */
std::vector<std::string> turnBoard(const std::vector<std::string>& rows) {
    const std::size_t H = rows.size();
    const std::size_t W = rows.front().size();
    std::vector<std::string> out(W, std::string(H, '.'));
    for (std::size_t y = 0; y < H; ++y) {
        for (std::size_t x = 0; x < W; ++x) {
            char c = rows[y][x];
            switch (c) { // a ball's flight turns with the board
            case '>':
                c = 'v';
                break;
            case 'v':
                c = '<';
                break;
            case '<':
                c = '^';
                break;
            case '^':
                c = '>';
                break;
            default:
                break;
            }
            out[x][H - 1 - y] = c;
        }
    }
    return out;
}

int encode(const agent::EgoEncoder& ego, const std::vector<std::string>& rows, int owner) {
    std::vector<std::string_view> views(rows.begin(), rows.end());
    test::BoardOptions opts;
    opts.ballOwner = owner;
    return ego.encode(test::worldFromAscii(views, opts), core::kNpc);
}

} // namespace

TEST_CASE("ego encoder: a quarter turn of the world is a quarter turn of its state") {
    const std::vector<std::vector<std::string>> boards = {
        // A ball coming from the west, on the row below the NPC's; an obstacle north of it.
        {".......", ".......", "...#...", "...N...", "<......", ".......", "@......"},
        // A ball coming from the north on the NPC's column, a wall east of it.
        {"......N", "......^", ".......", ".......", ".......", "......v", "@......"},
        // The player poised to throw: in line 3 cells away, a ball ready; walls west and south.
        {".......", ".......", ".......", ".......", ".......", ".......", "N...@.."},
        // Nothing coming, boxed in on three sides.
        {"@......", ".......", "..#....", ".#N#...", ".......", ".......", "......."},
    };
    // Without the opponent features (the default): exact. With them the opponent's dominant
    // direction breaks diagonal ties x first, which no turn respects, so they are left out.
    for (const bool withOpponent : {false}) {
        const agent::EgoEncoder ego(withOpponent);
        for (std::size_t i = 0; i < boards.size(); ++i) {
            CAPTURE(i);
            CAPTURE(withOpponent);
            std::vector<std::string> board = boards[i];
            int s = encode(ego, board, core::kPlayer);
            for (int k = 1; k <= 4; ++k) {
                board = turnBoard(board);
                const int t = encode(ego, board, core::kPlayer);
                CAPTURE(ego.describe(s));
                CAPTURE(ego.describe(t));
                CHECK(t == ego.turned(s, 1));
                CHECK(ego.turned(s, 1) != -1);
                s = t;
            }
            CHECK(s == encode(ego, boards[i], core::kPlayer)); // four turns: back where it was
        }
    }
    // A turn is a permutation whose inverse is three more.
    const agent::EgoEncoder ego;
    std::vector<int> seen(static_cast<std::size_t>(ego.numStates()), 0);
    for (int s = 0; s < ego.numStates(); ++s) {
        const int t = ego.turned(s, 1);
        REQUIRE(t >= 0);
        REQUIRE(t < ego.numStates());
        ++seen[static_cast<std::size_t>(t)];
        CHECK(ego.turned(t, 3) == s);
    }
    for (int n : seen) {
        CHECK(n == 1);
    }
}

TEST_CASE(
    "symmetry prior: an unseen pair borrows its turned images, a well-seen one keeps its own") {
    auto encoder = std::make_unique<agent::EgoEncoder>();
    const agent::EgoEncoder& ego = *encoder;
    const agent::LevelShape shape = agent::MdpLevel::makeShape(ego, agent::RecordRule::Tick);
    REQUIRE(shape.turned.size() == static_cast<std::size_t>(ego.numStates()) * 3);
    learning::Experience e(static_cast<std::size_t>(ego.numStates()), 4);
    // A ball from the west on self's row (eta 2): seen 10 times, moving north (a = 0) led to
    // state s1 each time, reward -1. Its quarter turn (the ball from the north) is never seen.
    agent::EgoEncoder::Features f;
    f.ball = 2;
    f.ballDir = core::Dir::E;
    f.offset = 0;
    f.eta = 2;
    const int s = ego.compose(f);
    agent::EgoEncoder::Features g = f;
    g.eta = 1;
    g.offset = -1;
    const int s1 = ego.compose(g);
    for (int i = 0; i < 10; ++i) {
        e.record(static_cast<std::size_t>(s), 0, static_cast<std::size_t>(s1), -1.0);
    }
    const double weight = 3;
    const learning::Experience pooled = agent::withSymmetryPrior(e, shape, weight);
    // The turned pair: state turned once, action north turned once = east.
    const int t = ego.turned(s, 1);
    const int t1 = ego.turned(s1, 1);
    CHECK(e.visits(static_cast<std::size_t>(t), 1) == 0);
    CHECK(pooled.visits(static_cast<std::size_t>(t), 1) == doctest::Approx(weight));
    CHECK(pooled.count(static_cast<std::size_t>(t), 1, static_cast<std::size_t>(t1)) ==
          doctest::Approx(weight));
    CHECK(pooled.rewardSum(static_cast<std::size_t>(t), 1) == doctest::Approx(-weight));
    CHECK(pooled.visits(static_cast<std::size_t>(t), 0) == 0); // other actions borrow nothing
    // The seen pair's own images are unseen: its counts are unchanged.
    CHECK(pooled.visits(static_cast<std::size_t>(s), 0) == doctest::Approx(10));
    CHECK(pooled.count(static_cast<std::size_t>(s), 0, static_cast<std::size_t>(s1)) ==
          doctest::Approx(10));
    // Off: weight 0 leaves the experience as it was.
    const learning::Experience off = agent::withSymmetryPrior(e, shape, 0);
    CHECK(off.visits(static_cast<std::size_t>(t), 1) == 0);
    // Seen once only, an image lends one observation, not the whole weight.
    learning::Experience once(static_cast<std::size_t>(ego.numStates()), 4);
    once.record(static_cast<std::size_t>(s), 0, static_cast<std::size_t>(s1), -1.0);
    CHECK(agent::withSymmetryPrior(once, shape, weight).visits(static_cast<std::size_t>(t), 1) ==
          doctest::Approx(1));
}
