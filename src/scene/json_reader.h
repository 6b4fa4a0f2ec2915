#pragma once
// A checked reader for the JSON objects of a user's file (the scene loader's building block):
// typed getters with defaults and range checks, and a final check that every key present was
// one the reader asked for, so a misspelt key is an error. Every failure is a UserError
// carrying the file, the JSON path and, where known, the line:column of the value.
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "json_locations.h"
#include "snell/core/math.h"

namespace snell::json_detail {

// A value as it appears in error messages: its JSON text, cut to 40 characters.
std::string describe(const nlohmann::json& value);

// The keys, sorted and comma-separated, for "(known: ...)" in error messages.
std::string joinKeys(const std::set<std::string>& keys);

// Everything one parse shares: the file name and the position of every value.
struct ParseContext {
    std::string source;
    JsonLocations locations;

    // Fails at the value at `path`, or at its key when `atKey`.
    [[noreturn]] void fail(const std::string& path, const std::string& message,
                           bool atKey = false) const;
};

// A JSON object being read: typed getters with defaults and range checks, and a
// final check that every key present was one the reader asked for.
class ObjectReader {
  public:
    ObjectReader(const ParseContext& context, const nlohmann::json& value, std::string path);
    ~ObjectReader() = default;

    bool has(const std::string& key);
    const nlohmann::json& raw(const std::string& key);
    std::string pathOf(const std::string& key) const;
    [[noreturn]] void failAt(const std::string& key, const std::string& message) const;
    [[noreturn]] void fail(const std::string& message) const;
    const ParseContext& context() const { return context_; }

    double number(const std::string& key, double fallback, double lo, double hi,
                  const std::string& what, bool loOpen = false);
    int integer(const std::string& key, int fallback, int lo, int hi, const std::string& what);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key, const std::string& fallback);
    template <typename Enum>
    Enum choice(const std::string& key, Enum fallback, const std::map<std::string, Enum>& options) {
        if (!has(key)) return fallback;
        const std::string name = string(key, "");
        if (auto it = options.find(name); it != options.end()) return it->second;
        std::set<std::string> names;
        for (const auto& [n, _] : options) names.insert(n);
        failAt(key, "unknown value \"" + name + "\" (known: " + joinKeys(names) + ")");
    }
    Vec3 vec3(const std::string& key, const Vec3& fallback, const std::string& what);
    // A colour: [r, g, b] or one number for grey; each channel in [lo, hi].
    Color color(const std::string& key, const Color& fallback, double hi = 1e30);
    // Rejects any key no getter asked for, naming the ones that are known.
    void finish() const;

    double checkedNumber(const nlohmann::json& v, const std::string& path, double lo, double hi,
                         const std::string& what, bool loOpen) const;
    Vec3 checkedVec3(const nlohmann::json& v, const std::string& path,
                     const std::string& what) const;
    static std::string trim(double d);

  private:
    const ParseContext& context_;
    const nlohmann::json& value_;
    std::string path_;
    std::set<std::string> known_;
};

}  // namespace snell::json_detail
