// libFuzzer target: control::parseScript, then walking the parsed ticks and writing them back.
#include "dodge/control/script.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
    using namespace dodge;
    const std::string_view text(reinterpret_cast<const char*>(bytes), size);
    const control::ParseResult parsed = control::parseScript(text, "fuzz");
    if (!parsed) {
        if (parsed.error().message.empty()) {
            __builtin_trap();
        }
        return 0;
    }
    const control::Script& script = parsed.script();
    // Walk a bounded number of ticks (repeats can make a script billions of ticks long).
    std::int64_t walked = 0;
    std::ostringstream out;
    {
        control::ScriptWriter writer(out);
        writer.header(script.directives());
        for (const control::ScriptTick t : script.ticks()) {
            const core::Command player = t.player.resolve(core::Dir::E);
            const core::Command npc = t.npc ? t.npc->resolve(core::Dir::W) : core::Command{};
            writer.add(player, npc);
            if (++walked == 2000) {
                break;
            }
        }
        writer.finish();
    }
    if (walked > script.tickCount()) {
        __builtin_trap();
    }
    // What the writer produced must parse again (a recording is always a valid script).
    const control::ParseResult again = control::parseScript(out.str(), "rewritten");
    if (!again) {
        __builtin_trap();
    }
    if (walked < 2000 && again.script().tickCount() != walked) {
        __builtin_trap();
    }
    return 0;
}
