// Command-line parsing for every `snell` command: declared options, strict validation, generated --help.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace snell::app {

/// A usage error (unknown option, missing or impossible value): the command prints it and exits with 2.
class UsageError : public std::runtime_error {
public:
    explicit UsageError(const std::string& m) : std::runtime_error(m) {}
};

/// One declared option. Flags have an empty `value_name`.
struct OptionSpec {
    std::string name;        ///< "--spp"
    std::string value_name;  ///< "N" (empty: a flag)
    std::string help;        ///< one line; mention the default
};

/// A command's declared interface and, after parse(), its values.
class Command {
public:
    Command(std::string name, std::string synopsis, std::string description, std::vector<OptionSpec> options,
            std::vector<std::string> positional_names, size_t min_positionals, size_t max_positionals);

    /// Parses argv[first..argc). Throws UsageError. Returns false when --help was given (help printed).
    bool parse(int argc, char** argv, int first);
    std::string help() const;
    const std::string& name() const { return m_name; }

    bool has(const std::string& option) const { return m_values.count(option) > 0; }
    std::string get(const std::string& option, const std::string& fallback = "") const;
    /// Integer in [lo, hi]; throws UsageError naming the option otherwise.
    long long get_int(const std::string& option, long long fallback, long long lo, long long hi) const;
    /// Finite number in [lo, hi]; throws UsageError otherwise.
    double get_double(const std::string& option, double fallback, double lo, double hi) const;
    /// One of `choices`; throws UsageError otherwise.
    std::string get_choice(const std::string& option, const std::string& fallback,
                           const std::vector<std::string>& choices) const;
    const std::vector<std::string>& positionals() const { return m_positionals; }

private:
    std::string m_name, m_synopsis, m_description;
    std::vector<OptionSpec> m_options;
    std::vector<std::string> m_positional_names;
    size_t m_min_pos, m_max_pos;
    std::map<std::string, std::string> m_values;
    std::vector<std::string> m_positionals;
};

/// Parses "W" "x" "H" as in --size 512x512.
std::pair<int, int> parse_size(const std::string& option, const std::string& text, int max_side);
/// Parses "X,Y,Z".
std::vector<double> parse_vec3(const std::string& option, const std::string& text);

}  // namespace snell::app
