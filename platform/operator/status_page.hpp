#pragma once
// The status page (GET /): one self-contained HTML document, inline CSS and JS, no external
// assets (the box has no internet, and the page must not depend on one). It polls
// /status.json and draws the separation and the TCP speed of the last minute on a canvas.
#include <string_view>

namespace aca::op {

std::string_view status_page_html();

}  // namespace aca::op
