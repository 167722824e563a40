// libFuzzer target: the save loader (persist::decodeFile / decodePayload) and, for what decodes,
// the round trip through a LearningNpc. Any crash, sanitizer report or broken invariant (trap)
// is a finding.
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_data.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {

using namespace dodge;

/** Invariants of a decoded save: canonical bytes, and restore() then capture() is the identity. */
void checkDecoded(const persist::SaveData& data, std::uint16_t minor, std::string_view payload) {
    if (!data.meta.upgraded.empty()) {
        // An older format the decoder upgraded (an ego save before 1.2 loses its zone level):
        // it has no canonical bytes in its own minor; check the upgraded save in today's.
        minor = persist::kFormatMinor;
        payload = {};
    }
    const std::string again = persist::encodePayload(data, minor);
    if (!payload.empty() && again != payload) {
        __builtin_trap(); // two different byte strings decode to the same save
    }
    const persist::DecodeResult reread = persist::decodePayload(again, minor);
    if (!reread.ok() || !(reread.data->levels == data.levels)) {
        __builtin_trap();
    }
    std::uint64_t cells = 0;
    for (const persist::SavedLevel& l : data.levels) {
        cells += std::uint64_t{l.states} * l.actions;
    }
    // Keep the NPC small so each input stays fast (the loader itself has no such limit).
    if (cells > (1u << 16) || data.game.width * data.game.height > 2500) {
        return;
    }
    const auto npc = persist::restore(data, core::makeWorld(data.game).arena, data.game.seed);
    const persist::SaveData back = persist::capture(*npc, data.game);
    if (!(back.levels == data.levels) || back.meta.ticksObserved != data.meta.ticksObserved ||
        !persist::sameAgentConfig(back.agent, data.agent)) {
        __builtin_trap();
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
    if (size == 0) {
        (void)persist::decodeFile({});
        return 0;
    }
    // First byte: even = the rest is a whole file (header, checksums, inflate, content);
    // odd = the rest is a raw payload of minor (byte >> 1) % (kFormatMinor + 1), so mutations
    // reach the content checks without first having to forge a CRC.
    const std::uint8_t mode = bytes[0];
    const std::string_view rest(reinterpret_cast<const char*>(bytes + 1), size - 1);
    if ((mode & 1) == 0) {
        const persist::DecodeResult r = persist::decodeFile(rest);
        if (r.ok()) {
            checkDecoded(*r.data, r.frame.minor, {});
        } else if (r.problem.empty()) {
            __builtin_trap(); // every failure says what is wrong
        }
        return 0;
    }
    const auto minor = static_cast<std::uint16_t>((mode >> 1) % (persist::kFormatMinor + 1));
    const persist::DecodeResult r = persist::decodePayload(rest, minor);
    if (r.ok()) {
        checkDecoded(*r.data, minor, rest);
        // The framed file of a good payload decodes to the same save, deflated or not.
        for (const bool deflate : {false, true}) {
            const persist::DecodeResult f =
                persist::decodeFile(persist::framePayload(rest, minor, deflate));
            if (!f.ok() || !(f.data->levels == r.data->levels)) {
                __builtin_trap();
            }
        }
    } else if (r.problem.empty()) {
        __builtin_trap();
    }
    return 0;
}
