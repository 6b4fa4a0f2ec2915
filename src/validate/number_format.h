#pragma once
// How the refraction validation prints numbers, shared by the sweep (failure messages,
// tolerance reasons, describe()) and the report writers, so that both spell a value the
// same way.
#include <cstdio>
#include <limits>
#include <string>

namespace snell::validate_detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline std::string formatNumber(const char* format, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, value);
    return buffer;
}
// Three significant digits, for messages.
inline std::string sci(double value) {
    return formatNumber("%.3g", value);
}
// Every digit of a double (round-trips), for records.
inline std::string full(double value) {
    return formatNumber("%.17g", value);
}
// Ten significant digits, for labels of inputs (indices, angles).
inline std::string labelNumber(double value) {
    return formatNumber("%.10g", value);
}

}  // namespace snell::validate_detail
