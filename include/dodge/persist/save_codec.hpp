/** The save file format: a fixed, checksummed header and a (deflated) little-endian payload. */
#pragma once

#include "dodge/persist/save_data.hpp"
#include "dodge/persist/save_error.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dodge::persist {

/**
 * Format version. Readers accept the current major with any minor <= kFormatMinor and branch on
 * the minor (docs/SAVES.md lists what each minor added); anything newer is refused by name.
 *   1.0  first format
 *   1.1  adds AgentConfig::imitation and each level's human-action counts (1.0 reads as 0 / none)
 *   1.2  the option zone level (record rule code 2, 5 actions, option statistics), the policy
 *        kind, value loss and hold ticks, and the acting solver's spec with a solved policy.
 *        An ego save of 1.0 or 1.1 loads with its ego counts kept and the zone level emptied
 *        (re-learned as options): SaveData::meta.upgraded says so.
 *   1.3  the ego state's poised-opponent values (EgoEncoder: 800 -> 1184 states, appended, so
 *        old state numbers stay), and the zone level's threat bit includes them. An ego save of
 *        1.2 loads with both levels' counts kept and its policies re-solved.
 *   1.4  the reward line weight (older saves read it as 0).
 *   1.5  the player's calm style (CalmStyle counts) and the zone level's option persistence
 *        counts, after the levels. Older saves load with both empty: the hold patrols until
 *        the style has been seen again, and options carry no persistence weight.
 */
inline constexpr std::uint16_t kFormatMajor = 1;
inline constexpr std::uint16_t kFormatMinor = 6;

/** "\x89DBS\r\n\x1a\n": the high byte and the CR LF / ^Z catch 7-bit and newline-mangling copies.
 */
inline constexpr std::array<unsigned char, 8> kMagic{0x89, 'D', 'B', 'S', '\r', '\n', 0x1a, '\n'};

/**
 * The header, frozen for every major so that any future file is at least recognised and named:
 *   0  magic[8]   8 major u16   10 minor u16   12 flags u32 (bit 0: payload deflated)
 *   16 payload length u64 (bytes stored after the header)
 *   24 raw length u64 (payload bytes before compression; = payload length when not deflated)
 *   32 CRC-32 of the stored payload u32   36 CRC-32 of bytes 0..35 u32
 * All integers little-endian.
 */
inline constexpr std::size_t kHeaderBytes = 40;
inline constexpr std::uint32_t kFlagDeflate = 1;
/** Largest file and payload accepted, so a bad length cannot allocate without bound. */
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t{1} << 30;

/** What the header said, for `save info`. */
struct FrameInfo {
    std::uint16_t major = 0;
    std::uint16_t minor = 0;
    std::uint32_t flags = 0;
    std::uint64_t fileBytes = 0;
    std::uint64_t storedBytes = 0; ///< payload as stored
    std::uint64_t rawBytes = 0;    ///< payload inflated
};

/**
 * A decoded save, or why not. `kind` and `problem` are set on failure; `problem` reads like
 * "bad checksum (the file is corrupt)" and has no path (see SaveError).
 */
struct [[nodiscard]] DecodeResult {
    std::optional<SaveData> data;
    FrameInfo frame;
    SaveProblem kind = SaveProblem::Corrupt;
    std::string problem;
    bool ok() const { return data.has_value(); }
};

/** The payload in format 1.`minor` (minor <= kFormatMinor; fields newer than minor are dropped). */
std::string encodePayload(const SaveData& data, std::uint16_t minor = kFormatMinor);
/** Header + payload, deflated when `deflate`. The CPU-heavy part of a write (run it off-thread). */
std::string
framePayload(std::string_view payload, std::uint16_t minor = kFormatMinor, bool deflate = true);
/** framePayload(encodePayload(data, minor), minor, deflate). */
std::string
encodeFile(const SaveData& data, std::uint16_t minor = kFormatMinor, bool deflate = true);

/**
 * Check and decode a whole file held in memory. Never throws (but bad_alloc), never reads out of
 * bounds: every length is checked against the bytes left before anything is allocated, every
 * index against its dimension, every number for NaN / Inf and its range, and trailing bytes
 * are corruption. O(length).
 */
DecodeResult decodeFile(std::string_view bytes);
/** Decode a payload of format 1.`minor` without a header (fuzzing, tests). */
DecodeResult decodePayload(std::string_view payload, std::uint16_t minor);

} // namespace dodge::persist
