#pragma once

#include <string>
#include <string_view>

namespace cropline::reports {

// Text made safe to place in HTML or SVG, inside elements or quoted attributes.
std::string escape_markup(std::string_view text);

}  // namespace cropline::reports
