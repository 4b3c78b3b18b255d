// Mitsuba 3 XML scenes (version 3 and the 2.x files still about): parsed with pugixml and
// translated into the darts JSON document the loader builds scenes from, with Mitsuba's
// defaults and conventions written out (docs/mitsuba-xml.md lists what is read and how).
// Errors name the XML file, line and column of the element at fault.
#pragma once
#include <map>
#include <string>
#include <nlohmann/json.hpp>

namespace musa {

struct SceneSource;

/// `$name` values for a scene's parameters (the command line's -D name=value), which take
/// precedence over its <default> elements.
using XmlParameters = std::map<std::string, std::string>;

/// The darts JSON of a Mitsuba XML scene (its text, read from `filename`). Records in
/// `src` where each JSON value came from, so that errors found while building the scene
/// name the XML element. Throws SceneError ("file:line:col: message").
nlohmann::json translateMitsubaXml(const std::string &text, const std::string &filename, const XmlParameters &params,
                                   SceneSource &src);

}  // namespace musa
