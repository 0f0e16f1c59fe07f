// Scripted viewer input (for tests and reproducible demos): one command per line, '#' starts a comment. The viewer
// stops when the script has run to its end (or at --frames N, whichever comes first).
//
//   spp N                wait until every image on screen (walter, naive, or both in a split) has N samples/pixel
//   frames N             run N frames without input          orbit DX DY        left-drag by DX, DY pixels
//   pan DX DY            middle-drag                         zoom STEPS         wheel (positive: closer)
//   reset                Enter (initial view)                light X Y Z        put the light there
//   light-drag DX DY     Ctrl-drag (in the view plane)       light-push STEPS   Ctrl-wheel (along the view)
//   method NAME          walter | naive | pathtrace          compare MODE       off | split | toggle
//   exposure EV          display exposure                    tonemap NAME       pbr-neutral | aces | linear
//   resize W H           window size in pixels               minimize | restore iconify / restore the window
//   overlay on|off       show or hide the overlay            screenshot FILE    .png (shown) or .exr (mean)
#pragma once

#include <string>
#include <vector>

namespace snell::app {

struct ScriptCommand {
    std::string name;
    std::vector<std::string> args;
    int line = 0;
};

/// Parses and validates a script file; throws snell::Error naming the file and line for anything unknown.
std::vector<ScriptCommand> parse_script(const std::string& path);

/// The same parser over a script's text (the fuzz target's entry); `name` stands for the file in errors.
std::vector<ScriptCommand> parse_script_text(const std::string& text, const std::string& name);

/// Numeric argument i of a command (validated by parse_script).
double script_number(const ScriptCommand& c, size_t i);

}  // namespace snell::app
