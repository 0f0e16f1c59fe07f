// Strict option parsing: every option is declared, values are range-checked, unknown input is an error.
#include "app/cli.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace snell::app {

Command::Command(std::string name, std::string synopsis, std::string description, std::vector<OptionSpec> options,
                 std::vector<std::string> positional_names, size_t min_positionals, size_t max_positionals)
    : m_name(std::move(name)), m_synopsis(std::move(synopsis)), m_description(std::move(description)),
      m_options(std::move(options)), m_positional_names(std::move(positional_names)), m_min_pos(min_positionals),
      m_max_pos(max_positionals) {
    m_options.push_back({"--help", "", "show this help and exit"});
}

bool Command::parse(int argc, char** argv, int first) {
    for (int i = first; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg.size() > 1 && arg[0] == '-' &&
            !(arg.size() > 1 && (std::isdigit((unsigned char)arg[1]) || arg[1] == '.'))) {
            std::string key = arg, value;
            bool inline_value = false;
            auto eq = arg.find('=');
            if (eq != std::string::npos) key = arg.substr(0, eq), value = arg.substr(eq + 1), inline_value = true;
            const OptionSpec* spec = nullptr;
            for (const OptionSpec& o : m_options)
                if (o.name == key) spec = &o;
            if (!spec)
                throw UsageError("unknown option '" + key + "' for 'snell " + m_name + "' (see snell " + m_name +
                                 " --help)");
            if (key == "--help") {
                std::fputs(help().c_str(), stdout);
                return false;
            }
            if (spec->value_name.empty()) {
                if (inline_value) throw UsageError("option " + key + " takes no value");
                m_values[key] = "1";
            } else {
                if (!inline_value) {
                    if (i + 1 >= argc) throw UsageError("option " + key + " needs a value " + spec->value_name);
                    value = argv[++i];
                }
                m_values[key] = value;
            }
        } else {
            m_positionals.push_back(arg);
        }
    }
    if (m_positionals.size() < m_min_pos || m_positionals.size() > m_max_pos) {
        std::string expected;
        for (const auto& p : m_positional_names) expected += " " + p;
        throw UsageError("'snell " + m_name + "' expects" + (expected.empty() ? " no arguments" : expected) + " (got " +
                         std::to_string(m_positionals.size()) + " arguments)");
    }
    return true;
}

std::string Command::help() const {
    std::ostringstream s;
    s << "usage: snell " << m_name << " " << m_synopsis << "\n\n" << m_description << "\n";
    if (!m_options.empty()) {
        s << "\noptions:\n";
        for (const OptionSpec& o : m_options) {
            std::string left = "  " + o.name + (o.value_name.empty() ? "" : " " + o.value_name);
            if (left.size() < 26) left.resize(26, ' ');
            else left += "\n" + std::string(26, ' ');
            s << left << o.help << "\n";
        }
    }
    return s.str();
}

std::string Command::get(const std::string& option, const std::string& fallback) const {
    auto it = m_values.find(option);
    return it == m_values.end() ? fallback : it->second;
}

long long Command::get_int(const std::string& option, long long fallback, long long lo, long long hi) const {
    auto it = m_values.find(option);
    if (it == m_values.end()) return fallback;
    errno = 0;
    char* end = nullptr;
    long long v = std::strtoll(it->second.c_str(), &end, 10);
    if (errno || end == it->second.c_str() || *end != '\0' || v < lo || v > hi)
        throw UsageError(option + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                         "], got '" + it->second + "'");
    return v;
}

double Command::get_double(const std::string& option, double fallback, double lo, double hi) const {
    auto it = m_values.find(option);
    if (it == m_values.end()) return fallback;
    char* end = nullptr;
    double v = std::strtod(it->second.c_str(), &end);
    if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
        std::ostringstream s;
        s << option << " must be a number in [" << lo << ", " << hi << "], got '" << it->second << "'";
        throw UsageError(s.str());
    }
    return v;
}

std::string Command::get_choice(const std::string& option, const std::string& fallback,
                                const std::vector<std::string>& choices) const {
    std::string v = get(option, fallback);
    for (const auto& c : choices)
        if (c == v) return v;
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
    throw UsageError(option + " must be one of " + list + ", got '" + v + "'");
}

std::pair<int, int> parse_size(const std::string& option, const std::string& text, int max_side) {
    auto x = text.find('x');
    if (x == std::string::npos) throw UsageError(option + " must look like WxH (e.g. 512x512), got '" + text + "'");
    char* end = nullptr;
    long w = std::strtol(text.c_str(), &end, 10);
    bool ok = end == text.c_str() + x;
    long h = std::strtol(text.c_str() + x + 1, &end, 10);
    ok = ok && *end == '\0';
    if (!ok || w < 1 || h < 1 || w > max_side || h > max_side)
        throw UsageError(option + " must be WxH with 1 <= W, H <= " + std::to_string(max_side) + ", got '" + text +
                         "'");
    return {int(w), int(h)};
}

std::vector<double> parse_vec3(const std::string& option, const std::string& text) {
    std::vector<double> v;
    std::stringstream ss(text);
    std::string part;
    while (std::getline(ss, part, ',')) {
        char* end = nullptr;
        double d = std::strtod(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !std::isfinite(d)) v.clear(), v.push_back(NAN);
        else v.push_back(d);
    }
    if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
        throw UsageError(option + " must be X,Y,Z (three finite numbers), got '" + text + "'");
    return v;
}

}  // namespace snell::app
