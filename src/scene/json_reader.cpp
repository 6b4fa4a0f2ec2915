#include "json_reader.h"

#include <cmath>
#include <sstream>

#include "snell/core/error.h"

namespace snell::json_detail {

using nlohmann::json;

std::string describe(const json& value) {
    std::string dumped = value.dump();
    if (dumped.size() > 40) dumped = dumped.substr(0, 37) + "...";
    return dumped;
}

std::string joinKeys(const std::set<std::string>& keys) {
    std::string out;
    for (const auto& k : keys) out += (out.empty() ? "" : ", ") + k;
    return out;
}

void ParseContext::fail(const std::string& path, const std::string& message, bool atKey) const {
    SourceLocation where{source, path, 0, 0};
    if (auto it = locations.find(atKey ? keyLocationPath(path) : path); it != locations.end()) {
        where.line = it->second.line;
        where.column = it->second.column;
    }
    throw UserError(where, message);
}

ObjectReader::ObjectReader(const ParseContext& context, const json& value, std::string path)
    : context_(context), value_(value), path_(std::move(path)) {
    if (!value_.is_object()) fail("expected an object, got " + describe(value_));
}

bool ObjectReader::has(const std::string& key) {
    known_.insert(key);
    return value_.contains(key);
}

const json& ObjectReader::raw(const std::string& key) {
    known_.insert(key);
    return value_.at(key);
}

std::string ObjectReader::pathOf(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
}

void ObjectReader::failAt(const std::string& key, const std::string& message) const {
    context_.fail(pathOf(key), message);
}

void ObjectReader::fail(const std::string& message) const {
    context_.fail(path_, message);
}

double ObjectReader::number(const std::string& key, double fallback, double lo, double hi,
                            const std::string& what, bool loOpen) {
    if (!has(key)) return fallback;
    return checkedNumber(raw(key), pathOf(key), lo, hi, what, loOpen);
}

int ObjectReader::integer(const std::string& key, int fallback, int lo, int hi,
                          const std::string& what) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    if (!v.is_number_integer() &&
        !(v.is_number() && v.get<double>() == std::floor(v.get<double>())))
        failAt(key, "expected " + what + ", got " + describe(v));
    const double d = v.get<double>();
    if (d < lo || d > hi)
        failAt(key, "expected " + what + " in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                        "], got " + describe(v));
    return static_cast<int>(d);
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    if (!v.is_boolean()) failAt(key, "expected true or false, got " + describe(v));
    return v.get<bool>();
}

std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    if (!v.is_string()) failAt(key, "expected a string, got " + describe(v));
    return v.get<std::string>();
}

Vec3 ObjectReader::vec3(const std::string& key, const Vec3& fallback, const std::string& what) {
    if (!has(key)) return fallback;
    return checkedVec3(raw(key), pathOf(key), what);
}

Color ObjectReader::color(const std::string& key, const Color& fallback, double hi) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    const std::string what = hi >= 1e30 ? "a non-negative number or [r, g, b]"
                                        : "a number in [0, " + trim(hi) + "] or [r, g, b]";
    if (v.is_number()) {
        const double g = checkedNumber(v, pathOf(key), 0.0, hi, what, false);
        return Color(g);
    }
    const Vec3 c = checkedVec3(v, pathOf(key), what);
    for (int i = 0; i < 3; ++i)
        if (!(c[i] >= 0.0 && c[i] <= hi)) failAt(key, "expected " + what + ", got " + describe(v));
    return c;
}

void ObjectReader::finish() const {
    for (const auto& [key, _] : value_.items()) {
        if (!known_.count(key))
            context_.fail(pathOf(key),
                          "unknown key \"" + key + "\" (known: " + joinKeys(known_) + ")", true);
    }
}

double ObjectReader::checkedNumber(const json& v, const std::string& path, double lo, double hi,
                                   const std::string& what, bool loOpen) const {
    if (!v.is_number()) context_.fail(path, "expected " + what + ", got " + describe(v));
    const double d = v.get<double>();
    const bool below = loOpen ? !(d > lo) : !(d >= lo);
    if (below || !(d <= hi) || !std::isfinite(d))
        context_.fail(path, "expected " + what + " in " + (loOpen ? "(" : "[") + trim(lo) + ", " +
                                trim(hi) + "], got " + describe(v));
    return d;
}

Vec3 ObjectReader::checkedVec3(const json& v, const std::string& path,
                               const std::string& what) const {
    if (!v.is_array() || v.size() != 3)
        context_.fail(path, "expected " + what + " as [x, y, z], got " + describe(v));
    Vec3 out;
    for (int i = 0; i < 3; ++i) {
        const std::string elementPath = path + "[" + std::to_string(i) + "]";
        if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
            context_.fail(elementPath, "expected a finite number, got " + describe(v[i]));
        out[i] = v[i].get<double>();
    }
    return out;
}

std::string ObjectReader::trim(double d) {
    std::ostringstream os;
    os << d;
    return os.str();
}

}  // namespace snell::json_detail
