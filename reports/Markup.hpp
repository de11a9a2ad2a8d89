#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace cropline::reports {

// Text made safe to place in HTML or SVG, inside elements or quoted attributes.
std::string escape_markup(std::string_view text);

// JSON to embed in a <script> element of a page, safe whatever the strings inside it hold.
std::string script_json(const nlohmann::json& j);

}  // namespace cropline::reports
