// The browser preview's one page: self-contained HTML, CSS and script (no file, font or
// script from anywhere else), served by PreviewServer.
#pragma once
#include <string>

namespace musa {

/// The page's HTML.
const std::string &previewPage();

}  // namespace musa
