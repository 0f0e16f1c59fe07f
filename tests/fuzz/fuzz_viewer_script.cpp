// libFuzzer entry over the viewer's script parser: any text must parse into validated commands or throw
// snell::Error on one line naming the script, never crash, hang or leak.
#include "app/viewer/script.h"
#include "core/error.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string name = "fuzz-script";
    try {
        std::vector<snell::app::ScriptCommand> script =
            snell::app::parse_script_text(std::string(reinterpret_cast<const char*>(data), size), name);
        // What parse_script promises the viewer: every leading numeric argument is a finite number.
        for (const auto& c : script) {
            if (c.line < 1 || c.name.empty()) __builtin_trap();
            for (size_t i = 0; i < c.args.size(); ++i)
                if (c.name != "method" && c.name != "compare" && c.name != "tonemap" && c.name != "overlay" &&
                    c.name != "screenshot" && !std::isfinite(snell::app::script_number(c, i)))
                    __builtin_trap();
        }
    } catch (const snell::Error& e) {
        const std::string what = e.what();
        if (what.compare(0, name.size(), name) != 0 || what.find('\n') != std::string::npos) __builtin_trap();
    }
    return 0;
}
