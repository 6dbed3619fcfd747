#pragma once
/// JSON the project writes (every --json file): strings escaped, numbers that are not finite
/// written as null, and a syntax check that every file passes before it is written, so that
/// a NaN or an unescaped quote is an error of the command, never an invalid file.
#include <optional>
#include <string>
#include <string_view>

namespace gk {

/// `s` as a JSON string literal, quotes included: " and \ escaped, control bytes as \u00XX.
std::string jsonString(std::string_view s);

/// `v` with `decimals` digits after the point, or null where it is not finite.
std::string jsonNumber(double v, int decimals);

/// Why `text` is not one JSON value (RFC 8259, by nlohmann::json), naming the line and column; nothing if it is.
std::optional<std::string> jsonSyntaxError(std::string_view text);

} // namespace gk
